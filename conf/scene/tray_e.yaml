# Tray E of the paper's Figure 7 (in our layout):
# a wall and a post leave two bays that each hold two cups with room to spare.
# The cups, tray, table and goal are tray_a's; the obstacles are fixed.
defaults:
  - tray_a
  - _self_

name: tray_e
description: "a wall and a post leave two bays that each hold two cups with room to spare"
objects:
  wall:
    type: obstacle
    size: [0.400, 0.100, 0.040]
    pose: {position: [0.050, -0.100, 0.74]}
  post:
    type: obstacle
    size: [0.040, 0.100, 0.040]
    pose: {position: [0.050, 0.100, 0.74]}
