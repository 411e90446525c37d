<?xml version="1.0"?>
<!-- A small cylindrical (yaw, lift, reach) arm with a parallel two-finger gripper, for the
     simulator's tests. The tool frame lies between the fingertips, x pointing away from the
     column (the approach direction), fingers closing along y. Finger joint values are each
     finger's distance from the tool's x axis: 0.045 open, 0 closed. -->
<robot name="cylinder_arm">
  <link name="base">
    <inertial><mass value="5"/><inertia ixx="0.05" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.025"/><geometry><box size="0.12 0.12 0.05"/></geometry></collision>
  </link>
  <link name="column">
    <inertial><origin xyz="0 0 0.3"/><mass value="2"/><inertia ixx="0.06" iyy="0.06" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 0.3"/><geometry><box size="0.06 0.06 0.6"/></geometry></collision>
  </link>
  <link name="carriage">
    <inertial><mass value="1"/><inertia ixx="0.002" iyy="0.002" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="0.08 0.08 0.06"/></geometry></collision>
  </link>
  <link name="forearm">
    <inertial><origin xyz="0.175 0 0"/><mass value="1"/><inertia ixx="0.001" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.2 0 0"/><geometry><box size="0.3 0.04 0.04"/></geometry></collision>
  </link>
  <link name="hand">
    <inertial><origin xyz="0 0 -0.1"/><mass value="0.5"/><inertia ixx="0.002" iyy="0.002" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0 -0.085"/><geometry><box size="0.02 0.04 0.17"/></geometry></collision>
    <collision><origin xyz="0.015 0 -0.16"/><geometry><box size="0.01 0.13 0.03"/></geometry></collision>
  </link>
  <link name="tool">
    <inertial><mass value="0.01"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="left_finger">
    <inertial><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="-0.005 0.005 0"/><geometry><box size="0.08 0.01 0.02"/></geometry></collision>
  </link>
  <link name="right_finger">
    <inertial><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="-0.005 -0.005 0"/><geometry><box size="0.08 0.01 0.02"/></geometry></collision>
  </link>

  <joint name="yaw" type="revolute">
    <parent link="base"/><child link="column"/><origin xyz="0 0 0.05"/><axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="500" velocity="2"/>
  </joint>
  <joint name="lift" type="prismatic">
    <parent link="column"/><child link="carriage"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0.45" effort="500" velocity="0.5"/>
  </joint>
  <joint name="reach" type="prismatic">
    <parent link="carriage"/><child link="forearm"/><origin xyz="0.04 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.6" effort="500" velocity="0.5"/>
  </joint>
  <joint name="wrist" type="fixed">
    <parent link="forearm"/><child link="hand"/><origin xyz="0.35 0 0"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="hand"/><child link="tool"/><origin xyz="0.065 0 -0.16"/>
  </joint>
  <joint name="left_finger_joint" type="prismatic">
    <parent link="hand"/><child link="left_finger"/><origin xyz="0.065 0 -0.16"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.05" effort="100" velocity="0.2"/>
  </joint>
  <joint name="right_finger_joint" type="prismatic">
    <parent link="hand"/><child link="right_finger"/><origin xyz="0.065 0 -0.16"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.05" effort="100" velocity="0.2"/>
  </joint>
</robot>
