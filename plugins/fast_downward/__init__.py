"""Symbolic planning with unified-planning and Fast Downward (FF heuristic).

Registers the ``fast_downward`` planner. Importing this module is cheap: the
planner libraries are imported when a run builds the planner.
"""

from __future__ import annotations

from typing import Any

from tampkit_plugins.fast_downward.params import FastDownwardParams

from tampkit import hookimpl
from tampkit.components import ComponentContext, ComponentKind


def build(context: ComponentContext) -> Any:
    """The ``fast_downward`` planner for one run."""
    from tampkit_plugins.fast_downward.planner import FastDownwardPlanner

    return FastDownwardPlanner.from_context(context)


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
