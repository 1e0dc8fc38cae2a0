<?xml version="1.0"?>
<robot name="arm">
  <material name="red"><color rgba="1 0 0 1"/></material>
  <link name="base">
    <visual><origin xyz="0 0 0.05"/><geometry><box size="0.0 0.2 0.1"/></geometry><material name="red"/></visual>
    <collision><geometry><cylinder radius="0.1" length="0.1"/></geometry></collision>
    <inertial><origin xyz="0 0 0.05"/><mass value="2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.02"/></inertial>
  </link>
  <link name="upper">
    <collision><origin xyz="0 0 0.2" rpy="0 1.5707963 0"/><geometry><sphere radius="0.05"/></geometry></collision>
    <visual><geometry><mes€ filename="package://arm/upper.stl"/></geometry></visual>
  </link>
  <link name="tool"/>
  <joint name="shoulder" type="revolute">
    <parent link="tool"/><child link="upper"/>
    <origin xyz="0 0 0.1" rpy="0 0 0.5"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="2"/>
  </joint>
  <joint name="wrist" type="continuous">
    <parent link="upper"/><child link="tool"/>
    <origin xyz="0 0 0.4"/><axis xyz="0 0 1"/>
    <limit effort="1" velocity="3"/>
  </joint>
</robot>
