# The four states of the paper's Figure 4 on tray_a (tray top at z = 0.74, centre (0.05, 0)):
# positions of the two cups (bottom centre, metres); every other object stays where tray_a puts it.
name: table1
scene: tray_a
atoms:
  - (above cup tray)
  - (touching cup tray)
  - (above cup2 tray)
  - (touching cup2 tray)
  - (touching cup cup2)
  - (above cup cup2)
descriptions:
  a: two cups apart on the tray
  b: cup held above the tray, cup2 on the table
  c: cup held above cup2, which stands on the tray
  d: cup nested in cup2, which stands on the tray
states:
  a: {cup: [-0.04, 0.03, 0.74], cup2: [0.14, -0.04, 0.74]}
  b: {cup: [0.02, 0.0, 0.86], cup2: [0.08, 0.25, 0.72]}
  c: {cup: [0.08, 0.0, 0.90], cup2: [0.08, 0.0, 0.74]}
  d: {cup: [0.08, 0.0, 0.77], cup2: [0.08, 0.0, 0.74]}
