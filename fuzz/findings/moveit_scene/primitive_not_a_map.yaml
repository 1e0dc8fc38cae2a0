world:
  collision_objects:
    - id: shelf
      header: {frame_id: world}
      primitives: [box]
      primitive_poses: [{position: [0, 0, 0]}]
