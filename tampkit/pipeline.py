"""The Algorithm 1 driver: classify, plan, regress, move, simulate, backtrack.

The driver knows only the component protocols of :mod:`tampkit.components`.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from functools import partial
from pathlib import Path
from typing import Any, Protocol, TypeVar

from tampkit.components import (
    GeometryOptimiser,
    MotionPlanner,
    MotionRequest,
    PredicateModel,
    SimulationRequest,
    SimulationResult,
    Simulator,
    StageStatus,
    SymbolicPlanner,
    SymbolicPlanRequest,
    SymbolicProblem,
)
from tampkit.errors import InputError
from tampkit.loading import DomainSpec
from tampkit.mapping import classify
from tampkit.model import (
    BAD_INPUT,
    Atom,
    Failure,
    GeometricPlan,
    GeometricState,
    Scene,
    Stage,
    SymbolicPlan,
    SymbolicState,
)
from tampkit.regression import Batch, regress
from tampkit.results import BacktrackEvent, BacktrackKind, RunResult, RunStatus, StageReport, StageTimes
from tampkit.robot import RobotSpec
from tampkit.run_context import RunInfo
from tampkit.timing import Deadline, StageClock


class Observers(Protocol):
    """Who is told about the run as it goes (the plugin host, in practice)."""

    def on_run_start(self, run: RunInfo) -> None:
        """The run is about to start."""
        ...

    def on_stage_end(self, report: StageReport) -> None:
        """A stage has ended, well or not."""
        ...

    def on_backtrack(self, event: BacktrackEvent) -> None:
        """The driver backtracks."""
        ...

    def on_run_end(self, result: RunResult, output_dir: Path | None) -> None:
        """The run has ended with ``result``."""
        ...


@dataclass(frozen=True)
class Components:
    """The components of one run; ``motion`` and ``simulator`` may be ``None``
    to skip those stages."""

    planner: SymbolicPlanner
    predicates: PredicateModel
    optimiser: GeometryOptimiser
    motion: MotionPlanner | None = None
    simulator: Simulator | None = None
    names: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class Limits:
    """Backtracking limits and the run's time budget (the config's ``backtrack`` and ``budget``)."""

    geometric_backtracks: int
    symbolic_backtracks: int
    seconds: float


class _StageCrash(Exception):
    """A component call raised; ``failure`` is what that means for the run."""

    def __init__(self, failure: Failure) -> None:
        super().__init__(failure.message)
        self.failure = failure


_Result = TypeVar("_Result")


def _crash_failure(stage: Stage, error: Exception) -> Failure:
    """The failure for a component call that raised: bad input the component
    could only find out when called (a planner that checks its domain in a
    worker process) is a setup failure naming the culprit; anything else is a
    crash of the stage, with its traceback."""
    if isinstance(error, InputError):
        return Failure(Stage.SETUP, BAD_INPUT, str(error), {"stage": stage.value})
    return Failure.of_exception(stage, error)


def static_facts(scene: Scene, domain: DomainSpec) -> SymbolicState:
    """The atoms every initial state holds besides the learned ones: each
    object's properties as unary atoms, and the domain's own facts."""
    atoms = {Atom(prop, (obj.name,)) for obj in scene.objects for prop in obj.properties}
    return SymbolicState(frozenset(atoms) | domain.facts.atoms)


class Driver:
    """Runs Algorithm 1 for one scene with one set of components."""

    def __init__(
        self,
        *,
        scene: Scene,
        robot: RobotSpec | None,
        domain: DomainSpec,
        components: Components,
        observers: Observers,
        limits: Limits,
        seed: int,
        output_dir: Path | None = None,
        output: Mapping[str, Any] | None = None,
    ) -> None:
        self.scene = scene
        self.robot = robot
        self.domain = domain
        self.components = components
        self.observers = observers
        self.limits = limits
        self.seed = seed
        self.output_dir = output_dir
        self.output = dict(output or {})
        self._clock = StageClock()
        self._attempt = (0, 0)
        self._failures: list[Failure] = []
        self._backtracks = {BacktrackKind.GEOMETRIC: 0, BacktrackKind.SYMBOLIC: 0}
        self._symbolic_plan: SymbolicPlan | None = None
        self._geometric_plan: GeometricPlan | None = None
        self._checked: SimulationResult | None = None

    def run(self) -> RunResult:
        """Plan until solved, out of plans or backtracks, or out of time."""
        self.observers.on_run_start(
            RunInfo(
                self.scene,
                self.robot,
                self.components.names,
                self.limits.geometric_backtracks,
                self.limits.symbolic_backtracks,
                self.seed,
                self.output_dir,
                self.output,
                self.components.predicates,
            )
        )
        started = time.perf_counter()
        deadline = Deadline.after(self.limits.seconds)
        try:
            status = self._solve(deadline)
        except _StageCrash as crash:
            self._failures.append(crash.failure)
            status = RunStatus.ERROR
        times = StageTimes(
            classify=self._clock.seconds(Stage.CLASSIFY),
            symbolic=self._clock.seconds(Stage.SYMBOLIC),
            geometry=self._clock.seconds(Stage.GEOMETRY),
            motion=self._clock.seconds(Stage.MOTION),
            simulation=self._clock.seconds(Stage.SIMULATION),
            total=time.perf_counter() - started,
        )
        return RunResult(
            status=status,
            scene=self.scene.name,
            robot=self.robot.name if self.robot else None,
            seed=self.seed,
            symbolic_plan=self._symbolic_plan,
            geometric_plan=self._geometric_plan,
            geometric_backtracks=self._backtracks[BacktrackKind.GEOMETRIC],
            symbolic_backtracks=self._backtracks[BacktrackKind.SYMBOLIC],
            times=times,
            failures=tuple(self._failures),
            components=self.components.names,
            object_types={o.name: o.type for o in self.scene.objects},
            simulation=self._checked if status is RunStatus.SOLVED else None,
        )

    # --- the algorithm -------------------------------------------------------------

    def _solve(self, deadline: Deadline) -> RunStatus:
        problem = self._initial_problem()
        plans: list[SymbolicPlan] = []
        for symbolic_attempt in range(self.limits.symbolic_backtracks + 1):
            self._attempt = (symbolic_attempt, 0)
            if deadline.expired:
                return self._timed_out(Stage.SYMBOLIC)
            request = SymbolicPlanRequest(problem, tuple(plans), tuple(self._failures), deadline)
            planned = self._stage(Stage.SYMBOLIC, lambda: self.components.planner.plan(request))  # noqa: B023
            if planned.status is not StageStatus.OK or planned.plan is None:
                return self._failed(planned.status, planned.failure)
            if symbolic_attempt:
                self._backtrack(BacktrackKind.SYMBOLIC)
            plans.append(planned.plan)
            self._symbolic_plan, self._geometric_plan = planned.plan, None
            status = self._realise(planned.plan, deadline)
            if status is not None:
                return status
        return RunStatus.NO_PLAN

    def _realise(self, plan: SymbolicPlan, deadline: Deadline) -> RunStatus | None:
        """Geometry, motion and simulation for one symbolic plan, with geometric
        backtracking; ``None`` asks for a symbolic backtrack."""
        history: dict[Batch, tuple[GeometricState, ...]] = {}
        for geometric_attempt in range(self.limits.geometric_backtracks + 1):
            self._attempt = (self._attempt[0], geometric_attempt)
            steps: tuple[tuple[Stage, Callable[[], tuple[StageStatus, Failure | None]]], ...] = (
                (Stage.GEOMETRY, partial(self._geometry, plan, history, deadline, backtracking=geometric_attempt > 0)),
                (Stage.MOTION, partial(self._motion, deadline)),
                (Stage.SIMULATION, partial(self._simulation, plan, deadline)),
            )
            for stage, step in steps:
                if deadline.expired:
                    return self._timed_out(stage)
                status, failure = step()
                if status is StageStatus.TIMEOUT:
                    return self._failed(status, failure)
                if status is StageStatus.FAILED:
                    self._failures.append(failure)  # type: ignore[arg-type]
                    if stage is Stage.GEOMETRY:
                        return None
                    break
            else:
                return RunStatus.SOLVED
        return None

    def _initial_problem(self) -> SymbolicProblem:
        model = self.components.predicates
        learned = self._stage(Stage.CLASSIFY, lambda: classify(model, self.scene, self.scene.initial))
        return SymbolicProblem(
            domain=self.domain.pddl,
            objects={o.name: o.type for o in self.scene.objects},
            initial=SymbolicState(learned.atoms | static_facts(self.scene, self.domain).atoms),
            goal=self.scene.goal,
        )

    def _geometry(
        self,
        plan: SymbolicPlan,
        history: dict[Batch, tuple[GeometricState, ...]],
        deadline: Deadline,
        *,
        backtracking: bool,
    ) -> tuple[StageStatus, Failure | None]:
        if backtracking:
            self._backtrack(BacktrackKind.GEOMETRIC)
        result = self._stage(
            Stage.GEOMETRY,
            lambda: regress(
                plan,
                scene=self.scene,
                domain=self.domain,
                model=self.components.predicates,
                optimiser=self.components.optimiser,
                avoid=history,
                seed=(self.seed, *self._attempt),
                deadline=deadline,
            ),
        )
        for batch, solution in result.solutions.items():
            history[batch] = (*history.get(batch, ()), solution)
        if result.plan is not None:
            self._geometric_plan = result.plan
        return result.status, result.failure

    def _motion(self, deadline: Deadline) -> tuple[StageStatus, Failure | None]:
        motion = self.components.motion
        if motion is None:
            return StageStatus.OK, None
        assert self._geometric_plan is not None
        request = MotionRequest(self._geometric_plan, deadline)
        result = self._stage(Stage.MOTION, lambda: motion.plan(request))
        if result.plan is not None:
            self._geometric_plan = result.plan
        return result.status, result.failure

    def _simulation(self, plan: SymbolicPlan, deadline: Deadline) -> tuple[StageStatus, Failure | None]:
        simulator = self.components.simulator
        if simulator is None:
            return StageStatus.OK, None
        assert self._geometric_plan is not None
        request = SimulationRequest(self._geometric_plan, deadline)
        result = self._stage(Stage.SIMULATION, lambda: self._simulated(simulator, request, plan))
        self._checked = result if result.status is StageStatus.OK else None
        return result.status, result.failure

    def _simulated(self, simulator: Simulator, request: SimulationRequest, plan: SymbolicPlan) -> SimulationResult:
        """The simulator's result, failed where its states do not map forward to the plan's."""
        result = simulator.simulate(request)
        if result.status is not StageStatus.OK:
            return result
        assert result.states is not None
        failure = self._state_mismatch(plan, result.states)
        return result if failure is None else replace(result, status=StageStatus.FAILED, failure=failure)

    def _state_mismatch(self, plan: SymbolicPlan, states: tuple[GeometricState, ...]) -> Failure | None:
        """Why the simulated states do not match the plan's: the forward mapping of
        each must equal the plan's state after the same step."""
        model = self.components.predicates
        if len(states) != len(plan.actions):
            return Failure(
                Stage.SIMULATION,
                "incomplete",
                f"the simulator returned {len(states)} states for {len(plan.actions)} steps",
            )
        for index, (simulated, planned) in enumerate(zip(states, plan.states[1:], strict=True), start=1):
            seen = classify(model, self.scene, simulated)
            expected = planned.restricted_to(model.signatures)
            if seen != expected:
                return Failure(
                    Stage.SIMULATION,
                    "state_mismatch",
                    f"after step {index} ({plan.actions[index - 1]}) the simulated state differs from the plan's",
                    {
                        "step": index,
                        "missing": sorted(str(a) for a in expected.atoms - seen.atoms),
                        "unexpected": sorted(str(a) for a in seen.atoms - expected.atoms),
                    },
                )
        return None

    # --- bookkeeping ---------------------------------------------------------------

    def _stage(self, stage: Stage, call: Callable[[], _Result]) -> _Result:
        """Run one stage call, timed and reported; an exception becomes a crash
        (reported as the stage failed, with the crash's failure)."""
        started = time.perf_counter()
        try:
            with self._clock.measure(stage):
                result = call()
        except Exception as error:
            crash = _crash_failure(stage, error)
            self.observers.on_stage_end(
                StageReport(stage, StageStatus.FAILED, time.perf_counter() - started, self._attempt, crash)
            )
            raise _StageCrash(crash) from error
        status = getattr(result, "status", StageStatus.OK)
        failure = getattr(result, "failure", None)
        report = StageReport(stage, status, time.perf_counter() - started, self._attempt, failure)
        self.observers.on_stage_end(report)
        return result

    def _backtrack(self, kind: BacktrackKind) -> None:
        self._backtracks[kind] += 1
        self.observers.on_backtrack(BacktrackEvent(kind, self._backtracks[kind], self._failures[-1]))

    def _failed(self, status: StageStatus, failure: Failure | None) -> RunStatus:
        assert failure is not None
        self._failures.append(failure)
        return RunStatus.TIMEOUT if status is StageStatus.TIMEOUT else RunStatus.NO_PLAN

    def _timed_out(self, stage: Stage) -> RunStatus:
        self._failures.append(
            Failure(stage, "budget_exhausted", f"the run's budget of {self.limits.seconds:g} s ran out before {stage}")
        )
        return RunStatus.TIMEOUT
