# Skip the simulation stage.
name: none
params: {}
