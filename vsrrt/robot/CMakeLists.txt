# vsrrt_robot: written with the robot kinematics
