"""The ``fast_downward`` symbolic planner: Fast Downward's greedy search with
the FF heuristic, one fork server per run, the plans already returned compiled
into the problem so that each call gives a geometrically different plan."""

from __future__ import annotations

from tampkit_plugins.fast_downward.compile import constrain
from tampkit_plugins.fast_downward.downward import DirectFastDownward
from tampkit_plugins.fast_downward.params import FastDownwardParams
from tampkit_plugins.fast_downward.planning import Task, UnifiedPlanner

from tampkit.components import SymbolicPlanRequest, SymbolicPlanResult


class FastDownwardPlanner(UnifiedPlanner):
    """Plans with Fast Downward's translator and search binary, run directly."""

    name = "fast_downward"
    params_type = FastDownwardParams

    def __init__(self, params: FastDownwardParams, movable: frozenset[str] = frozenset()) -> None:
        super().__init__(params, movable)
        self.fd_params = params
        self.engine = DirectFastDownward(
            translate_options=list(params.translate_options), memory_limit_mb=params.memory_limit_mb
        )

    def search(self, task: Task, request: SymbolicPlanRequest, seconds: float) -> SymbolicPlanResult:
        """One Fast Downward run on ``task``, its earlier plans and failures compiled in."""
        problem = constrain(task.problem, task.patterns, self.placements) if task.patterns else task.problem
        result = self.engine.solve(problem, self.fd_params.search, seconds)
        return self.outcome(task, result, request)
