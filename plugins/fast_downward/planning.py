"""What both planners share: the problem of a request, learning from earlier
plans and failures, checking plans and reading their states, typed failures.

These planners run in the planner worker process
(:mod:`tampkit_plugins.fast_downward.worker`); they can also be used in any
process directly, as the tests and the benchmark do.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Generic, TypeVar

from tampkit_plugins.fast_downward.compile import PREFIX, check_phase
from tampkit_plugins.fast_downward.domain import DomainText, domains
from tampkit_plugins.fast_downward.downward import FAST_DOWNWARD, Outcome, SearchResult, Toolchain, server
from tampkit_plugins.fast_downward.evaluate import Fact, Step, run
from tampkit_plugins.fast_downward.knowledge import MOVABLE, Knowledge, Pattern, Placements, learn
from tampkit_plugins.fast_downward.params import PlannerParams
from tampkit_plugins.fast_downward.pddl import fact_text, problem_text
from tampkit_plugins.fast_downward.problem import Frame, frame
from tampkit_plugins.fast_downward.results import planner_failure

from tampkit.components import StageStatus, SymbolicPlanRequest, SymbolicPlanResult, SymbolicProblem
from tampkit.errors import InputError
from tampkit.model import Atom, SymbolicAction, SymbolicPlan, SymbolicState

ParamsT = TypeVar("ParamsT", bound=PlannerParams)


@dataclass(frozen=True)
class Task:
    """One request made concrete: the frame (objects and goal), the initial
    facts with the learned knowledge, and the patterns the next plan must
    end outside of."""

    frame: Frame
    initial: frozenset[Fact]
    patterns: tuple[Pattern, ...]
    plans_so_far: int


class UnifiedPlanner(ABC, Generic[ParamsT]):
    """A :class:`tampkit.components.SymbolicPlanner` on a domain read by unified-planning,
    with the parameters of its kind."""

    name = "?"
    toolchain: Toolchain = FAST_DOWNWARD

    def __init__(self, params: ParamsT, movable: frozenset[str] = frozenset()) -> None:
        self.params = params
        self.movable = movable
        self.placements = Placements.from_primitives(params.primitives)
        server(self.toolchain)  # started now, so that its start overlaps with what comes before the first plan

    def check(self, problem: SymbolicProblem) -> None:
        """Raise :class:`InputError` if the domain, the action costs, an
        object, an atom, the goal or the primitives map (an action the domain
        lacks, an argument it does not have) is unusable."""
        found = self.frame(problem)
        found.facts(problem.initial.atoms, "initial state")
        found.domain.text(self.params.action_costs)
        actions = found.domain.actions
        for name, spec in self.params.primitives.items():
            action = actions.get(name.lower())
            if action is None:
                raise InputError(
                    f"domain.primitives.{name}: {found.domain.path} has no action {name!r}"
                    f" (its actions: {', '.join(sorted(actions))})"
                )
            index = spec.get("object_arg", 0)
            if not 0 <= index < len(action.parameters):
                raise InputError(
                    f"domain.primitives.{name}.object_arg={index}: {name} has {len(action.parameters)} parameters"
                )

    def frame(self, problem: SymbolicProblem) -> Frame:
        """The objects and goal of ``problem`` in the terms of its domain."""
        domain = domains().domain(Path(problem.domain))
        return frame(domain, tuple(sorted(problem.objects.items())), problem.goal)

    def plan(self, request: SymbolicPlanRequest) -> SymbolicPlanResult:
        """A checked plan that ends outside what every earlier plan asked of the
        geometry and respects what the failures taught, or why there is none."""
        seconds = request.deadline.bounded(self.params.time_limit)
        if seconds <= 0:
            return self.failure(StageStatus.TIMEOUT, "timeout", "no time left for symbolic planning", request)
        task = self.task(request)
        if task.frame.contradictory:
            return self.failure(StageStatus.FAILED, "unsolvable", "the goal contradicts itself", request)
        return self.search(task, request, seconds)

    def task(self, request: SymbolicPlanRequest) -> Task:
        """The problem to solve for ``request``."""
        found = self.frame(request.problem)
        movable = {a for a in (Atom(MOVABLE, (m,)) for m in sorted(self.movable)) if found.admits(a)}
        initial = SymbolicState(request.problem.initial.atoms | movable)
        knowledge: Knowledge = learn(
            request.previous,
            request.feedback,
            initial,
            self.placements,
            self.params.learned_predicates,
            found.admits,
        )
        facts = found.facts(initial.atoms | knowledge.initial, "initial state")
        patterns = (_admitted(found, p) for p in knowledge.patterns)
        return Task(found, facts, tuple(p for p in patterns if p is not None), len(request.previous))

    def problem_text(self, task: Task, domain: DomainText) -> str:
        """``task`` in PDDL for ``domain`` (with the check phase if ``task`` has patterns)."""
        objects, facts, goal = dict(task.frame.world.objects), list(task.initial), [task.frame.goal_text(domain)]
        if task.patterns:
            phase = check_phase(task.patterns, self._placeable(task.frame))
            objects |= phase.objects
            facts += phase.facts
            goal += [fact_text(domain, f) for f in phase.goal]
        return problem_text(domain, objects, facts, goal)

    def domain_text(self, task: Task) -> DomainText:
        """The domain in PDDL for ``task``: with the check phase if it has patterns."""
        placements = self.placements if task.patterns else None
        return task.frame.domain.text(self.params.action_costs, placements)

    def _placeable(self, found: Frame) -> dict[str, str]:
        """The objects a placing action can move, with their root types."""
        domain = found.domain
        types = {
            domain.actions[name].parameters[index][1]
            for name, index in self.placements.object_arg.items()
            if name in domain.actions
        }
        return {
            obj: domain.root(type_name)
            for obj, type_name in found.world.objects.items()
            if any(found.world.is_a(obj, t) for t in types)
        }

    @abstractmethod
    def search(self, task: Task, request: SymbolicPlanRequest, seconds: float) -> SymbolicPlanResult:
        """Plan for ``task`` within ``seconds``."""

    def outcome(self, task: Task, result: SearchResult, request: SymbolicPlanRequest) -> SymbolicPlanResult:
        """The typed result of a search's first plan for ``task``."""
        if result.outcome is Outcome.SOLVED and result.plans:
            plan, reason = self.checked(task, result.plans[0])
            if plan is None:
                return self.failure(StageStatus.FAILED, "invalid_plan", f"the plan does not hold: {reason}", request)
            return SymbolicPlanResult(StageStatus.OK, plan)
        return self.engine_failure(task, result.outcome, request, result.log)

    def checked(self, task: Task, steps: Sequence[Step]) -> tuple[SymbolicPlan | None, str]:
        """The plan of ``steps`` (without the check phase) with the states it
        visits, if each step applies and it reaches the goal; otherwise
        ``None`` and why not."""
        actions = [s for s in steps if not s[0].startswith(PREFIX)]
        found = task.frame
        states, reason = run(found.domain.actions, task.initial, actions, found.reaches_goal, found.world)
        if states is None:
            return None, reason
        atoms: dict[Fact, Atom] = {}

        def state(facts: frozenset[Fact]) -> SymbolicState:
            return SymbolicState(frozenset(atoms.get(f) or atoms.setdefault(f, Atom(f[0], f[1:])) for f in facts))

        plan = SymbolicPlan(tuple(SymbolicAction(n, a) for n, a in actions), tuple(state(s) for s in states))
        return plan, ""

    def engine_failure(
        self, task: Task, outcome: Outcome, request: SymbolicPlanRequest, log: str = ""
    ) -> SymbolicPlanResult:
        """The failure for a search that found no (new) plan."""
        if outcome is Outcome.UNSOLVABLE:
            if task.plans_so_far or task.patterns:
                message = f"no plan is left that differs from the {task.plans_so_far} already returned"
                return self.failure(StageStatus.FAILED, "exhausted", message, request)
            return self.failure(StageStatus.FAILED, "unsolvable", "the goal cannot be reached", request)
        if outcome is Outcome.TIMEOUT:
            return self.failure(StageStatus.TIMEOUT, "timeout", "the planner ran out of time", request, log)
        if outcome is Outcome.MEMOUT:
            limit = self.params.memory_limit_mb
            return self.failure(StageStatus.FAILED, "memory_limit", f"the planner needed over {limit} MB", request, log)
        return self.failure(StageStatus.FAILED, "planner_error", f"the planner ended with {outcome}", request, log)

    def failure(
        self, status: StageStatus, reason: str, message: str, request: SymbolicPlanRequest, log: str = ""
    ) -> SymbolicPlanResult:
        """A failed or timed-out result."""
        return planner_failure(self.name, status, reason, message, len(request.previous), log)

    def differs(self, plan: SymbolicPlan, patterns: Sequence[Pattern]) -> bool:
        """Whether ``plan`` ends outside every pattern."""
        moved = self.placements.moved(plan)
        return not any(p.matches(plan.states[-1], moved) for p in patterns)


def _admitted(found: Frame, pattern: Pattern) -> Pattern | None:
    """``pattern`` without atoms the domain lacks; ``None`` if nothing is left to witness."""
    positive = frozenset(a for a in pattern.positive if found.admits(a))
    if not positive and pattern.moved is None:
        return None
    return Pattern(positive, pattern.moved)
