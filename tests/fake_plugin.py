"""Fake components for testing the pipeline's control flow (never shipped).

Each fake is scripted through its params so that tests (and subprocess CLI
tests, via ``TAMPKIT_PLUGIN_MODULES=fake_plugin``) can make a stage fail a
given number of times. The fake predicate model is a hand-written geometric
rule, standing in for the learned one only in these control-flow tests.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from tampkit import hookimpl
from tampkit.components import (
    ComponentContext,
    ComponentKind,
    GeometryRequest,
    GeometryResult,
    MotionRequest,
    MotionResult,
    PredicateEvaluation,
    PredicateSignature,
    SimulationRequest,
    SimulationResult,
    StageStatus,
    SymbolicPlanRequest,
    SymbolicPlanResult,
)
from tampkit.errors import InputError
from tampkit.features import SIZE_A, SIZE_B, TRANSLATION
from tampkit.model import Atom, Failure, GeometricState, Pose, Stage, SymbolicAction, SymbolicPlan, SymbolicState
from tampkit.registry import ComponentRegistry

CALLS: dict[str, list[Any]] = {"planner": [], "optimiser": [], "motion": [], "simulator": []}
"""Every request each fake received, in order (tests clear it)."""


@dataclass
class PlannerParams:
    plans: int = 2
    """How many distinct plans exist; the second and later nest the last cup in the first."""


class FakePlanner:
    """Cups onto the tray one by one; later plans nest the last cup in the first."""

    def __init__(self, context: ComponentContext) -> None:
        self.plans = context.params["plans"]

    def plan(self, request: SymbolicPlanRequest) -> SymbolicPlanResult:
        CALLS["planner"].append(request)
        index = len(request.previous)
        if index >= self.plans:
            return SymbolicPlanResult(
                StageStatus.FAILED, failure=Failure(Stage.SYMBOLIC, "exhausted", f"only {self.plans} plans exist")
            )
        problem = request.problem
        cups = sorted(name for name, kind in problem.objects.items() if kind == "cup")
        state = set(problem.initial.atoms)
        actions, states = [], [SymbolicState(frozenset(state))]
        for position, cup in enumerate(cups):
            target = cups[0] if index and position == len(cups) - 1 and len(cups) > 1 else "tray"
            for action in (("grasp", cup), ("move" if target == "tray" else "stack", cup, target), ("release", cup)):
                if action[0] in ("move", "stack"):
                    state = {a for a in state if not (a.predicate in ("above", "touching") and a.args[0] == cup)}
                    state |= {Atom("above", (cup, target)), Atom("touching", (cup, target))}
                    if target != "tray":
                        state |= {Atom("above", (cup, "tray")), Atom("touching", (target, cup))}
                actions.append(SymbolicAction(action[0], action[1:]))
                states.append(SymbolicState(frozenset(state)))
        return SymbolicPlanResult(StageStatus.OK, plan=SymbolicPlan(tuple(actions), tuple(states)))


class FakePredicates:
    """above: over the footprint and higher; touching: resting on (gap < 5 mm)."""

    signatures: ClassVar[dict[str, PredicateSignature]] = {
        "above": PredicateSignature("above", 2, (("cup",), ("cup", "tray"))),
        "touching": PredicateSignature("touching", 2, (("cup",), ("cup", "tray", "table"))),
    }
    threshold = 0.8

    def __init__(self, context: ComponentContext) -> None:
        del context

    def evaluate(self, predicate: str, features: np.ndarray, *, gradient: bool = False) -> PredicateEvaluation:
        t, size_b = features[:, TRANSLATION], features[:, SIZE_B]
        over = np.all(np.abs(t[:, :2]) <= size_b[:, :2] / 2, axis=1)
        if predicate == "above":
            holds = over & (t[:, 2] > 0.001)
        else:
            gap = np.abs(t[:, 2] - size_b[:, 2])
            same_size = np.all(features[:, SIZE_A] == size_b, axis=1)
            nested = over & same_size & (np.abs(t[:, 2]) > 0.001) & (np.abs(t[:, 2]) < 0.05)
            holds = over & ((gap < 0.005) | nested | (np.abs(t[:, 2]) < 0.005))
        p = np.where(holds, 0.99, 0.01)
        return PredicateEvaluation(np.log(p), np.log1p(-p))


@dataclass
class OptimiserParams:
    fail: bool = False


class FakeOptimiser:
    """Puts each cup on its `above` target, spread along x; shifts away from `avoid`."""

    def __init__(self, context: ComponentContext) -> None:
        self.fail = context.params["fail"]

    def solve(self, request: GeometryRequest) -> GeometryResult:
        CALLS["optimiser"].append(request)
        if self.fail:
            return GeometryResult(StageStatus.FAILED, failure=Failure(Stage.GEOMETRY, "no_geometry", "scripted"))
        poses = {}
        shift = 0.01 * len(request.avoid)
        for slot, name in enumerate(request.place):
            targets = [
                lit.atom.args[1]
                for lit in request.literals
                if lit.positive and lit.atom.predicate == "above" and lit.atom.args[0] == name
            ]
            target = min(targets, key=lambda t: t == "tray")
            base = poses.get(target) or request.fixed[target]
            height = request.scene.object(target).size[2]
            if target == "tray":
                x, y, z = base.position[0] - 0.1 + 0.1 * slot + shift, base.position[1], base.position[2] + height
            else:
                x, y, z = base.position[0], base.position[1], base.position[2] + 0.02
            poses[name] = Pose((x, y, z))
        return GeometryResult(StageStatus.OK, poses=poses, probability=0.9)


@dataclass
class StageParams:
    fail_first: int = 0
    """Fail this many calls before succeeding."""
    timeout: bool = False
    crash: bool = False
    bad_input: bool = False
    """Raise :class:`InputError`, as a component that checks its input lazily would."""
    crash_when_built: bool = False
    seconds: float = 0.0
    """How long each call takes."""


class FakeMotion:
    def __init__(self, context: ComponentContext) -> None:
        if context.params["crash_when_built"]:
            raise ValueError("scripted crash while building")
        self.params = context.params
        self.calls = 0

    def plan(self, request: MotionRequest) -> MotionResult:
        CALLS["motion"].append(request)
        self.calls += 1
        time.sleep(self.params["seconds"])
        if self.params["crash"]:
            raise RuntimeError("scripted crash")
        if self.params["bad_input"]:
            raise InputError("scripted bad input")
        if self.params["timeout"]:
            return MotionResult(StageStatus.TIMEOUT, failure=Failure(Stage.MOTION, "timeout", "scripted"))
        if self.calls <= self.params["fail_first"]:
            return MotionResult(StageStatus.FAILED, failure=Failure(Stage.MOTION, "no_path", "scripted", {"step": 1}))
        return MotionResult(StageStatus.OK, plan=request.plan)


@dataclass
class SimulatorParams:
    fail_first: int = 0
    """Drop a cup in this many calls before replaying the plan faithfully."""
    timeout: bool = False
    refuse: bool = False
    """Fail every call, as a plan the physics cannot execute."""
    states_short: bool = False
    """Return one state fewer than the plan has steps."""
    lose_cup: bool = False
    """Return states that lack a cup (which the forward mapping cannot classify)."""


class FakeSimulator:
    def __init__(self, context: ComponentContext) -> None:
        self.params = context.params
        self.calls = 0

    def simulate(self, request: SimulationRequest) -> SimulationResult:
        CALLS["simulator"].append(request)
        self.calls += 1
        if self.params["timeout"]:
            return SimulationResult(StageStatus.TIMEOUT, failure=Failure(Stage.SIMULATION, "timeout", "scripted"))
        if self.params["refuse"]:
            failure = Failure(Stage.SIMULATION, "fell", "scripted", {"step": 2})
            return SimulationResult(StageStatus.FAILED, failure=failure)
        states = tuple(step.state for step in request.plan.steps)
        if self.calls <= self.params["fail_first"]:
            first = request.plan.steps[1].state
            cup = next(iter(name for name in first.poses if name.startswith("cup")))
            dropped = first.with_poses({cup: replace(first[cup], position=(5.0, 5.0, 0.0))})
            states = (states[0], dropped, *states[2:])
        if self.params["states_short"]:
            states = states[:-1]
        if self.params["lose_cup"]:
            states = tuple(GeometricState({n: p for n, p in s.poses.items() if n != "cup1"}) for s in states)
        return SimulationResult(StageStatus.OK, states=states)


@hookimpl
def tampkit_register_components(registry: ComponentRegistry) -> None:
    registry.add(ComponentKind.SYMBOLIC_PLANNER, "fake", FakePlanner, params=PlannerParams, description="scripted")
    registry.add(ComponentKind.PREDICATE_MODEL, "fake", FakePredicates, description="geometric rule")
    registry.add(ComponentKind.GEOMETRY_OPTIMISER, "fake", FakeOptimiser, params=OptimiserParams, description="grid")
    registry.add(ComponentKind.MOTION_PLANNER, "fake", FakeMotion, params=StageParams, description="scripted")
    registry.add(ComponentKind.SIMULATOR, "fake", FakeSimulator, params=SimulatorParams, description="replays the plan")


FAKE_ARM = Path(__file__).parent / "data" / "fake_arm.urdf"
FAKE_CONF = Path(__file__).parent / "conf"

FAKE_OVERRIDES = [
    "+robot=kuka",
    f"robot.urdf={FAKE_ARM}",
    "robot.arms={arm: {joints: [j1, j2], tool_link: tool, home: [0, 0]}}",
    "+scene=tray_a",
    "scene.cups=2",
    f"hydra.searchpath=[file://{FAKE_CONF}]",
    *(f"{group}=fake" for group in ("planner", "predicates", "optimiser", "motion", "simulator")),
]
"""Overrides that select every fake (append more to script them)."""
