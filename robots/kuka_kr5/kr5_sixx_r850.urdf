<?xml version="1.0"?>
<!-- KUKA KR5 sixx R850 (6 DOF) with a parallel two-finger gripper; written by hand from
     the public kinematic data (a = 75, 365, 90 mm; d = 335, 405, 80 mm) with the ROS-Industrial
     KUKA axis conventions (A1, A4, A6 turn about -z, -x, -x). Collision geometry: primitives.
     finger_left/finger_right: distance of each finger's inner face from the grasp centre line. -->
<robot name="kuka_kr5_sixx_r850">
  <material name="grey"><color rgba="0.6 0.6 0.62 1"/></material>
  <material name="orange"><color rgba="1.0 0.45 0.0 1"/></material>
  <material name="dark"><color rgba="0.15 0.15 0.15 1"/></material>
  <material name="white"><color rgba="0.92 0.92 0.92 1"/></material>
  <link name="base_link">
    <visual><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.12" length="0.2"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.12" length="0.2"/></geometry></collision>
    <inertial><origin xyz="0 0 0.1" rpy="0 0 0"/><mass value="20"/><inertia ixx="0.2" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.2"/></inertial>
  </link>
  <joint name="a1" type="revolute">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="link_1"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.96706" upper="2.96706" velocity="6.54498" effort="100"/>
  </joint>
  <link name="link_1">
    <visual><origin xyz="0 0 0.0675" rpy="0 0 0"/><geometry><cylinder radius="0.11" length="0.135"/></geometry><material name="orange"/></visual>
    <collision><origin xyz="0 0 0.0675" rpy="0 0 0"/><geometry><cylinder radius="0.11" length="0.135"/></geometry></collision>
    <visual><origin xyz="0.06 0 0.12" rpy="0 0 0"/><geometry><box size="0.16 0.2 0.12"/></geometry><material name="orange"/></visual>
    <collision><origin xyz="0.06 0 0.12" rpy="0 0 0"/><geometry><box size="0.16 0.2 0.12"/></geometry></collision>
    <inertial><origin xyz="0 0 0.0675" rpy="0 0 0"/><mass value="10"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <joint name="a2" type="revolute">
    <origin xyz="0.075 0 0.135" rpy="0 0 0"/>
    <parent link="link_1"/>
    <child link="link_2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.31613" upper="0.785398" velocity="5.23599" effort="100"/>
  </joint>
  <link name="link_2">
    <visual><origin xyz="0.1825 0 0" rpy="0 1.570796 0"/><geometry><cylinder radius="0.065" length="0.3"/></geometry><material name="orange"/></visual>
    <collision><origin xyz="0.1825 0 0" rpy="0 1.570796 0"/><geometry><cylinder radius="0.065" length="0.3"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="1.570796 0 0"/><geometry><cylinder radius="0.08" length="0.12"/></geometry><material name="orange"/></visual>
    <collision><origin xyz="0 0 0" rpy="1.570796 0 0"/><geometry><cylinder radius="0.08" length="0.12"/></geometry></collision>
    <inertial><origin xyz="0.1825 0 0" rpy="0 0 0"/><mass value="8"/><inertia ixx="0.08" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="0.08"/></inertial>
  </link>
  <joint name="a3" type="revolute">
    <origin xyz="0.365 0 0" rpy="0 0 0"/>
    <parent link="link_2"/>
    <child link="link_3"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.07694" upper="2.87979" velocity="6.54498" effort="100"/>
  </joint>
  <link name="link_3">
    <visual><origin xyz="0 0 0" rpy="1.570796 0 0"/><geometry><cylinder radius="0.07" length="0.14"/></geometry><material name="orange"/></visual>
    <collision><origin xyz="0 0 0" rpy="1.570796 0 0"/><geometry><cylinder radius="0.07" length="0.14"/></geometry></collision>
    <visual><origin xyz="0.03 0 0.06" rpy="0 0 0"/><geometry><box size="0.12 0.1 0.1"/></geometry><material name="orange"/></visual>
    <collision><origin xyz="0.03 0 0.06" rpy="0 0 0"/><geometry><box size="0.12 0.1 0.1"/></geometry></collision>
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="5"/><inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/></inertial>
  </link>
  <joint name="a4" type="revolute">
    <origin xyz="0.09 0 0.09" rpy="0 0 0"/>
    <parent link="link_3"/>
    <child link="link_4"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-3.31613" upper="3.31613" velocity="7.15585" effort="100"/>
  </joint>
  <link name="link_4">
    <visual><origin xyz="0.14 0 0" rpy="0 1.570796 0"/><geometry><cylinder radius="0.05" length="0.25"/></geometry><material name="orange"/></visual>
    <collision><origin xyz="0.14 0 0" rpy="0 1.570796 0"/><geometry><cylinder radius="0.05" length="0.25"/></geometry></collision>
    <inertial><origin xyz="0.14 0 0" rpy="0 0 0"/><mass value="3"/><inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/></inertial>
  </link>
  <joint name="a5" type="revolute">
    <origin xyz="0.315 0 0" rpy="0 0 0"/>
    <parent link="link_4"/>
    <child link="link_5"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0944" upper="2.0944" velocity="7.15585" effort="100"/>
  </joint>
  <link name="link_5">
    <visual><origin xyz="0 0 0" rpy="1.570796 0 0"/><geometry><cylinder radius="0.045" length="0.1"/></geometry><material name="orange"/></visual>
    <collision><origin xyz="0 0 0" rpy="1.570796 0 0"/><geometry><cylinder radius="0.045" length="0.1"/></geometry></collision>
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="a6" type="revolute">
    <origin xyz="0.08 0 0" rpy="0 0 0"/>
    <parent link="link_5"/>
    <child link="link_6"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-6.24828" upper="6.24828" velocity="11.5192" effort="100"/>
  </joint>
  <link name="link_6">
    <visual><origin xyz="-0.006 0 0" rpy="0 1.570796 0"/><geometry><cylinder radius="0.04" length="0.012"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="-0.006 0 0" rpy="0 1.570796 0"/><geometry><cylinder radius="0.04" length="0.012"/></geometry></collision>
    <inertial><origin xyz="-0.006 0 0" rpy="0 0 0"/><mass value="0.3"/><inertia ixx="0.003" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.003"/></inertial>
  </link>
  <joint name="gripper_mount" type="fixed">
    <origin xyz="0 0 0" rpy="0 1.570796 0"/>
    <parent link="link_6"/>
    <child link="gripper_base"/>
  </joint>
  <link name="gripper_base">
    <visual><origin xyz="0 0 0.025" rpy="0 0 0"/><geometry><box size="0.06 0.13 0.05"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 0.025" rpy="0 0 0"/><geometry><box size="0.06 0.13 0.05"/></geometry></collision>
    <inertial><origin xyz="0 0 0.025" rpy="0 0 0"/><mass value="0.6"/><inertia ixx="0.006" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.006"/></inertial>
  </link>
  <joint name="finger_left" type="prismatic">
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <parent link="gripper_base"/>
    <child link="finger_left_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.045" velocity="0.1" effort="40"/>
  </joint>
  <link name="finger_left_link">
    <visual><origin xyz="0 0.006 0.04" rpy="0 0 0"/><geometry><box size="0.03 0.012 0.08"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0.006 0.04" rpy="0 0 0"/><geometry><box size="0.03 0.012 0.08"/></geometry></collision>
    <inertial><origin xyz="0 0.006 0.04" rpy="0 0 0"/><mass value="0.05"/><inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/></inertial>
  </link>
  <joint name="finger_right" type="prismatic">
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <parent link="gripper_base"/>
    <child link="finger_right_link"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.045" velocity="0.1" effort="40"/>
  </joint>
  <link name="finger_right_link">
    <visual><origin xyz="0 -0.006 0.04" rpy="0 0 0"/><geometry><box size="0.03 0.012 0.08"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 -0.006 0.04" rpy="0 0 0"/><geometry><box size="0.03 0.012 0.08"/></geometry></collision>
    <inertial><origin xyz="0 -0.006 0.04" rpy="0 0 0"/><mass value="0.05"/><inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/></inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <origin xyz="0 0 0.11" rpy="0 0 0"/>
    <parent link="gripper_base"/>
    <child link="tool"/>
  </joint>
  <link name="tool"/>
</robot>
