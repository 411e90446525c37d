"""Symbolic planning with SymK top-k search through unified-planning.

Registers the ``symk`` planner: one SymK run enumerates the cheapest plans
with distinct action multisets, and each call returns the next one that asks
something new of the geometry. Importing this module is cheap, and so is
building the planner: like ``fast_downward`` it is a client of the planner
worker process (:mod:`tampkit_plugins.fast_downward.client`).
"""

from __future__ import annotations

from typing import Any

from tampkit_plugins.fast_downward.params import SymkParams

from tampkit import hookimpl
from tampkit.components import ComponentContext, ComponentKind

PLANNER = "tampkit_plugins.symk.planner:SymkPlanner"
"""The planner the worker runs for ``symk``."""


def build(context: ComponentContext) -> Any:
    """The ``symk`` planner for one run."""
    from tampkit_plugins.fast_downward.client import PlannerClient

    return PlannerClient.from_context("symk", PLANNER, SymkParams, context)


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
