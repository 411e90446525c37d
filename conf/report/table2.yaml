# The compound goals of the paper's Table 2, solved on tray_a (cups renamed cup, cup2, cup3).
name: table2
scene: tray_a
goals:
  a: (and (above cup tray) (touching cup tray))
  b: (and (above cup tray) (touching cup tray) (above cup2 tray) (touching cup2 tray) (not (touching cup cup2)))
  c: (and (above cup tray) (touching cup tray) (above cup2 tray) (touching cup2 tray) (above cup3 tray) (touching cup3 tray) (not (touching cup cup2)) (not (touching cup cup3)) (not (touching cup2 cup3)))
  d: (and (above cup tray) (touching cup tray) (above cup2 tray) (touching cup2 tray) (above cup3 cup2) (touching cup3 cup2) (not (touching cup cup2)))
