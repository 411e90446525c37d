# Tray A of the paper's Figure 7: an empty tray, cups beside it on the table.
# `cups` keeps the first N cups (1 to 4). Positions are metres; z = 0 is the floor.
name: tray_a
description: empty tray, up to four cups beside it
cups: 4
goal: (and (forall (?c - cup) (not (touching ?c table))) (forall (?c - cup) (not (holds ?c))))
objects:
  table:
    type: table
    size: [1.0, 0.8, 0.72]
    pose: {position: [0.15, 0.0, 0.0]}
  tray:
    type: tray
    size: [0.40, 0.30, 0.02]
    pose: {position: [0.05, 0.0, 0.72]}
  cup1:
    type: cup
    shape: cup
    size: [0.08, 0.08, 0.10]
    movable: true
    properties: [stackable]
    pose: {position: [-0.20, 0.25, 0.72]}
  cup2:
    type: cup
    shape: cup
    size: [0.08, 0.08, 0.10]
    movable: true
    properties: [stackable]
    pose: {position: [-0.07, 0.25, 0.72]}
  cup3:
    type: cup
    shape: cup
    size: [0.08, 0.08, 0.10]
    movable: true
    properties: [stackable]
    pose: {position: [0.06, 0.25, 0.72]}
  cup4:
    type: cup
    shape: cup
    size: [0.08, 0.08, 0.10]
    movable: true
    properties: [stackable]
    pose: {position: [0.19, 0.25, 0.72]}
