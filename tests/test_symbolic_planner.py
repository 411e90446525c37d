"""The ``fast_downward`` symbolic planner against the real Fast Downward."""

from __future__ import annotations

import contextlib
import gc
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest
from omegaconf import OmegaConf
from tampkit_plugins.fast_downward import PLANNER
from tampkit_plugins.fast_downward import client as client_module
from tampkit_plugins.fast_downward.client import PlannerClient, worker
from tampkit_plugins.fast_downward.compile import constrained
from tampkit_plugins.fast_downward.domain import DomainCache, domains
from tampkit_plugins.fast_downward.downward import FAST_DOWNWARD, Workspace, server
from tampkit_plugins.fast_downward.params import FastDownwardParams
from tampkit_plugins.fast_downward.planner import FastDownwardPlanner

from tampkit import resources
from tampkit.components import (
    StageStatus,
    SymbolicPlanner,
    SymbolicPlanRequest,
    SymbolicPlanResult,
    SymbolicProblem,
)
from tampkit.config import SceneConfig
from tampkit.errors import InputError
from tampkit.loading import scene_from_config
from tampkit.model import Atom, Failure, Stage, SymbolicAction, SymbolicPlan, SymbolicState
from tampkit.timing import Deadline

DOMAIN = resources.config_dir() / "domain" / "cups.pddl"
NO_CUP_ON_TABLE = "(forall (?c - cup) (not (touching ?c table)))"
HAND_EMPTY = "(forall (?x) (not (holds ?x)))"


def problem(
    cups: int, goal: str, *, extra: dict[str, str] | None = None, atoms: tuple[str, ...] = ()
) -> SymbolicProblem:
    """``cups`` stackable cups on the table beside a tray."""
    names = [f"cup{i}" for i in range(1, cups + 1)]
    objects = {"table": "table", "tray": "tray", **dict.fromkeys(names, "cup"), **(extra or {})}
    initial = ["(handempty)", *(f"(touching {c} table)" for c in names), *(f"(stackable {c})" for c in names)]
    return SymbolicProblem(DOMAIN, objects, SymbolicState.of([*initial, *atoms]), goal)


def scene_problem(scene: str) -> SymbolicProblem:
    """The problem of a bundled scene, every cup on the table."""
    path = resources.config_dir() / "scene" / f"{scene}.yaml"
    node = OmegaConf.merge(OmegaConf.structured(SceneConfig), OmegaConf.load(path))
    loaded = scene_from_config(OmegaConf.to_container(node))
    cups = [o.name for o in loaded.objects if o.type == "cup"]
    initial = ["(handempty)", *(f"(touching {c} table)" for c in cups), *(f"(stackable {c})" for c in cups)]
    return SymbolicProblem(DOMAIN, {o.name: o.type for o in loaded.objects}, SymbolicState.of(initial), loaded.goal)


@pytest.fixture(scope="module")
def planner() -> FastDownwardPlanner:
    return FastDownwardPlanner(FastDownwardParams())


def solve(planner: SymbolicPlanner, prob: SymbolicProblem, *previous: SymbolicPlan) -> SymbolicPlan:
    result = planner.plan(SymbolicPlanRequest(prob, tuple(previous)))
    assert result.status is StageStatus.OK, result.failure
    assert result.plan is not None
    return result.plan


def moves(plan: SymbolicPlan) -> list[str]:
    return [str(a) for a in plan.actions if a.name not in ("grasp", "release")]


def every_plan(planner: SymbolicPlanner, prob: SymbolicProblem) -> tuple[list[SymbolicPlan], SymbolicPlanResult]:
    """Ask ``planner`` for new plans until it has none; the plans and its last answer."""
    plans: list[SymbolicPlan] = []
    while True:
        result = planner.plan(SymbolicPlanRequest(prob, tuple(plans)))
        if result.status is not StageStatus.OK or result.plan is None:
            return plans, result
        plans.append(result.plan)


def final(plan: SymbolicPlan) -> set[str]:
    return set(plan.states[-1].to_list())


@pytest.mark.parametrize("cups", [1, 2, 3, 4])
def test_cups_onto_the_tray_one_by_one(planner: FastDownwardPlanner, cups: int) -> None:
    plan = solve(planner, problem(cups, f"(and {NO_CUP_ON_TABLE} {HAND_EMPTY})"))
    assert sorted(moves(plan)) == [f"(move cup{i} tray)" for i in range(1, cups + 1)]
    assert len(plan.states) == len(plan.actions) + 1
    assert plan.states[0] == problem(cups, "(handempty)").initial
    for i in range(1, cups + 1):
        assert {f"(above cup{i} tray)", f"(touching cup{i} tray)"} <= final(plan)
        assert f"(touching cup{i} table)" not in final(plan)
    assert "(handempty)" in final(plan)


def test_saucer_example_and_its_nested_alternative(planner: FastDownwardPlanner) -> None:
    prob = scene_problem("saucer")
    first = solve(planner, prob)
    assert sorted(moves(first)) == ["(move cup1 saucer)", "(move cup2 saucer)"]
    second = solve(planner, prob, first)
    assert any(m.startswith("(stack") for m in moves(second))
    nested = final(second)
    assert {"(above cup1 saucer)", "(above cup2 saucer)"} <= nested
    lower, upper = ("cup1", "cup2") if "(above cup2 cup1)" in nested else ("cup2", "cup1")
    assert {f"(touching {lower} {upper})", f"(touching {upper} {lower})", f"(touching {lower} saucer)"} <= nested
    assert f"(touching {upper} saucer)" not in nested


def test_nesting_makes_the_upper_cup_above_all_below(planner: FastDownwardPlanner) -> None:
    goal = "(and (above cup3 cup2) (above cup2 cup1) (touching cup1 tray) (handempty))"
    plan = solve(planner, problem(3, goal))
    state = final(plan)
    assert {"(above cup3 cup1)", "(above cup3 tray)", "(above cup2 tray)"} <= state
    assert {"(touching cup3 cup2)", "(touching cup2 cup3)", "(touching cup2 cup1)", "(touching cup1 cup2)"} <= state
    assert not {"(touching cup3 cup1)", "(touching cup2 tray)", "(touching cup3 tray)"} & state


@pytest.mark.parametrize(
    ("goal", "on_tray"),
    [
        (f"(and {NO_CUP_ON_TABLE} {HAND_EMPTY})", 2),
        (
            "(and (forall (?x) (imply (cup ?x) (and (above ?x tray) (touching ?x tray))))"
            " (forall (?x) (not (holds ?x))))",
            2,
        ),
        ("(and (exists (?c - cup) (above ?c tray)) (not (exists (?x - thing) (holds ?x))))", 1),
    ],
    ids=["no-cup-on-the-table", "forall-cups-on-the-tray", "exists-a-cup-on-the-tray"],
)
def test_quantified_goals(planner: FastDownwardPlanner, goal: str, on_tray: int) -> None:
    state = final(solve(planner, problem(2, goal)))
    assert "(handempty)" in state
    assert sum(f"(above cup{i} tray)" in state for i in (1, 2)) == on_tray  # forall: both; exists: the one it needs


def test_every_cup_touching_the_tray_rules_out_nesting(planner: FastDownwardPlanner) -> None:
    prob = problem(2, "(forall (?x) (imply (cup ?x) (and (above ?x tray) (touching ?x tray))))")
    first = solve(planner, prob)
    result = planner.plan(SymbolicPlanRequest(prob, (first,)))
    assert result.status is StageStatus.FAILED and result.failure is not None
    assert result.failure.reason == "exhausted"


def test_backtracking_gives_new_placements_until_none_is_left(planner: FastDownwardPlanner) -> None:
    prob = problem(2, f"(and {NO_CUP_ON_TABLE} {HAND_EMPTY})")
    plans, result = every_plan(planner, prob)
    assert result.failure is not None and result.failure.reason == "exhausted"
    assert not any(m.startswith("(stack") for m in moves(plans[0]))
    assert any(m.startswith("(stack") for m in moves(plans[1]))
    finals = [frozenset(p.states[-1].restricted_to(["above", "touching"]).atoms) for p in plans]
    # Both cups on the tray, cup2 in cup1, cup1 in cup2: every final placement once.
    assert len(plans) == len(set(finals)) == 3


def test_geometry_failure_rules_out_the_failed_placement(planner: FastDownwardPlanner) -> None:
    prob = problem(3, f"(and {NO_CUP_ON_TABLE} {HAND_EMPTY})")
    first = solve(planner, prob)
    failure = Failure(
        Stage.GEOMETRY, "no_geometry", "no room", {"state": len(first.states) - 1, "objects": ["cup1", "cup2", "cup3"]}
    )
    result = planner.plan(SymbolicPlanRequest(prob, (first,), (failure,)))
    assert result.plan is not None
    state = final(result.plan)
    assert not all(f"(touching cup{i} tray)" in state for i in (1, 2, 3))
    assert any(m.startswith("(stack") for m in moves(result.plan))


def test_a_movable_obstacle_blocking_the_tray_is_cleared_after_a_failure() -> None:
    """The paper's Section 6 open problem, solved through feedback."""
    planner = FastDownwardPlanner(FastDownwardParams(), movable=frozenset({"box", "cup1", "cup2"}))
    prob = problem(2, f"(and {NO_CUP_ON_TABLE} {HAND_EMPTY})", extra={"box": "obstacle"})
    first = solve(planner, prob)
    assert not any("box" in m for m in moves(first))
    details = {"state": len(first.states) - 1, "objects": ["cup1", "cup2"]}
    failure = Failure(Stage.GEOMETRY, "no_geometry", "no room", details)
    second = planner.plan(SymbolicPlanRequest(prob, (first,), (failure,))).plan
    assert second is not None
    names = [str(a) for a in second.actions]
    assert names[:3] == ["(pick box)", "(clear box table)", "(drop box)"]
    assert sorted(m for m in moves(second) if "box" not in m) == ["(move cup1 tray)", "(move cup2 tray)"]
    assert Atom("blocks", ("box", "tray")) in second.states[0]


def test_an_unsolvable_goal_is_a_typed_no_plan(planner: FastDownwardPlanner) -> None:
    result = planner.plan(SymbolicPlanRequest(problem(1, "(above cup1 table)")))
    assert result.status is StageStatus.FAILED and result.failure is not None
    assert result.failure.reason == "unsolvable" and result.failure.stage is Stage.SYMBOLIC


def test_a_contradictory_goal_is_a_typed_no_plan(planner: FastDownwardPlanner) -> None:
    result = planner.plan(SymbolicPlanRequest(problem(1, "(and (above cup1 tray) (not (above cup1 tray)))")))
    assert result.status is StageStatus.FAILED and result.failure is not None
    assert result.failure.reason == "unsolvable" and "contradicts" in result.failure.message


def test_no_time_left_is_a_timeout(planner: FastDownwardPlanner) -> None:
    result = planner.plan(SymbolicPlanRequest(problem(1, NO_CUP_ON_TABLE), deadline=Deadline.after(0)))
    assert result.status is StageStatus.TIMEOUT and result.failure is not None
    assert result.failure.reason == "timeout"


def test_the_memory_bound_is_a_typed_failure() -> None:
    # The translator needs about 45 MB of address space for 16 cups.
    planner = FastDownwardPlanner(FastDownwardParams(memory_limit_mb=32))
    result = planner.plan(SymbolicPlanRequest(problem(16, f"(and {NO_CUP_ON_TABLE} {HAND_EMPTY})")))
    assert result.status is StageStatus.FAILED and result.failure is not None
    assert result.failure.reason == "memory_limit"
    assert "out of memory" in result.failure.details["log"]


def test_the_time_bound_is_a_timeout() -> None:
    # Translating 40 cups takes seconds.
    planner = FastDownwardPlanner(FastDownwardParams(time_limit=0.3))
    start = time.perf_counter()
    result = planner.plan(SymbolicPlanRequest(problem(40, f"(and {NO_CUP_ON_TABLE} {HAND_EMPTY})")))
    assert result.status is StageStatus.TIMEOUT and result.failure is not None
    assert result.failure.reason == "timeout"
    assert time.perf_counter() - start < 5.0


def test_no_files_are_left_in_the_working_directory(
    planner: FastDownwardPlanner, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    solve(planner, problem(2, NO_CUP_ON_TABLE))
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("goal", "culprit"),
    [
        ("(and (abov cup1 tray)", "never closed"),
        ("(abov cup1 tray)", "'abov'"),
        ("(above cup9 tray)", "'cup9'"),
        ("(forall (?x - mug) (above ?x tray))", "'mug'"),
        ("(above cup1)", "2 argument"),
        ("(above tray cup1)", "'above' takes a cup here, but 'tray' is a tray"),
    ],
)
def test_a_bad_goal_is_an_input_error_naming_the_culprit(planner: FastDownwardPlanner, goal: str, culprit: str) -> None:
    with pytest.raises(InputError, match="goal") as error:
        planner.plan(SymbolicPlanRequest(problem(1, goal)))
    assert culprit in str(error.value)


def test_bad_initial_atoms_and_types_are_input_errors(planner: FastDownwardPlanner) -> None:
    with pytest.raises(InputError, match="'near'"):
        planner.plan(SymbolicPlanRequest(problem(1, NO_CUP_ON_TABLE, atoms=("(near cup1 tray)",))))
    with pytest.raises(InputError, match="'ghost'"):
        planner.plan(SymbolicPlanRequest(problem(1, NO_CUP_ON_TABLE, atoms=("(touching cup1 ghost)",))))
    with pytest.raises(InputError, match="'plate'"):
        planner.plan(SymbolicPlanRequest(problem(1, NO_CUP_ON_TABLE, extra={"plate1": "plate"})))


def test_a_primitive_naming_no_action_of_the_domain_is_an_input_error() -> None:
    primitives = {"mvoe": {"kind": "move", "object_arg": 0}}
    planner = FastDownwardPlanner(FastDownwardParams(primitives=primitives))
    with pytest.raises(InputError, match=r"domain\.primitives\.mvoe: .*cups\.pddl has no action 'mvoe'"):
        planner.check(problem(1, NO_CUP_ON_TABLE))


def test_a_malformed_domain_is_an_input_error_with_file_and_line(planner: FastDownwardPlanner, tmp_path: Path) -> None:
    text = DOMAIN.read_text().replace("(:action release", "(:actoin release")
    broken = tmp_path / "broken.pddl"
    broken.write_text(text)
    line = text[: text.index("(:actoin")].count("\n") + 1
    prob = SymbolicProblem(broken, problem(1, "").objects, problem(1, "").initial, NO_CUP_ON_TABLE)
    with pytest.raises(InputError, match=r"broken\.pddl:\d+") as error:
        planner.plan(SymbolicPlanRequest(prob))
    reported = int(str(error.value).split("broken.pddl:")[1].split(":")[0])
    assert abs(reported - line) <= 1


def test_the_fork_server_is_restarted_when_it_dies() -> None:
    planner = FastDownwardPlanner(FastDownwardParams())
    solve(planner, problem(1, NO_CUP_ON_TABLE))
    process = server(FAST_DOWNWARD)._process
    assert process is not None
    process.kill()
    process.wait()
    assert sorted(moves(solve(planner, problem(2, NO_CUP_ON_TABLE)))) == ["(move cup1 tray)", "(move cup2 tray)"]


def nestings(plan: SymbolicPlan) -> int:
    return sum(a.name == "stack" for a in plan.actions)


def test_backtracking_nests_one_cup_at_a_time(planner: FastDownwardPlanner) -> None:
    """As the paper's symbolic backtracking: after the individual placement, the
    cheapest alternatives (stacking costs more) nest a single cup, not a tower."""
    prob = problem(4, f"(and {NO_CUP_ON_TABLE} {HAND_EMPTY})")
    plans = [solve(planner, prob)]
    assert nestings(plans[0]) == 0
    failure = Failure(
        Stage.GEOMETRY, "no_geometry", "no room", {"state": 12, "objects": ["cup1", "cup2", "cup3", "cup4"]}
    )
    for _ in range(3):
        plan = planner.plan(SymbolicPlanRequest(prob, tuple(plans), (failure,))).plan
        assert plan is not None and nestings(plan) == 1
        plans.append(plan)
    finals = {frozenset(p.states[-1].restricted_to(["above", "touching"]).atoms) for p in plans}
    assert len(finals) == len(plans)


def test_the_check_phase_keeps_the_action_costs(planner: FastDownwardPlanner) -> None:
    domain = domains().domain(DOMAIN)
    model = constrained(domain.with_costs({"stack": 2}), planner.placements)
    (metric,) = model.quality_metrics
    costs = {a.name: metric.get_action_cost(a).constant_value() for a in model.actions}
    assert costs["stack"] == 2 and costs["move"] == costs["grasp"] == 1
    assert all(cost == 0 for name, cost in costs.items() if name.startswith("tampkit_"))


# --- through the planner worker, as a run uses the planner ---------------------------------------


def client(params: FastDownwardParams | None = None, check: SymbolicProblem | None = None) -> PlannerClient:
    return PlannerClient("fast_downward", PLANNER, params or FastDownwardParams(), check=check)


def test_the_worker_gives_the_plans_and_failures_the_planner_gives() -> None:
    prob = problem(2, f"(and {NO_CUP_ON_TABLE} {HAND_EMPTY})")
    remote = every_plan(client(), prob)
    assert remote == every_plan(FastDownwardPlanner(FastDownwardParams()), prob)
    assert len(remote[0]) == 3 and remote[1].failure is not None and remote[1].failure.reason == "exhausted"
    first = remote[0][0]
    failure = Failure(Stage.GEOMETRY, "no_geometry", "", {"state": len(first.states) - 1, "objects": ["cup1", "cup2"]})
    request = SymbolicPlanRequest(prob, (first,), (failure,))
    assert client().plan(request) == FastDownwardPlanner(FastDownwardParams()).plan(request)


def test_bad_input_found_by_the_worker_is_raised_by_plan() -> None:
    bad = problem(1, "(above cup9 tray)")
    planner = client(check=bad)
    for _ in range(2):
        with pytest.raises(InputError, match="'cup9'"):
            planner.plan(SymbolicPlanRequest(bad))
    with pytest.raises(InputError, match="'ghost'"):
        client().plan(SymbolicPlanRequest(problem(1, NO_CUP_ON_TABLE, atoms=("(touching cup1 ghost)",))))


def _children(parent: int) -> list[int]:
    """The live (not zombie) processes whose parent is ``parent``."""
    found = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        with contextlib.suppress(OSError):
            fields = stat.read_text().rpartition(")")[2].split()
            if int(fields[1]) == parent and fields[0] != "Z":
                found.append(int(stat.parent.name))
    return found


def _environment(pid: int) -> dict[str, str]:
    """The environment process ``pid`` started with."""
    pairs = Path(f"/proc/{pid}/environ").read_bytes().split(b"\0")
    return dict(pair.decode().split("=", 1) for pair in pairs if b"=" in pair)


def _alive(pids: list[int]) -> list[int]:
    """Those of ``pids`` that still run (not zombies)."""
    alive = []
    for pid in pids:
        with contextlib.suppress(OSError):
            if Path(f"/proc/{pid}/stat").read_text().rpartition(")")[2].split()[0] != "Z":
                alive.append(pid)
    return alive


def test_a_killed_worker_is_a_typed_failure_and_the_next_call_starts_a_new_one() -> None:
    planner = client(FastDownwardParams(time_limit=20))
    solve(planner, problem(1, NO_CUP_ON_TABLE))
    process = worker().process
    servers = _children(process.pid)
    files = Path(_environment(process.pid)["TAMPKIT_FD_WORKSPACE"])
    assert files.is_dir()
    killer = threading.Timer(0.5, process.kill)
    killer.start()
    try:
        result = planner.plan(SymbolicPlanRequest(problem(40, f"(and {NO_CUP_ON_TABLE} {HAND_EMPTY})")))
    finally:
        killer.cancel()
    assert result.status is StageStatus.FAILED and result.failure is not None
    assert result.failure.reason == "planner_error"
    assert "ended (killed by SIGKILL)" in result.failure.message
    assert moves(solve(planner, problem(1, NO_CUP_ON_TABLE))) == ["(move cup1 tray)"]
    assert worker().process.pid != process.pid
    assert servers and not _alive(servers)  # its fork servers (and their planner runs) went with it
    assert not files.exists()  # and its files, which a killed worker cannot remove itself


def test_a_worker_that_does_not_answer_is_stopped_within_the_time_bound(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(client_module, "GRACE_SECONDS", 0.5)
    planner = client(FastDownwardParams(time_limit=0.5))
    solve(planner, problem(1, NO_CUP_ON_TABLE))
    process = worker().process
    servers = _children(process.pid)
    process.send_signal(signal.SIGSTOP)
    start = time.perf_counter()
    result = planner.plan(SymbolicPlanRequest(problem(1, NO_CUP_ON_TABLE)))
    assert time.perf_counter() - start < 3.0
    assert result.failure is not None and result.failure.reason == "planner_error"
    assert "no answer within 1.0 s" in result.failure.message
    assert process.poll() is not None and servers and not _alive(servers)


def test_the_main_process_never_imports_unified_planning_and_the_worker_ends_with_it(tmp_path: Path) -> None:
    script = f"""
import os, sys
from tampkit_plugins.fast_downward import PLANNER
from tampkit_plugins.fast_downward.client import PlannerClient, worker
from tampkit_plugins.fast_downward.params import FastDownwardParams
from tampkit.components import SymbolicPlanRequest, SymbolicProblem
from tampkit.model import SymbolicState
problem = SymbolicProblem({str(DOMAIN)!r}, {{"table": "table", "tray": "tray", "cup1": "cup"}},
                          SymbolicState.of(["(handempty)", "(touching cup1 table)"]), {NO_CUP_ON_TABLE!r})
result = PlannerClient("fast_downward", PLANNER, FastDownwardParams()).plan(SymbolicPlanRequest(problem))
assert result.plan is not None, result
assert not [m for m in sys.modules if m.startswith("unified_planning")]
pid = worker().process.pid
print(pid, *open(f"/proc/{{pid}}/task/{{pid}}/children").read().split())
"""
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    pids = [int(p) for p in run.stdout.split()]
    assert len(pids) == 2  # the worker and its fork server
    deadline = time.monotonic() + 30.0
    while _running(pids) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not _running(pids)


def _running(pids: list[int]) -> list[int]:
    """Those of ``pids`` that are neither gone nor zombies."""
    running = []
    for pid in pids:
        with contextlib.suppress(FileNotFoundError):
            if "zombie" not in Path(f"/proc/{pid}/status").read_text():
                running.append(pid)
    return running


def test_plans_and_their_states_agree_with_unified_plannings_validator(tmp_path: Path) -> None:
    """tampkit checks plans with the domain's actions compiled to functions;
    unified-planning's validator, on the PDDL tampkit writes, must agree."""
    from unified_planning.engines.plan_validator import SequentialPlanValidator
    from unified_planning.engines.results import ValidationResultStatus
    from unified_planning.io import PDDLReader
    from unified_planning.plans import ActionInstance, SequentialPlan

    goal = f"(and {NO_CUP_ON_TABLE} {HAND_EMPTY})"
    planner = FastDownwardPlanner(FastDownwardParams(), movable=frozenset({"box", "cup1", "cup2"}))
    cleared, nested = problem(2, goal, extra={"box": "obstacle"}), problem(3, goal)
    first, individual = solve(planner, cleared), solve(planner, nested)
    failure = Failure(Stage.GEOMETRY, "no_geometry", "", {"state": len(first.states) - 1, "objects": ["cup1", "cup2"]})
    requests = [SymbolicPlanRequest(cleared, (first,), (failure,)), SymbolicPlanRequest(nested, (individual,))]
    for request in requests:
        plan = planner.plan(request).plan
        assert plan is not None
        task = replace(planner.task(request), patterns=())
        domain = planner.domain_text(task)
        (tmp_path / "domain.pddl").write_text(domain.text)
        (tmp_path / "problem.pddl").write_text(planner.problem_text(task, domain))
        parsed = PDDLReader().parse_problem(str(tmp_path / "domain.pddl"), str(tmp_path / "problem.pddl"))
        validator = SequentialPlanValidator(environment=parsed.environment)

        def validate(actions: list[SymbolicAction], parsed: Any = parsed, validator: Any = validator) -> Any:
            steps = [ActionInstance(parsed.action(a.name), [parsed.object(o) for o in a.args]) for a in actions]
            return validator.validate(parsed, SequentialPlan(steps, parsed.environment))

        result = validate(list(plan.actions))
        assert result.status is ValidationResultStatus.VALID
        atoms = {f: Atom(f.fluent().name, tuple(a.object().name for a in f.args)) for f in parsed.initial_values}
        for ours, theirs in zip(plan.states, result.trace, strict=True):
            assert ours.atoms == {atom for f, atom in atoms.items() if theirs.get_value(f).is_true()}
        swapped = [plan.actions[1], plan.actions[0], *plan.actions[2:]]
        assert planner.checked(task, [(a.name, a.args) for a in swapped])[0] is None
        assert validate(swapped).status is ValidationResultStatus.INVALID


def test_planning_imports_no_unified_planning_engine(tmp_path: Path) -> None:
    """unified-planning's engines cost a second to import; the worker's planners need none."""
    script = f"""
import sys
from tampkit_plugins.fast_downward.params import FastDownwardParams
from tampkit_plugins.fast_downward.planner import FastDownwardPlanner
from tampkit.components import SymbolicPlanRequest, SymbolicProblem
from tampkit.model import SymbolicState
problem = SymbolicProblem({str(DOMAIN)!r}, {{"table": "table", "tray": "tray", "cup1": "cup"}},
                          SymbolicState.of(["(handempty)", "(touching cup1 table)"]), {NO_CUP_ON_TABLE!r})
planner = FastDownwardPlanner(FastDownwardParams())
first = planner.plan(SymbolicPlanRequest(problem)).plan
assert first is not None and planner.plan(SymbolicPlanRequest(problem, (first,))).failure.reason == "exhausted"
assert "unified_planning.engines" not in sys.modules
"""
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert run.returncode == 0, run.stderr


def test_the_environment_without_engines_has_the_fields_of_unified_plannings() -> None:
    from tampkit_plugins.fast_downward.domain import _Environment
    from unified_planning.environment import Environment

    assert set(vars(_Environment())) | {"_factory"} == set(vars(Environment()))


def test_a_collected_planner_closes_its_session_with_the_next_message() -> None:
    planner = client()
    session = planner._open.session
    del planner
    gc.collect()
    assert session in client_module._closed
    solve(client(), problem(1, NO_CUP_ON_TABLE))
    assert session not in client_module._closed


def test_a_domain_file_rewritten_under_its_old_modification_time_is_parsed_again(tmp_path):
    path = tmp_path / "cups.pddl"
    path.write_text((resources.config_dir() / "domain" / "cups.pddl").read_text())
    cache = DomainCache()
    first = cache.domain(path)
    before = path.stat()
    # the same size, the old modification time: as cp -p or tar restore an edited copy
    path.write_text(path.read_text().replace("(:action move", "(:action mov_"))
    os.utime(path, ns=(before.st_atime_ns, before.st_mtime_ns))
    assert cache.domain(path) is not first and cache.domain(path) is cache.domain(path)


def test_the_workspace_never_gives_two_domains_one_file_even_after_its_directory_went(tmp_path):
    workspace = Workspace()
    for domain in ("(domain a)", "(domain b)"):
        workspace.prepare(domain, "(problem)")
    shutil.rmtree(workspace.path)  # a temporary-files cleaner removed it: both are written again
    for domain in ("(domain a)", "(domain b)", "(domain a)"):
        name, _ = workspace.prepare(domain, "(problem)")
        assert (workspace.path / name).read_text() == domain
    workspace.remove()
