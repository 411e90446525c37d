# Figure 3 style maps: Pr of a conjunction for `cup` placed over an x-y grid `height` metres above
# the top of `over`, with the other cups at `poses` (bottom centres, metres).
name: heatmap
scene: tray_a
cups: 3
cup: cup
over: tray
height: 0.03
margin: 0.1
resolution: 120
poses:
  cup2: [-0.05, 0.04, 0.74]
  cup3: [0.12, -0.05, 0.74]
maps:
  b: (above cup tray)
  c: (and (above cup tray) (not (touching cup cup2)) (not (touching cup cup3)))
  d: (and (above cup cup3) (touching cup cup3))
