name: two_boxes
objects:
  - {name: a, size: [0.1, 0.1, 0.1], position: [0.7, 0.1]}
  - {name: b, shape: cylinder, diameter: 0.05, height: 0.1, position: [0.8, -0.1, -0.1]}
target: a
goal: {position: [0.7, 0.1, 0.2], rpy_deg: [180, 0, 90]}
