<?xml version="1.0"?>
<!-- The 3-DOF arm of paper 001 (Nussbaum-ASMC) as docs/paper001.md specifies it (our choice,
     the paper's Table 1 is lost): a planar 3R arm in the vertical x-z plane, uniform rods of
     m = 2 kg, l = 1 m, centre of mass at l/2, inertia m l^2 / 12 about the centre of mass (iyy; ixx is a
     thin-rod placeholder that planar motion never excites). q1 from the horizontal, q2, q3 relative,
     all about -y (positive lifts). g = 9.81 m/s^2 (Pinocchio's default). Friction defaults of the
     paper's simulation live in three_link.toml. -->
<robot name="three_link">
  <material name="steel"><color rgba="0.6 0.6 0.65 1"/></material>
  <material name="blue"><color rgba="0.2 0.4 0.8 1"/></material>
  <link name="base">
    <visual><geometry><box size="0.15 0.15 0.15"/></geometry><material name="steel"/></visual>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base"/><child link="link1"/>
    <origin xyz="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-6.2832" upper="6.2832" effort="400" velocity="10"/>
  </joint>
  <link name="link1">
    <inertial><origin xyz="0.5 0 0"/><mass value="2.0"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.16666666666666666" iyz="0" izz="0.16666666666666666"/></inertial>
    <visual><origin xyz="0.5 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.04" length="1.0"/></geometry><material name="blue"/></visual>
  </link>
  <joint name="joint2" type="planar">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="1.0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-6.2832" upper="6.2832" effort="300" velocity="10"/>
  </joint>
  <link name="link2">
    <inertial><origin xyz="0.5 0 0"/><mass value="2.0"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.16666666666666666" iyz="0" izz="0.16666666666666666"/></inertial>
    <visual><origin xyz="0.5 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.035" length="1.0"/></geometry><material name="steel"/></visual>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="1.0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-6.2832" upper="6.2832" effort="150" velocity="10"/>
  </joint>
  <link name="link3">
    <inertial><origin xyz="0.5 0 0"/><mass value="2.0"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.16666666666666666" iyz="0" izz="0.16666666666666666"/></inertial>
    <visual><origin xyz="0.5 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.03" length="1.0"/></geometry><material name="blue"/></visual>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link3"/><child link="tool"/><origin xyz="1.0 0 0"/>
  </joint>
  <link name="tool"><visual><geometry><sphere radius="0.05"/></geometry><material name="steel"/></visual></link>
</robot>
