"""The paper's experiment (Section 5, Table 3) timed end to end, and the whole-process time.

For every tray scene and cup count it runs the full pipeline (classification,
Fast Downward, BFGS geometry, OMPL motion, SAPIEN simulation) in this process,
as ``tampkit +robot=ROBOT +scene=tray_X scene.cups=N`` would, and prints our
total time (the run's ``times.total``: interpreter start-up, config
composition and component set-up excluded) beside the paper's Table 3 time and
the ratio (each scenario run ``--repeats`` times; the run of median total time is
reported, with the spread, since a single run on a shared machine can be slowed
by a hiccup of the machine), the ratio for planning alone (our total less the SAPIEN physics
check, which the paper's system did not have: its total is symbolic planning,
geometry and path planning), and the time with composition and set-up included. It then times
whole ``tampkit`` processes for tray A with one cup
(the figure to set beside PDDLStream's 1.0 to 1.4 s for its one-object Kuka
kitchen problem on this kind of machine). The last line is JSON.

    python benchmarks/bench_pipeline.py [--robot kuka] [--trays a,b,c,d,e,f] [--cups 1,2,3,4]
        [--repeats 3] [--processes 3]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from tampkit import testing
from tampkit.sweep import outcome, paper_time

TARGET_SPEEDUP = 30.0

CONSOLE_SCRIPT = "import tampkit.cli as cli; getattr(cli, 'console_main', cli.main)()"
"""What the ``tampkit`` script runs (older checkouts have only ``main``)."""


def scenario(robot: str, tray: str, cups: int, seed: int) -> dict[str, object]:
    """One run of the pipeline; its outcome, backtracks, times and ratio to the paper."""
    started = time.perf_counter()
    result = testing.run(
        [f"+robot={robot}", f"+scene=tray_{tray}", f"scene.cups={cups}", f"seed={seed}"],
        plugins={},
    )
    with_setup = time.perf_counter() - started
    document = result.to_dict()
    paper = paper_time((tray.upper(), cups), outcome(document))
    assert paper is not None, f"the paper reports no time for tray {tray.upper()} with {cups} cups"
    total = result.times.total
    planning = total - result.times.simulation
    return {
        "tray": tray.upper(),
        "cups": cups,
        "status": result.status.value,
        "outcome": outcome(document),
        "geometric_backtracks": result.geometric_backtracks,
        "symbolic_backtracks": result.symbolic_backtracks,
        "times": {k: round(v, 3) for k, v in result.times.to_dict().items()},
        "with_setup_s": round(with_setup, 3),
        "paper_total_s": paper,
        "speedup": round(paper / total, 1),
        "planning_speedup": round(paper / planning, 1),
        "meets_target": result.status.value == "solved" and paper / total >= TARGET_SPEEDUP,
        "planning_meets_target": result.status.value == "solved" and paper / planning >= TARGET_SPEEDUP,
    }


def repeated(robot: str, tray: str, cups: int, seed: int, repeats: int) -> dict[str, object]:
    """The run of median total time out of ``repeats`` runs of one scenario, with every run's
    total and the outcomes seen (one: the same seed gives the same plan in every run)."""
    runs = sorted((scenario(robot, tray, cups, seed) for _ in range(repeats)), key=lambda r: r["times"]["total"])
    median = dict(runs[(len(runs) - 1) // 2])
    median["totals_s"] = [r["times"]["total"] for r in runs]
    median["outcomes"] = sorted({str(r["outcome"]) for r in runs})
    return median


def whole_process(robot: str, repeats: int) -> list[float]:
    """Wall-clock seconds of complete ``tampkit`` processes for tray A with one cup."""
    seconds = []
    with tempfile.TemporaryDirectory() as directory:
        for index in range(repeats):
            started = time.perf_counter()
            subprocess.run(
                [
                    sys.executable,
                    "-c",
                    CONSOLE_SCRIPT,
                    f"+robot={robot}",
                    "+scene=tray_a",
                    "scene.cups=1",
                    "output.pictures=false",
                    "output.animation=false",
                    f"hydra.run.dir={Path(directory) / str(index)}",
                ],
                check=True,
                capture_output=True,
            )
            seconds.append(time.perf_counter() - started)
    return seconds


def main() -> None:
    """Run the scenarios, print each one's ratio to the paper, then the whole-process time; the last line as JSON."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default="kuka")
    parser.add_argument("--trays", default="a,b,c,d,e,f")
    parser.add_argument("--cups", default="1,2,3,4")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--repeats", type=int, default=3, help="runs per scenario (the median is reported)")
    parser.add_argument("--processes", type=int, default=3, help="whole-process repetitions")
    args = parser.parse_args()
    if args.repeats < 1:
        parser.error("--repeats must be 1 or more")

    rows = []
    for tray in args.trays.split(","):
        for cups in (int(c) for c in args.cups.split(",")):
            row = repeated(args.robot, tray, cups, args.seed, args.repeats)
            rows.append(row)
            totals = row["totals_s"]
            outcomes = "/".join(row["outcomes"])
            print(
                f"tray {row['tray']} {cups} cups: {row['status']:8} {outcomes:10} "
                f"bt {row['geometric_backtracks']}/{row['symbolic_backtracks']} "
                f"{row['times']['total']:7.2f} s [{totals[0]:.2f}-{totals[-1]:.2f}] "
                f"(paper {row['paper_total_s']:7.2f} s, x{row['speedup']}, "
                f"planning alone x{row['planning_speedup']}; "
                f"{row['with_setup_s']:.2f} s with config and set-up)",
                flush=True,
            )
    processes = whole_process(args.robot, args.processes) if args.processes else []
    if processes:
        print(f"whole process, tray A with 1 cup: median {statistics.median(processes):.2f} s over {len(processes)}")
    summary = {
        "robot": args.robot,
        "scenarios": rows,
        "solved": sum(r["status"] == "solved" for r in rows),
        "meeting_30x": sum(bool(r["meets_target"]) for r in rows),
        "planning_meeting_30x": sum(bool(r["planning_meets_target"]) for r in rows),
        "whole_process_tray_a_1_cup_s": round(statistics.median(processes), 3) if processes else None,
        "pddlstream_reference_process_s": [1.0, 1.4],
    }
    print(json.dumps(summary))


if __name__ == "__main__":
    main()
