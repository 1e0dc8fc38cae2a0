# Franka Emika Panda, as MoveIt's own tests know it (moveit_resources: panda_description and the SRDF of
# panda_moveit_config), with a wrist camera that its URDF does not have, mounted beside the hand.
#   vsrrt run --robot configs/robots/panda.yaml --seed 3 --out out/panda3
# Its files come through package:// URIs, searched in --package-path folders, then the package_paths
# below, then $ROS_PACKAGE_PATH. The build makes build/ros_packages/moveit_resources_panda_description
# a link to ../shared/data/panda (this machine's copy); on a ROS machine point --package-path at the
# folder holding moveit_resources_panda_description instead.
name: panda
urdf: package://moveit_resources_panda_description/panda.urdf
srdf: package://moveit_resources_panda_description/panda.srdf
package_paths: [../../build/ros_packages]
planning_group: panda_arm
arm_base_link: panda_link0
wrist_camera:
  link: panda_wrist_camera              # added to the URDF: the optical frame (z forward, x right, y down)
  mount:                                # on the hand, 7 cm beside its axis, looking along the fingers
    parent: panda_hand                  # (outside the camera's view: they would move with the image)
    xyz: [0.07, 0.0, 0.06]
    rpy_deg: [0, 0, 0]
  width: 640
  height: 400
  fx: 404
  fy: 404
scene: ../../scenes/panda_tabletop.yaml
scene_generator:                        # targets in front of the arm (table frame [m])
  target_x_min: -0.15
  target_x_max: 0.05
  target_y_min: -0.25
  target_y_max: 0.25
mission:
  perception:
    crop: {min: [0.12, -0.8, -0.25], max: [1.2, 0.8, 0.8]}   # the table in front of the base, above the floor
    self_filter:
      arms: [{base_link: panda_link0, tip_link: panda_hand}]
