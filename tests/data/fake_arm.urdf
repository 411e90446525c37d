<?xml version="1.0"?>
<!-- A two-joint arm used only by the control-flow tests with fake components. -->
<robot name="fake_arm">
  <link name="base"/>
  <link name="upper"/>
  <link name="tool"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="upper"/><child link="tool"/><origin xyz="0 0 0.4"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/>
  </joint>
</robot>
