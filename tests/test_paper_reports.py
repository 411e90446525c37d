"""``tampkit-paper`` end to end: the report files and the paper's targets."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

PAPER_ERRORS = {"above": 24, "touching": 32}
PAPER_TABLE2 = {"a": 0.989, "b": 0.977, "c": 0.941, "d": 0.887}


def _run(report: str, directory: Path) -> None:
    command = [sys.executable, "-c", "from tampkit_plugins.paper.app import main; main()"]
    subprocess.run([*command, f"report={report}", f"hydra.run.dir={directory}"], check=True, capture_output=True)


@pytest.mark.slow
def test_crossval_writes_the_confusion_matrices_with_no_more_errors_than_the_paper(tmp_path: Path) -> None:
    _run("crossval", tmp_path)
    result = json.loads((tmp_path / "crossval.json").read_text())
    assert result["threshold"] == 0.8
    for name, limit in PAPER_ERRORS.items():
        matrix = result["predicates"][name]
        assert set(matrix) == {"tp", "fn", "fp", "tn"}
        assert matrix["fn"] + matrix["fp"] <= limit


@pytest.mark.slow
def test_table2_reaches_the_papers_probabilities_and_draws_figure_5(tmp_path: Path) -> None:
    _run("table2", tmp_path)
    states = json.loads((tmp_path / "table2.json").read_text())["states"]
    for label, paper in PAPER_TABLE2.items():
        assert states[label]["goal"].startswith("(and")
        assert states[label]["probability"] >= paper
        assert (tmp_path / f"figure5_{label}.png").stat().st_size > 0


def test_heatmaps_of_figure_3_peak_where_their_conjunctions_can_hold(tmp_path: Path) -> None:
    _run("heatmap", tmp_path)
    maps = json.loads((tmp_path / "heatmap.json").read_text())["maps"]
    assert set(maps) == {"b", "c", "d"}
    assert all(entry["max"] >= 0.8 for entry in maps.values())  # somewhere each conjunction holds
    assert maps["c"]["max"] <= maps["b"]["max"]  # (c) is (b) and more: a product of more factors
    for entry in maps.values():
        assert (tmp_path / entry["file"]).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_table1_classifies_every_atom_correctly(tmp_path: Path) -> None:
    _run("table1", tmp_path)
    states = json.loads((tmp_path / "table1.json").read_text())["states"]
    holds = {
        "a": [1, 1, 1, 1, 0, 0],
        "b": [1, 0, 0, 0, 0, 0],
        "c": [1, 0, 1, 1, 0, 1],
        "d": [1, 0, 1, 1, 1, 1],
    }
    for label, expected in holds.items():
        assert [int(p >= 0.8) for p in states[label].values()] == expected


@pytest.mark.parametrize(
    ("settings", "message"),
    [
        (["report=heatmap", "report.cup=mug"], "report.cup='mug': tray_a has no such object (objects: table, tray,"),
        (["report=heatmap", "+report.poses.mug=[0, 0, 0]"], "report.poses.mug='mug': tray_a has no such object"),
        (["report=table1", "report.atoms=['(above mug tray)']"], "report.atoms: (above mug tray): no predicate"),
        (
            ["report=table2", "report.goals.a='(and (above cup tray) (touching cup'"],
            "report.goals.a: '(' at line 1, column 23 is never closed",
        ),
        (
            ["report=table2", "report.goals.a='(or (above cup tray) (touching cup tray))'"],
            "report.goals.a: expected an atom or (not atom) at line 1, column 1",
        ),
    ],
    ids=["heatmap-cup", "heatmap-pose", "table1-atom", "table2-unclosed", "table2-or"],
)
def test_a_report_naming_what_its_scene_lacks_is_one_line(tmp_path: Path, settings: list[str], message: str) -> None:
    command = [sys.executable, "-c", "from tampkit_plugins.paper.app import main; main()", *settings]
    run = subprocess.run([*command, f"hydra.run.dir={tmp_path}"], capture_output=True, text=True)
    assert run.returncode == 2 and "Traceback" not in run.stderr, run.stderr
    assert run.stderr.startswith(f"tampkit-paper: error: {message}") and run.stderr.count("\n") == 1
