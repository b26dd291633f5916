<?xml version="1.0"?>
<!-- A small test arm whose middle joint is continuous (no limits; Pinocchio stores it as cos/sin):
     revolute shoulder about -y, continuous "wrist" about x, revolute elbow about -y. Uniform rods. -->
<robot name="continuous_wrist">
  <link name="base"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/><axis xyz="0 -1 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="80" velocity="8"/>
  </joint>
  <link name="upper">
    <inertial><origin xyz="0.25 0 0"/><mass value="2.0"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.042" iyz="0" izz="0.042"/></inertial>
  </link>
  <joint name="wrist" type="continuous">
    <parent link="upper"/><child link="forearm"/><origin xyz="0.5 0 0"/><axis xyz="1 0 0"/>
    <limit effort="20" velocity="10"/>
  </joint>
  <link name="forearm">
    <inertial><origin xyz="0.2 0 0.02"/><mass value="1.0"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.014" iyz="0" izz="0.014"/></inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="forearm"/><child link="hand"/><origin xyz="0.4 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-2.5" upper="2.5" effort="30" velocity="8"/>
  </joint>
  <link name="hand">
    <inertial><origin xyz="0.1 0 0"/><mass value="0.5"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0017" iyz="0" izz="0.0017"/></inertial>
  </link>
</robot>
