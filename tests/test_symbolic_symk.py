"""The ``symk`` top-k symbolic planner against the real SymK."""

from __future__ import annotations

from tampkit_plugins.fast_downward.client import PlannerClient
from tampkit_plugins.fast_downward.params import SymkParams
from tampkit_plugins.symk import PLANNER
from tampkit_plugins.symk.planner import SymkPlanner
from test_symbolic_planner import every_plan

from tampkit import resources
from tampkit.components import StageStatus, SymbolicPlanRequest, SymbolicProblem
from tampkit.model import Failure, Stage, SymbolicPlan, SymbolicState
from tampkit.timing import Deadline

DOMAIN = resources.config_dir() / "domain" / "cups.pddl"
GOAL = "(and (forall (?c - cup) (not (touching ?c table))) (forall (?x) (not (holds ?x))))"


def problem(cups: int, goal: str = GOAL, surface: str = "tray") -> SymbolicProblem:
    names = [f"cup{i}" for i in range(1, cups + 1)]
    objects = {"table": "table", surface: surface, **dict.fromkeys(names, "cup")}
    initial = ["(handempty)", *(f"(touching {c} table)" for c in names), *(f"(stackable {c})" for c in names)]
    return SymbolicProblem(DOMAIN, objects, SymbolicState.of(initial), goal)


def moves(plan: SymbolicPlan) -> list[str]:
    return sorted(str(a) for a in plan.actions if a.name not in ("grasp", "release"))


def test_top_k_enumerates_every_placement_once_cheapest_first() -> None:
    planner = SymkPlanner(SymkParams(number_of_plans=16, max_plans=64))
    prob = problem(2)
    plans, result = every_plan(planner, prob)
    assert result.failure is not None and result.failure.reason == "exhausted"
    assert moves(plans[0]) == ["(move cup1 tray)", "(move cup2 tray)"]
    assert all(any(m.startswith("(stack") for m in moves(p)) for p in plans[1:])
    finals = {frozenset(p.states[-1].restricted_to(["above", "touching"]).atoms) for p in plans}
    assert len(plans) == len(finals) == 3
    assert all(len(p.states) == len(p.actions) + 1 for p in plans)


def test_saucer_example_nests_after_a_failure() -> None:
    planner = SymkPlanner(SymkParams(number_of_plans=4))
    goal = "(and (above cup1 saucer) (above cup2 saucer) (forall (?x) (not (holds ?x))))"
    prob = problem(2, goal, surface="saucer")
    first = planner.plan(SymbolicPlanRequest(prob)).plan
    assert first is not None and moves(first) == ["(move cup1 saucer)", "(move cup2 saucer)"]
    failure = Failure(Stage.GEOMETRY, "no_geometry", "", {"state": len(first.states) - 1, "objects": ["cup1", "cup2"]})
    second = planner.plan(SymbolicPlanRequest(prob, (first,), (failure,))).plan
    assert second is not None
    assert any(m.startswith("(stack") for m in moves(second))
    assert {"(above cup1 saucer)", "(above cup2 saucer)"} <= set(second.states[-1].to_list())


def test_an_unsolvable_goal_is_a_typed_no_plan() -> None:
    result = SymkPlanner(SymkParams(number_of_plans=2)).plan(SymbolicPlanRequest(problem(1, "(above cup1 table)")))
    assert result.status is StageStatus.FAILED and result.failure is not None
    assert result.failure.reason == "unsolvable"


def test_the_memory_bound_is_a_typed_failure() -> None:
    result = SymkPlanner(SymkParams(memory_limit_mb=45)).plan(SymbolicPlanRequest(problem(16)))
    assert result.status is StageStatus.FAILED and result.failure is not None
    assert result.failure.reason == "memory_limit"


def test_through_the_worker_as_a_run_uses_it() -> None:
    params = SymkParams(number_of_plans=4)
    planner = PlannerClient("symk", PLANNER, params, check=problem(2))
    remote, _ = every_plan(planner, problem(2))
    local, _ = every_plan(SymkPlanner(params), problem(2))
    assert remote == local and len(remote) == 3


def test_the_same_problem_gives_the_same_plans() -> None:
    """SymK orders plans of equal cost differently from run to run; the planner does not."""
    runs = {tuple(every_plan(SymkPlanner(SymkParams(number_of_plans=4)), problem(2))[0]) for _ in range(3)}
    assert len(runs) == 1


def test_a_run_cut_short_by_the_deadline_is_run_again_by_the_next_call() -> None:
    planner = SymkPlanner(SymkParams(number_of_plans=4))
    cut = planner.plan(SymbolicPlanRequest(problem(2), deadline=Deadline.after(0.05)))
    assert cut.status is StageStatus.TIMEOUT
    again = planner.plan(SymbolicPlanRequest(problem(2)))
    assert again.status is StageStatus.OK and again.plan is not None
