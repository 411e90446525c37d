# The primary config of `tampkit`. Choose a robot and a scene on the command line:
#   tampkit +robot=kuka +scene=tray_d
# (they are deliberately not in the defaults list, so that the `+` form works).
defaults:
  - tampkit_schema
  - domain: cups
  - planner: fast_downward
  - predicates: kde
  - optimiser: bfgs
  - motion: ompl
  - simulator: sapien
  - _self_

seed: 0
backtrack:
  geometric: 3
  symbolic: 4
budget:
  seconds: 600

hydra:
  job:
    name: tampkit  # the log file (tampkit.log) and --help say tampkit, not the module's name
    chdir: false
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}
  sweep:
    dir: multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}
  callbacks:
    sweep_summary:
      _target_: tampkit.sweep.SweepSummary
