"""Aggregating a Hydra multirun: every job's ``result.json`` into one table.

Each job writes ``result.json`` into its own output directory; when the sweep
ends, :class:`SweepSummary` globs the sweep directory and writes
``summary.csv`` and ``summary.md`` there. A job that died without writing its
result still gets a row (status ``missing``), so no job's outcome is lost.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Any

from hydra.experimental.callback import Callback
from omegaconf import DictConfig, OmegaConf

from tampkit.runner import RESULT_FILE

COLUMNS = (
    "job",
    "overrides",
    "scene",
    "robot",
    "seed",
    "status",
    "actions",
    "geometric_backtracks",
    "symbolic_backtracks",
    "symbolic_s",
    "geometry_s",
    "motion_s",
    "simulation_s",
    "total_s",
    "reason",
)


def _overrides(job_dir: Path) -> str:
    path = job_dir / ".hydra" / "overrides.yaml"
    if not path.exists():
        return ""
    overrides = OmegaConf.load(path)
    return " ".join(str(o) for o in overrides)


def summary_row(job_dir: Path) -> dict[str, Any]:
    """One row of the summary for the job whose output directory is ``job_dir``."""
    row: dict[str, Any] = dict.fromkeys(COLUMNS, "")
    row["job"] = job_dir.name
    row["overrides"] = _overrides(job_dir)
    result_path = job_dir / RESULT_FILE
    if not result_path.exists():
        row["status"] = "missing"
        row["reason"] = "the job wrote no result.json (it crashed or was killed)"
        return row
    result = json.loads(result_path.read_text())
    times, backtracks, plan = result["times"], result["backtracks"], result["plan"]
    row.update(
        scene=result["scene"],
        robot=result["robot"] or "",
        seed=result["seed"],
        status=result["status"],
        actions=len(plan["actions"]) if plan else "",
        geometric_backtracks=backtracks["geometric"],
        symbolic_backtracks=backtracks["symbolic"],
        **{f"{stage}_s": round(times[stage], 3) for stage in ("symbolic", "geometry", "motion", "simulation", "total")},
    )
    if result["status"] != "solved" and result["failures"]:
        last = result["failures"][-1]
        row["reason"] = f"{last['stage']}: {last['reason']}"
    return row


def summarise(sweep_dir: Path) -> list[dict[str, Any]]:
    """Write ``summary.csv`` and ``summary.md`` for every job directory of a sweep."""
    job_dirs = sorted(
        (p for p in sweep_dir.iterdir() if p.is_dir() and (p / ".hydra").is_dir()),
        key=lambda p: (len(p.name), p.name),
    )
    rows = [summary_row(d) for d in job_dirs]
    with (sweep_dir / "summary.csv").open("w", newline="") as stream:
        writer = csv.DictWriter(stream, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows(rows)
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    lines += ["| " + " | ".join(str(row[c]).replace("|", "\\|") for c in COLUMNS) + " |" for row in rows]
    (sweep_dir / "summary.md").write_text("\n".join(lines) + "\n")
    return rows


class SweepSummary(Callback):
    """Hydra callback writing the sweep's summary when a multirun ends."""

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        sweep_dir = Path(config.hydra.sweep.dir)
        if sweep_dir.is_dir():
            rows = summarise(sweep_dir)
            print(f"tampkit: {len(rows)} jobs summarised in {sweep_dir / 'summary.md'}")
