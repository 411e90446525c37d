# The cups domain of the paper (Section 2). `pddl` is a path, or relative to the bundled conf/.
# `primitives` says what each action schema asks of the robot: `move`, `stack`,
# `putdown` and `clear` carry the held object (argument 0) to a new placement.
pddl: domain/cups.pddl
facts:
  - (handempty)
primitives:
  grasp: {kind: grasp, object_arg: 0}
  move: {kind: move, object_arg: 0}
  stack: {kind: move, object_arg: 0}
  putdown: {kind: move, object_arg: 0}
  release: {kind: release, object_arg: 0}
  pick: {kind: grasp, object_arg: 0}
  clear: {kind: move, object_arg: 0}
  drop: {kind: release, object_arg: 0}
