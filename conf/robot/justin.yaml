# DLR Justin: torso and two 7-DOF arms, standing at the table (the paper's simulated robot).
# `arm: auto` lets the motion planner choose the arm per object (nearest shoulder first, the other
# arm when the nearer one cannot grasp and place it).
#
# Posture: the torso stays at its URDF rest, the working posture of robots/justin/justin.urdf
# (lower torso leaning towards the table, chest 0.3 rad forward). The base stands 0.80 m behind
# the tray's centre line, turned 0.5 rad towards the tray (quaternion w, x, y, z), so that the left
# arm reaches from above, with a straight approach, every cup start of the tray scenes (y = 0.25,
# x = -0.20 .. 0.19) and the tray; the right arm reaches the tray's near half and is the fallback.
# Each home keeps its hand above the table's edge, clear of the tray and of the row of cups.
name: justin
urdf: justin/justin.urdf
base: {position: [-0.80, 0.0, 0.0], orientation: [0.9689124217, 0.0, 0.0, -0.2474039593]}
arm: auto
arms:
  left:
    joints: [left_arm1, left_arm2, left_arm3, left_arm4, left_arm5, left_arm6, left_arm7]
    tool_link: left_tool
    home: [-1.73, 0.72, -1.03, -1.92, -1.89, 1.17, -0.06]
    gripper_joints: [left_finger_a, left_finger_b]
    gripper_open: 0.045
    gripper_closed: 0.0
  right:
    joints: [right_arm1, right_arm2, right_arm3, right_arm4, right_arm5, right_arm6, right_arm7]
    tool_link: right_tool
    home: [0.52, 0.72, -0.76, 1.94, -1.58, 1.28, 0.88]
    gripper_joints: [right_finger_a, right_finger_b]
    gripper_open: 0.045
    gripper_closed: 0.0
