"""The ``tampkit`` command as a user runs it: exit codes, messages, result files, sweeps."""

from __future__ import annotations

import contextlib
import csv
import json
import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Sequence
from pathlib import Path

import pytest
from fake_plugin import FAKE_OVERRIDES

TESTS = Path(__file__).parent
TAMPKIT = [sys.executable, "-c", "from tampkit.cli import console_main; console_main()"]


def tampkit(
    *args: str, cwd: Path, fakes: bool = False, timeout: float = 120, fake_overrides: Sequence[str] = FAKE_OVERRIDES
) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ)
    if fakes:
        env["TAMPKIT_PLUGIN_MODULES"] = "fake_plugin"
        env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(TESTS), env.get("PYTHONPATH")]))
        args = (*args, *fake_overrides) if args[:1] == ("-m",) else (*fake_overrides, *args)
    return subprocess.run([*TAMPKIT, *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)


def assert_clean_error(run: subprocess.CompletedProcess[str], code: int, *needles: str) -> None:
    assert run.returncode == code, run.stdout + run.stderr
    assert "Traceback" not in run.stderr
    for needle in needles:
        assert needle in run.stderr


def test_plugins_that_fail_to_load_are_one_line_for_the_plugins_listing_and_for_a_run(tmp_path):
    env = {**os.environ, "TAMPKIT_PLUGIN_MODULES": "tampkit_plugins.kde"}
    for args in (["--plugins"], ["+robot=kuka", "+scene=tray_a"]):
        run = subprocess.run([*TAMPKIT, *args], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)
        assert_clean_error(run, 2, "TAMPKIT_PLUGIN_MODULES: plugin 'tampkit_plugins.kde' is loaded already, as 'kde'")
        assert run.stderr.count("\n") == 1, run.stderr


def test_without_robot_lists_the_robots(tmp_path):
    run = tampkit(cwd=tmp_path)
    assert_clean_error(run, 2, "no robot selected", "+robot=NAME", "justin", "kuka")


def test_without_scene_lists_the_scenes(tmp_path):
    run = tampkit("+robot=kuka", f"hydra.run.dir={tmp_path / 'out'}", cwd=tmp_path)
    assert_clean_error(run, 2, "no scene selected", "tray_a")
    assert json.loads((tmp_path / "out" / "result.json").read_text())["status"] == "error"


@pytest.mark.parametrize(
    ("args", "group", "setting"),
    [
        (["+robot=kuka", "scene.cups=1"], "scene", "scene.cups=1"),
        (["scene.cups=1"], "scene", "scene.cups=1"),
        (["+robot=kuka", "++scene.cups=1"], "scene", "++scene.cups=1"),
        (["+scene=tray_a", "robot.arm=left"], "robot", "robot.arm=left"),
        (["-m", "+robot=kuka", "scene.cups=1,2"], "scene", "scene.cups=1"),
        (["hydra.mode=MULTIRUN", "+robot=kuka", "scene.cups=1"], "scene", "scene.cups=1"),
        (["-m", "+scene=tray_a,tray_b", "robot.arm=left"], "robot", "robot.arm=left"),
        (["+robot=kuka", "scene.cups=1", "--cfg", "job"], "scene", "scene.cups=1"),
    ],
    ids=["scene", "scene-no-robot", "scene-force-add", "robot", "multirun", "hydra-mode", "multirun-robot", "cfg"],
)
def test_a_setting_inside_an_unselected_group_names_it_and_the_group(tmp_path, args, group, setting):
    run = tampkit(*args, cwd=tmp_path)
    choice = "tray_a" if group == "scene" else "kuka"
    message = f"{setting} sets a key of the {group}, but no {group} is selected"
    assert_clean_error(run, 2, message, f"+{group}=NAME", choice)


def test_a_setting_inside_a_group_the_primary_config_selects_applies(tmp_path):
    conf = tmp_path / "conf"
    conf.mkdir()
    (conf / "mine.yaml").write_text("defaults:\n  - tampkit\n  - robot: kuka\n  - scene: tray_b\n  - _self_\n")
    out = tmp_path / "run"
    fixed = [o for o in FAKE_OVERRIDES if not o.startswith(("+robot=", "+scene="))]
    run = tampkit(
        f"--config-dir={conf}",
        "--config-name=mine",
        *fixed,
        "scene.cups=1",
        f"hydra.run.dir={out}",
        cwd=tmp_path,
        fakes=True,
        fake_overrides=(),
    )
    assert run.returncode == 0, run.stderr
    assert "tray_b with kuka: solved with 3 actions" in run.stdout


def test_unknown_robot_lists_the_options(tmp_path):
    run = tampkit("+robot=r2d2", "+scene=tray_a", cwd=tmp_path)
    assert_clean_error(run, 2, "r2d2", "kuka", "justin")


def test_misspelt_key_names_the_key(tmp_path):
    run = tampkit("+robot=kuka", "+scene=tray_a", "backtrack.geometrc=1", cwd=tmp_path)
    assert_clean_error(run, 2, "geometrc")


def test_missing_component_is_named_rather_than_pretended(tmp_path):
    run = tampkit("motion.name=warp_drive", cwd=tmp_path, fakes=True)
    assert_clean_error(run, 2, "warp_drive", "motion")


def test_plugins_listing():
    run = subprocess.run([*TAMPKIT, "--plugins"], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0
    listed: dict[str, list[str]] = {}
    for line in run.stdout.splitlines():
        if not line.startswith(" "):
            entries = listed[line.split()[0]] = []
        else:
            entries.append(line.strip().split(":")[0])
    built_in = {
        "bfgs": ["optimiser=bfgs"],
        "fast_downward": ["planner=fast_downward"],
        "kde": ["predicates=kde"],
        "ompl": ["motion=ompl"],
        "progress": ["(observer hooks only)"],
        "report": ["(observer hooks only)"],
        "sapien": ["simulator=sapien"],
        "symk": ["planner=symk"],
    }
    assert {name: listed.get(name) for name in built_in} == built_in  # others may be installed too


def test_solved_run_exits_zero_and_writes_result_json(tmp_path):
    out = tmp_path / "run"
    run = tampkit(f"hydra.run.dir={out}", cwd=tmp_path, fakes=True)
    assert run.returncode == 0, run.stderr
    assert "solved with 6 actions" in run.stdout
    result = json.loads((out / "result.json").read_text())
    assert result["schema"] == 1 and result["status"] == "solved"
    assert result["backtracks"] == {"geometric": 0, "symbolic": 0}


def test_no_plan_and_timeout_have_their_own_exit_codes(tmp_path):
    no_plan = tampkit("++motion.params.fail_first=99", f"hydra.run.dir={tmp_path / 'a'}", cwd=tmp_path, fakes=True)
    assert_clean_error(no_plan, 3, "no_plan", "symbolic failed (exhausted)", "motion failed (no_path)")
    timeout = tampkit("++motion.params.timeout=true", f"hydra.run.dir={tmp_path / 'b'}", cwd=tmp_path, fakes=True)
    assert_clean_error(timeout, 4, "timeout")


def test_a_component_crashing_while_built_exits_1_with_one_line_and_its_result(tmp_path):
    out = tmp_path / "run"
    run = tampkit("++motion.params.crash_when_built=true", f"hydra.run.dir={out}", cwd=tmp_path, fakes=True)
    assert_clean_error(run, 1, "setup failed (exception): ValueError: scripted crash while building")
    assert run.stderr.count("\n") == 1, run.stderr
    assert json.loads((out / "result.json").read_text())["failures"][0]["reason"] == "exception"


def test_a_negative_seed_is_bad_input(tmp_path):
    run = tampkit("seed=-1", cwd=tmp_path, fakes=True)
    assert_clean_error(run, 2, "tampkit: error: seed=-1: must be 0 or more")


def test_multirun_summarises_every_job_even_when_some_crash(tmp_path):
    sweep = tmp_path / "sweep"
    run = tampkit(
        "-m",
        "backtrack.geometric=0,2",
        "++motion.params.fail_first=1",
        "++motion.params.crash=false,true",
        f"hydra.sweep.dir={sweep}",
        cwd=tmp_path,
        fakes=True,
        timeout=240,
    )
    assert run.returncode == 1, run.stderr  # every job ran, and two crashed
    assert run.stderr.splitlines()[-1] == "tampkit: jobs 1, 3 ended in error (see summary.md)"
    rows = list(csv.DictReader((sweep / "summary.csv").open()))
    assert ["backtrack.geometric=0" in r["overrides"] for r in rows] == [True, True, False, False]
    assert [r["status"] for r in rows] == ["solved", "error", "solved", "error"]
    assert rows[1]["reason"] == "motion: exception"
    # without geometric backtracking the first plan's motion failure forces a second plan
    assert [r["geometric_backtracks"] for r in rows[::2]] == ["0", "1"]
    assert [r["symbolic_backtracks"] for r in rows[::2]] == ["1", "0"]
    assert "| job |" in (sweep / "summary.md").read_text()
    table3 = list(csv.DictReader((sweep / "table3.csv").open()))
    assert {(r["tray"], r["cups"], r["paper_total_s"]) for r in table3} == {("A", "2", "16.33")}
    assert sorted(r["outcome"] for r in table3) == ["failed", "failed", "individual", "nested"]
    table4 = list(csv.DictReader((sweep / "table4.csv").open()))
    assert len(table4) == 4 and {"symbolic", "geometry", "motion", "simulation", "total"} <= set(table4[0])
    # the four jobs share robot, tray, cups and seed: each keeps its own times
    assert sorted(r["total"] for r in table4) == sorted(r["total_s"] for r in table3)
    # planning leaves out the physics check, which the paper's times did not include
    with_simulation = {r["total"]: float(r["total"]) - float(r["simulation"]) for r in table4}
    assert all(float(r["planning_s"]) == pytest.approx(with_simulation[r["total_s"]], abs=2e-3) for r in table3)


@pytest.mark.slow
@pytest.mark.parametrize(
    "launcher",
    [
        ["hydra/launcher=joblib", "hydra.launcher.n_jobs=2"],
        ["hydra/launcher=ray", "+hydra.launcher.ray.init.num_cpus=2"],
    ],
    ids=["joblib", "ray"],
)
def test_launchers_run_jobs_in_parallel_processes(tmp_path, launcher):
    sweep = tmp_path / "sweep"
    run = tampkit("-m", *launcher, "seed=1,2", f"hydra.sweep.dir={sweep}", cwd=tmp_path, fakes=True, timeout=300)
    assert run.returncode == 0, run.stderr
    rows = list(csv.DictReader((sweep / "summary.csv").open()))
    assert sorted(r["seed"] for r in rows) == ["1", "2"]
    assert {r["status"] for r in rows} == {"solved"}


@pytest.mark.parametrize("multirun", ["-m", "hydra.mode=MULTIRUN"])
def test_a_setting_inside_a_swept_group_applies_to_every_job(tmp_path, multirun):
    sweep = tmp_path / "sweep"
    fixed = [o for o in FAKE_OVERRIDES if not o.startswith(("+scene=", "scene."))]
    run = tampkit(
        multirun,
        "+scene=tray_a,tray_b",
        "scene.cups=1",
        f"hydra.sweep.dir={sweep}",
        cwd=tmp_path,
        fakes=True,
        fake_overrides=fixed,
    )
    assert run.returncode == 0, run.stderr
    rows = list(csv.DictReader((sweep / "table3.csv").open()))
    assert sorted((r["tray"], r["cups"]) for r in rows) == [("A", "1"), ("B", "1")]


def test_hydra_mode_on_the_command_line_starts_a_sweep_without_dash_m(tmp_path):
    sweep = tmp_path / "sweep"
    run = tampkit("hydra.mode=MULTIRUN", f"hydra.sweep.dir={sweep}", cwd=tmp_path, fakes=True)
    assert run.returncode == 0, run.stderr
    assert [r["status"] for r in csv.DictReader((sweep / "summary.csv").open())] == ["solved"]


def user_scene(tmp_path: Path, name: str, text: str) -> Path:
    """A scene file ``myconf/scene/NAME.yaml`` outside the repository; returns ``myconf``."""
    scenes = tmp_path / "myconf" / "scene"
    scenes.mkdir(parents=True, exist_ok=True)
    (scenes / f"{name}.yaml").write_text(text)
    return tmp_path / "myconf"


TRAY_A = (Path(__file__).parents[1] / "conf" / "scene" / "tray_a.yaml").read_text()


@pytest.mark.parametrize("where", ["searchpath", "config-dir"])
def test_a_yaml_syntax_error_in_a_user_scene_is_one_line_naming_file_line_and_column(tmp_path, where):
    broken = TRAY_A.replace("pose: {position: [0.06, 0.25, 0.72]}", "pose: {position: [0.06, 0.25, 0.72]")
    conf = user_scene(tmp_path, "bad", broken)
    line = broken.splitlines().index("    pose: {position: [0.06, 0.25, 0.72]") + 1
    search = f"hydra.searchpath=[file://{conf}]" if where == "searchpath" else f"--config-dir={conf}"
    run = tampkit("+robot=kuka", "+scene=bad", search, cwd=tmp_path)
    assert_clean_error(run, 2, f"{conf / 'scene' / 'bad.yaml'}, line {line + 1}, column 3: expected ',' or '}}'")
    assert f"while parsing a flow mapping at line {line}, column 11" in run.stderr
    assert run.stderr.count("\n") == 1, run.stderr


def test_a_misspelt_key_in_a_user_scene_is_one_line_with_the_allowed_keys(tmp_path):
    conf = user_scene(tmp_path, "typo", TRAY_A.replace("movable: true", "moveable: true", 1))
    run = tampkit("+robot=kuka", "+scene=typo", f"hydra.searchpath=[file://{conf}]", cwd=tmp_path)
    message = (
        "tampkit: error: in scene/typo: scene.objects.cup1 has no key 'moveable'"
        " (allowed: type, size, pose, shape, movable, properties)\n"
    )
    assert_clean_error(run, 2)
    assert run.stderr == message


@pytest.mark.parametrize(
    ("missing", "key"),
    [("    type: tray\n", "scene.objects.tray.type"), ("    size: [0.40, 0.30, 0.02]\n", "scene.objects.tray.size")],
)
def test_a_key_left_out_of_a_user_scenes_object_is_named(tmp_path, missing, key):
    conf = user_scene(tmp_path, "lacking", TRAY_A.replace(missing, "", 1))
    run = tampkit("+robot=kuka", "+scene=lacking", f"hydra.searchpath=[file://{conf}]", cwd=tmp_path)
    assert_clean_error(run, 2, f"tampkit: error: {key}: missing")
    assert run.stderr.count("\n") == 1, run.stderr


def test_a_misspelt_override_is_one_line_with_the_allowed_keys(tmp_path):
    run = tampkit("+robot=kuka", "+scene=tray_a", "scene.objects.cup1.colour=red", cwd=tmp_path)
    assert_clean_error(run, 2, "scene.objects.cup1 has no key 'colour' (allowed: type, size, pose,")
    assert run.stderr.count("\n") == 1, run.stderr


def test_zero_cups_is_refused_with_the_allowed_range(tmp_path):
    out = tmp_path / "run"
    run = tampkit("+robot=kuka", "+scene=tray_a", "scene.cups=0", f"hydra.run.dir={out}", cwd=tmp_path)
    assert_clean_error(run, 2, "scene.cups=0: scene 'tray_a' has 4 cups; choose 1 to 4")
    assert json.loads((out / "result.json").read_text())["status"] == "error"


@pytest.mark.parametrize(
    ("settings", "message"),
    [
        (["backtrack.geometric=-1"], "tampkit: error: backtrack.geometric=-1: must be 0 or more\n"),
        (
            ["backtrack.symbolic=-2", "budget.seconds=0"],
            "tampkit: error: backtrack.symbolic=-2: must be 0 or more; budget.seconds=0: must be more than 0\n",
        ),
    ],
    ids=["geometric", "symbolic-and-budget"],
)
def test_a_negative_limit_is_refused_naming_the_key_and_its_value(tmp_path, settings, message):
    run = tampkit(*settings, f"hydra.run.dir={tmp_path / 'run'}", cwd=tmp_path, fakes=True)
    assert_clean_error(run, 2)
    assert run.stderr == message


@pytest.mark.parametrize(
    ("outputs", "files"),
    [
        ([], "result.json, pictures/ and plan.html"),
        (["output.pictures=false"], "result.json and plan.html"),
        (["output.pictures=false", "output.animation=false"], "result.json"),
    ],
    ids=["default", "no-pictures", "no-pictures-no-animation"],
)
def test_the_summary_line_names_the_files_written_and_the_output_directory(tmp_path, outputs, files):
    run = tampkit("+robot=kuka", "+scene=tray_a", "scene.cups=1", *outputs, "hydra.run.dir=run", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    lines = run.stdout.splitlines()
    assert lines[-1].startswith("tampkit: tray_a with kuka: solved with 3 actions in ")
    assert lines[-1].endswith(f" backtracks); {files} in run{os.sep}")
    assert (tmp_path / "run" / "result.json").is_file()


def test_the_summary_line_leaves_out_files_an_earlier_run_left_in_the_same_directory(tmp_path):
    first = tampkit("+robot=kuka", "+scene=tray_a", "scene.cups=1", "hydra.run.dir=run", cwd=tmp_path)
    assert first.returncode == 0 and (tmp_path / "run" / "plan.html").is_file(), first.stderr
    quiet = ("output.pictures=false", "output.animation=false")
    second = tampkit("+robot=kuka", "+scene=tray_a", "scene.cups=1", *quiet, "hydra.run.dir=run", cwd=tmp_path)
    assert second.returncode == 0, second.stderr
    assert second.stdout.splitlines()[-1].endswith(f" backtracks); result.json in run{os.sep}")


@pytest.mark.parametrize(
    ("setting", "message"),
    [
        ("scene.cups=abc", "Error merging override scene.cups=abc: Value 'abc' of type 'str' could not be converted"),
        ("seed=abc", "Error merging override seed=abc: Value 'abc' of type 'str' could not be converted to Integer"),
        ("backtrack.geometric=null", "backtrack.geometric=null: field 'backtrack.geometric' is not Optional"),
    ],
    ids=["cups", "seed", "limit"],
)
def test_a_value_of_the_wrong_type_is_one_line_naming_the_override(tmp_path, setting, message):
    run = tampkit("+robot=kuka", "+scene=tray_a", setting, cwd=tmp_path)
    assert_clean_error(run, 2, message)
    assert run.stderr.count("\n") == 1, run.stderr


def test_a_component_parameter_its_config_file_does_not_list_is_set_plainly_and_checked_by_the_component(tmp_path):
    def run(setting: str) -> subprocess.CompletedProcess[str]:
        return tampkit("+robot=kuka", "+scene=tray_a", setting, f"hydra.run.dir={tmp_path / 'run'}", cwd=tmp_path)

    assert_clean_error(run("simulator.params.grasp=glue"), 2, "simulator.params.grasp='glue': choose one of friction")
    assert_clean_error(run("planner.params.time_limt=5"), 2, "Key 'time_limt' not in", "(known: domain, time_limit")


def _session(leader: int) -> list[int]:
    """The processes of the session that ``leader`` leads."""
    members = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        with contextlib.suppress(OSError):
            if int(stat.read_text().rpartition(")")[2].split()[3]) == leader:
                members.append(int(stat.parent.name))
    return members


def _command_line(pid: int) -> str:
    with contextlib.suppress(OSError):
        return Path(f"/proc/{pid}/cmdline").read_text().replace("\0", " ")
    return ""


def test_ctrl_c_on_a_terminal_ends_the_run_and_every_helper_process_with_one_line(tmp_path):
    terminal, child_end = os.openpty()  # standard error is a terminal: the progress line shows
    process = subprocess.Popen(
        [*TAMPKIT, "+robot=justin", "+scene=tray_d", "scene.cups=4", f"hydra.run.dir={tmp_path / 'run'}"],
        cwd=tmp_path,
        stdout=subprocess.DEVNULL,
        stderr=child_end,
        start_new_session=True,  # Ctrl-C signals the terminal's whole process group: the workers too
    )
    os.close(child_end)
    written = bytearray()

    def read_terminal() -> None:
        with contextlib.suppress(OSError):  # EIO once every process has closed the terminal
            while chunk := os.read(terminal, 4096):
                written.extend(chunk)

    reader = threading.Thread(target=read_terminal)
    reader.start()
    deadline = time.monotonic() + 60
    while b"tray_d with justin" not in written or not any(
        "forkserver.py" in _command_line(pid) for pid in _session(process.pid)
    ):  # the run has started, its progress line and Fast Downward's fork server are up
        assert time.monotonic() < deadline and process.poll() is None, written.decode(errors="replace")
        time.sleep(0.05)
    os.killpg(process.pid, signal.SIGINT)
    process.wait(timeout=60)
    reader.join(timeout=60)
    os.close(terminal)
    shown = written.decode(errors="replace")
    assert process.returncode == -signal.SIGINT, shown  # a shell's loop stops, as for any program ended by Ctrl-C
    assert "tampkit: interrupted" in shown and "Traceback" not in shown
    assert shown.rfind("\x1b[?25h") > shown.rfind("\x1b[?25l")  # the progress line has given the cursor back
    deadline = time.monotonic() + 10
    while _session(process.pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not _session(process.pid), [_command_line(pid) for pid in _session(process.pid)]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["+robot=pr2", "+scene=tray_a"], "no robot config 'pr2' (available: justin, kuka)"),
        (["+robot=kuka", "+scene=tray_z"], "no scene config 'tray_z' (available: saucer, tray_a, tray_b,"),
        (["-m", "+robot=kuka", "+scene=tray_a,tray_q"], "no scene config 'tray_q' (available: saucer,"),
        (["+robot=kuka", "+scene=tray_a", "optimiser=nelder"], "no optimiser config 'nelder' (available: bfgs)"),
        (["--config-name", "mine"], "Cannot find primary config 'mine'"),
        (
            ["+robot=kuka", "+scene=/somewhere/my_tray.yaml"],
            "a scene is chosen by name, not by file: put my_tray.yaml into DIR/scene/ and give +scene=my_tray",
        ),
    ],
    ids=["robot", "scene", "swept-scene", "component", "primary", "scene-file"],
)
def test_an_unknown_config_choice_is_one_line_with_the_choices(tmp_path, args, message):
    run = tampkit(*args, cwd=tmp_path)
    assert_clean_error(run, 2, f"tampkit: error: {message}")
    assert run.stderr.count("\n") == 1, run.stderr


@pytest.mark.parametrize(
    ("settings", "message"),
    [
        (["motion.params.straight_steps=0"], "motion.params.straight_steps=0: must be positive"),
        (["motion.params.via_detour=0.5"], "motion.params.via_detour=0.5: must be 1 or more"),
        (["planner.params.time_limit=-1"], "planner.params: time_limit=-1.0 and memory_limit_mb=4096 must be positive"),
        (
            ["planner=symk", "planner.params.number_of_plans=0"],
            "planner.params: number_of_plans=0 must be at least 1 and at most max_plans=64",
        ),
        (
            ["planner=symk", "planner.params.search='symk_fw(plan_selection=unordered(num_plans={n}))'"],
            "planner.params.search='symk_fw(plan_selection=unordered(num_plans={n}))': KeyError('n');"
            " only {number_of_plans} may stand in braces",
        ),
        (
            [
                "predicates.params.predicates.above.bandwidth=null",
                "predicates.params.predicates.above.bandwidth_candidates=[]",
            ],
            "predicates.params.predicates.above.bandwidth_candidates=[]: name one or more positive bandwidths",
        ),
        (
            ["predicates.params.predicates.above.bandwidth=inf"],
            "predicates.params.predicates.above.bandwidth=inf: must be a positive number",
        ),
        (
            ["optimiser.params.penetration_weight=-1"],
            "optimiser.params: penetration_weight, collision_margin and settle_limit must not be negative",
        ),
        (["optimiser.params.mask_scale=nan"], "optimiser.params: mask_scale=nan: must be a finite number"),
        (["domain.primitives.move.object_arg=5"], "domain.primitives.move.object_arg=5: move has 2 parameters"),
        (["+robot.posture.a1=0.1"], "robot 'kuka': posture names ['a1'], which an arm moves"),
        (["+robot.posture.waist=0.1"], "robot config 'kuka', posture: 'waist' is not a movable joint of"),
        (["domain.primitives.stack.object_arg=-1"], "domain.primitives.stack.object_arg=-1: must be 0 or more"),
        (
            ["simulator.params.cup_wall=0.02"],
            "simulator.params.cup_wall=0.02, nest_offset=0.027: cup1: a cup 0.1 m high",
        ),
        (
            ["simulator.params.settle_min_seconds=3"],
            "simulator.params.settle_min_seconds=3.0 must not exceed settle_max_seconds=2.0",
        ),
        (
            ["simulator.params.contact_distance=0.01"],
            "simulator.params.contact_distance=0.01: must be under 0.005 m, the distance at which PhysX",
        ),
    ],
    ids=[
        "ompl-steps",
        "ompl-detour",
        "planner-time",
        "symk-plans",
        "symk-search",
        "kde-candidates",
        "kde-bandwidth",
        "bfgs-weight",
        "bfgs-nan",
        "primitive-argument",
        "posture-arm-joint",
        "posture-unknown-joint",
        "primitive-negative",
        "sapien-cup-design",
        "sapien-settle",
        "sapien-contact",
    ],
)
def test_a_component_parameter_out_of_range_is_one_line_naming_it(tmp_path, settings, message):
    run = tampkit("+robot=kuka", "+scene=tray_a", "scene.cups=1", *settings, cwd=tmp_path)
    assert_clean_error(run, 2, f"tampkit: error: {message}")
    assert run.stderr.count("\n") == 1, run.stderr


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (
            ("movable: true", "movable: maybe"),
            "in scene/mine: scene.objects.cup1.movable: Value 'maybe' is not a valid bool",
        ),
        (("size: [0.40, 0.30, 0.02]", "size: big"), "in scene/mine: scene.objects.tray.size: must be a list"),
        (("name: tray_a\n", ""), "scene.name: missing (docs/scenes.md lists a scene's keys)"),
        (("goal: ", "# goal: "), "scene.goal: missing (docs/scenes.md lists a scene's keys)"),
        (("  cup1:", "  Cup1:"), "scene.objects.Cup1: name 'Cup1': must be a lower-case PDDL name"),
    ],
    ids=["bool", "list", "no-name", "no-goal", "upper-case-name"],
)
def test_a_wrong_or_missing_value_in_a_user_scene_is_one_line_naming_its_key(tmp_path, change, message):
    old, new = change
    assert old in TRAY_A
    conf = user_scene(tmp_path, "mine", TRAY_A.replace(old, new, 1))
    run = tampkit(
        "+robot=kuka", "+scene=mine", f"hydra.run.dir={tmp_path / 'run'}", f"--config-dir={conf}", cwd=tmp_path
    )
    assert_clean_error(run, 2, f"tampkit: error: {message}")
    assert run.stderr.count("\n") == 1, run.stderr


def test_a_component_parameter_of_the_wrong_type_is_one_line_naming_it(tmp_path):
    run = tampkit("+robot=kuka", "+scene=tray_a", "planner.params.time_limit=fast", cwd=tmp_path)
    assert_clean_error(run, 2, "tampkit: error: planner.params.time_limit: Value 'fast' of type 'str' could not be")


def test_an_output_directory_that_cannot_be_made_is_one_line_naming_it(tmp_path):
    (tmp_path / "a_file").write_text("")
    run = tampkit("+robot=kuka", "+scene=tray_a", f"hydra.run.dir={tmp_path / 'a_file' / 'out'}", cwd=tmp_path)
    assert_clean_error(run, 2, f"tampkit: error: Not a directory: {tmp_path / 'a_file' / 'out'}")
    assert run.stderr.count("\n") == 1, run.stderr


def test_a_search_path_that_does_not_exist_is_one_line_naming_it(tmp_path):
    missing = tmp_path / "no-such-conf"
    run = tampkit("+robot=kuka", "+scene=tray_a", f"hydra.searchpath=[file://{missing}]", cwd=tmp_path)
    assert_clean_error(run, 2, f"tampkit: error: hydra.searchpath: {missing} does not exist")
    assert run.stderr.count("\n") == 1, run.stderr


def test_an_override_that_does_not_parse_is_one_line_with_how_to_quote_it(tmp_path):
    run = tampkit("+robot=kuka", "+scene=tray_a", "scene.goal=(above cup1 tray)", cwd=tmp_path)
    assert_clean_error(run, 2, "tampkit: error: scene.goal=(above cup1 tray): quote a value with spaces or parentheses")
    assert run.stderr.count("\n") == 1, run.stderr


def test_config_dir_may_go_between_overrides(tmp_path):
    conf = user_scene(tmp_path, "mine", TRAY_A)
    run = tampkit(
        "+robot=kuka",
        "--config-dir",
        str(conf),
        "+scene=mine",
        "scene.cups=1",
        "output.pictures=false",
        f"hydra.run.dir={tmp_path / 'run'}",
        cwd=tmp_path,
    )
    assert run.returncode == 0, run.stderr
    assert json.loads((tmp_path / "run" / "result.json").read_text())["status"] == "solved"


def test_a_config_dir_without_its_value_is_refused(tmp_path):
    run = tampkit("+robot=kuka", "+scene=tray_a", "--config-dir", cwd=tmp_path)
    assert_clean_error(run, 2, "argument --config-dir/-cd: expected one argument")
