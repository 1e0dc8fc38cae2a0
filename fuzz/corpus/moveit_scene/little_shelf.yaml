name: little_shelf
robot_state:
  joint_state:
    name: [left_s0, l_gripper_l_finger_joint]
    position: [0.1, 0.02]
allowed_collision_matrix:
  entry_names: [left_hand, torso, no_such_link]
  entry_values:
    - [false, true, true]
    - [true, false, false]
    - [true, false, false]
world:
  collision_objects:
    - id: can
      header: {frame_id: world}
      primitives:
        - type: cylinder
          dimensions: [0.14, 0.03]
      primitive_poses:
        - position: [1.0, 0.2, 0.1]
          orientation: [0, 0, 0, 1]
    - id: shelf
      pose: {position: {x: 1.0, y: 0.0, z: 0.0}, orientation: {x: 0, y: 0, z: 0.7071067811865476, w: 0.7071067811865476}}
      primitives:
        - {type: box, dimensions: [1.2, 1.0, 0.04]}
        - {type: sphere, dimensions: [0.05]}
      primitive_poses:
        - {position: [0.1, 0, 0.3], orientation: [0, 0, 0, 1]}
        - {position: [0, 0, 0], orientation: [0, 0, 0, 1]}
