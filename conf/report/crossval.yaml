# Leave-one-out cross-validation of each learned predicate (Section 5 of the paper).
name: crossval
threshold: 0.8
sweep: [0.5, 0.6, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95]
