# Tray B of the paper's Figure 7 (in our layout):
# one block in a corner of the tray.
# The cups, tray, table and goal are tray_a's; the obstacles are fixed.
defaults:
  - tray_a
  - _self_

name: tray_b
description: "one block in a corner of the tray"
objects:
  block:
    type: obstacle
    size: [0.100, 0.100, 0.050]
    pose: {position: [0.150, 0.050, 0.74]}
