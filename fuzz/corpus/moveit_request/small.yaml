group_name: left_arm
planner_id: RRTConnectkConfigDefault
allowed_planning_time: 5
start_state:
  joint_state: {name: [left_s0, left_s1], position: [0.1, -0.2]}
goal_constraints:
  - joint_constraints:
      - {joint_name: left_s0, position: 0.5, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1}
      - {joint_name: left_e1, position: 1.2}
