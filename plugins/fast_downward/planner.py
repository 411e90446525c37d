"""The ``fast_downward`` symbolic planner: Fast Downward's greedy search with
the FF heuristic, the plans already returned compiled into the problem so
that each call gives a geometrically different plan."""

from __future__ import annotations

from tampkit_plugins.fast_downward.downward import solve
from tampkit_plugins.fast_downward.params import FastDownwardParams
from tampkit_plugins.fast_downward.planning import Task, UnifiedPlanner

from tampkit.components import SymbolicPlanRequest, SymbolicPlanResult


class FastDownwardPlanner(UnifiedPlanner[FastDownwardParams]):
    """Plans with Fast Downward's translator and search binary, run through a fork server."""

    name = "fast_downward"

    def search(self, task: Task, request: SymbolicPlanRequest, seconds: float) -> SymbolicPlanResult:
        """One Fast Downward run on ``task``, its earlier plans and failures compiled in."""
        domain = self.domain_text(task)
        result = solve(
            self.toolchain,
            domain,
            self.problem_text(task, domain),
            search=self.params.search,
            translate_options=self.params.translate_options,
            memory_limit_mb=self.params.memory_limit_mb,
            seconds=seconds,
        )
        return self.outcome(task, result, request)
