"""The report worker: the process that draws each run's pictures and animation."""

from __future__ import annotations

import os
import pickle
import sys

import fake_plugin
import numpy as np
import pytest
from fake_plugin import FAKE_OVERRIDES
from PIL import Image
from tampkit_plugins.report import client
from tampkit_plugins.report.heatmaps import plan_heatmaps
from tampkit_plugins.report.pictures import draw_plan

from tampkit import hookimpl, testing
from tampkit.results import RunStatus, StageReport


@pytest.fixture
def fresh_worker():
    """No report worker before the test, and none left after it."""
    _stop_worker()
    yield
    _stop_worker()


def _stop_worker() -> None:
    """Stop this process's report worker, as the interpreter's exit does."""
    if client.worker.current is not None:
        client.worker.current.stop()
        assert client.worker.current.process.returncode is not None  # ended and reaped


def test_the_worker_draws_the_same_pictures_as_this_process(tmp_path, fresh_worker):
    overrides = [*FAKE_OVERRIDES, "output.heatmaps=true", "output.animation=false"]
    result = testing.run(overrides, plugins={"fake": fake_plugin}, output_dir=tmp_path / "worker")
    scene = testing.scene(overrides)
    heatmaps = plan_heatmaps(fake_plugin.FakePredicates(None), scene, result.geometric_plan, result.symbolic_plan)
    here = draw_plan(scene, result.geometric_plan, tmp_path / "here", heatmaps)
    assert [p.name for p in here] == sorted(p.name for p in (tmp_path / "worker" / "pictures").iterdir())
    for path in here:
        drawn = np.asarray(Image.open(tmp_path / "worker" / "pictures" / path.name))
        np.testing.assert_array_equal(drawn, np.asarray(Image.open(path)))


def test_one_worker_serves_every_run_of_a_process(tmp_path, fresh_worker):
    pids = []
    for run in ("a", "b"):
        testing.run(FAKE_OVERRIDES, plugins={"fake": fake_plugin}, output_dir=tmp_path / run)
        pids.append(client.worker.current.process.pid)
        assert (tmp_path / run / "plan.html").exists() and (tmp_path / run / "pictures" / "final.png").exists()
    assert pids[0] == pids[1]


def test_a_drawing_failure_is_one_warning_and_the_run_stands(tmp_path, capsys, fresh_worker):
    (tmp_path / "pictures").write_text("a file where the pictures' folder goes")
    result = testing.run(FAKE_OVERRIDES, plugins={"fake": fake_plugin}, output_dir=tmp_path)
    assert result.status is RunStatus.SOLVED and (tmp_path / "result.json").exists()
    assert (tmp_path / "plan.html").exists()  # the other output is still written
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("tampkit: warning: could not write the pictures: FileExistsError")


class WorkerKiller:
    """Kills the report worker while the run plans."""

    @hookimpl
    def tampkit_on_stage_end(self, report: StageReport) -> None:
        if client.worker.current is not None and client.worker.current.process.poll() is None:
            client.worker.current.process.kill()


def test_a_lost_worker_is_one_warning_and_the_next_run_has_a_new_one(tmp_path, capsys, fresh_worker):
    plugins = {"fake": fake_plugin, "killer": WorkerKiller()}
    result = testing.run(FAKE_OVERRIDES, plugins=plugins, output_dir=tmp_path / "killed")
    assert result.status is RunStatus.SOLVED and (tmp_path / "killed" / "result.json").exists()
    assert capsys.readouterr().err == "tampkit: warning: the report worker ended (killed by SIGKILL)\n"
    assert client.worker.current.process.returncode is not None  # reaped
    testing.run(FAKE_OVERRIDES, plugins={"fake": fake_plugin}, output_dir=tmp_path / "next")
    assert (tmp_path / "next" / "plan.html").exists() and capsys.readouterr().err == ""


def test_a_worker_that_cannot_start_is_one_warning(tmp_path, capsys, fresh_worker, monkeypatch):
    monkeypatch.setattr(sys, "executable", str(tmp_path / "no-python"))
    result = testing.run(FAKE_OVERRIDES, plugins={"fake": fake_plugin}, output_dir=tmp_path)
    assert result.status is RunStatus.SOLVED and (tmp_path / "result.json").exists()
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("tampkit: warning: could not start the report worker")
    assert lines[0].endswith("; no pictures") and (tmp_path / "plan.html").exists()


def test_the_worker_ends_when_its_input_closes(fresh_worker):
    worker = client.worker()
    assert worker.process.stdin is not None
    worker.process.stdin.close()
    assert worker.process.wait(timeout=30) == 0


def test_a_failed_run_draws_nothing_and_leaves_the_worker_idle(tmp_path, fresh_worker):
    overrides = [*FAKE_OVERRIDES, "++planner.params.plans=0"]
    result = testing.run(overrides, plugins={"fake": fake_plugin}, output_dir=tmp_path)
    assert result.geometric_plan is None
    assert not (tmp_path / "pictures").exists() and not (tmp_path / "plan.html").exists()
    assert client.worker.current.alive  # for the next run of the process


def test_the_worker_runs_at_a_lower_priority_than_the_run(tmp_path, fresh_worker):
    testing.run(FAKE_OVERRIDES, plugins={"fake": fake_plugin}, output_dir=tmp_path)
    ours = os.getpriority(os.PRIO_PROCESS, 0)
    assert os.getpriority(os.PRIO_PROCESS, client.worker.current.process.pid) == min(ours + client.WORKER_NICENESS, 19)


def test_a_job_that_does_not_pickle_is_one_warning_and_the_worker_serves_the_next_run(
    tmp_path, capsys, fresh_worker, monkeypatch
):
    def refuse(job):
        raise pickle.PicklingError("scripted")

    with monkeypatch.context() as patch:
        patch.setattr(client.pickle, "dumps", refuse)
        result = testing.run(FAKE_OVERRIDES, plugins={"fake": fake_plugin}, output_dir=tmp_path / "refused")
    assert result.status is RunStatus.SOLVED and (tmp_path / "refused" / "plan.html").exists()
    lines = capsys.readouterr().err.splitlines()
    assert lines == ["tampkit: warning: could not write the pictures: PicklingError: scripted"]
    testing.run(FAKE_OVERRIDES, plugins={"fake": fake_plugin}, output_dir=tmp_path / "next")
    assert (tmp_path / "next" / "pictures" / "final.png").exists() and capsys.readouterr().err == ""


def test_a_run_that_fails_after_the_geometry_still_draws_its_last_plan(tmp_path, fresh_worker):
    overrides = [*FAKE_OVERRIDES, "++motion.params.fail_first=100", "backtrack.geometric=0", "backtrack.symbolic=0"]
    result = testing.run(overrides, plugins={"fake": fake_plugin}, output_dir=tmp_path)
    assert result.status is RunStatus.NO_PLAN and result.geometric_plan is not None
    assert (tmp_path / "pictures" / "final.png").exists() and (tmp_path / "plan.html").exists()
