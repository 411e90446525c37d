name: sapien
params: {}
