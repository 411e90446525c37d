"""The ``ompl`` motion planner plugin: the robots' kinematics, python-fcl collision
checking and OMPL path planning for every step of a geometric plan.

Importing this package only registers the component; OMPL, FCL and yourdfpy
are imported when a planner is built.
"""

from __future__ import annotations

from tampkit_plugins.ompl.params import OmplParams

from tampkit import hookimpl
from tampkit.components import ComponentContext, ComponentKind
from tampkit.registry import ComponentRegistry


def build(context: ComponentContext) -> object:
    """The factory: an :class:`~tampkit_plugins.ompl.planner.OmplMotionPlanner` for the run."""
    from tampkit_plugins.ompl.planner import OmplMotionPlanner

    return OmplMotionPlanner(context)


@hookimpl
def tampkit_register_components(registry: ComponentRegistry) -> None:
    """Register the ``ompl`` motion planner."""
    registry.add(
        ComponentKind.MOTION_PLANNER,
        "ompl",
        build,
        params=OmplParams,
        description="OMPL geometric planners (RRTConnect by default) with python-fcl collision checking",
    )
