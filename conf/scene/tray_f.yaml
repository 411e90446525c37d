# Tray F of the paper's Figure 7 (in our layout):
# a deep wall and a post leave two bays that hold two cups each only when packed tightly.
# The cups, tray, table and goal are tray_a's; the obstacles are fixed.
defaults:
  - tray_a
  - _self_

name: tray_f
description: "a deep wall and a post leave two bays that hold two cups each only when packed tightly"
objects:
  wall:
    type: obstacle
    size: [0.400, 0.160, 0.040]
    pose: {position: [0.050, -0.070, 0.74]}
  post:
    type: obstacle
    size: [0.060, 0.100, 0.040]
    pose: {position: [0.050, 0.100, 0.74]}
