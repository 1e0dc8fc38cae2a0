# A Panda on the edge of a table, the default scene of configs/robots/panda.yaml: the table and objects
# scaled to its reach (0.85 m), the pedestal RGB-D across the table. World frame = the Panda's base
# (panda_link0: x forward, y left, z up) [m]; the table top is at z = 0. Fields as in scenes/tabletop.yaml.
name: panda_tabletop
floor_z: -0.75

robot:
  # MoveIt's "ready" pose [rad], fingers open [m].
  initial_q: {panda_joint1: 0.0, panda_joint2: -0.785, panda_joint3: 0.0, panda_joint4: -2.356, panda_joint5: 0.0,
              panda_joint6: 1.571, panda_joint7: 0.785, panda_finger_joint1: 0.035, panda_finger_joint2: 0.035}
  kinematic_error: {enabled: true, seed: 1}

table:
  center: [0.55, 0.0, -0.02]   # its top at z = 0, its near edge 0.25 m in front of the base
  size: [0.60, 0.90, 0.04]
  leg_height: 0.71
  texture_seed: 1000

objects:
  - {name: cereal_box, shape: box, size: [0.07, 0.16, 0.22], position: [0.72, 0.24], yaw_deg: 10, texture_seed: 1}
  - {name: target_box, shape: box, size: [0.12, 0.16, 0.08], position: [0.50, 0.10], yaw_deg: -15, texture_seed: 2}
  - {name: can, shape: cylinder, diameter: 0.07, height: 0.14, position: [0.42, 0.30], texture_seed: 3}
  - {name: tall_can, shape: cylinder, diameter: 0.09, height: 0.22, position: [0.70, -0.14], texture_seed: 4}
  - {name: book, shape: box, size: [0.20, 0.14, 0.04], position: [0.45, -0.25], yaw_deg: 30, texture_seed: 5}
target: target_box
goal:
  look_at_target: {standoff: 0.30, yaw_deg: 0}

depth_camera:
  width: 640
  height: 480
  hfov_deg: 58
  position: [1.40, 0.0, 0.85]
  look_at: [0.55, 0.0, 0.0]
  z_near: 0.3
  z_far: 4.0
