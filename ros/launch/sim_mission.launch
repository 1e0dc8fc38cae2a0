<?xml version="1.0"?>
<!-- The whole system over ROS 1 in one command (roslaunch starts the master when none runs):
       export ROS_PACKAGE_PATH=$PWD/build/ros_packages:/usr/share
       roslaunch vsrrt_ros sim_mission.launch seed:=3 out:=$PWD/out/ros3
     the simulated Baxter (vsrrt ros-sim) on the Baxter SDK's topics, robot_state_publisher for tf and
     RViz, and the mission (vsrrt ros-mission) against them; the launch ends when the mission does. -->
<launch>
  <arg name="seed" default="3" doc="The scene: vsrrt run's --seed"/>
  <arg name="out" default="$(env PWD)/out/ros_mission" doc="Where run.json and report.html go"/>
  <arg name="real_time_factor" default="1" doc="Simulated seconds per wall second at most"/>
  <arg name="mission_args" default="" doc="More vsrrt run options, e.g. --planner RRTstar"/>
  <arg name="rviz" default="false" doc="Start RViz with rviz/vsrrt.rviz (needs a display and the rviz package)"/>

  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(find vsrrt_ros)/models/baxter/baxter.urdf"/>

  <node pkg="vsrrt_ros" type="vsrrt" name="vsrrt_sim" args="ros-sim --seed $(arg seed) --quiet" output="screen">
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
  </node>

  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
    <remap from="joint_states" to="/robot/joint_states"/>
  </node>

  <node pkg="vsrrt_ros" type="vsrrt" name="vsrrt_mission" required="true" output="screen"
        args="ros-mission --seed $(arg seed) --out $(arg out) $(arg mission_args)"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find vsrrt_ros)/rviz/vsrrt.rviz"/>
</launch>
