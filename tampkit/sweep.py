"""Aggregating a Hydra multirun: every job's ``result.json`` into tables.

Each job writes ``result.json`` into its own output directory; when the sweep
ends, :class:`SweepSummary` reads them all from the sweep directory and writes
there, each as CSV and markdown:

* ``summary``: one row per job with its overrides, status, backtracks and times;
* ``table3``: the paper's Table 3 (backtracks, total time, outcome: ``individual``,
  ``nested`` or ``failed``) beside the paper's own numbers and outcomes, and the speed-up;
* ``table4``: the paper's Table 4 (seconds per stage) beside the paper's.

``table3`` and ``table4`` are written only where some job ran on a tray scene.
Settings that the sweep varies (or, for the backtracking limits, sets) get columns
of their own in all three (:func:`setting_keys`), so that jobs differing only in
them can be told apart. A job that died without writing its result still gets a
row (status ``missing``), so no job's outcome is lost.
"""

from __future__ import annotations

import csv
import json
import re
import sys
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

# The backtracking limits, from each job's composed config: config key -> column.
LIMIT_COLUMNS = {"backtrack.geometric": "geometric_limit", "backtrack.symbolic": "symbolic_limit"}

# Override keys whose values the tables show in columns of their own already.
SHOWN_KEYS = frozenset({"robot", "scene", "scene.cups", "seed"})

# What each table written holds, for the sweep's last line.
TABLE_TITLES = {"summary": "summary", "table3": "table3 (the paper's Table 3)", "table4": "table4 (time per stage)"}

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


def _overrides(job_dir: Path) -> list[str]:
    """The job's command-line overrides, as Hydra saved them, with booleans as
    they are typed (Hydra's sweeper writes ``output.pictures=false`` as ``False``)."""
    path = job_dir / ".hydra" / "overrides.yaml"
    saved = [str(o) for o in OmegaConf.load(path)] if path.exists() else []
    return [re.sub(r"=(True|False)$", lambda match: f"={match.group(1).lower()}", o) for o in saved]


def override_values(overrides: Sequence[str]) -> dict[str, str]:
    """Config key -> value for each ``key=value`` override (``+``/``++``/``~`` prefixes dropped)."""
    pairs = (override.split("=", 1) for override in overrides if "=" in override)
    return {key.lstrip("+~"): value for key, value in pairs}


def job_limits(job_dir: Path) -> dict[str, Any]:
    """The job's backtracking limits as its composed config (``.hydra/config.yaml``) has them."""
    path = job_dir / ".hydra" / "config.yaml"
    if not path.exists():
        return {}
    config = OmegaConf.load(path)
    values = {key: OmegaConf.select(config, key, default=None) for key in LIMIT_COLUMNS}
    return {key: value for key, value in values.items() if value is not None}


def setting_keys(overrides: Sequence[dict[str, str]], limits: Sequence[dict[str, Any]]) -> list[str]:
    """The config keys that get columns, given each job's :func:`override_values`
    and :func:`job_limits`: a backtracking limit where some job overrides it or the
    jobs' limits differ; any other overridden key whose value differs between
    jobs, but those whose values the tables show already (:data:`SHOWN_KEYS`)."""
    keys = [
        key
        for key in LIMIT_COLUMNS
        if any(key in job for job in overrides) or len({str(job.get(key)) for job in limits}) > 1
    ]
    overridden = dict.fromkeys(key for job in overrides for key in job)
    keys += [
        key
        for key in overridden
        if key not in SHOWN_KEYS and key not in LIMIT_COLUMNS and len({job.get(key, "") for job in overrides}) > 1
    ]
    return keys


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
    overrides = _overrides(job_dir)
    row["overrides"] = " ".join(overrides)
    try:
        row.update(_result_fields(json.loads((job_dir / RESULT_FILE).read_text()), overrides))
    except (OSError, ValueError, KeyError, TypeError) as error:
        if isinstance(error, FileNotFoundError):
            reason = "the job wrote no result.json (it crashed or was killed)"
        else:
            reason = f"its result.json cannot be read ({type(error).__name__}: {error})"
        row.update(status="missing", outcome="failed", reason=reason)
    return row


def _result_fields(result: dict[str, Any], overrides: list[str]) -> dict[str, Any]:
    """A job's row from its ``result.json`` document; a key it lacks raises :class:`KeyError`."""
    times, backtracks, plan, objects = result["times"], result["backtracks"], result["plan"], result.get("objects", {})
    fields = {
        "scene": result["scene"],
        "robot": result["robot"] or "",
        # a job refused before its scene was built has no objects: the cups it asked for
        "cups": sum(kind == "cup" for kind in objects.values())
        if objects
        else override_values(overrides).get("scene.cups", ""),
        "seed": result["seed"],
        "status": result["status"],
        "outcome": outcome(result),
        "actions": len(plan["actions"]) if plan else "",
        "geometric_backtracks": backtracks["geometric"],
        "symbolic_backtracks": backtracks["symbolic"],
        **{f"{stage}_s": round(times[stage], 3) for stage in STAGES},
    }
    if result["status"] != "solved" and result["failures"]:
        last = result["failures"][-1]
        fields["reason"] = f"{last['stage']}: {last['reason']}"
    return fields


def _tray(row: dict[str, Any]) -> tuple[str, int] | None:
    scene = str(row["scene"])
    if not scene.startswith("tray_") or not row["cups"]:
        return None
    return scene.removeprefix("tray_").upper(), int(row["cups"])


def _tray_jobs(rows: Sequence[dict[str, Any]]) -> list[tuple[dict[str, Any], tuple[str, int]]]:
    """The jobs on tray scenes with their (tray, cups), in table order."""
    ordered = sorted(rows, key=lambda r: (str(r["robot"]), str(r["scene"]), _numeric(r["cups"]), _numeric(r["seed"])))
    return [(row, key) for row in ordered if (key := _tray(row)) is not None]


def _numeric(value: object) -> tuple[int, str]:
    """A sort key that puts numbers in numeric order (2 before 10), anything else after them."""
    text = str(value)
    return (int(text), "") if text.lstrip("-").isdigit() else (sys.maxsize, text)


def _ratio(paper: float | None, ours: object) -> float | str:
    return round(paper / ours, 1) if paper and isinstance(ours, float) and ours > 0 else ""


def _job_columns(row: dict[str, Any], key: tuple[str, int], settings: Sequence[str]) -> dict[str, Any]:
    """The columns naming a job in Table 3 and Table 4: robot, tray, cups, seed and the sweep's ``settings``."""
    return {"robot": row["robot"], "tray": key[0], "cups": key[1], "seed": row["seed"], **{c: row[c] for c in settings}}


def table3_rows(rows: Sequence[dict[str, Any]], settings: Sequence[str] = ()) -> list[dict[str, Any]]:
    """Table 3: per job on a tray scene, ours beside the paper's, with the
    ``settings`` columns of the summary rows. ``speedup`` is the paper's time
    (:func:`paper_time`) over our whole run's; ``planning_s`` and
    ``planning_speedup`` leave out our physics check (the simulation stage),
    which the paper's system did not have: its total is symbolic planning,
    geometry and path planning (its Table 4). A run that found no plan has no
    speed-up: its time is not that of a solution."""
    table = []
    for row, key in _tray_jobs(rows):
        paper = PAPER_TABLE3.get(key, ())
        paper_total = paper_time(key, row["outcome"]) if row["outcome"] != "failed" else None
        total = row["total_s"]
        planning = round(total - row["simulation_s"], 3) if isinstance(total, float) else ""
        table.append(
            {
                **_job_columns(row, key, settings),
                "geometric_backtracks": row["geometric_backtracks"],
                "symbolic_backtracks": row["symbolic_backtracks"],
                "total_s": total,
                "outcome": row["outcome"],
                "paper_backtracks": " / ".join(f"{g},{s}" for g, s, _, _ in paper),
                "paper_total_s": " / ".join(f"{t:.2f}" for _, _, t, _ in paper),
                "paper_outcome": " / ".join(theirs for _, _, _, theirs in paper),
                "speedup": _ratio(paper_total, total),
                "planning_s": planning,
                "planning_speedup": _ratio(paper_total, planning),
            }
        )
    return table


def table4_rows(rows: Sequence[dict[str, Any]], settings: Sequence[str] = ()) -> list[dict[str, Any]]:
    """Table 4: seconds per stage per job on a tray scene, with its outcome and
    the ``settings`` columns of the summary rows, beside the paper's seconds
    where it reported them."""
    table = []
    for row, key in _tray_jobs(rows):
        entry = {**_job_columns(row, key, settings), "outcome": row["outcome"]}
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


def summarise(sweep_dir: Path) -> dict[str, list[dict[str, Any]]]:
    """Write the summary, and Table 3 and Table 4 where some job ran on a tray
    scene, for every job directory of a sweep; return each table written, by
    name (``summary``, ``table3``, ``table4``), with its rows."""
    job_dirs = sorted(
        (p for p in sweep_dir.iterdir() if p.is_dir() and (p / ".hydra").is_dir()),
        key=lambda p: (len(p.name), p.name),
    )
    overrides = [override_values(_overrides(d)) for d in job_dirs]
    limits = [job_limits(d) for d in job_dirs]
    keys = setting_keys(overrides, limits)
    settings = [LIMIT_COLUMNS.get(key, key) for key in keys]
    rows = []
    for job_dir, overridden, limit in zip(job_dirs, overrides, limits, strict=True):
        row = summary_row(job_dir)
        values = {**overridden, **limit}
        row.update({column: values.get(key, "") for key, column in zip(keys, settings, strict=True)})
        rows.append(row)
    after_seed = SUMMARY_COLUMNS.index("seed") + 1
    write_table(rows, [*SUMMARY_COLUMNS[:after_seed], *settings, *SUMMARY_COLUMNS[after_seed:]], sweep_dir / "summary")
    tables = {"summary": rows}
    table3 = table3_rows(rows, settings)
    if table3:
        tables.update(table3=table3, table4=table4_rows(rows, settings))
        for name in ("table3", "table4"):
            write_table(tables[name], list(tables[name][0]), sweep_dir / name)
    return tables


def sweep_line(tables: dict[str, list[dict[str, Any]]], sweep_dir: Path) -> str:
    """The sweep's last line: how many jobs, and which of :func:`summarise`'s ``tables`` are where."""
    jobs = len(tables["summary"])
    titles = [TABLE_TITLES[name] for name in tables]
    named = titles[0] if len(titles) == 1 else f"{', '.join(titles[:-1])} and {titles[-1]}"
    return f"tampkit: {jobs} job{'s' if jobs != 1 else ''}: {named}, as .md and .csv, in {sweep_dir}/"


failed_jobs: list[str] = []
"""The jobs of this process's last sweep that ended in error or wrote no result
(the ``tampkit`` command exits with :attr:`ExitCode.ERROR` when there are any)."""


class SweepSummary(Callback):
    """Hydra callback writing the sweep's tables when a multirun ends."""

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        """Write the tables into the sweep directory and print where they are,
        and which jobs ended in error."""
        sweep_dir = Path(config.hydra.sweep.dir)
        if not sweep_dir.is_dir():
            return
        tables = summarise(sweep_dir)
        print(sweep_line(tables, sweep_dir))
        failed_jobs[:] = [str(row["job"]) for row in tables["summary"] if row["status"] in ("error", "missing")]
        if failed_jobs:
            jobs = f"job{'s' if len(failed_jobs) > 1 else ''} {', '.join(failed_jobs)}"
            print(f"tampkit: {jobs} ended in error (see summary.md)", file=sys.stderr)
