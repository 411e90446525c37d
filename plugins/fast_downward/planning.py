"""What both unified-planning planners share: building the problem, learning
from earlier plans and failures, validating plans, typed failures."""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Self

from tampkit_plugins.fast_downward.compile import domain_actions
from tampkit_plugins.fast_downward.knowledge import MOVABLE, Knowledge, Pattern, Placements, learn
from tampkit_plugins.fast_downward.params import PlannerParams
from tampkit_plugins.fast_downward.problem import DomainCache, build_problem, ground_atom
from tampkit_plugins.fast_downward.trace import validated
from unified_planning.engines import PlanGenerationResult
from unified_planning.engines import PlanGenerationResultStatus as Status
from unified_planning.model import Problem

from tampkit import resources
from tampkit.components import ComponentContext, StageStatus, SymbolicPlanRequest, SymbolicPlanResult, SymbolicProblem
from tampkit.errors import InputError
from tampkit.model import Atom, Failure, Stage, SymbolicPlan, SymbolicState

SOLVED = (Status.SOLVED_SATISFICING, Status.SOLVED_OPTIMALLY)
UNSOLVABLE = (Status.UNSOLVABLE_PROVEN, Status.UNSOLVABLE_INCOMPLETELY)


@dataclass(frozen=True)
class Task:
    """One request made concrete: the problem with the learned knowledge in its
    initial state, and the patterns the next plan must end outside of."""

    problem: Problem
    patterns: tuple[Pattern, ...]
    plans_so_far: int


class UnifiedPlanner(ABC):
    """A :class:`tampkit.components.SymbolicPlanner` on a unified-planning engine."""

    name = "?"
    params_type: type[PlannerParams] = PlannerParams

    def __init__(self, params: PlannerParams, movable: frozenset[str] = frozenset()) -> None:
        self.params = params
        self.movable = movable
        self.placements = Placements.from_primitives(params.primitives)
        self._domains = DomainCache()

    @classmethod
    def from_context(cls, context: ComponentContext) -> Self:
        """The planner for one run: the scene's movable objects may be marked
        ``(movable x)``, and the configured domain is checked against the scene."""
        params = cls.params_type(**context.params)
        planner = cls(params, frozenset(o.name for o in context.scene.objects if o.movable))
        if params.domain:
            try:
                path = resources.resolve(params.domain, resources.config_dir())
            except FileNotFoundError as error:
                raise InputError(f"planner.params.domain: {error}") from None
            objects = {o.name: o.type for o in context.scene.objects}
            planner.check(SymbolicProblem(path, objects, SymbolicState(), context.scene.goal))
        return planner

    def check(self, problem: SymbolicProblem) -> None:
        """Raise :class:`InputError` if the domain, an object, an atom or the goal is unusable."""
        build_problem(self._domains.domain(Path(problem.domain)), problem, self.params.action_costs)

    def plan(self, request: SymbolicPlanRequest) -> SymbolicPlanResult:
        """A validated plan that ends outside what every earlier plan asked of the
        geometry and respects what the failures taught, or why there is none."""
        seconds = request.deadline.bounded(self.params.time_limit)
        if seconds <= 0:
            return self.failure(StageStatus.TIMEOUT, "time_limit", "no time left for symbolic planning", request)
        task = self.task(request)
        if _contradictory(task.problem):
            return self.failure(StageStatus.FAILED, "unsolvable", "the goal contradicts itself", request)
        return self.search(task, request, seconds)

    def task(self, request: SymbolicPlanRequest) -> Task:
        """The problem to solve for ``request``."""
        domain = self._domains.domain(Path(request.problem.domain))
        base = build_problem(domain, request.problem, self.params.action_costs)
        movable = {a for a in (Atom(MOVABLE, (m,)) for m in sorted(self.movable)) if _admits(base, a)}
        initial = SymbolicState(request.problem.initial.atoms | movable)
        knowledge: Knowledge = learn(
            request.previous,
            request.feedback,
            initial,
            self.placements,
            self.params.learned_predicates,
            lambda atom: _admits(base, atom),
        )
        problem = replace(request.problem, initial=SymbolicState(initial.atoms | knowledge.initial))
        patterns = tuple(_admitted(base, p) for p in knowledge.patterns)
        return Task(
            build_problem(domain, problem, self.params.action_costs),
            tuple(p for p in patterns if p is not None),
            len(request.previous),
        )

    @abstractmethod
    def search(self, task: Task, request: SymbolicPlanRequest, seconds: float) -> SymbolicPlanResult:
        """Plan for ``task`` within ``seconds``."""

    def outcome(self, task: Task, result: PlanGenerationResult, request: SymbolicPlanRequest) -> SymbolicPlanResult:
        """The typed result of an engine's answer for ``task``."""
        if result.status in SOLVED and result.plan is not None:
            plan, reason = validated(task.problem, domain_actions(task.problem, result.plan.actions))
            if plan is None:
                return self.failure(
                    StageStatus.FAILED, "invalid_plan", f"the validator rejects the plan: {reason}", request
                )
            return SymbolicPlanResult(StageStatus.OK, plan)
        return self.engine_failure(task, result.status, request, _log_tail(result))

    def engine_failure(
        self, task: Task, status: Status, request: SymbolicPlanRequest, log: str = ""
    ) -> SymbolicPlanResult:
        """The failure for an engine status other than solved."""
        if status in UNSOLVABLE:
            if task.plans_so_far or task.patterns:
                message = f"no plan is left that differs from the {task.plans_so_far} already returned"
                return self.failure(StageStatus.FAILED, "exhausted", message, request)
            return self.failure(StageStatus.FAILED, "unsolvable", "the goal cannot be reached", request)
        if status is Status.TIMEOUT:
            return self.failure(StageStatus.TIMEOUT, "time_limit", "the planner ran out of time", request, log)
        if status is Status.MEMOUT:
            limit = self.params.memory_limit_mb
            return self.failure(StageStatus.FAILED, "memory_limit", f"the planner needed over {limit} MB", request, log)
        return self.failure(StageStatus.FAILED, "planner_error", f"the planner ended with {status.name}", request, log)

    def failure(
        self, status: StageStatus, reason: str, message: str, request: SymbolicPlanRequest, log: str = ""
    ) -> SymbolicPlanResult:
        """A failed or timed-out result."""
        details: dict[str, Any] = {"planner": self.name, "plans_so_far": len(request.previous)}
        if log:
            details["log"] = log
        return SymbolicPlanResult(status, failure=Failure(Stage.SYMBOLIC, reason, f"{self.name}: {message}", details))

    def differs(self, plan: SymbolicPlan, patterns: Sequence[Pattern]) -> bool:
        """Whether ``plan`` ends outside every pattern."""
        moved = self.placements.moved(plan)
        return not any(p.matches(plan.states[-1], moved) for p in patterns)


def _contradictory(problem: Problem) -> bool:
    """Whether the goal simplifies to false, such as ``(and (p) (not (p)))``."""
    manager = problem.environment.expression_manager
    goal = problem.environment.simplifier.simplify(manager.And(problem.goals))
    return bool(goal.is_false())


def _admits(problem: Problem, atom: Atom) -> bool:
    try:
        ground_atom(problem, atom, "knowledge")
    except InputError:
        return False
    return True


def _admitted(problem: Problem, pattern: Pattern) -> Pattern | None:
    """``pattern`` without atoms the domain lacks; ``None`` if nothing is left to witness."""
    positive = frozenset(a for a in pattern.positive if _admits(problem, a))
    negative = frozenset(a for a in pattern.negative if _admits(problem, a))
    if not positive and not negative and pattern.moved is None:
        return None
    return Pattern(positive, negative, pattern.moved)


def _log_tail(result: PlanGenerationResult, characters: int = 2000) -> str:
    text = "\n".join(m.message for m in result.log_messages or () if m.message.strip())
    return text[-characters:]
