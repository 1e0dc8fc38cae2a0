name: codes
world:
  collision_objects:
    - id: ball
      header: {frame_id: /world}
      pose: {position: [0.5, 0, 0.2], orientation: {x: 0, y: 0, z: 0, w: 1}}
      primitives: [{type: 2, dimensions: [0.05]}, {type: 1, dimensions: [0.1, 0.2, 0.3]}, {type: 3, dimensions: [0.2, 0.04]}]
      primitive_poses: [{position: {x: 0, y: 0, z: 0}}, {position: [0, 0.3, 0]}, {orientation: [0, 0, 0.7071, 0.7071]}]
