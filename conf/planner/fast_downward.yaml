name: fast_downward
params: {}
