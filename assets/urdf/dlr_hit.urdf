<?xml version="1.0"?>
<robot name="dlr_hit_ii">
  <link name="dlr_palm_link">
    <inertial><origin xyz="-0.005 0.04625 0.0" rpy="0.0 0.0 0.0"/><mass value="0.9"/><inertia ixx="0.0013917187500000004" ixy="0.0" ixz="0.0" iyy="0.0008175000000000001" iyz="0.0" izz="0.0007092187499999999"/></inertial>
    <collision><origin xyz="-0.005 0.04625 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.03 0.0925 0.1"/></geometry></collision>
  </link>
  <link name="dlr_thumb_base_link">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.03"/><inertia ixx="1.728e-06" ixy="0.0" ixz="0.0" iyy="1.728e-06" iyz="0.0" izz="1.728e-06"/></inertial>
  </link>
  <link name="dlr_thumb_proximal_link">
    <inertial><origin xyz="0.0 0.0275 0.0" rpy="0.0 0.0 0.0"/><mass value="0.05"/><inertia ixx="1.3854166666666667e-05" ixy="0.0" ixz="0.0" iyy="2.5e-06" iyz="0.0" izz="1.3854166666666667e-05"/></inertial>
    <collision><origin xyz="0.0 0.027500000000000004 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><capsule radius="0.01" length="0.031000000000000003"/></geometry></collision>
  </link>
  <link name="dlr_thumb_middle_link">
    <inertial><origin xyz="0.0 0.0125 0.0" rpy="0.0 0.0 0.0"/><mass value="0.02"/><inertia ixx="1.5416666666666668e-06" ixy="0.0" ixz="0.0" iyy="1.0000000000000002e-06" iyz="0.0" izz="1.5416666666666668e-06"/></inertial>
    <collision><origin xyz="0.0 0.0125 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><capsule radius="0.01" length="0.0010000000000000009"/></geometry></collision>
  </link>
  <link name="dlr_thumb_distal_link">
    <inertial><origin xyz="0.0 0.0125 0.0" rpy="0.0 0.0 0.0"/><mass value="0.02"/><inertia ixx="1.5416666666666668e-06" ixy="0.0" ixz="0.0" iyy="1.0000000000000002e-06" iyz="0.0" izz="1.5416666666666668e-06"/></inertial>
    <collision><origin xyz="0.0 0.015500000000000002 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><capsule radius="0.01" length="0.007000000000000003"/></geometry></collision>
  </link>
  <link name="dlr_thumb_tip_link">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.001"/><inertia ixx="1.6e-09" ixy="0.0" ixz="0.0" iyy="1.6e-09" iyz="0.0" izz="1.6e-09"/></inertial>
  </link>
  <joint name="dlr_thumb_abd_joint" type="revolute">
    <parent link="dlr_palm_link"/>
    <child link="dlr_thumb_base_link"/>
    <origin xyz="0.06257 0.08004 -0.04454" rpy="-2.915789430668 1.083650005723 2.730252631685"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.2617993877991494" upper="0.2617993877991494" effort="0.5" velocity="2.0"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <joint name="dlr_thumb_prox_joint" type="revolute">
    <parent link="dlr_thumb_base_link"/>
    <child link="dlr_thumb_proximal_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.4835298641951802" effort="1.0" velocity="2.0"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <joint name="dlr_thumb_mid_joint" type="revolute">
    <parent link="dlr_thumb_proximal_link"/>
    <child link="dlr_thumb_middle_link"/>
    <origin xyz="0.0 0.055 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.1344640137963142" effort="0.5" velocity="2.0"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <joint name="dlr_thumb_dist_joint" type="revolute">
    <parent link="dlr_thumb_middle_link"/>
    <child link="dlr_thumb_distal_link"/>
    <origin xyz="0.0 0.025 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.1344640137963142" effort="0.5" velocity="2.0"/>
    <dynamics damping="0.01" friction="0.0"/>
    <mimic joint="dlr_thumb_mid_joint" multiplier="1.0" offset="0.0"/>
  </joint>
  <joint name="dlr_thumb_tip_joint" type="fixed">
    <parent link="dlr_thumb_distal_link"/>
    <child link="dlr_thumb_tip_link"/>
    <origin xyz="0.0 0.025 -0.007" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="dlr_index_base_link">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.03"/><inertia ixx="1.728e-06" ixy="0.0" ixz="0.0" iyy="1.728e-06" iyz="0.0" izz="1.728e-06"/></inertial>
  </link>
  <link name="dlr_index_proximal_link">
    <inertial><origin xyz="0.0 0.0275 0.0" rpy="0.0 0.0 0.0"/><mass value="0.05"/><inertia ixx="1.3854166666666667e-05" ixy="0.0" ixz="0.0" iyy="2.5e-06" iyz="0.0" izz="1.3854166666666667e-05"/></inertial>
    <collision><origin xyz="0.0 0.027500000000000004 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><capsule radius="0.01" length="0.031000000000000003"/></geometry></collision>
  </link>
  <link name="dlr_index_middle_link">
    <inertial><origin xyz="0.0 0.0125 0.0" rpy="0.0 0.0 0.0"/><mass value="0.02"/><inertia ixx="1.5416666666666668e-06" ixy="0.0" ixz="0.0" iyy="1.0000000000000002e-06" iyz="0.0" izz="1.5416666666666668e-06"/></inertial>
    <collision><origin xyz="0.0 0.0125 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><capsule radius="0.01" length="0.0010000000000000009"/></geometry></collision>
  </link>
  <link name="dlr_index_distal_link">
    <inertial><origin xyz="0.0 0.0125 0.0" rpy="0.0 0.0 0.0"/><mass value="0.02"/><inertia ixx="1.5416666666666668e-06" ixy="0.0" ixz="0.0" iyy="1.0000000000000002e-06" iyz="0.0" izz="1.5416666666666668e-06"/></inertial>
    <collision><origin xyz="0.0 0.015500000000000002 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><capsule radius="0.01" length="0.007000000000000003"/></geometry></collision>
  </link>
  <link name="dlr_index_tip_link">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.001"/><inertia ixx="1.6e-09" ixy="0.0" ixz="0.0" iyy="1.6e-09" iyz="0.0" izz="1.6e-09"/></inertial>
  </link>
  <joint name="dlr_index_abd_joint" type="revolute">
    <parent link="dlr_palm_link"/>
    <child link="dlr_index_base_link"/>
    <origin xyz="-0.00253 0.10874 -0.0368" rpy="-0.087310088949 -1.570796326795 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.2617993877991494" upper="0.2617993877991494" effort="0.5" velocity="2.0"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <joint name="dlr_index_prox_joint" type="revolute">
    <parent link="dlr_index_base_link"/>
    <child link="dlr_index_proximal_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.4835298641951802" effort="1.0" velocity="2.0"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <joint name="dlr_index_mid_joint" type="revolute">
    <parent link="dlr_index_proximal_link"/>
    <child link="dlr_index_middle_link"/>
    <origin xyz="0.0 0.055 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.1344640137963142" effort="0.5" velocity="2.0"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <joint name="dlr_index_dist_joint" type="revolute">
    <parent link="dlr_index_middle_link"/>
    <child link="dlr_index_distal_link"/>
    <origin xyz="0.0 0.025 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.1344640137963142" effort="0.5" velocity="2.0"/>
    <dynamics damping="0.01" friction="0.0"/>
    <mimic joint="dlr_index_mid_joint" multiplier="1.0" offset="0.0"/>
  </joint>
  <joint name="dlr_index_tip_joint" type="fixed">
    <parent link="dlr_index_distal_link"/>
    <child link="dlr_index_tip_link"/>
    <origin xyz="0.0 0.025 -0.007" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="dlr_middle_base_link">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.03"/><inertia ixx="1.728e-06" ixy="0.0" ixz="0.0" iyy="1.728e-06" iyz="0.0" izz="1.728e-06"/></inertial>
  </link>
  <link name="dlr_middle_proximal_link">
    <inertial><origin xyz="0.0 0.0275 0.0" rpy="0.0 0.0 0.0"/><mass value="0.05"/><inertia ixx="1.3854166666666667e-05" ixy="0.0" ixz="0.0" iyy="2.5e-06" iyz="0.0" izz="1.3854166666666667e-05"/></inertial>
    <collision><origin xyz="0.0 0.027500000000000004 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><capsule radius="0.01" length="0.031000000000000003"/></geometry></collision>
  </link>
  <link name="dlr_middle_middle_link">
    <inertial><origin xyz="0.0 0.0125 0.0" rpy="0.0 0.0 0.0"/><mass value="0.02"/><inertia ixx="1.5416666666666668e-06" ixy="0.0" ixz="0.0" iyy="1.0000000000000002e-06" iyz="0.0" izz="1.5416666666666668e-06"/></inertial>
    <collision><origin xyz="0.0 0.0125 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><capsule radius="0.01" length="0.0010000000000000009"/></geometry></collision>
  </link>
  <link name="dlr_middle_distal_link">
    <inertial><origin xyz="0.0 0.0125 0.0" rpy="0.0 0.0 0.0"/><mass value="0.02"/><inertia ixx="1.5416666666666668e-06" ixy="0.0" ixz="0.0" iyy="1.0000000000000002e-06" iyz="0.0" izz="1.5416666666666668e-06"/></inertial>
    <collision><origin xyz="0.0 0.015500000000000002 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><capsule radius="0.01" length="0.007000000000000003"/></geometry></collision>
  </link>
  <link name="dlr_middle_tip_link">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.001"/><inertia ixx="1.6e-09" ixy="0.0" ixz="0.0" iyy="1.6e-09" iyz="0.0" izz="1.6e-09"/></inertial>
  </link>
  <joint name="dlr_middle_abd_joint" type="revolute">
    <parent link="dlr_palm_link"/>
    <child link="dlr_middle_base_link"/>
    <origin xyz="-0.0037 0.11904 -0.01" rpy="0.0 -1.570796326795 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.2617993877991494" upper="0.2617993877991494" effort="0.5" velocity="2.0"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <joint name="dlr_middle_prox_joint" type="revolute">
    <parent link="dlr_middle_base_link"/>
    <child link="dlr_middle_proximal_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.4835298641951802" effort="1.0" velocity="2.0"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <joint name="dlr_middle_mid_joint" type="revolute">
    <parent link="dlr_middle_proximal_link"/>
    <child link="dlr_middle_middle_link"/>
    <origin xyz="0.0 0.055 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.1344640137963142" effort="0.5" velocity="2.0"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <joint name="dlr_middle_dist_joint" type="revolute">
    <parent link="dlr_middle_middle_link"/>
    <child link="dlr_middle_distal_link"/>
    <origin xyz="0.0 0.025 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.1344640137963142" effort="0.5" velocity="2.0"/>
    <dynamics damping="0.01" friction="0.0"/>
    <mimic joint="dlr_middle_mid_joint" multiplier="1.0" offset="0.0"/>
  </joint>
  <joint name="dlr_middle_tip_joint" type="fixed">
    <parent link="dlr_middle_distal_link"/>
    <child link="dlr_middle_tip_link"/>
    <origin xyz="0.0 0.025 -0.007" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="dlr_ring_base_link">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.03"/><inertia ixx="1.728e-06" ixy="0.0" ixz="0.0" iyy="1.728e-06" iyz="0.0" izz="1.728e-06"/></inertial>
  </link>
  <link name="dlr_ring_proximal_link">
    <inertial><origin xyz="0.0 0.0275 0.0" rpy="0.0 0.0 0.0"/><mass value="0.05"/><inertia ixx="1.3854166666666667e-05" ixy="0.0" ixz="0.0" iyy="2.5e-06" iyz="0.0" izz="1.3854166666666667e-05"/></inertial>
    <collision><origin xyz="0.0 0.027500000000000004 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><capsule radius="0.01" length="0.031000000000000003"/></geometry></collision>
  </link>
  <link name="dlr_ring_middle_link">
    <inertial><origin xyz="0.0 0.0125 0.0" rpy="0.0 0.0 0.0"/><mass value="0.02"/><inertia ixx="1.5416666666666668e-06" ixy="0.0" ixz="0.0" iyy="1.0000000000000002e-06" iyz="0.0" izz="1.5416666666666668e-06"/></inertial>
    <collision><origin xyz="0.0 0.0125 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><capsule radius="0.01" length="0.0010000000000000009"/></geometry></collision>
  </link>
  <link name="dlr_ring_distal_link">
    <inertial><origin xyz="0.0 0.0125 0.0" rpy="0.0 0.0 0.0"/><mass value="0.02"/><inertia ixx="1.5416666666666668e-06" ixy="0.0" ixz="0.0" iyy="1.0000000000000002e-06" iyz="0.0" izz="1.5416666666666668e-06"/></inertial>
    <collision><origin xyz="0.0 0.015500000000000002 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><capsule radius="0.01" length="0.007000000000000003"/></geometry></collision>
  </link>
  <link name="dlr_ring_tip_link">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.001"/><inertia ixx="1.6e-09" ixy="0.0" ixz="0.0" iyy="1.6e-09" iyz="0.0" izz="1.6e-09"/></inertial>
  </link>
  <joint name="dlr_ring_abd_joint" type="revolute">
    <parent link="dlr_palm_link"/>
    <child link="dlr_ring_base_link"/>
    <origin xyz="-0.00253 0.11404 0.0168" rpy="0.087310088949 -1.570796326795 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.2617993877991494" upper="0.2617993877991494" effort="0.5" velocity="2.0"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <joint name="dlr_ring_prox_joint" type="revolute">
    <parent link="dlr_ring_base_link"/>
    <child link="dlr_ring_proximal_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.4835298641951802" effort="1.0" velocity="2.0"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <joint name="dlr_ring_mid_joint" type="revolute">
    <parent link="dlr_ring_proximal_link"/>
    <child link="dlr_ring_middle_link"/>
    <origin xyz="0.0 0.055 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.1344640137963142" effort="0.5" velocity="2.0"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <joint name="dlr_ring_dist_joint" type="revolute">
    <parent link="dlr_ring_middle_link"/>
    <child link="dlr_ring_distal_link"/>
    <origin xyz="0.0 0.025 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.1344640137963142" effort="0.5" velocity="2.0"/>
    <dynamics damping="0.01" friction="0.0"/>
    <mimic joint="dlr_ring_mid_joint" multiplier="1.0" offset="0.0"/>
  </joint>
  <joint name="dlr_ring_tip_joint" type="fixed">
    <parent link="dlr_ring_distal_link"/>
    <child link="dlr_ring_tip_link"/>
    <origin xyz="0.0 0.025 -0.007" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="dlr_little_base_link">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.03"/><inertia ixx="1.728e-06" ixy="0.0" ixz="0.0" iyy="1.728e-06" iyz="0.0" izz="1.728e-06"/></inertial>
  </link>
  <link name="dlr_little_proximal_link">
    <inertial><origin xyz="0.0 0.0275 0.0" rpy="0.0 0.0 0.0"/><mass value="0.05"/><inertia ixx="1.3854166666666667e-05" ixy="0.0" ixz="0.0" iyy="2.5e-06" iyz="0.0" izz="1.3854166666666667e-05"/></inertial>
    <collision><origin xyz="0.0 0.027500000000000004 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><capsule radius="0.01" length="0.031000000000000003"/></geometry></collision>
  </link>
  <link name="dlr_little_middle_link">
    <inertial><origin xyz="0.0 0.0125 0.0" rpy="0.0 0.0 0.0"/><mass value="0.02"/><inertia ixx="1.5416666666666668e-06" ixy="0.0" ixz="0.0" iyy="1.0000000000000002e-06" iyz="0.0" izz="1.5416666666666668e-06"/></inertial>
    <collision><origin xyz="0.0 0.0125 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><capsule radius="0.01" length="0.0010000000000000009"/></geometry></collision>
  </link>
  <link name="dlr_little_distal_link">
    <inertial><origin xyz="0.0 0.0125 0.0" rpy="0.0 0.0 0.0"/><mass value="0.02"/><inertia ixx="1.5416666666666668e-06" ixy="0.0" ixz="0.0" iyy="1.0000000000000002e-06" iyz="0.0" izz="1.5416666666666668e-06"/></inertial>
    <collision><origin xyz="0.0 0.015500000000000002 0.0" rpy="-1.5707963267948966 0.0 0.0"/><geometry><capsule radius="0.01" length="0.007000000000000003"/></geometry></collision>
  </link>
  <link name="dlr_little_tip_link">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.001"/><inertia ixx="1.6e-09" ixy="0.0" ixz="0.0" iyy="1.6e-09" iyz="0.0" izz="1.6e-09"/></inertial>
  </link>
  <joint name="dlr_little_abd_joint" type="revolute">
    <parent link="dlr_palm_link"/>
    <child link="dlr_little_base_link"/>
    <origin xyz="0.00097 0.09504 0.0434" rpy="0.174486825018 -1.570796326795 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.2617993877991494" upper="0.2617993877991494" effort="0.5" velocity="2.0"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <joint name="dlr_little_prox_joint" type="revolute">
    <parent link="dlr_little_base_link"/>
    <child link="dlr_little_proximal_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.4835298641951802" effort="1.0" velocity="2.0"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <joint name="dlr_little_mid_joint" type="revolute">
    <parent link="dlr_little_proximal_link"/>
    <child link="dlr_little_middle_link"/>
    <origin xyz="0.0 0.055 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.1344640137963142" effort="0.5" velocity="2.0"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <joint name="dlr_little_dist_joint" type="revolute">
    <parent link="dlr_little_middle_link"/>
    <child link="dlr_little_distal_link"/>
    <origin xyz="0.0 0.025 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="-1.0 0.0 0.0"/>
    <limit lower="0.0" upper="1.1344640137963142" effort="0.5" velocity="2.0"/>
    <dynamics damping="0.01" friction="0.0"/>
    <mimic joint="dlr_little_mid_joint" multiplier="1.0" offset="0.0"/>
  </joint>
  <joint name="dlr_little_tip_joint" type="fixed">
    <parent link="dlr_little_distal_link"/>
    <child link="dlr_little_tip_link"/>
    <origin xyz="0.0 0.025 -0.007" rpy="0.0 0.0 0.0"/>
  </joint>
</robot>
