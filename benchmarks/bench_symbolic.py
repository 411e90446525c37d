"""Symbolic planning time per call for 1, 4 and 8 cups, three ways side by side,
and the time from starting the planner worker to its first plan.

The problems come from the tray scene ``tray_a``: its tray, table and goal ("no cup
touching the table"), with N stackable cups standing on the table. Per call (median
of the repeats, in one warm process):

* ``stock``: unified-planning's stock engine, ``OneshotPlanner(name="fast-downward")``
  with the same search configuration and translator options, on the same problem
  (parsed once from the PDDL tampkit writes), and its ``SequentialPlanValidator`` for
  the states the plan visits: what a user of unified-planning would write. The
  engine starts the Fast Downward driver and the translator as Python processes per call;
* ``in_process``: tampkit's ``fast_downward`` planner called in this process (what
  the worker does per call: the problem file, the fork server's translate and
  search, the plan check and its states);
* ``worker``: the planner as a run uses it, a client in this process of the planner
  worker process: ``in_process`` plus the pipe round trip; ``cpu`` is the CPU time of such a
  call in every process involved (main, worker, fork server and its child), which is its wall
  time on an idle machine, and is less disturbed than the wall time by other work on the machine;

and ``second``: the next plan through the worker (symbolic backtracking, which
compiles the first plan's placement out; one cup has no second placement, so that
call proves it ``exhausted``). ``start_to_first_plan`` is measured in a fresh process:
from building the client (which starts the worker) to the first plan, the worker's
imports, domain parse and fork server start included (and its CPU time).

Targets (issue 8): ``worker`` at most 0.05 s for 1 cup and 0.08 s for 4 cups. The
figures are printed as JSON on the last line (Linux: ``cpu`` reads ``/proc``).

    .venv/bin/python benchmarks/bench_symbolic.py [--repeats 10] [--cups 1 4 8]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

from omegaconf import OmegaConf
from tampkit_plugins.fast_downward import PLANNER
from tampkit_plugins.fast_downward.client import PlannerClient, worker
from tampkit_plugins.fast_downward.params import FastDownwardParams

from tampkit import resources
from tampkit.components import StageStatus, SymbolicPlanRequest, SymbolicProblem
from tampkit.config import SceneConfig
from tampkit.loading import scene_from_config
from tampkit.model import SymbolicState

TARGETS = {1: 0.05, 4: 0.08}
"""The most seconds a call through the worker may take, by number of cups."""


def tray_problem(cups: int) -> SymbolicProblem:
    """``tray_a`` with ``cups`` stackable cups on the table."""
    node = OmegaConf.merge(
        OmegaConf.structured(SceneConfig), OmegaConf.load(resources.config_dir() / "scene/tray_a.yaml")
    )
    scene = scene_from_config(OmegaConf.to_container(node))  # type: ignore[arg-type]
    names = [f"cup{i}" for i in range(1, cups + 1)]
    objects = {o.name: o.type for o in scene.objects if o.type != "cup"} | dict.fromkeys(names, "cup")
    initial = ["(handempty)", *(f"(touching {c} table)" for c in names), *(f"(stackable {c})" for c in names)]
    return SymbolicProblem(resources.config_dir() / "domain/cups.pddl", objects, SymbolicState.of(initial), scene.goal)


def median_seconds(call: Callable[[], Any], repeats: int) -> float:
    """The median wall-clock seconds of ``call`` (after one call to warm up)."""
    call()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def process_cpu_seconds(pid: int) -> float:
    """CPU seconds of process ``pid`` and of the children it has waited for (``/proc``)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return sum(int(f) for f in fields[11:15]) / os.sysconf("SC_CLK_TCK")


def cpu_per_call(call: Callable[[], Any], repeats: int, pids: Callable[[], list[int]]) -> float:
    """The mean CPU seconds of ``call``: this process's and those of the processes ``pids`` (the
    worker, the fork servers, and through them the translate-and-search children), whose sum is
    the call's wall time on an idle machine (the processes take turns)."""
    call()

    def total() -> float:
        return time.process_time() + sum(process_cpu_seconds(pid) for pid in pids())

    start = total()
    for _ in range(repeats):
        call()
    return (total() - start) / repeats


def worker_pids() -> list[int]:
    """The planner worker and its children (its fork servers)."""
    pid = worker().process.pid
    return [pid, *map(int, Path(f"/proc/{pid}/task/{pid}/children").read_text().split())]


def stock_call(problem: SymbolicProblem, params: FastDownwardParams) -> Callable[[], Any]:
    """One stock unified-planning call for ``problem``: plan, then validate for the states."""
    from tampkit_plugins.fast_downward.planner import FastDownwardPlanner
    from unified_planning.engines.plan_validator import SequentialPlanValidator
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import OneshotPlanner, get_environment

    planner = FastDownwardPlanner(params)
    task = planner.task(SymbolicPlanRequest(problem))
    domain = planner.domain_text(task)
    with tempfile.TemporaryDirectory() as directory, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        (Path(directory) / "domain.pddl").write_text(domain.text)
        (Path(directory) / "problem.pddl").write_text(planner.problem_text(task, domain))
        parsed = PDDLReader().parse_problem(f"{directory}/domain.pddl", f"{directory}/problem.pddl")
    get_environment().credits_stream = None
    options = {
        "fast_downward_search_config": "".join(params.search.split()),
        "fast_downward_translate_options": list(params.translate_options),
    }
    engine = OneshotPlanner(name="fast-downward", params=options)
    validator = SequentialPlanValidator(environment=parsed.environment)

    def call() -> Any:
        result = engine.solve(parsed, timeout=params.time_limit)
        assert result.plan is not None, result.status
        return validator.validate(parsed, result.plan).trace

    return call


def planner_call(planner: Any, problem: SymbolicProblem) -> Callable[[], Any]:
    """One first-plan call of ``planner`` for ``problem``."""

    def call() -> Any:
        result = planner.plan(SymbolicPlanRequest(problem))
        assert result.status is StageStatus.OK, result.failure
        return result.plan

    return call


def start_to_first_plan(cups: int) -> tuple[float, float]:
    """Seconds from building a client (the worker starts) to its first plan, in a fresh
    process: wall time, and the CPU time of the worker and its fork server by then (the worker's
    critical path, which overlaps with the run's other setup)."""
    code = (
        "import sys, time; sys.path.insert(0, 'benchmarks'); import bench_symbolic as b; "
        f"problem = b.tray_problem({cups}); start = time.perf_counter(); "
        "planner = b.PlannerClient('fast_downward', b.PLANNER, b.FastDownwardParams(), check=problem); "
        "assert planner.plan(b.SymbolicPlanRequest(problem)).plan is not None; "
        "print(time.perf_counter() - start, sum(map(b.process_cpu_seconds, b.worker_pids())))"
    )
    run = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)
    wall, cpu = run.stdout.split()[-2:]
    return float(wall), float(cpu)


def main() -> None:
    """Run the comparison and print the figures."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=10)
    parser.add_argument("--cups", type=int, nargs="+", default=[1, 4, 8])
    parser.add_argument("--starts", type=int, default=3, help="fresh processes for start_to_first_plan")
    args = parser.parse_args()
    from tampkit_plugins.fast_downward.planner import FastDownwardPlanner

    params = FastDownwardParams()
    in_process = FastDownwardPlanner(params)
    worker = PlannerClient("fast_downward", PLANNER, params)
    figures: dict[str, Any] = {"unit": "seconds", "targets": {f"{c} cups": t for c, t in TARGETS.items()}}
    print(f"{'cups':>4} {'stock':>8} {'in_process':>10} {'worker':>8} {'cpu':>8} {'second':>8}  second_outcome")
    for cups in args.cups:
        problem = tray_problem(cups)
        first = worker.plan(SymbolicPlanRequest(problem)).plan
        second = worker.plan(SymbolicPlanRequest(problem, (first,)))
        row = {
            "stock": median_seconds(stock_call(problem, params), max(3, args.repeats // 3)),
            "in_process": median_seconds(planner_call(in_process, problem), args.repeats),
            "worker": median_seconds(planner_call(worker, problem), args.repeats),
            "worker_cpu": cpu_per_call(planner_call(worker, problem), args.repeats, worker_pids),
            "second": median_seconds(lambda p=problem, f=first: worker.plan(SymbolicPlanRequest(p, (f,))), 3),
            "second_outcome": "ok" if second.failure is None else second.failure.reason,
        }
        figures[str(cups)] = {k: round(v, 4) if isinstance(v, float) else v for k, v in row.items()}
        print(
            f"{cups:4d} {row['stock']:8.3f} {row['in_process']:10.3f} {row['worker']:8.3f} {row['worker_cpu']:8.3f}"
            f" {row['second']:8.3f}"
            f"  {row['second_outcome']}",
            flush=True,
        )
    starts = [start_to_first_plan(1) for _ in range(args.starts)]
    figures["start_to_first_plan"] = round(statistics.median(w for w, _ in starts), 3)
    figures["start_to_first_plan_cpu"] = round(statistics.median(c for _, c in starts), 3)
    print(
        f"worker start to first plan (1 cup, fresh process): {figures['start_to_first_plan']:.3f} s, "
        f"CPU of the worker and its fork server {figures['start_to_first_plan_cpu']:.3f} s"
    )
    figures["meets_target"] = {
        key: all(figures[str(c)][key] <= t for c, t in TARGETS.items() if str(c) in figures)
        for key in ("worker", "worker_cpu")
    }
    print(json.dumps(figures))


if __name__ == "__main__":
    main()
