<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>qavatar_system_tests</name>
  <version>0.1.0</version>
  <description>
    Workspace-level system tests of qavatar that span processes and packages: the package
    boundaries as an outside project sees them (qavatar_sim without LibTorch, qavatar_core
    without Fast DDS), and later the node graph, fault injection and foreign DDS clients.
    Builds and installs nothing but tests.
  </description>
  <maintainer email="dev@qavatar.invalid">qavatar developers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>cmake</buildtool_depend>
  <test_depend>qavatar_msgs</test_depend>
  <test_depend>qavatar_core</test_depend>
  <test_depend>qavatar_sim</test_depend>
  <test_depend>qavatar_bringup</test_depend>
  <test_depend>binutils</test_depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
