<?xml version="1.0"?>
<package format="2">
  <name>vsrrt_ros</name>
  <version>0.1.0</version>
  <description>vsrrt's ROS 1 layer as roslaunch finds it: the vsrrt program (ros-sim, ros-mission,
    ros-perception), the launch files and the RViz config. Built by vsrrt's CMake into
    build/ros_packages/vsrrt_ros (put build/ros_packages on ROS_PACKAGE_PATH).</description>
  <maintainer email="vsrrt@localhost">vsrrt</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>baxter_core_msgs</exec_depend>
  <exec_depend>vsrrt_msgs</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
</package>
