"""The ``symk`` symbolic planner: SymK's top-k search with the unordered plan
selector (plans with distinct action multisets, cheapest first).

One SymK run enumerates up to ``number_of_plans`` plans; later calls for the
same problem return the next enumerated plan that ends outside every earlier
plan's pattern, and only when the enumeration is used up does SymK run again,
for four times as many plans.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from tampkit_plugins.fast_downward.compile import domain_actions
from tampkit_plugins.fast_downward.engine import BoundedSymk
from tampkit_plugins.fast_downward.params import SymkParams
from tampkit_plugins.fast_downward.planning import SOLVED, Task, UnifiedPlanner
from tampkit_plugins.fast_downward.trace import validated
from unified_planning.engines import PlanGenerationResultStatus as Status
from unified_planning.plans import SequentialPlan

from tampkit.components import StageStatus, SymbolicPlanRequest, SymbolicPlanResult
from tampkit.model import SymbolicPlan
from tampkit.timing import Deadline


@dataclass
class Enumeration:
    """The plans one SymK run found for a problem (validated as they are
    needed), and how the run ended."""

    wanted: int
    status: Status = Status.INTERNAL_ERROR
    log: str = ""
    raw: list[SequentialPlan] = field(default_factory=list)
    plans: dict[int, SymbolicPlan | None] = field(default_factory=dict)

    @property
    def complete(self) -> bool:
        """Whether SymK found fewer plans than asked for: then there are no more."""
        return len(self.raw) < self.wanted


class SymkPlanner(UnifiedPlanner):
    """Plans with unified-planning's SymK engine, top-k."""

    name = "symk"
    params_type = SymkParams

    def __init__(self, params: SymkParams, movable: frozenset[str] = frozenset()) -> None:
        super().__init__(params, movable)
        self.symk_params = params
        self._enumerations: dict[str, Enumeration] = {}

    def _engine(self, wanted: int, seconds: float) -> BoundedSymk:
        engine = BoundedSymk(
            search=self.symk_params.search.format(number_of_plans=wanted),
            translate_options=list(self.params.translate_options),
            memory_limit_mb=self.params.memory_limit_mb,
        )
        engine.time_limit = seconds
        return engine

    def search(self, task: Task, request: SymbolicPlanRequest, seconds: float) -> SymbolicPlanResult:
        """The next enumerated plan outside every pattern, enumerating more when needed."""
        limit = Deadline.after(seconds)
        key = _key(task)
        enumeration = self._enumerations.get(key)
        while True:
            if enumeration is not None:
                found = self._next(task, enumeration)
                if found is not None:
                    return SymbolicPlanResult(StageStatus.OK, found)
                if enumeration.status not in SOLVED or enumeration.complete or self._at_most(enumeration):
                    status = Status.UNSOLVABLE_PROVEN if enumeration.status in SOLVED else enumeration.status
                    return self.engine_failure(task, status, request, enumeration.log)
            if limit.expired:
                return self.engine_failure(task, Status.TIMEOUT, request)
            wanted = self.symk_params.number_of_plans if enumeration is None else 4 * enumeration.wanted
            wanted = min(wanted, self.symk_params.max_plans)
            enumeration = self._enumerate(task, wanted, limit.remaining())
            self._enumerations[key] = enumeration

    def _at_most(self, enumeration: Enumeration) -> bool:
        """Whether ``enumeration`` asked for the most plans allowed."""
        return enumeration.wanted >= self.symk_params.max_plans

    def _enumerate(self, task: Task, wanted: int, seconds: float) -> Enumeration:
        """One SymK run for up to ``wanted`` plans."""
        enumeration = Enumeration(wanted)
        for result in self._engine(wanted, seconds).get_solutions(task.problem, timeout=seconds + 1.0):
            if result.status is Status.INTERMEDIATE and result.plan is not None:
                enumeration.raw.append(result.plan)
            else:
                enumeration.status = result.status
                enumeration.log = "\n".join(m.message for m in result.log_messages or () if m.message.strip())[-2000:]
        return enumeration

    def _next(self, task: Task, enumeration: Enumeration) -> SymbolicPlan | None:
        """The first enumerated plan that ends outside every pattern."""
        for index, raw in enumerate(enumeration.raw):
            if index not in enumeration.plans:
                plan, _ = validated(task.problem, domain_actions(task.problem, raw.actions))
                enumeration.plans[index] = plan
            plan = enumeration.plans[index]
            if plan is not None and self.differs(plan, task.patterns):
                return plan
        return None


def _key(task: Task) -> str:
    """Identifies a problem (objects, initial state and goal) across calls."""
    problem = task.problem
    objects = sorted(f"{o.name}:{o.type}" for o in problem.all_objects)
    initial = sorted(str(k) for k, v in problem.explicit_initial_values.items() if v.bool_constant_value())
    return "|".join([*objects, *initial, *(str(g) for g in problem.goals)])
