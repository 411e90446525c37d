# Tray D of the paper's Figure 7 (in our layout):
# a wall and two posts leave three cup-sized pockets: the fourth cup must be nested.
# The cups, tray, table and goal are tray_a's; the obstacles are fixed.
defaults:
  - tray_a
  - _self_

name: tray_d
description: "a wall and two posts leave three cup-sized pockets: the fourth cup must be nested"
objects:
  wall:
    type: obstacle
    size: [0.400, 0.180, 0.040]
    pose: {position: [0.050, -0.060, 0.74]}
  post1:
    type: obstacle
    size: [0.050, 0.120, 0.040]
    pose: {position: [-0.025, 0.090, 0.74]}
  post2:
    type: obstacle
    size: [0.050, 0.120, 0.040]
    pose: {position: [0.125, 0.090, 0.74]}
