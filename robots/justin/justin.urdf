<?xml version="1.0"?>
<!-- DLR Justin (simplified): a mobile base, a 4-joint torso (torso4 coupled to torso3), a fixed
     head and two 7-DOF LWR-style arms (upper arm 0.40 m, forearm 0.39 m, flange 0.10 m past
     joint 7) with parallel two-finger hands; written by hand from the public figures.
     Collision geometry: primitives.
     Working posture: the planner and the simulator keep the torso at rest (0 clipped to each
     joint's limits). The joint origins are set so that rest is the posture for table work: the
     lower torso leans 0.45 rad towards the table, the middle link 0.22 rad back from vertical, the
     chest 0.3 rad forward (as torso3 = 0.7 rad would give with zero offsets; the torso3 and torso4
     limits are kept as published, measured from this rest). -->
<robot name="justin">
  <material name="grey"><color rgba="0.6 0.6 0.62 1"/></material>
  <material name="orange"><color rgba="1.0 0.45 0.0 1"/></material>
  <material name="dark"><color rgba="0.15 0.15 0.15 1"/></material>
  <material name="white"><color rgba="0.92 0.92 0.92 1"/></material>
  <link name="base_link">
    <visual><origin xyz="0 0 0.3" rpy="0 0 0"/><geometry><box size="0.4 0.56 0.6"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0 0.3" rpy="0 0 0"/><geometry><box size="0.4 0.56 0.6"/></geometry></collision>
    <inertial><origin xyz="0 0 0.3" rpy="0 0 0"/><mass value="60"/><inertia ixx="0.6" ixy="0" ixz="0" iyy="0.6" iyz="0" izz="0.6"/></inertial>
  </link>
  <joint name="torso1" type="revolute">
    <origin xyz="0 0 0.6" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="torso_link1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.745" upper="3.316" velocity="0.85" effort="100"/>
  </joint>
  <link name="torso_link1">
    <visual><origin xyz="0 0 0.05" rpy="0 0 0"/><geometry><cylinder radius="0.1" length="0.1"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.05" rpy="0 0 0"/><geometry><cylinder radius="0.1" length="0.1"/></geometry></collision>
    <inertial><origin xyz="0 0 0.05" rpy="0 0 0"/><mass value="5"/><inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/></inertial>
  </link>
  <joint name="torso2" type="revolute">
    <origin xyz="0 0 0.1" rpy="0 0.45 0"/>
    <parent link="torso_link1"/>
    <child link="torso_link2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.222" upper="0.524" velocity="0.85" effort="100"/>
  </joint>
  <link name="torso_link2">
    <visual><origin xyz="0 0 0.15" rpy="0 0 0"/><geometry><cylinder radius="0.09" length="0.3"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.15" rpy="0 0 0"/><geometry><cylinder radius="0.09" length="0.3"/></geometry></collision>
    <inertial><origin xyz="0 0 0.15" rpy="0 0 0"/><mass value="5"/><inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/></inertial>
  </link>
  <joint name="torso3" type="revolute">
    <origin xyz="0 0 0.3" rpy="0 -0.525 0"/>
    <parent link="torso_link2"/>
    <child link="torso_link3"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.175" upper="2.339" velocity="0.85" effort="100"/>
  </joint>
  <link name="torso_link3">
    <visual><origin xyz="0 0 0.15" rpy="0 0 0"/><geometry><cylinder radius="0.09" length="0.3"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.15" rpy="0 0 0"/><geometry><cylinder radius="0.09" length="0.3"/></geometry></collision>
    <inertial><origin xyz="0 0 0.15" rpy="0 0 0"/><mass value="5"/><inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/></inertial>
  </link>
  <joint name="torso4" type="revolute">
    <origin xyz="0 0 0.3" rpy="0 0.375 0"/>
    <parent link="torso_link3"/>
    <child link="torso_link4"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.57" upper="0" velocity="0.85" effort="100"/>
    <mimic joint="torso3" multiplier="-1" offset="0"/>
  </joint>
  <link name="torso_link4">
    <visual><origin xyz="0.04 0 0.07" rpy="0 0 0"/><geometry><box size="0.22 0.36 0.22"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0.04 0 0.07" rpy="0 0 0"/><geometry><box size="0.22 0.36 0.22"/></geometry></collision>
    <inertial><origin xyz="0.04 0 0.07" rpy="0 0 0"/><mass value="10"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <joint name="head_mount" type="fixed">
    <origin xyz="0.05 0 0.26" rpy="0 0 0"/>
    <parent link="torso_link4"/>
    <child link="head"/>
  </joint>
  <link name="head">
    <visual><origin xyz="0 0 0.08" rpy="0 0 0"/><geometry><box size="0.14 0.18 0.16"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.08" rpy="0 0 0"/><geometry><box size="0.14 0.18 0.16"/></geometry></collision>
    <inertial><origin xyz="0 0 0.08" rpy="0 0 0"/><mass value="2"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
  </link>
  <joint name="left_shoulder_mount" type="fixed">
    <origin xyz="0.088 0.256 0.19" rpy="-2.090796 0 0"/>
    <parent link="torso_link4"/>
    <child link="left_shoulder"/>
  </joint>
  <link name="left_shoulder">
    <visual><origin xyz="0 0 -0.03" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.06"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 -0.03" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.06"/></geometry></collision>
    <inertial><origin xyz="0 0 -0.03" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="left_arm1" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="left_shoulder"/>
    <child link="left_arm_link1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967" upper="2.967" velocity="0.85" effort="100"/>
  </joint>
  <link name="left_arm_link1">
    <visual><origin xyz="0 0 0.04" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.1"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.04" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.1"/></geometry></collision>
    <inertial><origin xyz="0 0 0.04" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="left_arm2" type="revolute">
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <parent link="left_arm_link1"/>
    <child link="left_arm_link2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094" upper="2.094" velocity="0.85" effort="100"/>
  </joint>
  <link name="left_arm_link2">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.07"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.07"/></geometry></collision>
    <visual><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.16"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.16"/></geometry></collision>
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="left_arm3" type="revolute">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="left_arm_link2"/>
    <child link="left_arm_link3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967" upper="2.967" velocity="0.85" effort="100"/>
  </joint>
  <link name="left_arm_link3">
    <visual><origin xyz="0 0 0.04" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.04" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry></collision>
    <inertial><origin xyz="0 0 0.04" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="left_arm4" type="revolute">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="left_arm_link3"/>
    <child link="left_arm_link4"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094" upper="2.094" velocity="0.85" effort="100"/>
  </joint>
  <link name="left_arm_link4">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.065"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.065"/></geometry></collision>
    <visual><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.16"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.16"/></geometry></collision>
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="left_arm5" type="revolute">
    <origin xyz="0 0 0.195" rpy="0 0 0"/>
    <parent link="left_arm_link4"/>
    <child link="left_arm_link5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967" upper="2.967" velocity="0.85" effort="100"/>
  </joint>
  <link name="left_arm_link5">
    <visual><origin xyz="0 0 0.05" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.12"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.05" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.12"/></geometry></collision>
    <inertial><origin xyz="0 0 0.05" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="left_arm6" type="revolute">
    <origin xyz="0 0 0.195" rpy="0 0 0"/>
    <parent link="left_arm_link5"/>
    <child link="left_arm_link6"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.785" upper="1.396" velocity="0.85" effort="100"/>
  </joint>
  <link name="left_arm_link6">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.05"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="left_arm7" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="left_arm_link6"/>
    <child link="left_arm_link7"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785" upper="2.356" velocity="0.85" effort="100"/>
  </joint>
  <link name="left_arm_link7">
    <visual><origin xyz="0 0 0.06" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.06"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.06" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.06"/></geometry></collision>
    <inertial><origin xyz="0 0 0.06" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="left_gripper_mount" type="fixed">
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <parent link="left_arm_link7"/>
    <child link="left_gripper_base"/>
  </joint>
  <link name="left_gripper_base">
    <visual><origin xyz="0 0 0.025" rpy="0 0 0"/><geometry><box size="0.06 0.13 0.05"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 0.025" rpy="0 0 0"/><geometry><box size="0.06 0.13 0.05"/></geometry></collision>
    <inertial><origin xyz="0 0 0.025" rpy="0 0 0"/><mass value="0.6"/><inertia ixx="0.006" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.006"/></inertial>
  </link>
  <joint name="left_finger_a" type="prismatic">
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <parent link="left_gripper_base"/>
    <child link="left_finger_a_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.045" velocity="0.1" effort="40"/>
  </joint>
  <link name="left_finger_a_link">
    <visual><origin xyz="0 0.006 0.04" rpy="0 0 0"/><geometry><box size="0.03 0.012 0.08"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0.006 0.04" rpy="0 0 0"/><geometry><box size="0.03 0.012 0.08"/></geometry></collision>
    <inertial><origin xyz="0 0.006 0.04" rpy="0 0 0"/><mass value="0.05"/><inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/></inertial>
  </link>
  <joint name="left_finger_b" type="prismatic">
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <parent link="left_gripper_base"/>
    <child link="left_finger_b_link"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.045" velocity="0.1" effort="40"/>
  </joint>
  <link name="left_finger_b_link">
    <visual><origin xyz="0 -0.006 0.04" rpy="0 0 0"/><geometry><box size="0.03 0.012 0.08"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 -0.006 0.04" rpy="0 0 0"/><geometry><box size="0.03 0.012 0.08"/></geometry></collision>
    <inertial><origin xyz="0 -0.006 0.04" rpy="0 0 0"/><mass value="0.05"/><inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/></inertial>
  </link>
  <joint name="left_tool_joint" type="fixed">
    <origin xyz="0 0 0.11" rpy="0 0 0"/>
    <parent link="left_gripper_base"/>
    <child link="left_tool"/>
  </joint>
  <link name="left_tool"/>
  <joint name="right_shoulder_mount" type="fixed">
    <origin xyz="0.088 -0.256 0.19" rpy="2.090796 0 0"/>
    <parent link="torso_link4"/>
    <child link="right_shoulder"/>
  </joint>
  <link name="right_shoulder">
    <visual><origin xyz="0 0 -0.03" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.06"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 -0.03" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.06"/></geometry></collision>
    <inertial><origin xyz="0 0 -0.03" rpy="0 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="right_arm1" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="right_shoulder"/>
    <child link="right_arm_link1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967" upper="2.967" velocity="0.85" effort="100"/>
  </joint>
  <link name="right_arm_link1">
    <visual><origin xyz="0 0 0.04" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.1"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.04" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.1"/></geometry></collision>
    <inertial><origin xyz="0 0 0.04" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="right_arm2" type="revolute">
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <parent link="right_arm_link1"/>
    <child link="right_arm_link2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094" upper="2.094" velocity="0.85" effort="100"/>
  </joint>
  <link name="right_arm_link2">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.07"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.07"/></geometry></collision>
    <visual><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.16"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.16"/></geometry></collision>
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="right_arm3" type="revolute">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="right_arm_link2"/>
    <child link="right_arm_link3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967" upper="2.967" velocity="0.85" effort="100"/>
  </joint>
  <link name="right_arm_link3">
    <visual><origin xyz="0 0 0.04" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.04" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry></collision>
    <inertial><origin xyz="0 0 0.04" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="right_arm4" type="revolute">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="right_arm_link3"/>
    <child link="right_arm_link4"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094" upper="2.094" velocity="0.85" effort="100"/>
  </joint>
  <link name="right_arm_link4">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.065"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.065"/></geometry></collision>
    <visual><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.16"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.16"/></geometry></collision>
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="right_arm5" type="revolute">
    <origin xyz="0 0 0.195" rpy="0 0 0"/>
    <parent link="right_arm_link4"/>
    <child link="right_arm_link5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967" upper="2.967" velocity="0.85" effort="100"/>
  </joint>
  <link name="right_arm_link5">
    <visual><origin xyz="0 0 0.05" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.12"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.05" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.12"/></geometry></collision>
    <inertial><origin xyz="0 0 0.05" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="right_arm6" type="revolute">
    <origin xyz="0 0 0.195" rpy="0 0 0"/>
    <parent link="right_arm_link5"/>
    <child link="right_arm_link6"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.785" upper="1.396" velocity="0.85" effort="100"/>
  </joint>
  <link name="right_arm_link6">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.05"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="right_arm7" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="right_arm_link6"/>
    <child link="right_arm_link7"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785" upper="2.356" velocity="0.85" effort="100"/>
  </joint>
  <link name="right_arm_link7">
    <visual><origin xyz="0 0 0.06" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.06"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.06" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.06"/></geometry></collision>
    <inertial><origin xyz="0 0 0.06" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="right_gripper_mount" type="fixed">
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <parent link="right_arm_link7"/>
    <child link="right_gripper_base"/>
  </joint>
  <link name="right_gripper_base">
    <visual><origin xyz="0 0 0.025" rpy="0 0 0"/><geometry><box size="0.06 0.13 0.05"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 0.025" rpy="0 0 0"/><geometry><box size="0.06 0.13 0.05"/></geometry></collision>
    <inertial><origin xyz="0 0 0.025" rpy="0 0 0"/><mass value="0.6"/><inertia ixx="0.006" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.006"/></inertial>
  </link>
  <joint name="right_finger_a" type="prismatic">
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <parent link="right_gripper_base"/>
    <child link="right_finger_a_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.045" velocity="0.1" effort="40"/>
  </joint>
  <link name="right_finger_a_link">
    <visual><origin xyz="0 0.006 0.04" rpy="0 0 0"/><geometry><box size="0.03 0.012 0.08"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0.006 0.04" rpy="0 0 0"/><geometry><box size="0.03 0.012 0.08"/></geometry></collision>
    <inertial><origin xyz="0 0.006 0.04" rpy="0 0 0"/><mass value="0.05"/><inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/></inertial>
  </link>
  <joint name="right_finger_b" type="prismatic">
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <parent link="right_gripper_base"/>
    <child link="right_finger_b_link"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.045" velocity="0.1" effort="40"/>
  </joint>
  <link name="right_finger_b_link">
    <visual><origin xyz="0 -0.006 0.04" rpy="0 0 0"/><geometry><box size="0.03 0.012 0.08"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 -0.006 0.04" rpy="0 0 0"/><geometry><box size="0.03 0.012 0.08"/></geometry></collision>
    <inertial><origin xyz="0 -0.006 0.04" rpy="0 0 0"/><mass value="0.05"/><inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/></inertial>
  </link>
  <joint name="right_tool_joint" type="fixed">
    <origin xyz="0 0 0.11" rpy="0 0 0"/>
    <parent link="right_gripper_base"/>
    <child link="right_tool"/>
  </joint>
  <link name="right_tool"/>
</robot>
