"""The bfgs optimiser against the real KDE model, scipy and FCL."""

from __future__ import annotations

import math

import numpy as np
import pytest
from omegaconf import OmegaConf
from tampkit_plugins.bfgs.optimiser import BfgsOptimiser, _Setup
from tampkit_plugins.bfgs.params import BfgsParams
from tampkit_plugins.kde import build
from tampkit_plugins.kde.labelling import NEST_RISE, Body, above, touching
from tampkit_plugins.paper.common import paper_scene, parse_literals

from tampkit import resources, testing
from tampkit.components import ComponentContext, GeometryRequest, PredicateModel, StageStatus
from tampkit.model import Atom, GeometricState, Literal
from tampkit.results import RunStatus
from tampkit.timing import Deadline


@pytest.fixture(scope="module")
def model() -> PredicateModel:
    params = OmegaConf.to_container(OmegaConf.load(resources.config_dir() / "predicates" / "kde.yaml").params)
    scene = paper_scene("tray_a", 3)
    return build(ComponentContext(params=params, scene=scene, robot=None, seed=0))  # type: ignore[arg-type]


def _request(model: PredicateModel, goal: str, cups: int, **kwargs: object) -> GeometryRequest:
    scene = paper_scene("tray_a", cups)
    literals = parse_literals(f"(and {goal})", "test")
    place = tuple(sorted({a for lit in literals for a in lit.atom.args if a.startswith("cup")}))
    fixed = GeometricState({n: p for n, p in scene.initial.poses.items() if n not in place})
    return GeometryRequest(scene, model, place, fixed, literals, **kwargs)  # type: ignore[arg-type]


def test_cups_on_the_tray_apart_meet_the_papers_probability_and_the_labelling_rule(model: PredicateModel) -> None:
    goal = "(above cup tray) (touching cup tray) (above cup2 tray) (touching cup2 tray) (not (touching cup cup2))"
    request = _request(model, goal, 2, seed=3)
    result = BfgsOptimiser(BfgsParams()).solve(request)
    assert result.status is StageStatus.OK and result.poses is not None
    assert result.probability >= 0.977
    scene = request.scene
    body = {
        n: Body.of(scene.object(n), result.poses.get(n, request.fixed.poses.get(n))) for n in ("cup", "cup2", "tray")
    }
    assert above(body["cup"], body["tray"]) and above(body["cup2"], body["tray"])
    assert not touching(body["cup"], body["cup2"])


def test_a_mask_moves_the_next_solution_away(model: PredicateModel) -> None:
    optimiser = BfgsOptimiser(BfgsParams())
    first = optimiser.solve(_request(model, "(above cup tray) (touching cup tray)", 1, seed=0))
    assert first.poses is not None
    again = optimiser.solve(
        _request(model, "(above cup tray) (touching cup tray)", 1, seed=0, avoid=(GeometricState(first.poses),))
    )
    assert again.status is StageStatus.OK and again.poses is not None
    (x0, y0, _), (x1, y1, _) = first.poses["cup"].position, again.poses["cup"].position
    assert math.hypot(x1 - x0, y1 - y0) > 0.04


@pytest.mark.parametrize(
    ("literals", "reason"),
    [
        ((Literal(Atom("above", ("cup", "cup"))),), "self_relation"),
        ((Literal(Atom("above", ("cup",))),), "wrong_arity"),
        ((Literal(Atom("above", ("cup", "tray"))), Literal(Atom("above", ("cup", "tray")), False)), "contradiction"),
    ],
)
def test_unsatisfiable_requests_end_as_no_geometry(model: PredicateModel, literals: tuple, reason: str) -> None:
    request = _request(model, "(above cup tray)", 1)
    request = GeometryRequest(request.scene, model, ("cup",), request.fixed, literals)
    result = BfgsOptimiser(BfgsParams()).solve(request)
    assert result.status is StageStatus.FAILED and result.failure is not None
    assert result.failure.reason == "no_geometry" and result.failure.details["reason"] == reason


def test_a_request_whose_deadline_has_passed_is_a_timeout(model: PredicateModel) -> None:
    request = _request(model, "(above cup tray) (touching cup tray)", 1, deadline=Deadline.after(0))
    result = BfgsOptimiser(BfgsParams()).solve(request)
    assert result.status is StageStatus.TIMEOUT and result.failure is not None
    assert result.failure.reason == "timeout"


def test_a_goal_the_model_cannot_meet_fails_after_the_restart_budget(model: PredicateModel) -> None:
    request = _request(model, "(above cup tray) (touching cup table)", 1, seed=1)
    result = BfgsOptimiser(BfgsParams(restarts=3)).solve(request)
    assert result.status is StageStatus.FAILED and result.failure is not None
    assert result.failure.reason == "no_geometry" and result.failure.details["restarts"] == 3


def test_cups_put_on_the_crowded_tray_rest_on_it_where_the_raw_optimum_leaves_air_below() -> None:
    base = ["+robot=kuka", "+scene=tray_f", "scene.cups=4", "seed=1", "motion=none", "simulator=none"]
    scene = testing.scene(base)
    top = scene.initial["tray"].position[2] + scene.object("tray").size[2]
    gaps = {}
    for limit in (0.0, BfgsParams().settle_limit):
        result = testing.run([*base, f"optimiser.params.settle_limit={limit}"], plugins={})
        assert result.status is RunStatus.SOLVED and result.geometric_plan is not None
        final = result.geometric_plan.steps[-1].state
        gaps[limit] = [final[o.name].position[2] - top for o in scene.movable]
    assert max(gaps[0.0]) > 2e-3
    assert all(0.0 <= gap < 5e-4 for gap in gaps[BfgsParams().settle_limit])


def test_the_shipped_config_is_the_params_defaults() -> None:
    shipped = OmegaConf.to_container(OmegaConf.load(resources.config_dir() / "optimiser" / "bfgs.yaml").params)
    assert BfgsParams(**shipped) == BfgsParams()  # type: ignore[arg-type]


def test_the_objectives_gradient_matches_finite_differences_with_a_mask_and_contact(model: PredicateModel) -> None:
    goal = "(above cup tray) (touching cup tray) (above cup2 tray) (touching cup2 tray) (not (touching cup cup2))"
    first = BfgsOptimiser(BfgsParams()).solve(_request(model, goal, 2, seed=1))
    assert first.poses is not None
    request = _request(model, goal, 2, seed=1, avoid=(GeometricState(first.poses),))
    setup = _Setup.build(request, BfgsParams())
    objective = setup.objective
    # A quarter of a cup's width off the mask's centre, the cups pressed 5 mm into each other:
    # every term of the objective is active.
    (i, j), (cup, cup2) = setup.placed, (setup.objects[k] for k in setup.placed)
    at = np.array(first.poses[cup.name].position) + np.array([0.25, 0.25, 0.0]) * cup.size[0]
    beside = at + np.array([(cup.size[0] + cup2.size[0]) / 2 - 0.005, 0.0, 0.0])
    point = objective.variables({i: at, j: beside})
    evaluation = objective.evaluate(point)
    assert max(evaluation.mask_values.values()) > 0.1
    assert objective.contacts.penalty(objective.positions(point))[0] > 0
    _, gradient = objective(point)
    step = 1e-3
    numeric = np.array(
        [(objective(point + step * e)[0] - objective(point - step * e)[0]) / (2 * step) for e in np.eye(len(point))]
    )
    np.testing.assert_allclose(gradient, numeric, rtol=2e-3, atol=2e-3 * np.abs(numeric).max())


def test_a_nested_cup_is_lowered_onto_its_nest_and_the_lower_cup_onto_the_tray() -> None:
    """Air under a nested cup, held a little higher in the hand, ended its touching in the
    physics check (tray D's nesting plan took a geometric and a second symbolic backtrack)."""
    base = ["+robot=kuka", "+scene=tray_d", "scene.cups=4", "motion=none", "simulator=none"]
    scene = testing.scene(base)
    top = scene.initial["tray"].position[2] + scene.object("tray").size[2]
    result = testing.run(base, plugins={})
    assert result.status is RunStatus.SOLVED and result.geometric_plan is not None
    (stack,) = [a for a in result.symbolic_plan.actions if a.name == "stack"]
    inner, outer = stack.args
    final = result.geometric_plan.steps[-1].state
    assert final[outer].position[2] - top == pytest.approx(0.0, abs=2e-4)
    assert final[inner].position[2] - final[outer].position[2] == pytest.approx(NEST_RISE, abs=1e-9)
