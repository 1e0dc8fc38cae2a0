# Mission parameters (vsrrt run / batch --config): the servo's depths from perception instead of the
# paper's constant Z* = 0.3 m. The reference view's rays are cast from the goal pose against the
# obstacle boxes perception found (vsrrt/pipeline/obstacle_depth.h) - what a real robot knows, not the
# simulator's truth - and the servo stops at a 0.3 px mean image error instead of 0.5 px.
# Seeds 0-99: 100/100 success, median final error 0.34 mm, max 1.36 mm (docs/EXPERIMENTS.md,
# "The whole mission"); the defaults (the paper's) give 98/100.
execution:
  servo_depth_from_perception: true
servo:
  servo:
    convergence_threshold_px: 0.3
