"""Aggregating a Hydra multirun: every job's ``result.json`` into tables.

Each job writes ``result.json`` into its own output directory; when the sweep
ends, :class:`SweepSummary` reads them all from the sweep directory and writes
there, each as CSV and markdown:

* ``summary``: one row per job with its overrides, status, backtracks and times;
* ``table3``: the paper's Table 3 (backtracks, total time, outcome: ``individual``,
  ``nested`` or ``failed``) beside the paper's own numbers and the speed-up;
* ``table4``: the paper's Table 4 (seconds per stage) beside the paper's.

A job that died without writing its result still gets a row (status
``missing``), so no job's outcome is lost.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from hydra.experimental.callback import Callback
from omegaconf import DictConfig, OmegaConf

from tampkit.runner import RESULT_FILE

STAGES = ("symbolic", "geometry", "motion", "simulation", "total")

SUMMARY_COLUMNS = (
    "job",
    "overrides",
    "scene",
    "robot",
    "cups",
    "seed",
    "status",
    "outcome",
    "actions",
    "geometric_backtracks",
    "symbolic_backtracks",
    *(f"{stage}_s" for stage in STAGES),
    "reason",
)

# Table 3 of the paper: (tray, cups) -> (geometric backtracks, symbolic backtracks, total s, outcome) per
# reported run; its caption gives the outcomes (tray F, four cups: F_1 found no plan, F_2 placed the cups
# individually, F_3 nested one).
PAPER_TABLE3: dict[tuple[str, int], tuple[tuple[int, int, float, str], ...]] = {
    ("A", 1): ((0, 0, 6.01, "individual"),),
    ("A", 2): ((0, 0, 16.33, "individual"),),
    ("A", 3): ((0, 0, 27.51, "individual"),),
    ("A", 4): ((0, 0, 46.03, "individual"),),
    ("B", 1): ((1, 0, 11.17, "individual"),),
    ("B", 2): ((0, 0, 15.27, "individual"),),
    ("B", 3): ((0, 0, 28.46, "individual"),),
    ("B", 4): ((0, 0, 49.84, "individual"),),
    ("C", 1): ((0, 0, 5.95, "individual"),),
    ("C", 2): ((1, 0, 30.67, "individual"),),
    ("C", 3): ((1, 0, 55.29, "individual"),),
    ("C", 4): ((1, 0, 91.41, "individual"),),
    ("D", 1): ((0, 0, 5.87, "individual"),),
    ("D", 2): ((2, 0, 54.39, "individual"),),
    ("D", 3): ((1, 0, 70.35, "individual"),),
    ("D", 4): ((6, 1, 246.26, "nested"),),
    ("E", 1): ((0, 0, 6.27, "individual"),),
    ("E", 2): ((1, 0, 36.35, "individual"),),
    ("E", 3): ((1, 0, 61.47, "individual"),),
    ("E", 4): ((1, 0, 124.73, "individual"),),
    ("F", 1): ((0, 0, 6.40, "individual"),),
    ("F", 2): ((2, 0, 44.37, "individual"),),
    ("F", 3): ((1, 0, 59.13, "individual"),),
    ("F", 4): ((6, 4, 528.60, "failed"), (1, 0, 110.85, "individual"), (1, 1, 270.08, "nested")),
}


def paper_time(key: tuple[str, int], our_outcome: str) -> float | None:
    """The paper's time to set beside one of our runs on (tray, cups) ``key``: that of
    its run with the same outcome, else its fastest run; ``None`` where it has none."""
    runs = PAPER_TABLE3.get(key, ())
    same = [total for _, _, total, theirs in runs if theirs == our_outcome]
    return min(same or [total for _, _, total, _ in runs], default=None)


# Table 4 of the paper: (tray, cups) -> seconds for symbolic planning, geometry generation, path planning, total.
PAPER_TABLE4: dict[tuple[str, int], tuple[float, float, float, float]] = {
    ("A", 1): (0.02, 3.50, 2.49, 6.01),
    ("B", 1): (0.02, 6.20, 4.56, 11.17),
    ("D", 1): (0.02, 3.49, 2.36, 5.87),
    ("D", 2): (0.04, 40.09, 13.46, 54.39),
    ("D", 4): (0.92, 210.60, 34.74, 246.26),
}


def _overrides(job_dir: Path) -> str:
    path = job_dir / ".hydra" / "overrides.yaml"
    if not path.exists():
        return ""
    return " ".join(str(o) for o in OmegaConf.load(path))


def outcome(result: dict[str, Any]) -> str:
    """``failed`` unless solved; ``nested`` when the final state has a cup
    above another cup; ``individual`` otherwise."""
    if result["status"] != "solved" or not result["plan"]:
        return "failed"
    types = result.get("objects", {})
    for atom in result["plan"]["states"][-1]:
        words = atom.strip("()").split()
        if words[0] == "above" and len(words) == 3 and types.get(words[1]) == types.get(words[2]) == "cup":
            return "nested"
    return "individual"


def summary_row(job_dir: Path) -> dict[str, Any]:
    """One row of the summary for the job whose output directory is ``job_dir``."""
    row: dict[str, Any] = dict.fromkeys(SUMMARY_COLUMNS, "")
    row["job"] = job_dir.name
    row["overrides"] = _overrides(job_dir)
    result_path = job_dir / RESULT_FILE
    if not result_path.exists():
        row["status"] = "missing"
        row["outcome"] = "failed"
        row["reason"] = "the job wrote no result.json (it crashed or was killed)"
        return row
    result = json.loads(result_path.read_text())
    times, backtracks, plan = result["times"], result["backtracks"], result["plan"]
    row.update(
        scene=result["scene"],
        robot=result["robot"] or "",
        cups=sum(kind == "cup" for kind in result.get("objects", {}).values()),
        seed=result["seed"],
        status=result["status"],
        outcome=outcome(result),
        actions=len(plan["actions"]) if plan else "",
        geometric_backtracks=backtracks["geometric"],
        symbolic_backtracks=backtracks["symbolic"],
        **{f"{stage}_s": round(times[stage], 3) for stage in STAGES},
    )
    if result["status"] != "solved" and result["failures"]:
        last = result["failures"][-1]
        row["reason"] = f"{last['stage']}: {last['reason']}"
    return row


def _tray(row: dict[str, Any]) -> tuple[str, int] | None:
    scene = str(row["scene"])
    if not scene.startswith("tray_") or not row["cups"]:
        return None
    return scene.removeprefix("tray_").upper(), int(row["cups"])


def _tray_jobs(rows: Sequence[dict[str, Any]]) -> list[tuple[dict[str, Any], tuple[str, int]]]:
    """The jobs on tray scenes with their (tray, cups), in table order."""
    ordered = sorted(rows, key=lambda r: (str(r["robot"]), str(r["scene"]), str(r["cups"]), str(r["seed"])))
    return [(row, key) for row in ordered if (key := _tray(row)) is not None]


def _ratio(paper: float | None, ours: object) -> float | str:
    return round(paper / ours, 1) if paper and isinstance(ours, float) and ours > 0 else ""


def table3_rows(rows: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """Table 3: per job on a tray scene, ours beside the paper's. ``speedup`` is
    the paper's time (:func:`paper_time`) over our whole run's; ``planning_s`` and
    ``planning_speedup`` leave out our physics check (the simulation stage),
    which the paper's system did not have: its total is symbolic planning,
    geometry and path planning (its Table 4)."""
    table = []
    for row, key in _tray_jobs(rows):
        paper = PAPER_TABLE3.get(key, ())
        paper_total = paper_time(key, row["outcome"])
        total = row["total_s"]
        planning = round(total - row["simulation_s"], 3) if isinstance(total, float) else ""
        table.append(
            {
                "robot": row["robot"],
                "tray": key[0],
                "cups": key[1],
                "seed": row["seed"],
                "geometric_backtracks": row["geometric_backtracks"],
                "symbolic_backtracks": row["symbolic_backtracks"],
                "total_s": total,
                "outcome": row["outcome"],
                "paper_backtracks": " / ".join(f"{g},{s}" for g, s, _, _ in paper),
                "paper_total_s": " / ".join(f"{t:.2f}" for _, _, t, _ in paper),
                "speedup": _ratio(paper_total, total),
                "planning_s": planning,
                "planning_speedup": _ratio(paper_total, planning),
            }
        )
    return table


def table4_rows(rows: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """Table 4: seconds per stage per job on a tray scene, with the paper's where it reported them."""
    table = []
    for row, key in _tray_jobs(rows):
        entry = {"robot": row["robot"], "tray": key[0], "cups": key[1], "seed": row["seed"]}
        entry.update({stage: row[f"{stage}_s"] for stage in STAGES})
        paper = PAPER_TABLE4.get(key) or ("", "", "", "")
        entry["paper_symbolic"], entry["paper_geometry"], entry["paper_motion"], entry["paper_total"] = paper
        table.append(entry)
    return table


def write_table(rows: Sequence[dict[str, Any]], columns: Sequence[str], stem: Path) -> None:
    """Write ``rows`` as ``stem.csv`` and ``stem.md``."""
    with stem.with_suffix(".csv").open("w", newline="") as stream:
        writer = csv.DictWriter(stream, fieldnames=list(columns))
        writer.writeheader()
        writer.writerows(rows)
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(str(row[c]).replace("|", "\\|") for c in columns) + " |" for row in rows]
    stem.with_suffix(".md").write_text("\n".join(lines) + "\n")


def summarise(sweep_dir: Path) -> list[dict[str, Any]]:
    """Write the summary, Table 3 and Table 4 for every job directory of a sweep."""
    job_dirs = sorted(
        (p for p in sweep_dir.iterdir() if p.is_dir() and (p / ".hydra").is_dir()),
        key=lambda p: (len(p.name), p.name),
    )
    rows = [summary_row(d) for d in job_dirs]
    write_table(rows, SUMMARY_COLUMNS, sweep_dir / "summary")
    table3 = table3_rows(rows)
    if table3:
        write_table(table3, list(table3[0]), sweep_dir / "table3")
        table4 = table4_rows(rows)
        write_table(table4, list(table4[0]), sweep_dir / "table4")
    return rows


class SweepSummary(Callback):
    """Hydra callback writing the sweep's tables when a multirun ends."""

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        sweep_dir = Path(config.hydra.sweep.dir)
        if sweep_dir.is_dir():
            rows = summarise(sweep_dir)
            print(f"tampkit: {len(rows)} jobs summarised in {sweep_dir / 'summary.md'}")
