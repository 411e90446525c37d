"""The ``symk`` symbolic planner: SymK's top-k search with the unordered plan
selector (plans with distinct action multisets, cheapest first).

One SymK run enumerates up to ``number_of_plans`` plans; later calls for the
same problem return the next enumerated plan that ends outside every earlier
plan's pattern, and only when the enumeration is used up does SymK run again,
for four times as many plans. SymK runs through a fork server, as Fast
Downward does (:mod:`tampkit_plugins.fast_downward.downward`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from tampkit_plugins.fast_downward.downward import Outcome, Toolchain, solve
from tampkit_plugins.fast_downward.evaluate import Fact, Step
from tampkit_plugins.fast_downward.params import SymkParams
from tampkit_plugins.fast_downward.planning import Task, UnifiedPlanner

from tampkit.components import StageStatus, SymbolicPlanRequest, SymbolicPlanResult
from tampkit.model import SymbolicPlan
from tampkit.timing import Deadline

SYMK = Toolchain("SymK", "up_symk", ("symk", "builds", "release", "bin"), "translate")


@dataclass
class Enumeration:
    """What one SymK run for up to ``wanted`` plans of a problem gave: how it
    ended, how many plans it ``found``, and the plans to use (``raw``, checked
    as they are needed)."""

    wanted: int
    outcome: Outcome
    log: str
    found: int
    raw: tuple[tuple[Step, ...], ...]
    plans: dict[int, SymbolicPlan | None] = field(default_factory=dict)

    @property
    def complete(self) -> bool:
        """Whether SymK found fewer plans than asked for: then there are no more."""
        return self.found < self.wanted


class SymkPlanner(UnifiedPlanner[SymkParams]):
    """Plans with SymK, top-k."""

    name = "symk"
    toolchain = SYMK

    def __init__(self, params: SymkParams, movable: frozenset[str] = frozenset()) -> None:
        super().__init__(params, movable)
        self._enumerations: dict[tuple[object, ...], Enumeration] = {}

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
                solved = enumeration.outcome is Outcome.SOLVED
                if not solved or enumeration.complete or enumeration.wanted >= self.params.max_plans:
                    outcome = Outcome.UNSOLVABLE if solved else enumeration.outcome
                    return self.engine_failure(task, outcome, request, enumeration.log)
            if limit.expired:
                return self.engine_failure(task, Outcome.TIMEOUT, request)
            wanted = self.params.number_of_plans if enumeration is None else 4 * enumeration.wanted
            enumeration = self._enumerate(task, min(wanted, self.params.max_plans), limit.remaining())
            if enumeration.outcome is Outcome.SOLVED:  # a run cut short is run again by a later call
                self._enumerations[key] = enumeration

    def _enumerate(self, task: Task, wanted: int, seconds: float) -> Enumeration:
        """One SymK run for up to ``wanted`` plans (on the problem without its
        patterns). SymK's order among plans of equal cost varies from run to
        run, and so, when it stops at ``wanted``, does which of the dearest
        plans it found: the plans are sorted by cost and action multiset, and
        the dearest cost is left to a larger run unless this one found every
        plan or is the largest allowed."""
        plain = Task(task.frame, task.initial, (), task.plans_so_far)
        domain = self.domain_text(plain)
        result = solve(
            self.toolchain,
            domain,
            self.problem_text(plain, domain),
            search=self.params.search.format(number_of_plans=wanted),
            translate_options=self.params.translate_options,
            memory_limit_mb=self.params.memory_limit_mb,
            seconds=seconds,
        )
        plans = sorted(result.plans, key=lambda steps: (self._cost(steps), sorted(steps), steps))
        usable = plans
        if len(plans) >= wanted and wanted < self.params.max_plans:
            dearest = self._cost(plans[-1])
            usable = [p for p in plans if self._cost(p) < dearest]
        return Enumeration(wanted, result.outcome, result.log, len(plans), tuple(usable))

    def _cost(self, steps: tuple[Step, ...]) -> int:
        """What ``steps`` cost (the action costs SymK minimises)."""
        return sum(self.params.action_costs.get(name, 1) for name, _ in steps)

    def _next(self, task: Task, enumeration: Enumeration) -> SymbolicPlan | None:
        """The first enumerated plan that ends outside every pattern."""
        for index, raw in enumerate(enumeration.raw):
            if index not in enumeration.plans:
                enumeration.plans[index] = self.checked(task, raw)[0]
            plan = enumeration.plans[index]
            if plan is not None and self.differs(plan, task.patterns):
                return plan
        return None


def _key(task: Task) -> tuple[object, ...]:
    """Identifies a problem (objects, initial state and goal) across calls."""
    initial: frozenset[Fact] = task.initial
    return (task.frame.domain.path, tuple(sorted(task.frame.objects.items())), str(task.frame.goal), initial)
