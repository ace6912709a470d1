<?xml version="1.0"?>
<robot name="softhand_right">
  <link name="right_hand_root_link">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="0.01"/><inertia ixx="4.0000000000000003e-07" ixy="0.0" ixz="0.0" iyy="4.0000000000000003e-07" iyz="0.0" izz="4.0000000000000003e-07"/></inertial>
  </link>
  <link name="right_hand_mount_link">
    <inertial><origin xyz="0.0 0.0 0.05" rpy="0.0 0.0 0.0"/><mass value="0.12"/><inertia ixx="0.00013068000000000002" ixy="0.0" ixz="0.0" iyy="0.00013068000000000002" iyz="0.0" izz="6.534000000000001e-05"/></inertial>
    <collision><origin xyz="0.0 0.0 0.0115" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.033" length="0.023"/></geometry></collision>
    <collision><origin xyz="0.0 0.0 0.033" rpy="0.0 0.0 0.0"/><geometry><box size="0.066 0.0725 0.0256"/></geometry></collision>
    <collision><origin xyz="0.0 0.0 0.068" rpy="0.0 0.0 0.0"/><geometry><box size="0.066 0.066 0.062"/></geometry></collision>
  </link>
  <joint name="right_hand_mount_joint" type="fixed">
    <parent link="right_hand_root_link"/>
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
