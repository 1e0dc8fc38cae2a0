depth_camera:
  width: 320
  height: 240
  hfov_deg: 60
  position: [1.5, 0, 0.8]
  rpy_deg: [0, 120, 180]
  noise: {enabled: true, sigma_base_mm: 1, dropout: 0.01, seed: 4}
  calibration_error: {translation_mm: [1, 0, 0], rotation_deg: [0, 0.5, 0]}
wrist_camera: {width: 320, height: 200, fx: 200, fy: 200, cx: 160, cy: 100, distortion: [0.01, 0], z_near: 0.02, z_far: 3}
robot:
  initial_q: {left_s1: -0.5}
  kinematic_error: {enabled: false}
table: {center: [0.8, 0, -0.2], size: [0.6, 1.0, 0.03], yaw_deg: 5, leg_height: 0.6, texture_seed: 3}
