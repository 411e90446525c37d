name: none
params: {}
