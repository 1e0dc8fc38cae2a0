world:
  collision_objects:
    - id: box
      primitives:
        - type: box
          dimensions: [0.1, [0.2], {z: 0.3}]
      primitive_poses:
        - position: [0.5, 0, 0]
