<?xml version="1.0"?>
<robot name="planar_disk">
  <link name="world_anchor"/>
  <link name="disk_x"><inertial><mass value="0.01"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="disk_y"><inertial><mass value="0.01"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="disk"><inertial><mass value="0.05"/><inertia ixx="6.667e-06" iyy="6.667e-06" izz="1.000e-05" ixy="0" ixz="0" iyz="0"/></inertial><collision><geometry><cylinder radius="0.02" length="0.02"/></geometry></collision></link>
  <joint name="u_x" type="prismatic"><parent link="world_anchor"/><child link="disk_x"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="100" velocity="10"/></joint>
  <joint name="u_y" type="prismatic"><parent link="disk_x"/><child link="disk_y"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="100" velocity="10"/></joint>
  <joint name="u_z_theta" type="continuous"><parent link="disk_y"/><child link="disk"/><axis xyz="0 0 1"/></joint>
</robot>
