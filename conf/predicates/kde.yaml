# Learned predicates (Section 3 of the paper): a KDE classifier per predicate.
# `bandwidth: null` chooses h by leave-one-out cross-validation among `bandwidth_candidates`.
# `feature_weights` scales feature columns (a diagonal bandwidth): `touching` needs millimetres
# in height but only centimetres across. Datasets: python -m tampkit_plugins.kde.generate --seed 0
name: kde
params:
  threshold: 0.8
  predicates:
    above:
      data: above.csv
      arg_types: [[cup], [cup, tray, saucer]]
      bandwidth: 0.03
    touching:
      data: touching.csv
      arg_types: [[cup], [cup, tray, saucer, table]]
      bandwidth: 0.01
      feature_weights: {t_z: 8.0}
