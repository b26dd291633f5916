<?xml version="1.0"?>
<!-- pinsmc stress arm: a 4-DOF arm whose last joint is a continuous, very light wrist roll
     (Izz = 1/2 m r^2 = 0.5 * 0.2 kg * (0.0447 m)^2 = 2.0e-4 kg m^2). A light joint next to heavy ones is where
     torque-level gains stop transferring between arms (docs/design.md). Uniform cylinders; SI units. -->
<robot name="stress_arm">
  <link name="base_link">
    <visual><geometry><cylinder radius="0.08" length="0.05"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material></visual>
  </link>

  <joint name="base_yaw" type="revolute">
    <parent link="base_link"/><child link="link1"/>
    <origin xyz="0 0 0.05"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="60" velocity="2.0"/>
  </joint>
  <link name="link1">
    <inertial><origin xyz="0 0 0.1"/><mass value="2.0"/>
      <inertia ixx="0.0117" iyy="0.0117" izz="0.0064" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.08" length="0.2"/></geometry>
      <material name="blue"><color rgba="0.2 0.4 0.8 1"/></material></visual>
  </link>

  <joint name="shoulder" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="60" velocity="2.0"/>
  </joint>
  <link name="link2">
    <inertial><origin xyz="0 0 0.2"/><mass value="1.5"/>
      <inertia ixx="0.0209" iyy="0.0209" izz="0.0019" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.05" length="0.4"/></geometry>
      <material name="orange"><color rgba="0.9 0.5 0.1 1"/></material></visual>
  </link>

  <joint name="elbow" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0 0 0.4"/><axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="30" velocity="3.0"/>
  </joint>
  <link name="link3">
    <inertial><origin xyz="0 0 0.15"/><mass value="1.0"/>
      <inertia ixx="0.0080" iyy="0.0080" izz="0.0008" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.04" length="0.3"/></geometry>
      <material name="blue"/></visual>
  </link>

  <joint name="wrist_roll" type="continuous">
    <parent link="link3"/><child link="wrist"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit effort="2.0" velocity="8.0"/>
  </joint>
  <link name="wrist">
    <inertial><origin xyz="0 0 0.025"/><mass value="0.2"/>
      <inertia ixx="1.42e-4" iyy="1.42e-4" izz="2.0e-4" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.025"/><geometry><cylinder radius="0.0447" length="0.05"/></geometry>
      <material name="red"><color rgba="0.8 0.2 0.2 1"/></material></visual>
  </link>
</robot>
