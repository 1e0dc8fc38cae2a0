planner: {planner: RRTstar, time_limit_s: 0.5, seed: 3}
collision: {link_padding: 0.02}
timing: {velocity_scale: 0.4}
execution: {settle_time_s: 1.5, guard_servo_steps: false}
success: {max_position_error_mm: 3, max_orientation_error_deg: 1}
perception_scoring: {truth_margin: 0.02}
