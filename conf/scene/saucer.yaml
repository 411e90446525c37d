# The running example of the paper's Section 2: two stackable cups onto a saucer.
name: saucer
description: two stackable cups and a saucer on the table
goal: (and (above cup1 saucer) (above cup2 saucer) (forall (?x - cup) (not (holds ?x))))
objects:
  table:
    type: table
    size: [1.0, 0.8, 0.72]
    pose: {position: [0.15, 0.0, 0.0]}
  saucer:
    type: saucer
    size: [0.16, 0.16, 0.015]
    pose: {position: [0.05, 0.0, 0.72]}
  cup1:
    type: cup
    shape: cup
    size: [0.08, 0.08, 0.10]
    movable: true
    properties: [stackable]
    pose: {position: [-0.12, 0.25, 0.72]}
  cup2:
    type: cup
    shape: cup
    size: [0.08, 0.08, 0.10]
    movable: true
    properties: [stackable]
    pose: {position: [0.10, 0.25, 0.72]}
