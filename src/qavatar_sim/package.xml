<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>qavatar_sim</name>
  <version>0.1.0</version>
  <description>
    qavatar's MuJoCo simulation: Panda and UR5e arm models and the Door and Wipe scenes written
    as MJCF from primitive geometry, an arm layer shaped like ros2_control's hardware interface
    (joint-velocity and gripper controllers, watchdog hold), the Door and Wipe tasks
    implementing qavatar_core's Env interface, an env registry, and the sim_node executable.
    Links no LibTorch.
  </description>
  <maintainer email="dev@qavatar.invalid">qavatar developers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>cmake</buildtool_depend>
  <depend>libmujoco-dev</depend>
  <depend>libglfw3-dev</depend>
  <depend>libpng-dev</depend>
  <depend>libeigen3-dev</depend>
  <depend>qavatar_core</depend>
  <depend>qavatar_msgs</depend>
  <depend>nlohmann-json-dev</depend>
  <test_depend>libgtest-dev</test_depend>
  <test_depend>xvfb</test_depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
