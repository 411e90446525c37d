name: ompl
params: {}
