<?xml version="1.0" encoding="UTF-8"?>
<!-- A Fast DDS XML profile used by the QoS tests: a keep-all reliable pair. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_writer profile_name="test_keep_all_writer">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
      </qos>
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos></topic>
    </data_writer>
    <data_reader profile_name="test_keep_all_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
      </qos>
      <topic><historyQos><kind>KEEP_ALL</kind></historyQos></topic>
    </data_reader>
    <!-- Deliberately inconsistent: the liveliness announcement period exceeds the lease
         duration. Fast DDS refuses to create a writer with it. -->
    <data_writer profile_name="test_inconsistent_writer">
      <qos>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
          <announcement_period><sec>2</sec></announcement_period>
        </liveliness>
      </qos>
    </data_writer>
  </profiles>
</dds>
