name: bfgs
params: {}
