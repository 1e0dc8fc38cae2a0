<?xml version="1.0"?>
<package format="2">
  <name>vsrrt_msgs</name>
  <version>0.1.0</version>
  <description>Messages of vsrrt's ROS layer: the mission's status, the servo's reference, the simulator's
    contact ground truth.</description>
  <maintainer email="vsrrt@localhost">vsrrt</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
