"""The config parameters of the symbolic planners (cheap to import: no planner libraries)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

BINARY_FACTS = ["--invariant-generation-max-candidates", "0"]
"""Translator options that keep facts binary: without them a negated goal such as
"no cup touching the table" is multiplied out over mutex groups, which needs tens
of GB at 8 cups (see the api-notes)."""


def _cups_primitives() -> dict[str, Any]:
    return {name: {"kind": "move", "object_arg": 0} for name in ("move", "stack", "putdown", "clear")}


@dataclass
class PlannerParams:
    """What both planners share.

    ``time_limit`` (seconds) bounds every planner call and
    ``memory_limit_mb`` the translator and the search of each call;
    ``translate_options`` are passed to Fast Downward's translator (by
    default :data:`BINARY_FACTS`); ``action_costs`` gives actions a cost other
    than 1 (nesting a cup, ``stack``, costs 2, so that plans place cups
    individually where they can); ``learned_predicates`` are the predicates the geometry realises;
    ``primitives`` is the domain's primitives map (the config interpolates
    ``${domain.primitives}``): its ``move`` entries say which argument of an
    action schema is the object it places. ``domain`` (``${domain.pddl}``),
    when set, is checked against the scene's objects and goal as soon as the
    planner worker is up, and a bad domain or goal stops the run when it
    first asks for a plan.
    """

    domain: str = ""
    time_limit: float = 30.0
    memory_limit_mb: int = 4096
    translate_options: list[str] = field(default_factory=lambda: list(BINARY_FACTS))
    learned_predicates: list[str] = field(default_factory=lambda: ["above", "touching"])
    action_costs: dict[str, int] = field(default_factory=lambda: {"stack": 2})
    primitives: dict[str, Any] = field(default_factory=_cups_primitives)

    def problems(self) -> list[str]:
        """What is wrong with these values, a line each naming its key."""
        if self.time_limit > 0 and self.memory_limit_mb > 0:
            return []
        return [
            f"planner.params: time_limit={self.time_limit} and memory_limit_mb={self.memory_limit_mb} must be positive"
        ]


@dataclass
class FastDownwardParams(PlannerParams):
    """Fast Downward's search configuration: the paper's greedy search with the
    FF heuristic, ties broken by plan cost so that the cheaper placements come first."""

    search: str = "eager(tiebreaking([ff(),g()]))"


@dataclass
class SymkParams(PlannerParams):
    """SymK's top-k search: each SymK run enumerates up to
    ``number_of_plans`` plans with distinct action multisets, cheapest first;
    when none of them is new, four times as many, up to ``max_plans``. The
    search is forward (``symk_fw``): the bidirectional one picks each step's
    direction by how long the last ones took, so on a busy machine the same
    problem could give other plans."""

    number_of_plans: int = 16
    max_plans: int = 64
    search: str = "symk_fw(plan_selection=unordered(num_plans={number_of_plans},dump_plans=true))"

    def problems(self) -> list[str]:
        """What is wrong with these values, a line each naming its key."""
        found = super().problems()
        if not 1 <= self.number_of_plans <= self.max_plans:
            found.append(
                f"planner.params: number_of_plans={self.number_of_plans} must be at least 1"
                f" and at most max_plans={self.max_plans}"
            )
        try:
            self.search.format(number_of_plans=1)
        except (KeyError, IndexError, ValueError) as error:
            found.append(
                f"planner.params.search={self.search!r}: {error!r}; only {{number_of_plans}} may stand in braces"
            )
        return found
