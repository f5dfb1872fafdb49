<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>qavatar_core</name>
  <version>0.1.0</version>
  <description>
    qavatar's learning library: the header-only Env interface, neural networks (MLP,
    tanh-Gaussian actor, twin critic), replay buffer, SAC, checkpoints and configuration on
    LibTorch and Eigen, with no DDS and no MuJoCo; plus the learner_node and policy_node
    executables, which alone talk DDS.
  </description>
  <maintainer email="dev@qavatar.invalid">qavatar developers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>cmake</buildtool_depend>
  <depend>libtorch-dev</depend>
  <depend>libeigen3-dev</depend>
  <depend>libyaml-cpp-dev</depend>
  <depend>zlib1g-dev</depend>
  <depend>qavatar_msgs</depend>
  <build_depend>nlohmann-json-dev</build_depend>  <!-- the benchmarks' JSON lines -->
  <exec_depend>libopenblas0-pthread</exec_depend>
  <test_depend>libgtest-dev</test_depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
