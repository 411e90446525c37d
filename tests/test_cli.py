"""The ``tampkit`` command as a user runs it: exit codes, messages, result files, sweeps."""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

import pytest
from fake_plugin import FAKE_OVERRIDES

TESTS = Path(__file__).parent
TAMPKIT = [sys.executable, "-c", "from tampkit.cli import main; main()"]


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
    assert "progress" in run.stdout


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
    assert run.returncode == 0, run.stderr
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
