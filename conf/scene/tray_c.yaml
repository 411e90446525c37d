# Tray C of the paper's Figure 7 (in our layout):
# a low wall along the back of the tray.
# The cups, tray, table and goal are tray_a's; the obstacles are fixed.
defaults:
  - tray_a
  - _self_

name: tray_c
description: "a low wall along the back of the tray"
objects:
  wall:
    type: obstacle
    size: [0.400, 0.100, 0.040]
    pose: {position: [0.050, -0.100, 0.74]}
