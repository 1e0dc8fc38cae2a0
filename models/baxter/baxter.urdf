<?xml version="1.0"?>
<!--
  Baxter (Rethink Robotics) for vsrrt: kinematics and primitive collision/visual geometry.

  Written for this project. Joint names, origins, axes, position/velocity/effort limits, the
  arm links' collision cylinders and the masses/inertias of the arm links are the facts of Rethink
  Robotics' baxter_description URDF (BSD licence); every mesh of that file is replaced by boxes,
  cylinders and spheres here, and the torso, pedestal, screen and gripper shapes are our own
  estimates of the real robot's size. Visuals repeat the collision shapes with a colour.

  Frames: the root link `base` is the world frame W of vsrrt (x forward, y left, z up, at the
  torso origin on the pedestal); the floor is at z = -0.93 m. Angles [rad], lengths [m].
  Movable joints: the 14 arm joints left_/right_ s0 s1 e0 e1 w0 w1 w2 (the head is fixed).
  Fixed *_visual links carry the reference's second collision cylinder of the elbow and forearm.
-->
<robot name="baxter">

  <!-- ================= body ================= -->
  <!-- World frame W. No geometry. -->
  <link name="base"/>
  <!-- Torso: 0.30 x 0.36 x 0.55 m from z = -0.05 to 0.50, between the shoulders. Its front corners are
       chamfered at 45 deg through the arm mounts (x + |y| <= 0.2443, the plane of the mount faces), as on
       the real robot: the upper arms swung in front of the chest clear it. Collision = that prism as the
       union of a 0.30 x 0.1886 m centre box, a 0.2143 x 0.36 m back box (x <= 0.0643) and two 45 deg
       boxes filling the chamfer triangles exactly; visuals repeat them. Inertia as the reference. -->
  <link name="torso">
    <visual>
      <origin xyz="0 0 0.225" rpy="0 0 0"/>
      <geometry><box size="0.3 0.1886 0.55"/></geometry>
      <material name="dark_grey"><color rgba="0.2 0.2 0.2 1"/></material>
    </visual>
    <visual>
      <origin xyz="-0.04285 0 0.225" rpy="0 0 0"/>
      <geometry><box size="0.2143 0.36 0.55"/></geometry>
      <material name="dark_grey"><color rgba="0.2 0.2 0.2 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.08523 0.11523 0.225" rpy="0 0 0.785398"/>
      <geometry><box size="0.062 0.122 0.55"/></geometry>
      <material name="dark_grey"><color rgba="0.2 0.2 0.2 1"/></material>
    </visual>
    <visual>
      <origin xyz="0.08523 -0.11523 0.225" rpy="0 0 -0.785398"/>
      <geometry><box size="0.062 0.122 0.55"/></geometry>
      <material name="dark_grey"><color rgba="0.2 0.2 0.2 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.225" rpy="0 0 0"/>
      <geometry><box size="0.3 0.1886 0.55"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.04285 0 0.225" rpy="0 0 0"/>
      <geometry><box size="0.2143 0.36 0.55"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.08523 0.11523 0.225" rpy="0 0 0.785398"/>
      <geometry><box size="0.062 0.122 0.55"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.08523 -0.11523 0.225" rpy="0 0 -0.785398"/>
      <geometry><box size="0.062 0.122 0.55"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="35.336455"/>
      <inertia ixx="1.849155" ixy="-0.000354" ixz="-0.154188" iyy="1.662671" iyz="0.003292" izz="0.802239"/>
    </inertial>
  </link>
  <joint name="torso_t0" type="fixed">
    <parent link="base"/>
    <child link="torso"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- Pedestal: a column (r 0.09 m) from the torso down to a 0.60 x 0.60 m foot on the floor (z = -0.93). -->
  <link name="pedestal">
    <visual>
      <origin xyz="0 0 -0.465" rpy="0 0 0"/>
      <geometry><cylinder radius="0.09" length="0.83"/></geometry>
      <material name="dark_grey"><color rgba="0.2 0.2 0.2 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.465" rpy="0 0 0"/>
      <geometry><cylinder radius="0.09" length="0.83"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 -0.905" rpy="0 0 0"/>
      <geometry><box size="0.6 0.6 0.05"/></geometry>
      <material name="dark_grey"><color rgba="0.2 0.2 0.2 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.905" rpy="0 0 0"/>
      <geometry><box size="0.6 0.6 0.05"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="60.86397744"/>
      <inertia ixx="5.0635929" ixy="0.00103417" ixz="0.80199628" iyy="6.08689388" iyz="0.00105311" izz="4.96191932"/>
    </inertial>
  </link>
  <joint name="pedestal_fixed" type="fixed">
    <parent link="torso"/>
    <child link="pedestal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- Head: the reference's collision sphere (r 0.22 m). -->
  <link name="head">
    <visual>
      <origin xyz="-0.02 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.22"/></geometry>
      <material name="dark_grey"><color rgba="0.2 0.2 0.2 1"/></material>
    </visual>
    <collision>
      <origin xyz="-0.02 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.22"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.547767"/>
      <inertia ixx="0.004641" ixy="0.000159" ixz="0.000242" iyy="0.003295" iyz="-0.001324" izz="0.003415"/>
    </inertial>
  </link>
  <!-- Fixed here (the reference has it fixed too). -->
  <joint name="head_pan" type="fixed">
    <parent link="torso"/>
    <child link="head"/>
    <origin xyz="0.06 0 0.686" rpy="0 0 0"/>
  </joint>
  <!-- Screen housing: z out of the display, x along its width (to the robot's left), y up-ish. -->
  <link name="screen">
    <visual>
      <origin xyz="0 -0.016 -0.017" rpy="0.2617993877991494 0 0"/>
      <geometry><box size="0.27 0.2 0.03"/></geometry>
      <material name="baxter_red"><color rgba="0.55 0.08 0.08 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 -0.016 -0.017" rpy="0.2617993877991494 0 0"/>
      <geometry><box size="0.27 0.2 0.03"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.440171"/>
      <inertia ixx="0.004006" ixy="0.00023" ixz="2e-06" iyy="0.0028" iyz="2.9e-05" izz="0.001509"/>
    </inertial>
  </link>
  <joint name="head_nod" type="fixed">
    <parent link="head"/>
    <child link="screen"/>
    <origin xyz="0.1227 0 0" rpy="1.75057 0 1.57079632679"/>
  </joint>
  <!-- The display face (as the reference: 0.218 x 0.16 m). -->
  <link name="display">
    <visual>
      <origin xyz="0 0 0" rpy="0.2617993877991494 0 0"/>
      <geometry><box size="0.218 0.16 0.001"/></geometry>
      <material name="black"><color rgba="0.05 0.05 0.05 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0.2617993877991494 0 0"/>
      <geometry><box size="0.218 0.16 0.001"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>
  <joint name="display_joint" type="fixed">
    <parent link="screen"/>
    <child link="display"/>
    <origin xyz="0 -0.016 0" rpy="0 0 0"/>
  </joint>

  <!-- ================= left arm ================= -->
  <link name="left_arm_mount">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>
  <joint name="left_torso_arm_mount" type="fixed">
    <parent link="torso"/>
    <child link="left_arm_mount"/>
    <origin xyz="0.024645 0.219645 0.118588" rpy="0 0 0.7854"/>
  </joint>
  <link name="left_upper_shoulder">
    <visual>
      <origin xyz="0 0 0.1361" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2722"/></geometry>
      <material name="baxter_red"><color rgba="0.55 0.08 0.08 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.1361" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2722"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.01783 0.00086 0.19127" rpy="0 0 0"/>
      <mass value="5.70044"/>
      <inertia ixx="0.04709102262" ixy="0.00012787556" ixz="0.00614870039" iyy="0.03766976455" iyz="0.00078086899" izz="0.03595988478"/>
    </inertial>
  </link>
  <joint name="left_s0" type="revolute">
    <parent link="left_arm_mount"/>
    <child link="left_upper_shoulder"/>
    <origin xyz="0.055695 0 0.011038" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.70167993878" upper="1.70167993878" effort="50.0" velocity="1.5"/>
    <dynamics damping="0.7" friction="0.0"/>
  </joint>
  <link name="left_lower_shoulder">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
      <material name="baxter_red"><color rgba="0.55 0.08 0.08 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.06845 0.00269 -0.00529" rpy="0 0 0"/>
      <mass value="3.22698"/>
      <inertia ixx="0.01175209419" ixy="-0.00030096398" ixz="0.00207675762" iyy="0.0278859752" iyz="-0.00018821993" izz="0.02078749298"/>
    </inertial>
  </link>
  <joint name="left_s1" type="revolute">
    <parent link="left_upper_shoulder"/>
    <child link="left_lower_shoulder"/>
    <origin xyz="0.069 0 0.27035" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.147" upper="1.047" effort="50.0" velocity="1.5"/>
    <dynamics damping="0.7" friction="0.0"/>
  </joint>
  <link name="left_upper_elbow">
    <visual>
      <origin xyz="0 0 -0.0535" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.107"/></geometry>
      <material name="baxter_red"><color rgba="0.55 0.08 0.08 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0535" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.107"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.00276 0.00132 0.18086" rpy="0 0 0"/>
      <mass value="4.31272"/>
      <inertia ixx="0.02661733557" ixy="0.00029270634" ixz="0.00392189887" iyy="0.02844355207" iyz="0.0010838933" izz="0.01248008322"/>
    </inertial>
  </link>
  <joint name="left_e0" type="revolute">
    <parent link="left_lower_shoulder"/>
    <child link="left_upper_elbow"/>
    <origin xyz="0.102 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05417993878" upper="3.05417993878" effort="50.0" velocity="1.5"/>
    <dynamics damping="0.7" friction="0.0"/>
  </joint>
  <link name="left_upper_elbow_visual">
    <visual>
      <origin xyz="0 0 0.1365" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.273"/></geometry>
      <material name="baxter_red"><color rgba="0.55 0.08 0.08 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.1365" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.273"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>
  <joint name="left_e0_fixed" type="fixed">
    <parent link="left_lower_shoulder"/>
    <child link="left_upper_elbow_visual"/>
    <origin xyz="0.107 0 0" rpy="1.57079632679 0 1.57079632679"/>
  </joint>
  <link name="left_lower_elbow">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
      <material name="baxter_red"><color rgba="0.55 0.08 0.08 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.02611 0.00159 -0.01117" rpy="0 0 0"/>
      <mass value="2.07206"/>
      <inertia ixx="0.00711582686" ixy="0.00036036173" ixz="0.0007459496" iyy="0.01318227876" iyz="-0.00019663418" izz="0.00926852064"/>
    </inertial>
  </link>
  <joint name="left_e1" type="revolute">
    <parent link="left_upper_elbow"/>
    <child link="left_lower_elbow"/>
    <origin xyz="0.069 0 0.26242" rpy="-1.57079632679 -1.57079632679 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="2.618" effort="50.0" velocity="1.5"/>
    <dynamics damping="0.7" friction="0.0"/>
  </joint>
  <link name="left_upper_forearm">
    <visual>
      <origin xyz="0 0 -0.044" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.088"/></geometry>
      <material name="baxter_red"><color rgba="0.55 0.08 0.08 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.044" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.088"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.00168 0.0046 0.13952" rpy="0 0 0"/>
      <mass value="2.24665"/>
      <inertia ixx="0.01667742825" ixy="0.00018403705" ixz="0.00018657629" iyy="0.01675457264" iyz="-0.00064732352" izz="0.0037463115"/>
    </inertial>
  </link>
  <joint name="left_w0" type="revolute">
    <parent link="left_lower_elbow"/>
    <child link="left_upper_forearm"/>
    <origin xyz="0.10359 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15.0" velocity="4.0"/>
    <dynamics damping="0.7" friction="0.0"/>
  </joint>
  <link name="left_upper_forearm_visual">
    <visual>
      <origin xyz="0 0 0.136" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.272"/></geometry>
      <material name="baxter_red"><color rgba="0.55 0.08 0.08 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.136" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.272"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>
  <joint name="left_w0_fixed" type="fixed">
    <parent link="left_lower_elbow"/>
    <child link="left_upper_forearm_visual"/>
    <origin xyz="0.088 0 0" rpy="1.57079632679 0 1.57079632679"/>
  </joint>
  <link name="left_lower_forearm">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
      <material name="baxter_red"><color rgba="0.55 0.08 0.08 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.06041 0.00697 0.006" rpy="0 0 0"/>
      <mass value="1.60979"/>
      <inertia ixx="0.00387607152" ixy="-0.00044384784" ixz="-0.00021115038" iyy="0.00700537914" iyz="0.00015348067" izz="0.0055275524"/>
    </inertial>
  </link>
  <joint name="left_w1" type="revolute">
    <parent link="left_upper_forearm"/>
    <child link="left_lower_forearm"/>
    <origin xyz="0.01 0 0.2707" rpy="-1.57079632679 -1.57079632679 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.57079632679" upper="2.094" effort="15.0" velocity="4.0"/>
    <dynamics damping="0.7" friction="0.0"/>
  </joint>
  <link name="left_wrist">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.165"/></geometry>
      <material name="wrist_black"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.165"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.00198 0.00125 0.01855" rpy="0 0 0"/>
      <mass value="0.35093"/>
      <inertia ixx="0.00025289155" ixy="5.75311e-06" ixz="-1.59345e-06" iyy="0.0002688601" iyz="-5.19818e-06" izz="0.0003074118"/>
    </inertial>
  </link>
  <joint name="left_w2" type="revolute">
    <parent link="left_lower_forearm"/>
    <child link="left_wrist"/>
    <origin xyz="0.115975 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15.0" velocity="4.0"/>
    <dynamics damping="0.7" friction="0.0"/>
  </joint>
  <!-- Hand: the wrist flange; z out of the gripper. -->
  <link name="left_hand">
    <visual>
      <origin xyz="0 0 -0.0232" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.0464"/></geometry>
      <material name="wrist_black"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0232" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.0464"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.01093 0.00042 -0.01532" rpy="0 0 0"/>
      <mass value="0.19125"/>
      <inertia ixx="0.00017588" ixy="1.47073e-06" ixz="2.43633e-05" iyy="0.00021166377" iyz="1.72689e-06" izz="0.00023745397"/>
    </inertial>
  </link>
  <joint name="left_hand" type="fixed">
    <parent link="left_wrist"/>
    <child link="left_hand"/>
    <origin xyz="0 0 0.11355" rpy="0 0 0"/>
  </joint>
  <!-- Wrist camera, OPTICAL frame: z forward (along the hand's z), x right, y down in the image (x = -y_hand, y = x_hand). A frame only, no geometry. -->
  <link name="left_hand_camera"/>
  <joint name="left_hand_camera" type="fixed">
    <parent link="left_hand"/>
    <child link="left_hand_camera"/>
    <origin xyz="0.03825 0.012 0.015355" rpy="0 0 -1.5707963267949"/>
  </joint>
  <!-- Electric gripper stand-in: a bar along the hand's y (the reference's cylinder), fingers fixed open. Mass as the reference; inertia of the cylinder. -->
  <link name="left_gripper_base">
    <visual>
      <origin xyz="0 0 0" rpy="-1.5707963267948966 3.141592653589793 0"/>
      <geometry><cylinder radius="0.029" length="0.1"/></geometry>
      <material name="light_grey"><color rgba="0.65 0.65 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="-1.5707963267948966 3.141592653589793 0"/>
      <geometry><cylinder radius="0.029" length="0.1"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000313075" ixy="0" ixz="0" iyy="0.00012615" iyz="0" izz="0.000313075"/>
    </inertial>
  </link>
  <joint name="left_gripper_base" type="fixed">
    <parent link="left_hand"/>
    <child link="left_gripper_base"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
  </joint>
  <link name="l_gripper_l_finger">
    <visual>
      <origin xyz="-0.005 -0.003 0.0083" rpy="0 0 0"/>
      <geometry><box size="0.01 0.05 0.017"/></geometry>
      <material name="light_grey"><color rgba="0.65 0.65 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="-0.005 -0.003 0.0083" rpy="0 0 0"/>
      <geometry><box size="0.01 0.05 0.017"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0.01725 0.0615" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
      <material name="light_grey"><color rgba="0.65 0.65 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0.01725 0.0615" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0.01275 0.0977" rpy="0 0 0"/>
      <geometry><box size="0.042 0.0065 0.037"/></geometry>
      <material name="black"><color rgba="0.05 0.05 0.05 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0.01275 0.0977" rpy="0 0 0"/>
      <geometry><box size="0.042 0.0065 0.037"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0.01725 0.0615" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="3.220885e-05" ixy="0" ixz="0" iyy="3.2003225e-05" iyz="0" izz="7.05625e-07"/>
    </inertial>
  </link>
  <joint name="l_gripper_l_finger_joint" type="fixed">
    <parent link="left_gripper_base"/>
    <child link="l_gripper_l_finger"/>
    <origin xyz="0 0.069333 0.02" rpy="0 0 0"/>
  </joint>
  <link name="l_gripper_r_finger">
    <visual>
      <origin xyz="0.005 0.003 0.0083" rpy="0 0 0"/>
      <geometry><box size="0.01 0.05 0.017"/></geometry>
      <material name="light_grey"><color rgba="0.65 0.65 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0.005 0.003 0.0083" rpy="0 0 0"/>
      <geometry><box size="0.01 0.05 0.017"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 -0.01725 0.0615" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
      <material name="light_grey"><color rgba="0.65 0.65 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 -0.01725 0.0615" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 -0.01275 0.0977" rpy="0 0 0"/>
      <geometry><box size="0.042 0.0065 0.037"/></geometry>
      <material name="black"><color rgba="0.05 0.05 0.05 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 -0.01275 0.0977" rpy="0 0 0"/>
      <geometry><box size="0.042 0.0065 0.037"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 -0.01725 0.0615" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="3.220885e-05" ixy="0" ixz="0" iyy="3.2003225e-05" iyz="0" izz="7.05625e-07"/>
    </inertial>
  </link>
  <joint name="l_gripper_r_finger_joint" type="fixed">
    <parent link="left_gripper_base"/>
    <child link="l_gripper_r_finger"/>
    <origin xyz="0 -0.069333 0.02" rpy="0 0 0"/>
  </joint>
  <!-- Gripper endpoint (between the finger tips). -->
  <link name="left_gripper">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>
  <joint name="left_endpoint" type="fixed">
    <parent link="left_gripper_base"/>
    <child link="left_gripper"/>
    <origin xyz="0 0 0.1327" rpy="0 0 0"/>
  </joint>

  <!-- ================= right arm ================= -->
  <link name="right_arm_mount">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>
  <joint name="right_torso_arm_mount" type="fixed">
    <parent link="torso"/>
    <child link="right_arm_mount"/>
    <origin xyz="0.024645 -0.219645 0.118588" rpy="0 0 -0.7854"/>
  </joint>
  <link name="right_upper_shoulder">
    <visual>
      <origin xyz="0 0 0.1361" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2722"/></geometry>
      <material name="baxter_red"><color rgba="0.55 0.08 0.08 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.1361" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2722"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.01783 0.00086 0.19127" rpy="0 0 0"/>
      <mass value="5.70044"/>
      <inertia ixx="0.04709102262" ixy="0.00012787556" ixz="0.00614870039" iyy="0.03766976455" iyz="0.00078086899" izz="0.03595988478"/>
    </inertial>
  </link>
  <joint name="right_s0" type="revolute">
    <parent link="right_arm_mount"/>
    <child link="right_upper_shoulder"/>
    <origin xyz="0.055695 0 0.011038" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.70167993878" upper="1.70167993878" effort="50.0" velocity="1.5"/>
    <dynamics damping="0.7" friction="0.0"/>
  </joint>
  <link name="right_lower_shoulder">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
      <material name="baxter_red"><color rgba="0.55 0.08 0.08 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.06845 0.00269 -0.00529" rpy="0 0 0"/>
      <mass value="3.22698"/>
      <inertia ixx="0.01175209419" ixy="-0.00030096398" ixz="0.00207675762" iyy="0.0278859752" iyz="-0.00018821993" izz="0.02078749298"/>
    </inertial>
  </link>
  <joint name="right_s1" type="revolute">
    <parent link="right_upper_shoulder"/>
    <child link="right_lower_shoulder"/>
    <origin xyz="0.069 0 0.27035" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.147" upper="1.047" effort="50.0" velocity="1.5"/>
    <dynamics damping="0.7" friction="0.0"/>
  </joint>
  <link name="right_upper_elbow">
    <visual>
      <origin xyz="0 0 -0.0535" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.107"/></geometry>
      <material name="baxter_red"><color rgba="0.55 0.08 0.08 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0535" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.107"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.00276 0.00132 0.18086" rpy="0 0 0"/>
      <mass value="4.31272"/>
      <inertia ixx="0.02661733557" ixy="0.00029270634" ixz="0.00392189887" iyy="0.02844355207" iyz="0.0010838933" izz="0.01248008322"/>
    </inertial>
  </link>
  <joint name="right_e0" type="revolute">
    <parent link="right_lower_shoulder"/>
    <child link="right_upper_elbow"/>
    <origin xyz="0.102 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05417993878" upper="3.05417993878" effort="50.0" velocity="1.5"/>
    <dynamics damping="0.7" friction="0.0"/>
  </joint>
  <link name="right_upper_elbow_visual">
    <visual>
      <origin xyz="0 0 0.1365" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.273"/></geometry>
      <material name="baxter_red"><color rgba="0.55 0.08 0.08 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.1365" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.273"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>
  <joint name="right_e0_fixed" type="fixed">
    <parent link="right_lower_shoulder"/>
    <child link="right_upper_elbow_visual"/>
    <origin xyz="0.107 0 0" rpy="1.57079632679 0 1.57079632679"/>
  </joint>
  <link name="right_lower_elbow">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
      <material name="baxter_red"><color rgba="0.55 0.08 0.08 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.02611 0.00159 -0.01117" rpy="0 0 0"/>
      <mass value="2.07206"/>
      <inertia ixx="0.00711582686" ixy="0.00036036173" ixz="0.0007459496" iyy="0.01318227876" iyz="-0.00019663418" izz="0.00926852064"/>
    </inertial>
  </link>
  <joint name="right_e1" type="revolute">
    <parent link="right_upper_elbow"/>
    <child link="right_lower_elbow"/>
    <origin xyz="0.069 0 0.26242" rpy="-1.57079632679 -1.57079632679 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="2.618" effort="50.0" velocity="1.5"/>
    <dynamics damping="0.7" friction="0.0"/>
  </joint>
  <link name="right_upper_forearm">
    <visual>
      <origin xyz="0 0 -0.044" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.088"/></geometry>
      <material name="baxter_red"><color rgba="0.55 0.08 0.08 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.044" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.088"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.00168 0.0046 0.13952" rpy="0 0 0"/>
      <mass value="2.24665"/>
      <inertia ixx="0.01667742825" ixy="0.00018403705" ixz="0.00018657629" iyy="0.01675457264" iyz="-0.00064732352" izz="0.0037463115"/>
    </inertial>
  </link>
  <joint name="right_w0" type="revolute">
    <parent link="right_lower_elbow"/>
    <child link="right_upper_forearm"/>
    <origin xyz="0.10359 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15.0" velocity="4.0"/>
    <dynamics damping="0.7" friction="0.0"/>
  </joint>
  <link name="right_upper_forearm_visual">
    <visual>
      <origin xyz="0 0 0.136" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.272"/></geometry>
      <material name="baxter_red"><color rgba="0.55 0.08 0.08 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.136" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.272"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>
  <joint name="right_w0_fixed" type="fixed">
    <parent link="right_lower_elbow"/>
    <child link="right_upper_forearm_visual"/>
    <origin xyz="0.088 0 0" rpy="1.57079632679 0 1.57079632679"/>
  </joint>
  <link name="right_lower_forearm">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
      <material name="baxter_red"><color rgba="0.55 0.08 0.08 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.06041 0.00697 0.006" rpy="0 0 0"/>
      <mass value="1.60979"/>
      <inertia ixx="0.00387607152" ixy="-0.00044384784" ixz="-0.00021115038" iyy="0.00700537914" iyz="0.00015348067" izz="0.0055275524"/>
    </inertial>
  </link>
  <joint name="right_w1" type="revolute">
    <parent link="right_upper_forearm"/>
    <child link="right_lower_forearm"/>
    <origin xyz="0.01 0 0.2707" rpy="-1.57079632679 -1.57079632679 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.57079632679" upper="2.094" effort="15.0" velocity="4.0"/>
    <dynamics damping="0.7" friction="0.0"/>
  </joint>
  <link name="right_wrist">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.165"/></geometry>
      <material name="wrist_black"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.165"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.00198 0.00125 0.01855" rpy="0 0 0"/>
      <mass value="0.35093"/>
      <inertia ixx="0.00025289155" ixy="5.75311e-06" ixz="-1.59345e-06" iyy="0.0002688601" iyz="-5.19818e-06" izz="0.0003074118"/>
    </inertial>
  </link>
  <joint name="right_w2" type="revolute">
    <parent link="right_lower_forearm"/>
    <child link="right_wrist"/>
    <origin xyz="0.115975 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15.0" velocity="4.0"/>
    <dynamics damping="0.7" friction="0.0"/>
  </joint>
  <!-- Hand: the wrist flange; z out of the gripper. -->
  <link name="right_hand">
    <visual>
      <origin xyz="0 0 -0.0232" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.0464"/></geometry>
      <material name="wrist_black"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0232" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.0464"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.01093 0.00042 -0.01532" rpy="0 0 0"/>
      <mass value="0.19125"/>
      <inertia ixx="0.00017588" ixy="1.47073e-06" ixz="2.43633e-05" iyy="0.00021166377" iyz="1.72689e-06" izz="0.00023745397"/>
    </inertial>
  </link>
  <joint name="right_hand" type="fixed">
    <parent link="right_wrist"/>
    <child link="right_hand"/>
    <origin xyz="0 0 0.11355" rpy="0 0 0"/>
  </joint>
  <!-- Wrist camera, OPTICAL frame: z forward (along the hand's z), x right, y down in the image (x = -y_hand, y = x_hand). A frame only, no geometry. -->
  <link name="right_hand_camera"/>
  <joint name="right_hand_camera" type="fixed">
    <parent link="right_hand"/>
    <child link="right_hand_camera"/>
    <origin xyz="0.03825 0.012 0.015355" rpy="0 0 -1.5707963267949"/>
  </joint>
  <!-- Electric gripper stand-in: a bar along the hand's y (the reference's cylinder), fingers fixed open. Mass as the reference; inertia of the cylinder. -->
  <link name="right_gripper_base">
    <visual>
      <origin xyz="0 0 0" rpy="-1.5707963267948966 3.141592653589793 0"/>
      <geometry><cylinder radius="0.029" length="0.1"/></geometry>
      <material name="light_grey"><color rgba="0.65 0.65 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="-1.5707963267948966 3.141592653589793 0"/>
      <geometry><cylinder radius="0.029" length="0.1"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000313075" ixy="0" ixz="0" iyy="0.00012615" iyz="0" izz="0.000313075"/>
    </inertial>
  </link>
  <joint name="right_gripper_base" type="fixed">
    <parent link="right_hand"/>
    <child link="right_gripper_base"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
  </joint>
  <link name="r_gripper_l_finger">
    <visual>
      <origin xyz="-0.005 -0.003 0.0083" rpy="0 0 0"/>
      <geometry><box size="0.01 0.05 0.017"/></geometry>
      <material name="light_grey"><color rgba="0.65 0.65 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="-0.005 -0.003 0.0083" rpy="0 0 0"/>
      <geometry><box size="0.01 0.05 0.017"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0.01725 0.0615" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
      <material name="light_grey"><color rgba="0.65 0.65 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0.01725 0.0615" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0.01275 0.0977" rpy="0 0 0"/>
      <geometry><box size="0.042 0.0065 0.037"/></geometry>
      <material name="black"><color rgba="0.05 0.05 0.05 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0.01275 0.0977" rpy="0 0 0"/>
      <geometry><box size="0.042 0.0065 0.037"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0.01725 0.0615" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="3.220885e-05" ixy="0" ixz="0" iyy="3.2003225e-05" iyz="0" izz="7.05625e-07"/>
    </inertial>
  </link>
  <joint name="r_gripper_l_finger_joint" type="fixed">
    <parent link="right_gripper_base"/>
    <child link="r_gripper_l_finger"/>
    <origin xyz="0 0.069333 0.02" rpy="0 0 0"/>
  </joint>
  <link name="r_gripper_r_finger">
    <visual>
      <origin xyz="0.005 0.003 0.0083" rpy="0 0 0"/>
      <geometry><box size="0.01 0.05 0.017"/></geometry>
      <material name="light_grey"><color rgba="0.65 0.65 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0.005 0.003 0.0083" rpy="0 0 0"/>
      <geometry><box size="0.01 0.05 0.017"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 -0.01725 0.0615" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
      <material name="light_grey"><color rgba="0.65 0.65 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 -0.01725 0.0615" rpy="0 0 0"/>
      <geometry><box size="0.01 0.0135 0.1127"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 -0.01275 0.0977" rpy="0 0 0"/>
      <geometry><box size="0.042 0.0065 0.037"/></geometry>
      <material name="black"><color rgba="0.05 0.05 0.05 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 -0.01275 0.0977" rpy="0 0 0"/>
      <geometry><box size="0.042 0.0065 0.037"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 -0.01725 0.0615" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="3.220885e-05" ixy="0" ixz="0" iyy="3.2003225e-05" iyz="0" izz="7.05625e-07"/>
    </inertial>
  </link>
  <joint name="r_gripper_r_finger_joint" type="fixed">
    <parent link="right_gripper_base"/>
    <child link="r_gripper_r_finger"/>
    <origin xyz="0 -0.069333 0.02" rpy="0 0 0"/>
  </joint>
  <!-- Gripper endpoint (between the finger tips). -->
  <link name="right_gripper">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0001"/>
      <inertia ixx="1e-08" ixy="0" ixz="0" iyy="1e-08" iyz="0" izz="1e-08"/>
    </inertial>
  </link>
  <joint name="right_endpoint" type="fixed">
    <parent link="right_gripper_base"/>
    <child link="right_gripper"/>
    <origin xyz="0 0 0.1327" rpy="0 0 0"/>
  </joint>

</robot>
