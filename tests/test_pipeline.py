"""The Algorithm 1 driver's control flow, with the scripted fakes of fake_plugin."""

from __future__ import annotations

import json
from pathlib import Path

import fake_plugin
import numpy as np
import pytest
from fake_plugin import CALLS, FAKE_OVERRIDES

from tampkit import hookimpl, testing
from tampkit.cli import exit_code
from tampkit.components import StageStatus
from tampkit.model import Atom, Failure, Stage
from tampkit.plugins import PluginLoadError
from tampkit.results import ExitCode, RunResult, RunStatus
from tampkit.runner import write_result


@pytest.fixture(autouse=True)
def _clear_calls():
    for calls in CALLS.values():
        calls.clear()


def run(*overrides: str, tmp_path=None):
    return testing.run([*FAKE_OVERRIDES, *overrides], plugins={"fake": fake_plugin}, output_dir=tmp_path)


def test_solves_first_time_and_writes_result(tmp_path):
    result = run(tmp_path=tmp_path)
    assert result.status is RunStatus.SOLVED
    assert (result.geometric_backtracks, result.symbolic_backtracks) == (0, 0)
    assert [str(a) for a in result.symbolic_plan.actions][:3] == ["(grasp cup1)", "(move cup1 tray)", "(release cup1)"]
    document = json.loads((tmp_path / "result.json").read_text())
    assert set(document) >= {"schema", "status", "plan", "backtracks", "times", "failures"}
    assert document["status"] == "solved"
    assert set(document["times"]) >= {"symbolic", "geometry", "motion", "simulation", "total"}
    steps = document["plan"]["geometric"]["steps"]
    assert len(steps) == 6
    assert steps[1]["primitive"] == "move"
    # the physics check that passed the plan reaches the observers, but not result.json
    assert result.simulation is not None and result.simulation.states == tuple(
        s.state for s in result.geometric_plan.steps
    )
    assert "simulation" not in document


def test_initial_state_combines_learned_atoms_properties_and_domain_facts():
    run()
    initial = CALLS["planner"][0].problem.initial
    assert Atom("touching", ("cup1", "table")) in initial
    assert Atom("stackable", ("cup1",)) in initial
    assert Atom("handempty") in initial
    assert Atom("above", ("cup1", "tray")) not in initial


def test_final_state_places_every_moved_cup_jointly_with_closed_world_literals():
    run()
    (request,) = CALLS["optimiser"]
    assert request.place == ("cup1", "cup2")
    literals = {str(lit) for lit in request.literals}
    assert "(above cup1 tray)" in literals
    assert "(not (touching cup1 table))" in literals
    assert "(not (touching cup1 cup2))" in literals
    assert set(request.fixed.poses) == {"table", "tray"}


def test_motion_failure_backtracks_geometrically_with_earlier_solutions_to_avoid():
    result = run("++motion.params.fail_first=2")
    assert result.status is RunStatus.SOLVED
    assert result.geometric_backtracks == 2
    assert [len(r.avoid) for r in CALLS["optimiser"]] == [0, 1, 2]
    assert [f.reason for f in result.failures] == ["no_path", "no_path"]


def test_exhausted_geometric_backtracks_lead_to_a_new_plan_with_feedback():
    result = run("++motion.params.fail_first=2", "backtrack.geometric=1")
    assert result.status is RunStatus.SOLVED
    assert (result.geometric_backtracks, result.symbolic_backtracks) == (1, 1)
    second = CALLS["planner"][1]
    assert len(second.previous) == 1
    assert [f.stage for f in second.feedback] == [Stage.MOTION, Stage.MOTION]
    assert "(stack cup2 cup1)" in [str(a) for a in result.symbolic_plan.actions]


def test_geometry_failure_skips_geometric_backtracking_and_reports_the_state():
    result = run("++optimiser.params.fail=true")
    assert result.status is RunStatus.NO_PLAN
    assert result.geometric_backtracks == 0
    assert result.symbolic_backtracks == 1
    geometry = [f for f in result.failures if f.stage is Stage.GEOMETRY]
    assert geometry[0].details["state"] == 6
    assert geometry[0].details["objects"] == ["cup1", "cup2"]
    assert result.reason.reason == "exhausted"


def test_symbolic_limit_ends_with_no_plan_naming_the_last_failure():
    result = run("++motion.params.fail_first=10", "backtrack.geometric=0", "backtrack.symbolic=1")
    assert result.status is RunStatus.NO_PLAN
    assert (result.geometric_backtracks, result.symbolic_backtracks) == (0, 1)
    assert result.reason.stage is Stage.MOTION
    assert "motion failed (no_path)" in result.summary()


def test_simulated_state_that_differs_from_the_plan_forces_a_backtrack():
    result = run("++simulator.params.fail_first=1")
    assert result.status is RunStatus.SOLVED
    assert result.geometric_backtracks == 1
    mismatch = result.failures[0]
    assert (mismatch.stage, mismatch.reason) == (Stage.SIMULATION, "state_mismatch")
    assert mismatch.details["step"] == 2
    assert "(above cup1 tray)" in mismatch.details["missing"]
    assert result.simulation is not None and result.simulation.states[1] == result.geometric_plan.steps[1].state


def test_too_few_simulated_states_fail_the_simulation_and_observers_hear_it(tmp_path):
    ends = []

    class Recorder:
        @hookimpl
        def tampkit_on_stage_end(self, report):
            ends.append((report.stage, report.status, report.failure and report.failure.reason))

    overrides = [
        *FAKE_OVERRIDES,
        "++simulator.params.states_short=true",
        "backtrack.geometric=1",
        "backtrack.symbolic=0",
    ]
    result = testing.run(overrides, plugins={"fake": fake_plugin, "recorder": Recorder()})
    assert result.status is RunStatus.NO_PLAN and result.geometric_backtracks == 1
    assert [f.reason for f in result.failures] == ["incomplete", "incomplete"]
    assert [e for e in ends if e[0] is Stage.SIMULATION] == [(Stage.SIMULATION, StageStatus.FAILED, "incomplete")] * 2


def test_simulated_states_the_mapping_cannot_classify_are_an_error_result_not_a_crash(tmp_path):
    result = run("++simulator.params.lose_cup=true", tmp_path=tmp_path)
    assert result.status is RunStatus.ERROR
    assert (result.reason.stage, result.reason.reason) == (Stage.SIMULATION, "exception")
    assert "cup1" in result.reason.message and "Traceback" in result.reason.details["traceback"]
    assert json.loads((tmp_path / "result.json").read_text())["status"] == "error"


def test_a_budget_that_runs_out_in_motion_counts_no_backtrack_that_never_ran():
    result = run("++motion.params.fail_first=1", "++motion.params.seconds=0.3", "budget.seconds=0.2")
    assert result.status is RunStatus.TIMEOUT and result.reason.reason == "budget_exhausted"
    assert result.geometric_backtracks == 0 and len(CALLS["optimiser"]) == 1


def test_stage_timeout_ends_the_run_as_timeout():
    result = run("++motion.params.timeout=true")
    assert result.status is RunStatus.TIMEOUT
    assert result.symbolic_plan is not None and result.geometric_plan is not None
    assert result.simulation is None


def test_a_simulation_timeout_ends_the_run_as_timeout_with_the_plan():
    result = run("++simulator.params.timeout=true")
    assert result.status is RunStatus.TIMEOUT and result.reason.stage is Stage.SIMULATION
    assert result.geometric_plan is not None and result.simulation is None


def test_a_plan_the_physics_always_refuses_backtracks_until_the_limits():
    result = run("++simulator.params.refuse=true", "backtrack.geometric=1", "backtrack.symbolic=1")
    assert result.status is RunStatus.NO_PLAN
    # two plans, each with one geometric backtrack: four physics checks, every one failed
    assert len(CALLS["simulator"]) == 4
    assert [f.reason for f in result.failures if f.stage is Stage.SIMULATION] == ["fell"] * 4
    assert (result.geometric_backtracks, result.symbolic_backtracks) == (2, 1)


def test_a_component_that_crashes_while_built_gives_an_error_result_with_its_traceback(tmp_path):
    result = run("++motion.params.crash_when_built=true", tmp_path=tmp_path)
    assert result.status is RunStatus.ERROR
    assert (result.reason.stage, result.reason.reason) == (Stage.SETUP, "exception")
    assert result.reason.message == "ValueError: scripted crash while building"
    assert "Traceback" in result.reason.details["traceback"]
    assert exit_code(result) is ExitCode.ERROR
    assert json.loads((tmp_path / "result.json").read_text())["status"] == "error"


def test_budget_exhausted_before_a_stage_is_a_timeout(tmp_path):
    result = run("budget.seconds=0.000001", tmp_path=tmp_path)
    assert result.status is RunStatus.TIMEOUT
    assert result.reason.reason == "budget_exhausted"
    assert json.loads((tmp_path / "result.json").read_text())["status"] == "timeout"


def test_a_crashing_component_gives_an_error_result_with_its_traceback(tmp_path):
    result = run("++motion.params.crash=true", tmp_path=tmp_path)
    assert result.status is RunStatus.ERROR
    assert result.reason.stage is Stage.MOTION
    assert "scripted crash" in result.reason.message
    assert "Traceback" in result.reason.details["traceback"]
    assert json.loads((tmp_path / "result.json").read_text())["status"] == "error"


def test_observers_hear_a_crashed_stage_end_as_failed_with_its_failure():
    ends = []

    class Recorder:
        @hookimpl
        def tampkit_on_stage_end(self, report):
            ends.append(report)

    result = testing.run(
        [*FAKE_OVERRIDES, "++motion.params.crash=true"], plugins={"fake": fake_plugin, "recorder": Recorder()}
    )
    assert result.status is RunStatus.ERROR
    assert (ends[-1].stage, ends[-1].status, ends[-1].failure) == (Stage.MOTION, StageStatus.FAILED, result.reason)


def test_bad_input_found_by_a_component_call_is_a_setup_failure(tmp_path):
    result = run("++motion.params.bad_input=true", tmp_path=tmp_path)
    assert result.status is RunStatus.ERROR
    assert (result.reason.stage, result.reason.reason) == (Stage.SETUP, "bad_input")
    assert result.reason.message == "scripted bad input"
    assert result.reason.details == {"stage": "motion"}
    assert exit_code(result) is ExitCode.BAD_INPUT


def test_disabled_motion_and_simulation_are_skipped():
    result = run("motion.name=none", "simulator.name=none")
    assert result.status is RunStatus.SOLVED
    assert CALLS["motion"] == [] and CALLS["simulator"] == []
    assert result.times.motion == 0.0
    assert result.simulation is None


def test_observers_hear_every_stage_and_backtrack():
    events = []

    class Recorder:
        @hookimpl
        def tampkit_on_setup(self, output_dir, output):
            events.append(("setup", output_dir, output["pictures"]))

        @hookimpl
        def tampkit_on_run_start(self, run):
            events.append(("start", run.scene.name))

        @hookimpl
        def tampkit_on_stage_end(self, report):
            events.append((report.stage.value, report.status.value))

        @hookimpl
        def tampkit_on_backtrack(self, event):
            events.append(("backtrack", event.kind.value))

        @hookimpl
        def tampkit_on_run_end(self, result, output_dir):
            events.append(("end", result.status.value))

    testing.run(
        [*FAKE_OVERRIDES, "++motion.params.fail_first=1"], plugins={"fake": fake_plugin, "recorder": Recorder()}
    )
    assert events == [
        ("setup", None, True),
        ("start", "tray_a"),
        ("classify", "ok"),
        ("symbolic", "ok"),
        ("geometry", "ok"),
        ("motion", "failed"),
        ("backtrack", "geometric"),
        ("geometry", "ok"),
        ("motion", "ok"),
        ("simulation", "ok"),
        ("end", "solved"),
    ]


def test_an_observer_that_raises_is_logged_and_the_run_goes_on_for_every_observer(tmp_path, caplog):
    heard = []

    class Broken:
        @hookimpl
        def tampkit_on_stage_end(self, report):
            raise RuntimeError("observer bug")

        @hookimpl
        def tampkit_on_run_end(self, result, output_dir):
            raise RuntimeError("observer bug at the end")

    class Listener:
        @hookimpl
        def tampkit_on_run_end(self, result, output_dir):
            heard.append(result.status)

    plugins = {"fake": fake_plugin, "broken": Broken(), "listener": Listener()}
    result = testing.run(FAKE_OVERRIDES, plugins=plugins, output_dir=tmp_path)
    assert result.status is RunStatus.SOLVED and heard == [RunStatus.SOLVED]
    assert json.loads((tmp_path / "result.json").read_text())["status"] == "solved"
    warnings = [r.getMessage() for r in caplog.records if r.levelname == "WARNING"]
    assert "plugin 'broken' failed in tampkit_on_stage_end: RuntimeError: observer bug" in warnings
    assert "plugin 'broken' failed in tampkit_on_run_end: RuntimeError: observer bug at the end" in warnings


def test_an_observer_hook_wrapper_is_a_load_error():
    class Wrapping:
        @hookimpl(wrapper=True)
        def tampkit_on_run_end(self, result, output_dir):
            return (yield)

    with pytest.raises(PluginLoadError, match="'wrapping': tampkit_on_run_end is an observer hook"):
        testing.run(FAKE_OVERRIDES, plugins={"fake": fake_plugin, "wrapping": Wrapping()})


def test_every_geometry_request_gets_its_own_seed_and_the_same_seed_gives_the_same_ones():
    def seeds(*overrides):
        CALLS["optimiser"].clear()
        run("++motion.params.fail_first=1", *overrides)
        return [request.seed for request in CALLS["optimiser"]]

    first = seeds()
    assert len(first) == 2 and len(set(first)) == 2  # the geometric backtrack draws anew
    assert seeds() == first
    assert not set(seeds("seed=1")) & set(first)


@pytest.mark.parametrize("key", ["seed", "planner.name", "backtrack.geometric", "budget.seconds"])
def test_a_value_left_missing_anywhere_is_bad_input_naming_its_key(key):
    result = run(f"{key}=???")
    assert result.status is RunStatus.ERROR and result.reason.bad_input
    assert result.reason.message == f"{key}: missing"


def test_failure_details_from_a_plugins_library_are_written_as_json(tmp_path):
    details = {"gap": np.float64(0.5), "joints": np.array([1.0, 2.0]), "where": Path("/somewhere")}
    failure = Failure(Stage.MOTION, "no_path", "no path", details)
    write_result(RunResult(RunStatus.NO_PLAN, "tray_a", None, 0, failures=(failure,)), tmp_path)
    written = json.loads((tmp_path / "result.json").read_text())["failures"][0]["details"]
    assert written == {"gap": 0.5, "joints": [1.0, 2.0], "where": "/somewhere"}
