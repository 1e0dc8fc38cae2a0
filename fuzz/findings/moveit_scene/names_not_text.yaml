name: [a, b]
robot_state: {joint_state: {name: [{left_s0: 1}], position: [0.1]}}
world:
  collision_objects:
    - id: {not: text}
      header: 5
      primitives: [{type: [box], dimensions: [1, 1, 1]}]
      primitive_poses: [{position: [0, 0, 0]}]
