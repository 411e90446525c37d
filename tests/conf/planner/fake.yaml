# The scripted fake of tests/fake_plugin.py.
name: fake
params: {}
