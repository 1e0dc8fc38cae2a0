# Segmentation parameters for clouds in the world frame W (docs/frames.md: the robot's base, z up, the
# table top near z = -0.19 m in the default scene), e.g. the simulator's pedestal depth camera. These are the defaults of
# vsrrt/perception/segmentation_params.h, spelled out; every field is optional. Lengths [m], angles [deg].
preset: world
method: fast                # fast (this project's plane and clusters) | paper (PCL's SACSegmentation + k-d tree clusters)
crop:                       # keep points in this box (in front of the robot, above the floor, below its head)
  enabled: true
  min: [0.25, -1.0, -0.45]
  max: [1.60, 1.0, 0.50]
plane:                      # RANSAC for the table
  method: fast              # fast (ours: subsampled scoring + least squares) | pcl (SACSegmentation)
  distance_threshold: 0.01  # inlier band half-width
  constrain_normal: true    # the table is near horizontal...
  expected_normal: [0, 0, 1]  # ...with "up" along world z
  max_normal_angle_deg: 10
  max_iterations: 500
  probability: 0.999
  sample_size: 4000         # fast: points each hypothesis is scored on
  refine_iterations: 3
  min_inliers: 500
  below_margin: 0.01        # points further below the plane are dropped (table edge, legs)
  seed: 0
table:                      # the table obstacle: inliers' rectangle, a slab below the top
  thickness: 0.04
  padding: 0.0
self_filter:                # capsules around the arms (nominal model, current joint positions)
  enabled: true
  arms: []                  # [{base_link, tip_link}, ...]: a robot config names its arms (configs/robots/)
  radius_from_model: true   # each capsule covers its link's collision shapes
  radius: 0.07              # used for links without shapes
  padding: 0.05             # covers the nominal model's error at the hand (up to ~5.6 cm in simulation)
  tip_extension: 0.0
  hand_link_capsules: true  # gripper base and fingers: one capsule each (not one over the whole hand)
cluster:                    # Euclidean clustering
  method: auto              # auto | organized (image-space neighbours) | kdtree (PCL, k-d tree)
  tolerance: 0.02
  min_size: 50
  max_size: 1000000
  max_pixel_gap: 12
box:                        # boxes around clusters
  padding: 0.01             # added to the published obstacle
  extend_to_table: true     # down to the table top: nothing hides under an object
  obstacle: oriented        # oriented (yaw about the table normal) | axis_aligned
  hull_bin: 0.002
  trim_fraction: 0.002      # fitted box ignores this fraction of points per side (depth noise)
