"""The whole pipeline with the real built-in components: KDE, Fast Downward, BFGS, OMPL and SAPIEN."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from tampkit import testing
from tampkit.model import Atom, PrimitiveKind
from tampkit.results import RunStatus

QUIET = ["output.pictures=false", "output.animation=false"]


def test_two_cups_onto_the_empty_tray_with_motion_and_physics(tmp_path):
    result = testing.run(["+robot=kuka", "+scene=tray_a", "scene.cups=2", *QUIET], output_dir=tmp_path)
    assert result.status is RunStatus.SOLVED, result.summary()
    plan = result.symbolic_plan
    final = plan.states[-1]
    for cup in ("cup1", "cup2"):
        assert Atom("above", (cup, "tray")) in final and Atom("touching", (cup, "tray")) in final
        assert Atom("touching", (cup, "table")) not in final
    assert Atom("touching", ("cup1", "cup2")) not in final
    steps = result.geometric_plan.steps
    tray = result.geometric_plan.initial["tray"].position
    for step in steps:
        if step.primitive.kind is not PrimitiveKind.NONE:
            assert step.trajectory is not None and len(step.trajectory.waypoints) >= 2
        if step.primitive.kind is PrimitiveKind.GRASP:
            assert step.grasp is not None
    for cup in ("cup1", "cup2"):
        x, y, z = steps[-1].state[cup].position
        assert abs(x - tray[0]) < 0.2 and abs(y - tray[1]) < 0.15 and z == pytest.approx(tray[2] + 0.02, abs=0.01)
    times = json.loads((tmp_path / "result.json").read_text())["times"]
    assert all(times[stage] > 0 for stage in ("symbolic", "geometry", "motion", "simulation"))


@pytest.mark.slow
def test_the_same_seed_gives_the_same_plan(tmp_path):
    def plan(run: str) -> dict:
        out = tmp_path / run
        subprocess.run(
            [
                sys.executable,
                "-c",
                "from tampkit.cli import console_main; console_main()",
                "+robot=kuka",
                "+scene=tray_c",
                "scene.cups=2",
                "seed=5",
                *QUIET,
                f"hydra.run.dir={out}",
            ],
            check=True,
            capture_output=True,
            timeout=300,
        )
        return json.loads((out / "result.json").read_text())["plan"]

    assert plan("first") == plan("second")


def test_a_run_plans_the_same_whatever_ran_before_it_in_the_process(monkeypatch):
    from tampkit_plugins.ompl import planning

    sampled = []
    real = planning.JointSpacePlanner._planned

    def counting(self, *args, **kwargs):
        sampled.append(1)
        return real(self, *args, **kwargs)

    monkeypatch.setattr(planning.JointSpacePlanner, "_planned", counting)

    def plan(seed: int) -> dict:
        overrides = ["+robot=justin", "+scene=tray_b", "scene.cups=1", f"seed={seed}", *QUIET]
        result = testing.run(overrides, plugins={})
        assert result.status is RunStatus.SOLVED, result.summary()
        return result.to_dict()["plan"]

    first = plan(0)
    assert sampled, "tray B's cup needs a sampled (OMPL) motion, or this test shows nothing"
    plan(3)
    assert plan(0) == first
