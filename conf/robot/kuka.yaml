# KUKA KR5 sixx R850 with a two-finger parallel gripper, mounted beside the table
# (the paper's real robot). See robots/README.md for how to add a robot.
name: kuka
urdf: kuka_kr5/kr5_sixx_r850.urdf
base: {position: [-0.55, 0.0, 0.72]}
arm: arm
arms:
  arm:
    joints: [a1, a2, a3, a4, a5, a6]
    tool_link: tool
    home: [0.0, -1.5708, 1.5708, 0.0, 1.5708, 0.0]
    gripper_joints: [finger_left, finger_right]
    gripper_open: 0.045
    gripper_closed: 0.0
