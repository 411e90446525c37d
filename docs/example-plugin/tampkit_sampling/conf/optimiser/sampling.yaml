# The sampling optimiser of the tampkit-sampling example plugin.
name: sampling
params:
  samples: 400
