<?xml version="1.0" encoding="UTF-8" ?>
<!-- A user's override (test_qos_override): the reliable preset with a history of 3. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_writer profile_name="qavatar_reliable">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>3</depth></historyQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability></qos>
    </data_writer>
    <data_reader profile_name="qavatar_reliable">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>3</depth></historyQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability></qos>
    </data_reader>
  </profiles>
</dds>
