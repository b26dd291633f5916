<robot name="one"><link name="base"/>
<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
<limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
<link name="l1"><inertial><origin xyz="0.5 0 0"/><mass value="1"/>
<inertia ixx="0" iyy="0" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link></robot>
