<?xml version="1.0"?>
<package format="2">
  <name>baxter_core_msgs</name>
  <version>0.1.0</version>
  <description>The Baxter SDK's JointCommand, defined by vsrrt with the SDK's fields (same MD5 sum) so that
    vsrrt builds without the SDK.</description>
  <maintainer email="vsrrt@localhost">vsrrt</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
</package>
