<?xml version="1.0"?>
<!-- DLR Justin (simplified): a mobile base, a 4-joint torso, a fixed head and two 7-DOF
     LWR-III arms with parallel two-finger hands; written by hand from the public figures of
     /work/shared/reference/kinematics.md and cross-checked with the nominal kinematics of Agile
     Justin in DLR's rokin (Robots/Justin19/justin19_par.py: DH_TORSO, DH_LEFT, DH_RIGHT,
     F_LEFT_BASE, F_RIGHT_BASE, coupled_passive_joints). tests/test_justin_model.py checks the
     published numbers below. Heights, link shapes and the hand are ours (primitives).

     Axes: every link frame has x forward, y left, z up when the robot stands at zero (arm frames:
     z along the arm). Torso: torso1 turns about z at 0.6 m; torso2, torso3, torso4 are pitch
     joints (positive leans forward) 0.1, 0.4 and 0.7 m higher, joined by 0.3 m links; torso4 is
     passive, coupled as torso4 = -(torso2 + torso3), which keeps the chest upright. A URDF
     <mimic> follows one joint: torso4 follows torso3, exact while torso2 stays at rest (the
     planner and the simulator never move the torso).

     Working posture: the planner and the simulator keep unplanned joints at 0 clipped to their
     limits, so the torso's working posture is built into the joint origins: the published
     values at the URDF's zero are torso2 = 0.15, torso3 = 0.25, torso4 = -0.40 (the lower link
     leans 0.15 rad forward, the upper link 0.40 rad, the chest stays upright; the shoulders end
     0.16 m in front of and 0.03 m below where they are with the torso straight). Each origin
     turns by that value about the joint's axis and each limit is the published one minus it:
     published value = URDF value + origin angle (torso1 -1.745..3.316, torso2 -1.222..0.524,
     torso3 0.175..2.339, torso4 -1.57..0 rad).

     Arms: the shoulder (where joints 1, 2 and 3 meet) sits at (0.088, +-0.256, 0.19) m in the
     chest frame (torso_link4): 0.19 m up along the torso and 0.088 m forward, as rokin's
     F_LEFT_BASE / F_RIGHT_BASE place it (kinematics.md lists the same numbers as (0.19, +-0.256,
     0.088), x along the torso); joint 1's axis points outwards and 0.52 rad (30 deg) up. Upper
     arm 0.40 m (shoulder to elbow), forearm 0.39 m (elbow to wrist); joint 5 turns the forearm,
     joints 6 and 7 cross at the wrist (the LWR-III's two-axis wrist) and the hand points along
     the forearm at zero; the flange is 0.10 m past the wrist. Joint axes and signs follow
     rokin's DH (the zero pose is its "Vitruvian" pose, arms stretched out sideways and 30 deg
     up). Limits (rad): joints 1, 3, 5 +-2.967; joints 2, 4 +-2.094; joint 6 -0.785..1.396;
     joint 7 -0.785..2.356; 0.85 rad/s. The tool frame is 0.21 m past the wrist, between the
     fingers; the fingers close along joint 7's axis. -->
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
    <origin xyz="0 0 0.1" rpy="0 0.15 0"/>
    <parent link="torso_link1"/>
    <child link="torso_link2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.372" upper="0.374" velocity="0.85" effort="100"/>
  </joint>
  <link name="torso_link2">
    <visual><origin xyz="0 0 0.15" rpy="0 0 0"/><geometry><cylinder radius="0.09" length="0.3"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.15" rpy="0 0 0"/><geometry><cylinder radius="0.09" length="0.3"/></geometry></collision>
    <inertial><origin xyz="0 0 0.15" rpy="0 0 0"/><mass value="5"/><inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/></inertial>
  </link>
  <joint name="torso3" type="revolute">
    <origin xyz="0 0 0.3" rpy="0 0.25 0"/>
    <parent link="torso_link2"/>
    <child link="torso_link3"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.075" upper="2.089" velocity="0.85" effort="100"/>
  </joint>
  <link name="torso_link3">
    <visual><origin xyz="0 0 0.15" rpy="0 0 0"/><geometry><cylinder radius="0.09" length="0.3"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.15" rpy="0 0 0"/><geometry><cylinder radius="0.09" length="0.3"/></geometry></collision>
    <inertial><origin xyz="0 0 0.15" rpy="0 0 0"/><mass value="5"/><inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/></inertial>
  </link>
  <joint name="torso4" type="revolute">
    <origin xyz="0 0 0.3" rpy="0 -0.4 0"/>
    <parent link="torso_link3"/>
    <child link="torso_link4"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.17" upper="0.4" velocity="0.85" effort="100"/>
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
    <origin xyz="0.088 0.256 0.19" rpy="0 -1.0471976 -1.5707963"/>
    <parent link="torso_link4"/>
    <child link="left_shoulder"/>
  </joint>
  <link name="left_shoulder"/>
  <joint name="left_arm1" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="left_shoulder"/>
    <child link="left_arm_link1"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.967" upper="2.967" velocity="0.85" effort="100"/>
  </joint>
  <link name="left_arm_link1">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.07"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.07"/></geometry></collision>
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="left_arm2" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="left_arm_link1"/>
    <child link="left_arm_link2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094" upper="2.094" velocity="0.85" effort="100"/>
  </joint>
  <link name="left_arm_link2">
    <visual><origin xyz="0 0 0.11" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.14"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.11" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.14"/></geometry></collision>
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="left_arm3" type="revolute">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="left_arm_link2"/>
    <child link="left_arm_link3"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-2.967" upper="2.967" velocity="0.85" effort="100"/>
  </joint>
  <link name="left_arm_link3">
    <visual><origin xyz="0 0 0.04" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.04" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry></collision>
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="left_arm4" type="revolute">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="left_arm_link3"/>
    <child link="left_arm_link4"/>
    <axis xyz="-1 0 0"/>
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
    <axis xyz="0 0 -1"/>
    <limit lower="-2.967" upper="2.967" velocity="0.85" effort="100"/>
  </joint>
  <link name="left_arm_link5">
    <visual><origin xyz="0 0 0.05" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.12"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.05" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.12"/></geometry></collision>
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="left_arm6" type="revolute">
    <origin xyz="0 0 0.195" rpy="0 0 0"/>
    <parent link="left_arm_link5"/>
    <child link="left_arm_link6"/>
    <axis xyz="1 0 0"/>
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
    <axis xyz="0 -1 0"/>
    <limit lower="-0.785" upper="2.356" velocity="0.85" effort="100"/>
  </joint>
  <link name="left_arm_link7">
    <visual><origin xyz="0 0 0.06" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.06"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.06" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.06"/></geometry></collision>
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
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
    <origin xyz="0.088 -0.256 0.19" rpy="0 -1.0471976 1.5707963"/>
    <parent link="torso_link4"/>
    <child link="right_shoulder"/>
  </joint>
  <link name="right_shoulder"/>
  <joint name="right_arm1" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="right_shoulder"/>
    <child link="right_arm_link1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967" upper="2.967" velocity="0.85" effort="100"/>
  </joint>
  <link name="right_arm_link1">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.07"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.07"/></geometry></collision>
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="right_arm2" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="right_arm_link1"/>
    <child link="right_arm_link2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094" upper="2.094" velocity="0.85" effort="100"/>
  </joint>
  <link name="right_arm_link2">
    <visual><origin xyz="0 0 0.11" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.14"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.11" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.14"/></geometry></collision>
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
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="right_arm4" type="revolute">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="right_arm_link3"/>
    <child link="right_arm_link4"/>
    <axis xyz="1 0 0"/>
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
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
  </link>
  <joint name="right_arm6" type="revolute">
    <origin xyz="0 0 0.195" rpy="0 0 0"/>
    <parent link="right_arm_link5"/>
    <child link="right_arm_link6"/>
    <axis xyz="-1 0 0"/>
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
    <axis xyz="0 -1 0"/>
    <limit lower="-0.785" upper="2.356" velocity="0.85" effort="100"/>
  </joint>
  <link name="right_arm_link7">
    <visual><origin xyz="0 0 0.06" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.06"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.06" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.06"/></geometry></collision>
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.5"/><inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/></inertial>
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
