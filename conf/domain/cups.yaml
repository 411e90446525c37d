# The cups domain of the paper (Section 2). `pddl` is a path, or relative to the bundled conf/.
pddl: domain/cups.pddl
facts:
  - (handempty)
primitives:
  grasp: {kind: grasp, object_arg: 0}
  move: {kind: move, object_arg: 0}
  stack: {kind: move, object_arg: 0}
  release: {kind: release, object_arg: 0}
