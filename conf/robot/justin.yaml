# DLR Justin: torso and two 7-DOF arms, standing at the table (the paper's simulated robot).
# `arm: auto` lets the motion planner choose the arm per object (nearest shoulder first, the other
# arm when the nearer one cannot grasp and place it).
#
# Posture: the torso stays at its URDF rest (`posture: {torso1: 0.3}` holds a joint elsewhere, for the
# motion planner and the simulator alike), the working posture of robots/justin/justin.urdf
# (torso2 = 0.15, torso3 = 0.25, torso4 = -0.40 rad: lower torso leaning 0.15 rad towards the
# table, upper torso 0.40 rad, chest upright; shoulders 1.46 m above the floor). The base stands
# square to the table, centred on the tray, its front 1 cm from the table's edge (x = -0.35); the
# shoulders are then 4 cm in over the edge (x = -0.31). From above (top grasp) with a straight
# approach and lift, and 3 cm to spare in x and y, the left arm reaches every cup start of the tray
# scenes (y = 0.25, x = -0.20 .. 0.19) and the tray but its far right corner, the right arm the
# tray but its far left corner (tests/test_justin_model.py prints the map).
# Homes: each hand waits beside the body, turned back towards it, clear of the tray, the cups and
# the other arm's reach: the left one out past the table's left edge (0.57 m left of the centre
# line, 1.0 m high), the right one over the table's near edge right of the tray.
name: justin
urdf: justin/justin.urdf
base: {position: [-0.56, 0.0, 0.0], orientation: [1.0, 0.0, 0.0, 0.0]}
arm: auto
arms:
  left:
    joints: [left_arm1, left_arm2, left_arm3, left_arm4, left_arm5, left_arm6, left_arm7]
    tool_link: left_tool
    home: [0.35, -0.88, -1.83, 1.79, -0.44, 0.15, 1.81]
    gripper_joints: [left_finger_a, left_finger_b]
    gripper_open: 0.045
    gripper_closed: 0.0
  right:
    joints: [right_arm1, right_arm2, right_arm3, right_arm4, right_arm5, right_arm6, right_arm7]
    tool_link: right_tool
    home: [1.27, -1.41, 0.74, -1.77, -1.07, 1.24, 0.51]
    gripper_joints: [right_finger_a, right_finger_b]
    gripper_open: 0.045
    gripper_closed: 0.0
