<?xml version="1.0"?>
<robot name="planar_two_finger">
  <link name="palm"><inertial><mass value="0.2"/><origin xyz="0 0 0"/><inertia ixx="1e-4" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial><collision><origin xyz="0 -0.02 0"/><geometry><box size="0.08 0.02 0.01"/></geometry></collision></link>
  <link name="f1_l1"><inertial><mass value="0.02"/><origin xyz="0.04 0 0"/><inertia ixx="3.333e-07" iyy="1.083e-05" izz="1.083e-05" ixy="0" ixz="0" iyz="0"/></inertial><collision><origin xyz="0.04 0 0"/><geometry><box size="0.08 0.01 0.01"/></geometry></collision></link>
  <joint name="f1_j1" type="revolute"><parent link="palm"/><child link="f1_l1"/><origin xyz="-0.03 0 0" rpy="0 0 1.5707963267948966"/><axis xyz="0 0 1"/><limit lower="-0.6" upper="1.6" effort="10" velocity="10"/></joint>
  <link name="f1_l2"><inertial><mass value="0.02"/><origin xyz="0.027 0 0"/><inertia ixx="3.333e-07" iyy="5.027e-06" izz="5.027e-06" ixy="0" ixz="0" iyz="0"/></inertial><collision><origin xyz="0.027 0 0"/><geometry><box size="0.054 0.01 0.01"/></geometry></collision></link>
  <joint name="f1_j2" type="revolute"><parent link="f1_l1"/><child link="f1_l2"/><origin xyz="0.08 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-2.6" upper="-0.05" effort="10" velocity="10"/></joint>
  <link name="f1_tip"><inertial><mass value="0.005"/><origin xyz="0 0 0"/><inertia ixx="7.200e-08" iyy="7.200e-08" izz="7.200e-08" ixy="0" ixz="0" iyz="0"/></inertial><collision><geometry><sphere radius="0.006"/></geometry></collision></link>
  <joint name="f1_tipfix" type="fixed"><parent link="f1_l2"/><child link="f1_tip"/><origin xyz="0.06 0 0"/></joint>
  <link name="f2_l1"><inertial><mass value="0.02"/><origin xyz="0.04 0 0"/><inertia ixx="3.333e-07" iyy="1.083e-05" izz="1.083e-05" ixy="0" ixz="0" iyz="0"/></inertial><collision><origin xyz="0.04 0 0"/><geometry><box size="0.08 0.01 0.01"/></geometry></collision></link>
  <joint name="f2_j1" type="revolute"><parent link="palm"/><child link="f2_l1"/><origin xyz="0.03 0 0" rpy="0 0 1.5707963267948966"/><axis xyz="0 0 1"/><limit lower="-1.6" upper="0.6" effort="10" velocity="10"/></joint>
  <link name="f2_l2"><inertial><mass value="0.02"/><origin xyz="0.027 0 0"/><inertia ixx="3.333e-07" iyy="5.027e-06" izz="5.027e-06" ixy="0" ixz="0" iyz="0"/></inertial><collision><origin xyz="0.027 0 0"/><geometry><box size="0.054 0.01 0.01"/></geometry></collision></link>
  <joint name="f2_j2" type="revolute"><parent link="f2_l1"/><child link="f2_l2"/><origin xyz="0.08 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="0.05" upper="2.6" effort="10" velocity="10"/></joint>
  <link name="f2_tip"><inertial><mass value="0.005"/><origin xyz="0 0 0"/><inertia ixx="7.200e-08" iyy="7.200e-08" izz="7.200e-08" ixy="0" ixz="0" iyz="0"/></inertial><collision><geometry><sphere radius="0.006"/></geometry></collision></link>
  <joint name="f2_tipfix" type="fixed"><parent link="f2_l2"/><child link="f2_tip"/><origin xyz="0.06 0 0"/></joint>
</robot>
