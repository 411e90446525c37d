"""tampkit: task and motion planning for robot manipulation.

An implementation of Dearden and Burbridge, "An Approach for Efficient
Planning of Robotic Manipulation Tasks" (ICAPS 2013), as a plugin framework.
``hookimpl`` marks a plugin's hook implementations (see
:mod:`tampkit.hookspecs`); the data model is in :mod:`tampkit.model` and the
component contracts in :mod:`tampkit.components`.
"""

from tampkit.hookspecs import hookimpl

__version__ = "0.1.0"

__all__ = ["__version__", "hookimpl"]
