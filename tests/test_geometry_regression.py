"""The bfgs optimiser through plan regression (tampkit.regression.regress) with the real kde model:
closed-world literals of whole plan states, several objects placed jointly, nesting, clutter."""

from __future__ import annotations

import types
from typing import Any

import pytest
from omegaconf import OmegaConf
from tampkit_plugins.bfgs import build as build_optimiser
from tampkit_plugins.kde import build as build_model
from tampkit_plugins.kde.labelling import Body, above, interpenetrate, nested_in, touching

from tampkit import resources, testing
from tampkit.components import (
    ComponentContext,
    GeometryOptimiser,
    GeometryRequest,
    GeometryResult,
    PredicateModel,
    StageStatus,
)
from tampkit.mapping import classify, literals_for
from tampkit.model import (
    Atom,
    GeometricState,
    Scene,
    Stage,
    SymbolicAction,
    SymbolicPlan,
    SymbolicState,
)
from tampkit.regression import RegressionResult, regress
from tampkit.timing import Deadline

DOMAIN = testing.domain()


@pytest.fixture(scope="module")
def model() -> PredicateModel:
    params = OmegaConf.to_container(OmegaConf.load(resources.config_dir() / "predicates" / "kde.yaml").params)
    scene = testing.scene(["+scene=tray_a", "scene.cups=1"])
    return build_model(ComponentContext(params=params, scene=scene, robot=None, seed=0))  # type: ignore[arg-type]


def _optimiser(**overrides: object) -> GeometryOptimiser:
    params: dict[str, Any] = OmegaConf.to_container(  # type: ignore[assignment]
        OmegaConf.load(resources.config_dir() / "optimiser" / "bfgs.yaml").params
    )
    params.update(overrides)
    return build_optimiser(
        ComponentContext(params=params, scene=testing.scene(["+scene=tray_a", "scene.cups=1"]), robot=None, seed=0)
    )


def _plan(model: PredicateModel, scene: Scene, placements: list[tuple[str, str, str]], final: set[str]) -> SymbolicPlan:
    """Grasp, place (``move`` or ``stack``) and release per placement; each state holds what the
    forward mapping gives the initial state, updated by the placements so far; the last is ``final``."""
    actions, states = [], []
    state = {str(a) for a in classify(model, scene, scene.initial)}
    states.append(set(state))
    for cup, verb, target in placements:
        state = {a for a in state if cup not in Atom.parse(a).args}
        states.append(set(state))
        actions.append(SymbolicAction("grasp", (cup,)))
        state |= {f"(above {cup} {target})", f"(touching {cup} {target})"}
        if target != "tray":
            state |= {f"(above {cup} tray)", f"(touching {target} {cup})"}
        for _ in range(2):
            states.append(set(state))
        actions += [SymbolicAction(verb, (cup, target)), SymbolicAction("release", (cup,))]
    states[-1] = final
    return SymbolicPlan(tuple(actions), tuple(SymbolicState(frozenset(Atom.parse(a) for a in s)) for s in states))


def _on_tray(cups: list[str]) -> set[str]:
    return {f"(above {c} tray)" for c in cups} | {f"(touching {c} tray)" for c in cups}


def _body(scene: Scene, state: GeometricState, name: str) -> Body:
    return Body.of(scene.object(name), state[name])


def _regress(
    model: PredicateModel,
    scene: Scene,
    plan: SymbolicPlan,
    *,
    seed: int = 0,
    avoid: dict[Any, Any] | None = None,
    optimiser: GeometryOptimiser | None = None,
) -> RegressionResult:
    """Plan regression with the real model and optimiser, as the driver runs it."""
    return regress(
        plan,
        scene=scene,
        domain=DOMAIN,
        model=model,
        optimiser=optimiser or _optimiser(),
        avoid=avoid or {},
        seed=(seed,),
        deadline=Deadline.after(60),
    )


def test_two_cups_placed_jointly_stand_apart_on_the_tray(model: PredicateModel) -> None:
    scene = testing.scene(["+scene=tray_a", "scene.cups=2"])
    plan = _plan(model, scene, [("cup1", "move", "tray"), ("cup2", "move", "tray")], _on_tray(["cup1", "cup2"]))
    optimiser = _optimiser()
    requests = []

    def solve(request: GeometryRequest) -> GeometryResult:
        requests.append(request)
        return optimiser.solve(request)

    recording = types.SimpleNamespace(solve=solve)
    result = regress(
        plan,
        scene=scene,
        domain=DOMAIN,
        model=model,
        optimiser=recording,
        avoid={},
        seed=(0,),
        deadline=Deadline.after(30),
    )
    assert result.status is StageStatus.OK and result.plan is not None
    assert [request.place for request in requests] == [("cup1", "cup2")]  # both hold in the last state: one request
    final = result.plan.steps[-1].state
    tray, table = _body(scene, final, "tray"), _body(scene, final, "table")
    cups = [_body(scene, final, c) for c in ("cup1", "cup2")]
    for cup in cups:
        assert above(cup, tray) and touching(cup, tray) and not touching(cup, table)
    assert not touching(cups[0], cups[1]) and not interpenetrate(cups[0], cups[1])
    # The forward mapping of the result is the plan's final state.
    assert classify(model, scene, final) == plan.states[-1]


def test_a_cup_nested_in_another_on_the_tray(model: PredicateModel) -> None:
    scene = testing.scene(["+scene=tray_a", "scene.cups=2"])
    final = _on_tray(["cup1", "cup2"]) | {"(above cup2 cup1)", "(touching cup2 cup1)", "(touching cup1 cup2)"}
    final -= {"(touching cup2 tray)"}
    plan = _plan(model, scene, [("cup1", "move", "tray"), ("cup2", "stack", "cup1")], final)
    result = _regress(model, scene, plan, seed=1)
    assert result.status is StageStatus.OK and result.plan is not None
    state = result.plan.steps[-1].state
    lower, upper = _body(scene, state, "cup1"), _body(scene, state, "cup2")
    assert nested_in(upper, lower) and touching(upper, lower)
    assert above(lower, _body(scene, state, "tray")) and not touching(upper, _body(scene, state, "tray"))


def test_three_cups_fill_the_pockets_of_tray_d_and_a_fourth_nests(model: PredicateModel) -> None:
    scene = testing.scene(["+scene=tray_d", "scene.cups=4"])
    cups = ["cup1", "cup2", "cup3", "cup4"]
    final = _on_tray(cups) | {"(above cup4 cup1)", "(touching cup4 cup1)", "(touching cup1 cup4)"}
    final -= {"(touching cup4 tray)"}
    steps = [("cup1", "move", "tray"), ("cup2", "move", "tray"), ("cup3", "move", "tray"), ("cup4", "stack", "cup1")]
    # A time limit the search never reaches, so that the outcome depends on the seed alone, not on the load.
    optimiser = _optimiser(time_limit=60.0)
    result = _regress(model, scene, _plan(model, scene, steps, final), seed=0, optimiser=optimiser)
    assert result.status is StageStatus.OK and result.plan is not None
    state = result.plan.steps[-1].state
    bodies = {name: _body(scene, state, name) for name in state.poses}
    assert nested_in(bodies["cup4"], bodies["cup1"])
    for cup in cups[:3]:
        assert above(bodies[cup], bodies["tray"])
        # FCL lets contact press in by the collision margin (2 mm) on each side.
        assert not any(interpenetrate(bodies[cup], bodies[o], 0.004) for o in ("wall", "post1", "post2"))


def test_four_cups_on_the_cluttered_tray_fail_within_the_budget_naming_the_state(model: PredicateModel) -> None:
    scene = testing.scene(["+scene=tray_d", "scene.cups=4"])
    cups = ["cup1", "cup2", "cup3", "cup4"]
    plan = _plan(model, scene, [(c, "move", "tray") for c in cups], _on_tray(cups))
    optimiser = _optimiser(evaluations=300, time_limit=60.0)
    result = _regress(model, scene, plan, seed=0, optimiser=optimiser)
    assert result.status is StageStatus.FAILED and result.failure is not None
    assert result.failure.stage is Stage.GEOMETRY and result.failure.reason == "no_geometry"
    assert result.failure.details["state"] == len(plan.states) - 1
    assert sorted(result.failure.details["objects"]) == cups
    assert "budget of 300 evaluations" in result.failure.message
    # BFGS stops at the first iteration past the budget: a few line-search evaluations beyond it.
    assert 300 <= result.failure.details["evaluations"] < 340
    # The budget is a count: the same seed fails after the same work, however busy the machine.
    again = _regress(model, scene, plan, seed=0, optimiser=optimiser)
    assert again.failure is not None and again.failure.details == result.failure.details


def test_a_rejected_solution_is_masked_in_the_next_regression(model: PredicateModel) -> None:
    scene = testing.scene(["+scene=tray_a", "scene.cups=1"])
    plan = _plan(model, scene, [("cup1", "move", "tray")], _on_tray(["cup1"]))
    first = _regress(model, scene, plan)
    assert first.status is StageStatus.OK
    avoid = {batch: (solution,) for batch, solution in first.solutions.items()}
    second = _regress(model, scene, plan, avoid=avoid)
    assert second.status is StageStatus.OK and second.plan is not None and first.plan is not None
    old, new = first.plan.steps[-1].state["cup1"].position, second.plan.steps[-1].state["cup1"].position
    distance = sum((a - b) ** 2 for a, b in zip(old, new, strict=True)) ** 0.5
    assert distance > 0.04  # at least a mask's standard deviation (half a cup) away


def test_a_start_is_drawn_clear_of_the_obstacles_and_the_same_seed_gives_the_same_poses(model: PredicateModel) -> None:
    scene = testing.scene(["+scene=tray_d", "scene.cups=1"])
    fixed = GeometricState({n: p for n, p in scene.initial.poses.items() if n != "cup1"})
    literals = tuple(literals_for(model, scene, SymbolicState.of(Atom.parse(a) for a in _on_tray(["cup1"])), ["cup1"]))
    request = GeometryRequest(scene, model, ("cup1",), fixed, literals, seed=5)
    # One BFGS iteration from one start: the result lies next to the start, which avoids the obstacles.
    optimiser = _optimiser(restarts=1, max_iterations=1)
    first, second = optimiser.solve(request), optimiser.solve(request)
    assert first.poses is not None and first.poses == second.poses and first.probability == second.probability
    cup = _body(scene, GeometricState(first.poses), "cup1")
    assert not any(interpenetrate(cup, _body(scene, fixed, o), 0.004) for o in ("wall", "post1", "post2"))
