# The paper's setup: Baxter in front of a table with a few objects; the left wrist camera must reach a
# pre-grasp view of the target. World frame = Baxter's base frame (x forward, y left, z up) [m];
# the floor is at z = floor_z. See docs/frames.md. Every field is optional; absent fields keep defaults.
name: tabletop
floor_z: -0.93

robot:                   # the robot itself comes from its config (configs/robots/baxter.yaml)
  # Baxter's untucked "neutral" pose [rad]; the right arm mirrors the left.
  initial_q: {left_s0: 0.0, left_s1: -0.55, left_e0: 0.0, left_e1: 0.75, left_w0: 0.0, left_w1: 1.26, left_w2: 0.0,
              right_s0: 0.0, right_s1: -0.55, right_e0: 0.0, right_e1: 0.75, right_w0: 0.0, right_w1: 1.26, right_w2: 0.0}
  # The "true" robot differs from the model the controllers use (zero offsets, link lengths).
  kinematic_error: {enabled: true, seed: 1}

table:
  center: [0.80, 0.0, -0.21]   # centre of the top slab; its top is at z = -0.19 (0.74 m above the floor)
  size: [0.80, 1.40, 0.04]
  leg_height: 0.70
  texture_seed: 1000

objects:
  - {name: cereal_box, shape: box, size: [0.07, 0.19, 0.27], position: [0.86, 0.30], yaw_deg: 10, texture_seed: 1}
  - {name: target_box, shape: box, size: [0.12, 0.16, 0.08], position: [0.66, 0.20], yaw_deg: -15, texture_seed: 2}
  - {name: can, shape: cylinder, diameter: 0.08, height: 0.16, position: [0.62, 0.42], texture_seed: 3}
  - {name: tall_can, shape: cylinder, diameter: 0.10, height: 0.24, position: [0.92, 0.05], texture_seed: 4}
  - {name: book, shape: box, size: [0.22, 0.15, 0.04], position: [0.75, -0.25], yaw_deg: 30, texture_seed: 5}
target: target_box
goal:
  look_at_target: {standoff: 0.30, yaw_deg: 0}   # wrist camera 0.30 m above the target's top, looking down

depth_camera:            # the pedestal RGB-D camera (Kinect-like), across the table from the robot
  width: 640
  height: 480
  hfov_deg: 58
  # 1.88 m above the floor, looking down at ~50 deg: from lower (0.55 m, ~34 deg) tall objects hid the
  # ones behind them (7 of 50 seeded scenes had an object seen as a sliver; docs/EXPERIMENTS.md Fig. 6).
  position: [1.75, 0.0, 0.95]
  look_at: [0.80, 0.0, -0.19]
  z_near: 0.3
  z_far: 4.0
  noise: {enabled: false, sigma_base_mm: 0.5, sigma_quadratic_mm: 1.5, dropout: 0.0, seed: 0}
  calibration_error: {translation_mm: [0, 0, 0], rotation_deg: [0, 0, 0]}

wrist_camera:            # Baxter's left hand camera (its link and intrinsics: configs/robots/baxter.yaml)
  distortion: [0, 0, 0, 0, 0]
