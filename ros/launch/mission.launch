<?xml version="1.0"?>
<!-- The mission alone, against a real Baxter (its SDK's topics; see docs/ROS.md's checklist first):
       roslaunch vsrrt_ros mission.launch out:=$HOME/vsrrt_run reference_dir:=$HOME/taught_reference
     The goal comes from a geometry_msgs/PoseStamped on goal_topic (the wrist camera's pose in `base`);
     the servo's reference from reference_dir (a folder SaveServoReference wrote) or the reference topic.
     There is no ground truth: run.json's errors and collisions are null. -->
<launch>
  <arg name="out" doc="Where run.json and report.html go"/>
  <arg name="goal_topic" default="/vsrrt/goal"/>
  <arg name="reference_dir" default="" doc="A taught reference; empty: the latched /vsrrt/reference"/>
  <arg name="command_rate" default="100" doc="JointCommand rate [Hz]"/>
  <arg name="max_image_age" default="0.1" doc="Wrist images older than this [s] are not used"/>
  <arg name="mission_args" default="" doc="More vsrrt run options, e.g. --config slow.yaml"/>

  <node pkg="vsrrt_ros" type="vsrrt" name="vsrrt_mission" required="true" output="screen"
        args="ros-mission --real-robot --out $(arg out) $(arg mission_args)">
    <param name="goal_topic" value="$(arg goal_topic)"/>
    <param name="reference_dir" value="$(arg reference_dir)"/>
    <param name="command_rate" value="$(arg command_rate)"/>
    <param name="max_image_age" value="$(arg max_image_age)"/>
  </node>
</launch>
