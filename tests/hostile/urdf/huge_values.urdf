<?xml version="1.0"?>
<!-- The two-link arm of Feng, Yu & Man (2002), used by paper 000 (ANTSMC vs NTSMC).
     Point masses m1 = 0.5 kg at r1 = 1 m on link 1 and m2 = 1.5 kg at r2 = 0.8 m from the elbow;
     the rotor inertias J1 = J2 = 5 kg m^2 live in two_link.toml ([armature]), gravity g = 9.8 m/s^2 too.
     Vertical x-z plane, links along +x at q = 0, both joints about -y so that q1 is measured from the
     horizontal (positive lifts the arm) and q2 is relative to link 1. Effort limit: the paper's 50 N m. -->
<robot name="two_link">
  <material name="steel"><color rgba="0.6 0.6 0.65 1"/></material>
  <material name="mass"><color rgba="0.85 0.3 0.2 1"/></material>
  <link name="base">
    <visual><geometry><box size="0.12 0.12 0.12"/></geometry><material name="steel"/></visual>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-6.2832" upper="6.2832" effort="50" velocity="20"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="1e200 0 0"/><mass value="0.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <visual><origin xyz="0.5 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.025" length="1.0"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="1.0 0 0"/><geometry><sphere radius="0.06"/></geometry><material name="mass"/></visual>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-6.2832" upper="6.2832" effort="50" velocity="20"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.8 0 0"/><mass value="1.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <visual><origin xyz="0.4 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.02" length="0.8"/></geometry><material name="steel"/></visual>
    <visual><origin xyz="0.8 0 0"/><geometry><sphere radius="0.08"/></geometry><material name="mass"/></visual>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link2"/><child link="tool"/><origin xyz="0.8 0 0"/>
  </joint>
  <link name="tool"/>
</robot>
