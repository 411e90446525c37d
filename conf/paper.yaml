# The primary config of `tampkit-paper`, which reproduces the paper's learned-mapping results:
#   tampkit-paper report=crossval hydra.run.dir=DIR   (also table1, heatmap, table2)
defaults:
  - predicates: kde
  - optimiser: bfgs
  - report: crossval
  - _self_

seed: 0

hydra:
  job:
    chdir: false
  run:
    dir: outputs/paper/${report.name}/${now:%Y-%m-%d_%H-%M-%S}
