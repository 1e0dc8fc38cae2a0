# A robot config whose fields have the wrong kinds: each must be bad input naming the field.
name: [not, a, name]
urdf: 42
planning_group: {group: arm}
wrist_camera:
  link: camera
  mount: {parent: hand, xyz: [0.1, x], rpy_deg: 7}
  width: -640
