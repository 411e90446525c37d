# DLR Justin: torso and two 7-DOF arms, standing at the table (the paper's simulated robot).
# `arm: auto` lets the motion planner choose the arm per object.
name: justin
urdf: justin/justin.urdf
base: {position: [-0.57, 0.0, 0.0]}
arm: auto
arms:
  left:
    joints: [left_arm1, left_arm2, left_arm3, left_arm4, left_arm5, left_arm6, left_arm7]
    tool_link: left_tool
    home: [0.0, -0.5, 0.0, -1.5, 0.0, 0.5, 0.0]
    gripper_joints: [left_finger_a, left_finger_b]
    gripper_open: 0.045
    gripper_closed: 0.0
  right:
    joints: [right_arm1, right_arm2, right_arm3, right_arm4, right_arm5, right_arm6, right_arm7]
    tool_link: right_tool
    home: [0.0, -0.5, 0.0, -1.5, 0.0, 0.5, 0.0]
    gripper_joints: [right_finger_a, right_finger_b]
    gripper_open: 0.045
    gripper_closed: 0.0
