<?xml version="1.0"?>
<robot name="vito">
  <link name="vito_anchor">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="1.0"/><inertia ixx="0.0008416666666666668" ixy="0.0" ixz="0.0" iyy="0.0008416666666666668" iyz="0.0" izz="0.001666666666666667"/></inertial>
  </link>
  <link name="vito_torso">
    <inertial><origin xyz="-0.1 0.0 0.25" rpy="0.0 0.0 0.0"/><mass value="20.0"/><inertia ixx="0.4406666666666667" ixy="0.0" ixz="0.0" iyy="0.4833333333333334" iyz="0.0" izz="0.09066666666666667"/></inertial>
    <collision><origin xyz="-0.1 0.0 0.25" rpy="0.0 0.0 0.0"/><geometry><box size="0.2 0.12 0.5"/></geometry></collision>
  </link>
  <joint name="vito_torso_joint" type="fixed">
    <parent link="vito_anchor"/>
    <child link="vito_torso"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="left_arm_base_link">
    <inertial><origin xyz="0.0 0.0 0.055" rpy="0.0 0.0 0.0"/><mass value="2.0"/><inertia ixx="0.004466666666666667" ixy="0.0" ixz="0.0" iyy="0.004466666666666667" iyz="0.0" izz="0.004900000000000001"/></inertial>
    <collision><origin xyz="0.0 0.0 0.055" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.07" length="0.11"/></geometry></collision>
  </link>
  <link name="left_arm_1_link">
    <inertial><origin xyz="0.0 0.0 0.10025" rpy="0.0 0.0 0.0"/><mass value="2.35"/><inertia ixx="0.010751298958333336" ixy="0.0" ixz="0.0" iyy="0.010751298958333336" iyz="0.0" izz="0.005757500000000002"/></inertial>
    <collision><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.07"/></geometry></collision>
    <collision><origin xyz="0.0 0.0 0.10025" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.07" length="0.2005"/></geometry></collision>
  </link>
  <link name="left_arm_2_link">
    <inertial><origin xyz="0.0 0.0 0.1" rpy="0.0 0.0 0.0"/><mass value="2.35"/><inertia ixx="0.010712083333333337" ixy="0.0" ixz="0.0" iyy="0.010712083333333337" iyz="0.0" izz="0.005757500000000002"/></inertial>
    <collision><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.07"/></geometry></collision>
    <collision><origin xyz="0.0 0.0 0.1" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.07" length="0.2"/></geometry></collision>
  </link>
  <link name="left_arm_3_link">
    <inertial><origin xyz="0.0 0.0 0.1" rpy="0.0 0.0 0.0"/><mass value="2.35"/><inertia ixx="0.010712083333333337" ixy="0.0" ixz="0.0" iyy="0.010712083333333337" iyz="0.0" izz="0.005757500000000002"/></inertial>
    <collision><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.07"/></geometry></collision>
    <collision><origin xyz="0.0 0.0 0.1" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.07" length="0.2"/></geometry></collision>
  </link>
  <link name="left_arm_4_link">
    <inertial><origin xyz="0.0 0.0 0.1" rpy="0.0 0.0 0.0"/><mass value="2.35"/><inertia ixx="0.010712083333333337" ixy="0.0" ixz="0.0" iyy="0.010712083333333337" iyz="0.0" izz="0.005757500000000002"/></inertial>
    <collision><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.07"/></geometry></collision>
    <collision><origin xyz="0.0 0.0 0.1" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.07" length="0.2"/></geometry></collision>
  </link>
  <link name="left_arm_5_link">
    <inertial><origin xyz="0.0 0.0 0.095" rpy="0.0 0.0 0.0"/><mass value="2.35"/><inertia ixx="0.009948333333333335" ixy="0.0" ixz="0.0" iyy="0.009948333333333335" iyz="0.0" izz="0.005757500000000002"/></inertial>
    <collision><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.07"/></geometry></collision>
    <collision><origin xyz="0.0 0.0 0.095" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.07" length="0.19"/></geometry></collision>
  </link>
  <link name="left_arm_6_link">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="1.1"/><inertia ixx="0.0023177000000000002" ixy="0.0" ixz="0.0" iyy="0.0023177000000000002" iyz="0.0" izz="0.0035200000000000006"/></inertial>
    <collision><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.08"/></geometry></collision>
  </link>
  <link name="left_arm_7_link">
    <inertial><origin xyz="0.0 0.0 -0.025" rpy="0.0 0.0 0.0"/><mass value="0.25"/><inertia ixx="0.00015208333333333333" ixy="0.0" ixz="0.0" iyy="0.00015208333333333333" iyz="0.0" izz="0.0002"/></inertial>
    <collision><origin xyz="0.0 0.0 -0.025" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.04" length="0.05"/></geometry></collision>
  </link>
  <joint name="left_arm_mount_joint" type="fixed">
    <parent link="vito_torso"/>
    <child link="left_arm_base_link"/>
    <origin xyz="-0.165 -0.1085854 0.39" rpy="1.5707963267948966 0.5235987755982988 -0.5235987755982988"/>
  </joint>
  <joint name="left_arm_0_joint" type="revolute">
    <parent link="left_arm_base_link"/>
    <child link="left_arm_1_link"/>
    <origin xyz="0.0 0.0 0.11" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="176.0" velocity="1.9198621771937625"/>
    <dynamics damping="1.0" friction="0.0"/>
  </joint>
  <joint name="left_arm_1_joint" type="revolute">
    <parent link="left_arm_1_link"/>
    <child link="left_arm_2_link"/>
    <origin xyz="0.0 0.0 0.2005" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="176.0" velocity="1.9198621771937625"/>
    <dynamics damping="1.0" friction="0.0"/>
  </joint>
  <joint name="left_arm_2_joint" type="revolute">
    <parent link="left_arm_2_link"/>
    <child link="left_arm_3_link"/>
    <origin xyz="0.0 0.0 0.2" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="100.0" velocity="2.234021442552742"/>
    <dynamics damping="1.0" friction="0.0"/>
  </joint>
  <joint name="left_arm_3_joint" type="revolute">
    <parent link="left_arm_3_link"/>
    <child link="left_arm_4_link"/>
    <origin xyz="0.0 0.0 0.2" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="100.0" velocity="2.234021442552742"/>
    <dynamics damping="1.0" friction="0.0"/>
  </joint>
  <joint name="left_arm_4_joint" type="revolute">
    <parent link="left_arm_4_link"/>
    <child link="left_arm_5_link"/>
    <origin xyz="0.0 0.0 0.2" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="100.0" velocity="3.5604716740684323"/>
    <dynamics damping="1.0" friction="0.0"/>
  </joint>
  <joint name="left_arm_5_joint" type="revolute">
    <parent link="left_arm_5_link"/>
    <child link="left_arm_6_link"/>
    <origin xyz="0.0 0.0 0.19" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="38.0" velocity="3.2114058236695664"/>
    <dynamics damping="1.0" friction="0.0"/>
  </joint>
  <joint name="left_arm_6_joint" type="revolute">
    <parent link="left_arm_6_link"/>
    <child link="left_arm_7_link"/>
    <origin xyz="0.0 0.0 0.078" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="38.0" velocity="3.2114058236695664"/>
    <dynamics damping="1.0" friction="0.0"/>
  </joint>
  <link name="left_hand_mount_link">
    <inertial><origin xyz="0.0 0.0 0.05" rpy="0.0 0.0 0.0"/><mass value="0.12"/><inertia ixx="0.00013068000000000002" ixy="0.0" ixz="0.0" iyy="0.00013068000000000002" iyz="0.0" izz="6.534000000000001e-05"/></inertial>
    <collision><origin xyz="0.0 0.0 0.0115" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.033" length="0.023"/></geometry></collision>
    <collision><origin xyz="0.0 0.0 0.033" rpy="0.0 0.0 0.0"/><geometry><box size="0.066 0.0725 0.0256"/></geometry></collision>
    <collision><origin xyz="0.0 0.0 0.068" rpy="0.0 0.0 0.0"/><geometry><box size="0.066 0.066 0.062"/></geometry></collision>
  </link>
  <joint name="left_hand_mount_joint" type="fixed">
    <parent link="left_arm_7_link"/>
    <child link="left_hand_mount_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="left_hand_palm_link">
    <inertial><origin xyz="-0.0033 0.0 0.0455" rpy="0.0 0.0 0.0"/><mass value="0.228"/><inertia ixx="0.00029431475000000004" ixy="0.0" ixz="0.0" iyy="0.00016194250999999998" iyz="0.0" izz="0.00018299774"/></inertial>
    <collision><origin xyz="-0.0033 0.0 0.0455" rpy="0.0 0.0 0.0"/><geometry><box size="0.0365 0.0911 0.0848"/></geometry></collision>
  </link>
  <joint name="left_hand_palm_joint" type="fixed">
    <parent link="left_hand_mount_link"/>
    <child link="left_hand_palm_link"/>
    <origin xyz="0.002 -0.00695 0.0905" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="left_hand_thumb_knuckle_link">
    <inertial><origin xyz="0.01125 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.009"/><inertia ixx="4.0368749999999997e-07" ixy="0.0" ixz="0.0" iyy="6.363749999999999e-07" iyz="0.0" izz="5.266874999999999e-07"/></inertial>
    <collision><origin xyz="0.01125 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.0225 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_thumb_abd_joint" type="revolute">
    <parent link="left_hand_palm_link"/>
    <child link="left_hand_thumb_knuckle_link"/>
    <origin xyz="0.00567 -0.02962 0.05531" rpy="0.0 -0.38397 -1.5707963267948966"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_thumb_inner_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_thumb_inner_a_joint" type="revolute">
    <parent link="left_hand_thumb_knuckle_link"/>
    <child link="left_hand_thumb_inner_virtual_link"/>
    <origin xyz="0.0225 -0.0033 0.0" rpy="-0.42663 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_thumb_inner_link">
    <inertial><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="8.81770833333333e-08" iyz="0.0" izz="5.770833333333334e-08"/></inertial>
    <collision><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.009 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_thumb_inner_b_joint" type="revolute">
    <parent link="left_hand_thumb_inner_virtual_link"/>
    <child link="left_hand_thumb_inner_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_thumb_outer_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_thumb_outer_a_joint" type="revolute">
    <parent link="left_hand_thumb_inner_link"/>
    <child link="left_hand_thumb_outer_virtual_link"/>
    <origin xyz="0.009 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_thumb_distal_link">
    <inertial><origin xyz="0.016 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.01"/><inertia ixx="4.641666666666667e-07" ixy="0.0" ixz="0.0" iyy="1.1541666666666667e-06" iyz="0.0" izz="1.0166666666666667e-06"/></inertial>
    <collision><origin xyz="0.016 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.032 0.014 0.019"/></geometry></collision>
    <collision><origin xyz="0.032 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.007"/></geometry></collision>
  </link>
  <joint name="left_hand_thumb_outer_b_joint" type="revolute">
    <parent link="left_hand_thumb_outer_virtual_link"/>
    <child link="left_hand_thumb_distal_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_index_knuckle_link">
    <inertial><origin xyz="0.0085 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.009"/><inertia ixx="6.157500000000001e-07" ixy="0.0" ixz="0.0" iyy="6.855e-07" iyz="0.0" izz="3.6375000000000006e-07"/></inertial>
    <collision><origin xyz="0.0085 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.017 0.014 0.025"/></geometry></collision>
  </link>
  <joint name="left_hand_index_abd_joint" type="revolute">
    <parent link="left_hand_palm_link"/>
    <child link="left_hand_index_knuckle_link"/>
    <origin xyz="-0.0033 -0.0195 0.0937" rpy="-1.5707963267948966 -1.48353 -1.5707963267948966"/>
    <axis xyz="0.0 0.0 -1.0"/>
    <limit lower="-0.5235987755982988" upper="0.5235987755982988" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_index_inner_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_index_inner_a_joint" type="revolute">
    <parent link="left_hand_index_knuckle_link"/>
    <child link="left_hand_index_inner_virtual_link"/>
    <origin xyz="0.017 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_index_inner_link">
    <inertial><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="8.81770833333333e-08" iyz="0.0" izz="5.770833333333334e-08"/></inertial>
    <collision><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.009 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_index_inner_b_joint" type="revolute">
    <parent link="left_hand_index_inner_virtual_link"/>
    <child link="left_hand_index_inner_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_index_middle_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_index_middle_a_joint" type="revolute">
    <parent link="left_hand_index_inner_link"/>
    <child link="left_hand_index_middle_virtual_link"/>
    <origin xyz="0.009 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_index_middle_link">
    <inertial><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="8.81770833333333e-08" iyz="0.0" izz="5.770833333333334e-08"/></inertial>
    <collision><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.009 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_index_middle_b_joint" type="revolute">
    <parent link="left_hand_index_middle_virtual_link"/>
    <child link="left_hand_index_middle_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_index_outer_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_index_outer_a_joint" type="revolute">
    <parent link="left_hand_index_middle_link"/>
    <child link="left_hand_index_outer_virtual_link"/>
    <origin xyz="0.009 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_index_distal_link">
    <inertial><origin xyz="0.016 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.01"/><inertia ixx="4.641666666666667e-07" ixy="0.0" ixz="0.0" iyy="1.1541666666666667e-06" iyz="0.0" izz="1.0166666666666667e-06"/></inertial>
    <collision><origin xyz="0.016 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.032 0.014 0.019"/></geometry></collision>
    <collision><origin xyz="0.032 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.007"/></geometry></collision>
  </link>
  <joint name="left_hand_index_outer_b_joint" type="revolute">
    <parent link="left_hand_index_outer_virtual_link"/>
    <child link="left_hand_index_distal_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_middle_knuckle_link">
    <inertial><origin xyz="0.0085 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.009"/><inertia ixx="6.157500000000001e-07" ixy="0.0" ixz="0.0" iyy="6.855e-07" iyz="0.0" izz="3.6375000000000006e-07"/></inertial>
    <collision><origin xyz="0.0085 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.017 0.014 0.025"/></geometry></collision>
  </link>
  <joint name="left_hand_middle_abd_joint" type="revolute">
    <parent link="left_hand_palm_link"/>
    <child link="left_hand_middle_knuckle_link"/>
    <origin xyz="-0.0033 0.0 0.1007" rpy="-3.141592653589793 -1.5707963267948966 0.0"/>
    <axis xyz="0.0 0.0 -1.0"/>
    <limit lower="-0.5235987755982988" upper="0.5235987755982988" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_middle_inner_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_middle_inner_a_joint" type="revolute">
    <parent link="left_hand_middle_knuckle_link"/>
    <child link="left_hand_middle_inner_virtual_link"/>
    <origin xyz="0.017 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_middle_inner_link">
    <inertial><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="8.81770833333333e-08" iyz="0.0" izz="5.770833333333334e-08"/></inertial>
    <collision><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.009 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_middle_inner_b_joint" type="revolute">
    <parent link="left_hand_middle_inner_virtual_link"/>
    <child link="left_hand_middle_inner_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_middle_middle_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_middle_middle_a_joint" type="revolute">
    <parent link="left_hand_middle_inner_link"/>
    <child link="left_hand_middle_middle_virtual_link"/>
    <origin xyz="0.009 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_middle_middle_link">
    <inertial><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="8.81770833333333e-08" iyz="0.0" izz="5.770833333333334e-08"/></inertial>
    <collision><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.009 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_middle_middle_b_joint" type="revolute">
    <parent link="left_hand_middle_middle_virtual_link"/>
    <child link="left_hand_middle_middle_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_middle_outer_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_middle_outer_a_joint" type="revolute">
    <parent link="left_hand_middle_middle_link"/>
    <child link="left_hand_middle_outer_virtual_link"/>
    <origin xyz="0.009 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_middle_distal_link">
    <inertial><origin xyz="0.016 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.01"/><inertia ixx="4.641666666666667e-07" ixy="0.0" ixz="0.0" iyy="1.1541666666666667e-06" iyz="0.0" izz="1.0166666666666667e-06"/></inertial>
    <collision><origin xyz="0.016 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.032 0.014 0.019"/></geometry></collision>
    <collision><origin xyz="0.032 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.007"/></geometry></collision>
  </link>
  <joint name="left_hand_middle_outer_b_joint" type="revolute">
    <parent link="left_hand_middle_outer_virtual_link"/>
    <child link="left_hand_middle_distal_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_ring_knuckle_link">
    <inertial><origin xyz="0.0085 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.009"/><inertia ixx="6.157500000000001e-07" ixy="0.0" ixz="0.0" iyy="6.855e-07" iyz="0.0" izz="3.6375000000000006e-07"/></inertial>
    <collision><origin xyz="0.0085 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.017 0.014 0.025"/></geometry></collision>
  </link>
  <joint name="left_hand_ring_abd_joint" type="revolute">
    <parent link="left_hand_palm_link"/>
    <child link="left_hand_ring_knuckle_link"/>
    <origin xyz="-0.0033 0.0195 0.0937" rpy="1.5707963267948966 -1.51844 1.5707963267948966"/>
    <axis xyz="0.0 0.0 -1.0"/>
    <limit lower="-0.5235987755982988" upper="0.5235987755982988" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_ring_inner_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_ring_inner_a_joint" type="revolute">
    <parent link="left_hand_ring_knuckle_link"/>
    <child link="left_hand_ring_inner_virtual_link"/>
    <origin xyz="0.017 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_ring_inner_link">
    <inertial><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="8.81770833333333e-08" iyz="0.0" izz="5.770833333333334e-08"/></inertial>
    <collision><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.009 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_ring_inner_b_joint" type="revolute">
    <parent link="left_hand_ring_inner_virtual_link"/>
    <child link="left_hand_ring_inner_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_ring_middle_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_ring_middle_a_joint" type="revolute">
    <parent link="left_hand_ring_inner_link"/>
    <child link="left_hand_ring_middle_virtual_link"/>
    <origin xyz="0.009 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_ring_middle_link">
    <inertial><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="8.81770833333333e-08" iyz="0.0" izz="5.770833333333334e-08"/></inertial>
    <collision><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.009 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_ring_middle_b_joint" type="revolute">
    <parent link="left_hand_ring_middle_virtual_link"/>
    <child link="left_hand_ring_middle_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_ring_outer_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_ring_outer_a_joint" type="revolute">
    <parent link="left_hand_ring_middle_link"/>
    <child link="left_hand_ring_outer_virtual_link"/>
    <origin xyz="0.009 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_ring_distal_link">
    <inertial><origin xyz="0.016 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.01"/><inertia ixx="4.641666666666667e-07" ixy="0.0" ixz="0.0" iyy="1.1541666666666667e-06" iyz="0.0" izz="1.0166666666666667e-06"/></inertial>
    <collision><origin xyz="0.016 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.032 0.014 0.019"/></geometry></collision>
    <collision><origin xyz="0.032 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.007"/></geometry></collision>
  </link>
  <joint name="left_hand_ring_outer_b_joint" type="revolute">
    <parent link="left_hand_ring_outer_virtual_link"/>
    <child link="left_hand_ring_distal_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_little_knuckle_link">
    <inertial><origin xyz="0.0085 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.009"/><inertia ixx="6.157500000000001e-07" ixy="0.0" ixz="0.0" iyy="6.855e-07" iyz="0.0" izz="3.6375000000000006e-07"/></inertial>
    <collision><origin xyz="0.0085 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.017 0.014 0.025"/></geometry></collision>
  </link>
  <joint name="left_hand_little_abd_joint" type="revolute">
    <parent link="left_hand_palm_link"/>
    <child link="left_hand_little_knuckle_link"/>
    <origin xyz="-0.0033 0.039 0.0837" rpy="1.5707963267948966 -1.48353 1.5707963267948966"/>
    <axis xyz="0.0 0.0 -1.0"/>
    <limit lower="-0.5235987755982988" upper="0.5235987755982988" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_little_inner_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_little_inner_a_joint" type="revolute">
    <parent link="left_hand_little_knuckle_link"/>
    <child link="left_hand_little_inner_virtual_link"/>
    <origin xyz="0.017 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_little_inner_link">
    <inertial><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="8.81770833333333e-08" iyz="0.0" izz="5.770833333333334e-08"/></inertial>
    <collision><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.009 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_little_inner_b_joint" type="revolute">
    <parent link="left_hand_little_inner_virtual_link"/>
    <child link="left_hand_little_inner_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_little_middle_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_little_middle_a_joint" type="revolute">
    <parent link="left_hand_little_inner_link"/>
    <child link="left_hand_little_middle_virtual_link"/>
    <origin xyz="0.009 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_little_middle_link">
    <inertial><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="8.81770833333333e-08" iyz="0.0" izz="5.770833333333334e-08"/></inertial>
    <collision><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.009 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_little_middle_b_joint" type="revolute">
    <parent link="left_hand_little_middle_virtual_link"/>
    <child link="left_hand_little_middle_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_little_outer_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="left_hand_little_outer_a_joint" type="revolute">
    <parent link="left_hand_little_middle_link"/>
    <child link="left_hand_little_outer_virtual_link"/>
    <origin xyz="0.009 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="left_hand_little_distal_link">
    <inertial><origin xyz="0.016 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.01"/><inertia ixx="4.641666666666667e-07" ixy="0.0" ixz="0.0" iyy="1.1541666666666667e-06" iyz="0.0" izz="1.0166666666666667e-06"/></inertial>
    <collision><origin xyz="0.016 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.032 0.014 0.019"/></geometry></collision>
    <collision><origin xyz="0.032 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.007"/></geometry></collision>
  </link>
  <joint name="left_hand_little_outer_b_joint" type="revolute">
    <parent link="left_hand_little_outer_virtual_link"/>
    <child link="left_hand_little_distal_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_arm_base_link">
    <inertial><origin xyz="0.0 0.0 0.055" rpy="0.0 0.0 0.0"/><mass value="2.0"/><inertia ixx="0.004466666666666667" ixy="0.0" ixz="0.0" iyy="0.004466666666666667" iyz="0.0" izz="0.004900000000000001"/></inertial>
    <collision><origin xyz="0.0 0.0 0.055" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.07" length="0.11"/></geometry></collision>
  </link>
  <link name="right_arm_1_link">
    <inertial><origin xyz="0.0 0.0 0.10025" rpy="0.0 0.0 0.0"/><mass value="2.35"/><inertia ixx="0.010751298958333336" ixy="0.0" ixz="0.0" iyy="0.010751298958333336" iyz="0.0" izz="0.005757500000000002"/></inertial>
    <collision><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.07"/></geometry></collision>
    <collision><origin xyz="0.0 0.0 0.10025" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.07" length="0.2005"/></geometry></collision>
  </link>
  <link name="right_arm_2_link">
    <inertial><origin xyz="0.0 0.0 0.1" rpy="0.0 0.0 0.0"/><mass value="2.35"/><inertia ixx="0.010712083333333337" ixy="0.0" ixz="0.0" iyy="0.010712083333333337" iyz="0.0" izz="0.005757500000000002"/></inertial>
    <collision><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.07"/></geometry></collision>
    <collision><origin xyz="0.0 0.0 0.1" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.07" length="0.2"/></geometry></collision>
  </link>
  <link name="right_arm_3_link">
    <inertial><origin xyz="0.0 0.0 0.1" rpy="0.0 0.0 0.0"/><mass value="2.35"/><inertia ixx="0.010712083333333337" ixy="0.0" ixz="0.0" iyy="0.010712083333333337" iyz="0.0" izz="0.005757500000000002"/></inertial>
    <collision><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.07"/></geometry></collision>
    <collision><origin xyz="0.0 0.0 0.1" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.07" length="0.2"/></geometry></collision>
  </link>
  <link name="right_arm_4_link">
    <inertial><origin xyz="0.0 0.0 0.1" rpy="0.0 0.0 0.0"/><mass value="2.35"/><inertia ixx="0.010712083333333337" ixy="0.0" ixz="0.0" iyy="0.010712083333333337" iyz="0.0" izz="0.005757500000000002"/></inertial>
    <collision><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.07"/></geometry></collision>
    <collision><origin xyz="0.0 0.0 0.1" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.07" length="0.2"/></geometry></collision>
  </link>
  <link name="right_arm_5_link">
    <inertial><origin xyz="0.0 0.0 0.095" rpy="0.0 0.0 0.0"/><mass value="2.35"/><inertia ixx="0.009948333333333335" ixy="0.0" ixz="0.0" iyy="0.009948333333333335" iyz="0.0" izz="0.005757500000000002"/></inertial>
    <collision><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.07"/></geometry></collision>
    <collision><origin xyz="0.0 0.0 0.095" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.07" length="0.19"/></geometry></collision>
  </link>
  <link name="right_arm_6_link">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="1.1"/><inertia ixx="0.0023177000000000002" ixy="0.0" ixz="0.0" iyy="0.0023177000000000002" iyz="0.0" izz="0.0035200000000000006"/></inertial>
    <collision><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.08"/></geometry></collision>
  </link>
  <link name="right_arm_7_link">
    <inertial><origin xyz="0.0 0.0 -0.025" rpy="0.0 0.0 0.0"/><mass value="0.25"/><inertia ixx="0.00015208333333333333" ixy="0.0" ixz="0.0" iyy="0.00015208333333333333" iyz="0.0" izz="0.0002"/></inertial>
    <collision><origin xyz="0.0 0.0 -0.025" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.04" length="0.05"/></geometry></collision>
  </link>
  <joint name="right_arm_mount_joint" type="fixed">
    <parent link="vito_torso"/>
    <child link="right_arm_base_link"/>
    <origin xyz="-0.165 0.10858 0.39" rpy="-1.5707963267948966 0.5235987755982988 0.5235987755982988"/>
  </joint>
  <joint name="right_arm_0_joint" type="revolute">
    <parent link="right_arm_base_link"/>
    <child link="right_arm_1_link"/>
    <origin xyz="0.0 0.0 0.11" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="176.0" velocity="1.9198621771937625"/>
    <dynamics damping="1.0" friction="0.0"/>
  </joint>
  <joint name="right_arm_1_joint" type="revolute">
    <parent link="right_arm_1_link"/>
    <child link="right_arm_2_link"/>
    <origin xyz="0.0 0.0 0.2005" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="176.0" velocity="1.9198621771937625"/>
    <dynamics damping="1.0" friction="0.0"/>
  </joint>
  <joint name="right_arm_2_joint" type="revolute">
    <parent link="right_arm_2_link"/>
    <child link="right_arm_3_link"/>
    <origin xyz="0.0 0.0 0.2" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="100.0" velocity="2.234021442552742"/>
    <dynamics damping="1.0" friction="0.0"/>
  </joint>
  <joint name="right_arm_3_joint" type="revolute">
    <parent link="right_arm_3_link"/>
    <child link="right_arm_4_link"/>
    <origin xyz="0.0 0.0 0.2" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="100.0" velocity="2.234021442552742"/>
    <dynamics damping="1.0" friction="0.0"/>
  </joint>
  <joint name="right_arm_4_joint" type="revolute">
    <parent link="right_arm_4_link"/>
    <child link="right_arm_5_link"/>
    <origin xyz="0.0 0.0 0.2" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="100.0" velocity="3.5604716740684323"/>
    <dynamics damping="1.0" friction="0.0"/>
  </joint>
  <joint name="right_arm_5_joint" type="revolute">
    <parent link="right_arm_5_link"/>
    <child link="right_arm_6_link"/>
    <origin xyz="0.0 0.0 0.19" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="38.0" velocity="3.2114058236695664"/>
    <dynamics damping="1.0" friction="0.0"/>
  </joint>
  <joint name="right_arm_6_joint" type="revolute">
    <parent link="right_arm_6_link"/>
    <child link="right_arm_7_link"/>
    <origin xyz="0.0 0.0 0.078" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="38.0" velocity="3.2114058236695664"/>
    <dynamics damping="1.0" friction="0.0"/>
  </joint>
  <link name="right_hand_mount_link">
    <inertial><origin xyz="0.0 0.0 0.05" rpy="0.0 0.0 0.0"/><mass value="0.12"/><inertia ixx="0.00013068000000000002" ixy="0.0" ixz="0.0" iyy="0.00013068000000000002" iyz="0.0" izz="6.534000000000001e-05"/></inertial>
    <collision><origin xyz="0.0 0.0 0.0115" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.033" length="0.023"/></geometry></collision>
    <collision><origin xyz="0.0 0.0 0.033" rpy="0.0 0.0 0.0"/><geometry><box size="0.066 0.0725 0.0256"/></geometry></collision>
    <collision><origin xyz="0.0 0.0 0.068" rpy="0.0 0.0 0.0"/><geometry><box size="0.066 0.066 0.062"/></geometry></collision>
  </link>
  <joint name="right_hand_mount_joint" type="fixed">
    <parent link="right_arm_7_link"/>
    <child link="right_hand_mount_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="right_hand_palm_link">
    <inertial><origin xyz="-0.0033 0.0 0.0455" rpy="0.0 0.0 0.0"/><mass value="0.228"/><inertia ixx="0.00029431475000000004" ixy="0.0" ixz="0.0" iyy="0.00016194250999999998" iyz="0.0" izz="0.00018299774"/></inertial>
    <collision><origin xyz="-0.0033 0.0 0.0455" rpy="0.0 0.0 0.0"/><geometry><box size="0.0365 0.0911 0.0848"/></geometry></collision>
  </link>
  <joint name="right_hand_palm_joint" type="fixed">
    <parent link="right_hand_mount_link"/>
    <child link="right_hand_palm_link"/>
    <origin xyz="0.002 0.00695 0.0905" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="right_hand_thumb_knuckle_link">
    <inertial><origin xyz="0.01125 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.009"/><inertia ixx="4.0368749999999997e-07" ixy="0.0" ixz="0.0" iyy="6.363749999999999e-07" iyz="0.0" izz="5.266874999999999e-07"/></inertial>
    <collision><origin xyz="0.01125 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.0225 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_thumb_abd_joint" type="revolute">
    <parent link="right_hand_palm_link"/>
    <child link="right_hand_thumb_knuckle_link"/>
    <origin xyz="0.00567 0.02962 0.05531" rpy="0.0 -0.38397 1.5707963267948966"/>
    <axis xyz="0.0 0.0 -1.0"/>
    <limit lower="0.0" upper="1.5707963267948966" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_thumb_inner_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_thumb_inner_a_joint" type="revolute">
    <parent link="right_hand_thumb_knuckle_link"/>
    <child link="right_hand_thumb_inner_virtual_link"/>
    <origin xyz="0.0225 0.0033 0.0" rpy="0.42663 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_thumb_inner_link">
    <inertial><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="8.81770833333333e-08" iyz="0.0" izz="5.770833333333334e-08"/></inertial>
    <collision><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.009 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_thumb_inner_b_joint" type="revolute">
    <parent link="right_hand_thumb_inner_virtual_link"/>
    <child link="right_hand_thumb_inner_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_thumb_outer_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_thumb_outer_a_joint" type="revolute">
    <parent link="right_hand_thumb_inner_link"/>
    <child link="right_hand_thumb_outer_virtual_link"/>
    <origin xyz="0.009 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_thumb_distal_link">
    <inertial><origin xyz="0.016 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.01"/><inertia ixx="4.641666666666667e-07" ixy="0.0" ixz="0.0" iyy="1.1541666666666667e-06" iyz="0.0" izz="1.0166666666666667e-06"/></inertial>
    <collision><origin xyz="0.016 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.032 0.014 0.019"/></geometry></collision>
    <collision><origin xyz="0.032 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.007"/></geometry></collision>
  </link>
  <joint name="right_hand_thumb_outer_b_joint" type="revolute">
    <parent link="right_hand_thumb_outer_virtual_link"/>
    <child link="right_hand_thumb_distal_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_index_knuckle_link">
    <inertial><origin xyz="0.0085 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.009"/><inertia ixx="6.157500000000001e-07" ixy="0.0" ixz="0.0" iyy="6.855e-07" iyz="0.0" izz="3.6375000000000006e-07"/></inertial>
    <collision><origin xyz="0.0085 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.017 0.014 0.025"/></geometry></collision>
  </link>
  <joint name="right_hand_index_abd_joint" type="revolute">
    <parent link="right_hand_palm_link"/>
    <child link="right_hand_index_knuckle_link"/>
    <origin xyz="-0.0033 0.0195 0.0937" rpy="1.5707963267948966 -1.48353 1.5707963267948966"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.5235987755982988" upper="0.5235987755982988" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_index_inner_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_index_inner_a_joint" type="revolute">
    <parent link="right_hand_index_knuckle_link"/>
    <child link="right_hand_index_inner_virtual_link"/>
    <origin xyz="0.017 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_index_inner_link">
    <inertial><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="8.81770833333333e-08" iyz="0.0" izz="5.770833333333334e-08"/></inertial>
    <collision><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.009 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_index_inner_b_joint" type="revolute">
    <parent link="right_hand_index_inner_virtual_link"/>
    <child link="right_hand_index_inner_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_index_middle_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_index_middle_a_joint" type="revolute">
    <parent link="right_hand_index_inner_link"/>
    <child link="right_hand_index_middle_virtual_link"/>
    <origin xyz="0.009 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_index_middle_link">
    <inertial><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="8.81770833333333e-08" iyz="0.0" izz="5.770833333333334e-08"/></inertial>
    <collision><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.009 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_index_middle_b_joint" type="revolute">
    <parent link="right_hand_index_middle_virtual_link"/>
    <child link="right_hand_index_middle_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_index_outer_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_index_outer_a_joint" type="revolute">
    <parent link="right_hand_index_middle_link"/>
    <child link="right_hand_index_outer_virtual_link"/>
    <origin xyz="0.009 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_index_distal_link">
    <inertial><origin xyz="0.016 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.01"/><inertia ixx="4.641666666666667e-07" ixy="0.0" ixz="0.0" iyy="1.1541666666666667e-06" iyz="0.0" izz="1.0166666666666667e-06"/></inertial>
    <collision><origin xyz="0.016 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.032 0.014 0.019"/></geometry></collision>
    <collision><origin xyz="0.032 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.007"/></geometry></collision>
  </link>
  <joint name="right_hand_index_outer_b_joint" type="revolute">
    <parent link="right_hand_index_outer_virtual_link"/>
    <child link="right_hand_index_distal_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_middle_knuckle_link">
    <inertial><origin xyz="0.0085 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.009"/><inertia ixx="6.157500000000001e-07" ixy="0.0" ixz="0.0" iyy="6.855e-07" iyz="0.0" izz="3.6375000000000006e-07"/></inertial>
    <collision><origin xyz="0.0085 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.017 0.014 0.025"/></geometry></collision>
  </link>
  <joint name="right_hand_middle_abd_joint" type="revolute">
    <parent link="right_hand_palm_link"/>
    <child link="right_hand_middle_knuckle_link"/>
    <origin xyz="-0.0033 0.0 0.1007" rpy="3.141592653589793 -1.5707963267948966 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.5235987755982988" upper="0.5235987755982988" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_middle_inner_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_middle_inner_a_joint" type="revolute">
    <parent link="right_hand_middle_knuckle_link"/>
    <child link="right_hand_middle_inner_virtual_link"/>
    <origin xyz="0.017 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_middle_inner_link">
    <inertial><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="8.81770833333333e-08" iyz="0.0" izz="5.770833333333334e-08"/></inertial>
    <collision><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.009 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_middle_inner_b_joint" type="revolute">
    <parent link="right_hand_middle_inner_virtual_link"/>
    <child link="right_hand_middle_inner_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_middle_middle_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_middle_middle_a_joint" type="revolute">
    <parent link="right_hand_middle_inner_link"/>
    <child link="right_hand_middle_middle_virtual_link"/>
    <origin xyz="0.009 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_middle_middle_link">
    <inertial><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="8.81770833333333e-08" iyz="0.0" izz="5.770833333333334e-08"/></inertial>
    <collision><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.009 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_middle_middle_b_joint" type="revolute">
    <parent link="right_hand_middle_middle_virtual_link"/>
    <child link="right_hand_middle_middle_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_middle_outer_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_middle_outer_a_joint" type="revolute">
    <parent link="right_hand_middle_middle_link"/>
    <child link="right_hand_middle_outer_virtual_link"/>
    <origin xyz="0.009 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_middle_distal_link">
    <inertial><origin xyz="0.016 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.01"/><inertia ixx="4.641666666666667e-07" ixy="0.0" ixz="0.0" iyy="1.1541666666666667e-06" iyz="0.0" izz="1.0166666666666667e-06"/></inertial>
    <collision><origin xyz="0.016 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.032 0.014 0.019"/></geometry></collision>
    <collision><origin xyz="0.032 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.007"/></geometry></collision>
  </link>
  <joint name="right_hand_middle_outer_b_joint" type="revolute">
    <parent link="right_hand_middle_outer_virtual_link"/>
    <child link="right_hand_middle_distal_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_ring_knuckle_link">
    <inertial><origin xyz="0.0085 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.009"/><inertia ixx="6.157500000000001e-07" ixy="0.0" ixz="0.0" iyy="6.855e-07" iyz="0.0" izz="3.6375000000000006e-07"/></inertial>
    <collision><origin xyz="0.0085 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.017 0.014 0.025"/></geometry></collision>
  </link>
  <joint name="right_hand_ring_abd_joint" type="revolute">
    <parent link="right_hand_palm_link"/>
    <child link="right_hand_ring_knuckle_link"/>
    <origin xyz="-0.0033 -0.0195 0.0937" rpy="-1.5707963267948966 -1.51844 -1.5707963267948966"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.5235987755982988" upper="0.5235987755982988" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_ring_inner_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_ring_inner_a_joint" type="revolute">
    <parent link="right_hand_ring_knuckle_link"/>
    <child link="right_hand_ring_inner_virtual_link"/>
    <origin xyz="0.017 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_ring_inner_link">
    <inertial><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="8.81770833333333e-08" iyz="0.0" izz="5.770833333333334e-08"/></inertial>
    <collision><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.009 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_ring_inner_b_joint" type="revolute">
    <parent link="right_hand_ring_inner_virtual_link"/>
    <child link="right_hand_ring_inner_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_ring_middle_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_ring_middle_a_joint" type="revolute">
    <parent link="right_hand_ring_inner_link"/>
    <child link="right_hand_ring_middle_virtual_link"/>
    <origin xyz="0.009 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_ring_middle_link">
    <inertial><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="8.81770833333333e-08" iyz="0.0" izz="5.770833333333334e-08"/></inertial>
    <collision><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.009 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_ring_middle_b_joint" type="revolute">
    <parent link="right_hand_ring_middle_virtual_link"/>
    <child link="right_hand_ring_middle_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_ring_outer_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_ring_outer_a_joint" type="revolute">
    <parent link="right_hand_ring_middle_link"/>
    <child link="right_hand_ring_outer_virtual_link"/>
    <origin xyz="0.009 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_ring_distal_link">
    <inertial><origin xyz="0.016 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.01"/><inertia ixx="4.641666666666667e-07" ixy="0.0" ixz="0.0" iyy="1.1541666666666667e-06" iyz="0.0" izz="1.0166666666666667e-06"/></inertial>
    <collision><origin xyz="0.016 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.032 0.014 0.019"/></geometry></collision>
    <collision><origin xyz="0.032 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.007"/></geometry></collision>
  </link>
  <joint name="right_hand_ring_outer_b_joint" type="revolute">
    <parent link="right_hand_ring_outer_virtual_link"/>
    <child link="right_hand_ring_distal_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_little_knuckle_link">
    <inertial><origin xyz="0.0085 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.009"/><inertia ixx="6.157500000000001e-07" ixy="0.0" ixz="0.0" iyy="6.855e-07" iyz="0.0" izz="3.6375000000000006e-07"/></inertial>
    <collision><origin xyz="0.0085 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.017 0.014 0.025"/></geometry></collision>
  </link>
  <joint name="right_hand_little_abd_joint" type="revolute">
    <parent link="right_hand_palm_link"/>
    <child link="right_hand_little_knuckle_link"/>
    <origin xyz="-0.0033 -0.039 0.0837" rpy="-1.5707963267948966 -1.48353 -1.5707963267948966"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.5235987755982988" upper="0.5235987755982988" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_little_inner_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_little_inner_a_joint" type="revolute">
    <parent link="right_hand_little_knuckle_link"/>
    <child link="right_hand_little_inner_virtual_link"/>
    <origin xyz="0.017 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_little_inner_link">
    <inertial><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="8.81770833333333e-08" iyz="0.0" izz="5.770833333333334e-08"/></inertial>
    <collision><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.009 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_little_inner_b_joint" type="revolute">
    <parent link="right_hand_little_inner_virtual_link"/>
    <child link="right_hand_little_inner_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_little_middle_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_little_middle_a_joint" type="revolute">
    <parent link="right_hand_little_inner_link"/>
    <child link="right_hand_little_middle_virtual_link"/>
    <origin xyz="0.009 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_little_middle_link">
    <inertial><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="8.81770833333333e-08" iyz="0.0" izz="5.770833333333334e-08"/></inertial>
    <collision><origin xyz="0.0045 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.009 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_little_middle_b_joint" type="revolute">
    <parent link="right_hand_little_middle_virtual_link"/>
    <child link="right_hand_little_middle_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_little_outer_virtual_link">
    <inertial><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.0025"/><inertia ixx="1.1213541666666666e-07" ixy="0.0" ixz="0.0" iyy="1.0651041666666666e-07" iyz="0.0" izz="7.604166666666666e-08"/></inertial>
    <collision><origin xyz="0.0065 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.013 0.014 0.0185"/></geometry></collision>
  </link>
  <joint name="right_hand_little_outer_a_joint" type="revolute">
    <parent link="right_hand_little_middle_link"/>
    <child link="right_hand_little_outer_virtual_link"/>
    <origin xyz="0.009 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
  <link name="right_hand_little_distal_link">
    <inertial><origin xyz="0.016 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.01"/><inertia ixx="4.641666666666667e-07" ixy="0.0" ixz="0.0" iyy="1.1541666666666667e-06" iyz="0.0" izz="1.0166666666666667e-06"/></inertial>
    <collision><origin xyz="0.016 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><box size="0.032 0.014 0.019"/></geometry></collision>
    <collision><origin xyz="0.032 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.007"/></geometry></collision>
  </link>
  <joint name="right_hand_little_outer_b_joint" type="revolute">
    <parent link="right_hand_little_outer_virtual_link"/>
    <child link="right_hand_little_distal_link"/>
    <origin xyz="0.013 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="0.0" upper="0.7853981633974483" effort="10.0" velocity="10.0"/>
  </joint>
</robot>
