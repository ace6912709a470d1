<?xml version="1.0"?>
<robot name="kuka_lwr">
  <link name="arm_base_link">
    <inertial><origin xyz="0.0 0.0 0.055" rpy="0.0 0.0 0.0"/><mass value="2.0"/><inertia ixx="0.004466666666666667" ixy="0.0" ixz="0.0" iyy="0.004466666666666667" iyz="0.0" izz="0.004900000000000001"/></inertial>
    <collision><origin xyz="0.0 0.0 0.055" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.07" length="0.11"/></geometry></collision>
  </link>
  <link name="arm_1_link">
    <inertial><origin xyz="0.0 0.0 0.10025" rpy="0.0 0.0 0.0"/><mass value="2.35"/><inertia ixx="0.010751298958333336" ixy="0.0" ixz="0.0" iyy="0.010751298958333336" iyz="0.0" izz="0.005757500000000002"/></inertial>
    <collision><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.07"/></geometry></collision>
    <collision><origin xyz="0.0 0.0 0.10025" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.07" length="0.2005"/></geometry></collision>
  </link>
  <link name="arm_2_link">
    <inertial><origin xyz="0.0 0.0 0.1" rpy="0.0 0.0 0.0"/><mass value="2.35"/><inertia ixx="0.010712083333333337" ixy="0.0" ixz="0.0" iyy="0.010712083333333337" iyz="0.0" izz="0.005757500000000002"/></inertial>
    <collision><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.07"/></geometry></collision>
    <collision><origin xyz="0.0 0.0 0.1" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.07" length="0.2"/></geometry></collision>
  </link>
  <link name="arm_3_link">
    <inertial><origin xyz="0.0 0.0 0.1" rpy="0.0 0.0 0.0"/><mass value="2.35"/><inertia ixx="0.010712083333333337" ixy="0.0" ixz="0.0" iyy="0.010712083333333337" iyz="0.0" izz="0.005757500000000002"/></inertial>
    <collision><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.07"/></geometry></collision>
    <collision><origin xyz="0.0 0.0 0.1" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.07" length="0.2"/></geometry></collision>
  </link>
  <link name="arm_4_link">
    <inertial><origin xyz="0.0 0.0 0.1" rpy="0.0 0.0 0.0"/><mass value="2.35"/><inertia ixx="0.010712083333333337" ixy="0.0" ixz="0.0" iyy="0.010712083333333337" iyz="0.0" izz="0.005757500000000002"/></inertial>
    <collision><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.07"/></geometry></collision>
    <collision><origin xyz="0.0 0.0 0.1" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.07" length="0.2"/></geometry></collision>
  </link>
  <link name="arm_5_link">
    <inertial><origin xyz="0.0 0.0 0.095" rpy="0.0 0.0 0.0"/><mass value="2.35"/><inertia ixx="0.009948333333333335" ixy="0.0" ixz="0.0" iyy="0.009948333333333335" iyz="0.0" izz="0.005757500000000002"/></inertial>
    <collision><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.07"/></geometry></collision>
    <collision><origin xyz="0.0 0.0 0.095" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.07" length="0.19"/></geometry></collision>
  </link>
  <link name="arm_6_link">
    <inertial><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><mass value="1.1"/><inertia ixx="0.0023177000000000002" ixy="0.0" ixz="0.0" iyy="0.0023177000000000002" iyz="0.0" izz="0.0035200000000000006"/></inertial>
    <collision><origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/><geometry><sphere radius="0.08"/></geometry></collision>
  </link>
  <link name="arm_7_link">
    <inertial><origin xyz="0.0 0.0 -0.025" rpy="0.0 0.0 0.0"/><mass value="0.25"/><inertia ixx="0.00015208333333333333" ixy="0.0" ixz="0.0" iyy="0.00015208333333333333" iyz="0.0" izz="0.0002"/></inertial>
    <collision><origin xyz="0.0 0.0 -0.025" rpy="0.0 0.0 0.0"/><geometry><cylinder radius="0.04" length="0.05"/></geometry></collision>
  </link>
  <joint name="arm_0_joint" type="revolute">
    <parent link="arm_base_link"/>
    <child link="arm_1_link"/>
    <origin xyz="0.0 0.0 0.11" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="176.0" velocity="1.9198621771937625"/>
    <dynamics damping="1.0" friction="0.0"/>
  </joint>
  <joint name="arm_1_joint" type="revolute">
    <parent link="arm_1_link"/>
    <child link="arm_2_link"/>
    <origin xyz="0.0 0.0 0.2005" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="176.0" velocity="1.9198621771937625"/>
    <dynamics damping="1.0" friction="0.0"/>
  </joint>
  <joint name="arm_2_joint" type="revolute">
    <parent link="arm_2_link"/>
    <child link="arm_3_link"/>
    <origin xyz="0.0 0.0 0.2" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="100.0" velocity="2.234021442552742"/>
    <dynamics damping="1.0" friction="0.0"/>
  </joint>
  <joint name="arm_3_joint" type="revolute">
    <parent link="arm_3_link"/>
    <child link="arm_4_link"/>
    <origin xyz="0.0 0.0 0.2" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="100.0" velocity="2.234021442552742"/>
    <dynamics damping="1.0" friction="0.0"/>
  </joint>
  <joint name="arm_4_joint" type="revolute">
    <parent link="arm_4_link"/>
    <child link="arm_5_link"/>
    <origin xyz="0.0 0.0 0.2" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="100.0" velocity="3.5604716740684323"/>
    <dynamics damping="1.0" friction="0.0"/>
  </joint>
  <joint name="arm_5_joint" type="revolute">
    <parent link="arm_5_link"/>
    <child link="arm_6_link"/>
    <origin xyz="0.0 0.0 0.19" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 -1.0 0.0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="38.0" velocity="3.2114058236695664"/>
    <dynamics damping="1.0" friction="0.0"/>
  </joint>
  <joint name="arm_6_joint" type="revolute">
    <parent link="arm_6_link"/>
    <child link="arm_7_link"/>
    <origin xyz="0.0 0.0 0.078" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" effort="38.0" velocity="3.2114058236695664"/>
    <dynamics damping="1.0" friction="0.0"/>
  </joint>
</robot>
