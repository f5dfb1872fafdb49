<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>qavatar_bringup</name>
  <version>0.1.0</version>
  <description>
    The user's entry point to qavatar: the `qavatar` command line (bench, and the verbs other
    packages install), launch files and the launcher for the node graph, the experiment
    runner and report, and the shipped Panda source artifacts.
  </description>
  <maintainer email="dev@qavatar.invalid">qavatar developers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>cmake</buildtool_depend>
  <depend>qavatar_msgs</depend>
  <depend>qavatar_core</depend>
  <depend>qavatar_sim</depend>
  <depend>nlohmann-json-dev</depend>
  <depend>libcli11-dev</depend>
  <test_depend>libgtest-dev</test_depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
