"""Symbolic planning with unified-planning and Fast Downward (FF heuristic).

Registers the ``fast_downward`` planner. Importing this module is cheap, and
so is building the planner: a run's planner is a client
(:mod:`tampkit_plugins.fast_downward.client`) of a planner worker process,
where unified-planning and Fast Downward run.
"""

from __future__ import annotations

from typing import Any

from tampkit_plugins.fast_downward.params import FastDownwardParams

from tampkit import hookimpl
from tampkit.components import ComponentContext, ComponentKind

PLANNER = "tampkit_plugins.fast_downward.planner:FastDownwardPlanner"
"""The planner the worker runs for ``fast_downward``."""


def build(context: ComponentContext) -> Any:
    """The ``fast_downward`` planner for one run."""
    from tampkit_plugins.fast_downward.client import PlannerClient

    return PlannerClient.from_context("fast_downward", PLANNER, FastDownwardParams, context)


@hookimpl
def tampkit_register_components(registry: Any) -> None:
    """Register the ``fast_downward`` symbolic planner."""
    registry.add(
        ComponentKind.SYMBOLIC_PLANNER,
        "fast_downward",
        build,
        params=FastDownwardParams,
        description="unified-planning + Fast Downward, greedy search with the FF heuristic",
    )
