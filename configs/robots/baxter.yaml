# Baxter (Rethink Robotics), the paper's robot and vsrrt's default: `vsrrt run` is `vsrrt run --robot
# configs/robots/baxter.yaml`. A robot config names no code: copy this file for another arm (see
# configs/robots/panda.yaml for one whose URDF has meshes, package:// paths and no camera frame).
# Relative paths are against this file's folder; urdf and srdf may be package:// URIs.
name: baxter
urdf: ../../models/baxter/baxter.urdf   # primitive collision shapes written for this project
srdf: ../../models/baxter/baxter.srdf   # groups as MoveIt's baxter_moveit_config names them
planning_group: left_arm                # the SRDF group the mission plans
arm_base_link: base                     # the servo's and the goal IK's chain: base ...
wrist_camera:                           # ... to the left hand camera's optical frame
  link: left_hand_camera
  width: 640
  height: 400
  fx: 404
  fy: 404
scene: ../../scenes/tabletop.yaml       # its default scene; --seed N scenes draw on it
scene_generator:                        # where --seed N puts the target (table frame [m]): the left arm's side
  target_x_max: 0.05
  target_y_min: 0.0
  target_y_max: 0.45
mission:                                # mission parameter sections it needs, under the user's --config
  perception:
    self_filter:
      arms:                             # the self-filter removes the points near both arms
        - {base_link: base, tip_link: left_hand}
        - {base_link: base, tip_link: right_hand}
    # perception: {self_calibrate_camera: true} registers the links fixed to the base (no kinematic error;
    # the arms' nominal model is off on purpose, and at the start pose they are out of the pedestal
    # camera's view) and the floor under the pedestal's foot (the torso and the column are seen from the
    # side only: the floor fixes the height). Without the median rejector: the floor's many close pairs
    # made it drop the links' pairs. Every second pixel, down to 2 cm pairs: with the depth noise on, finer
    # stages kept a biased few of the links' points (docs/EXPERIMENTS.md, issue 15 (b)).
    camera_calibration: {links: [torso, pedestal], floor: true, median_factor: 0, cloud_stride: 2,
                         correspondence_distances: [0.15, 0.08, 0.04, 0.02]}
