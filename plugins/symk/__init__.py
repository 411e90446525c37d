"""Symbolic planning with SymK top-k search through unified-planning.

Registers the ``symk`` planner: one SymK run enumerates the cheapest plans
with distinct action multisets, and each call returns the next one that asks
something new of the geometry. Importing this module is cheap.
"""

from __future__ import annotations

from typing import Any

from tampkit_plugins.fast_downward.params import SymkParams

from tampkit import hookimpl
from tampkit.components import ComponentContext, ComponentKind


def build(context: ComponentContext) -> Any:
    """The ``symk`` planner for one run."""
    from tampkit_plugins.symk.planner import SymkPlanner

    return SymkPlanner.from_context(context)


@hookimpl
def tampkit_register_components(registry: Any) -> None:
    """Register the ``symk`` symbolic planner."""
    registry.add(
        ComponentKind.SYMBOLIC_PLANNER,
        "symk",
        build,
        params=SymkParams,
        description="unified-planning + SymK, top-k plans with distinct action multisets, cheapest first",
    )
