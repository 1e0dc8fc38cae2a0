world: {collision_objects: [42]}
