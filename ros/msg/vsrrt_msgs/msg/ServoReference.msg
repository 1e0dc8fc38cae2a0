# The visual servo's reference: the wrist camera's view at the goal, as it was taught (latched on
# /vsrrt/reference; vsrrt ros-sim publishes the one its true robot takes at the goal).
Header header
sensor_msgs/Image image              # rgb8
sensor_msgs/Image mask               # mono8, non-zero where features may be (hides the gripper); empty: all
sensor_msgs/Image depth              # 32FC1, depth along the optical axis [m], NaN unknown; empty: none
sensor_msgs/CameraInfo camera_info   # of the camera that took it
sensor_msgs/JointState joint_state   # the arm's joints when it was taken
