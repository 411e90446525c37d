"""Symbolic planning time for 1, 2, 4, 8 and 16 cups: Fast Downward (FF) against SymK (top-k),
and against the same planner on unified-planning's stock Fast Downward engine.

The problems come from the tray scene ``tray_a``: its tray, table and goal ("no cup
touching the table"), with N stackable cups standing on the table. The planners are
``fast_downward`` (tampkit's, which runs Fast Downward's translator and search binary
through a fork server), ``fast_downward_stock`` (the same planner, problem, search
configuration and translator options on unified-planning's stock engine,
``OneshotPlanner(name="fast-downward")``, which starts the driver and the translator
as Python processes per call: what a user of unified-planning would pick) and
``symk``. For each planner and N it measures, in one process with the planner
already built:

* ``first``: the first plan (median of the repeats), the planner's own process
  start, translation, search, validation and the visited states included;
* ``second``: the plan after it, which must place the cups differently
  (symbolic backtracking), and ``second_outcome``: ``ok`` or why there is none
  (one cup has a single placement: Fast Downward proves it ``exhausted``,
  SymK enumerates detours until its plan or time limit);

and ``process``: a whole fresh Python process that builds the planner and plans
once at once (interpreter start, imports and the fork server's start included).

Targets (issue 5, issue 8): ``first`` well under 0.1 s for 1 to 4 cups and at most
1 s for 8 and 16 cups. The figures are printed as JSON on the last line.

    .venv/bin/python benchmarks/bench_symbolic.py [--repeats 3] [--cups 1 2 4 8 16] [--planners ...]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from typing import Any

from omegaconf import OmegaConf

from tampkit import resources
from tampkit.components import SymbolicPlanRequest, SymbolicProblem
from tampkit.config import SceneConfig
from tampkit.loading import scene_from_config
from tampkit.model import SymbolicState

PLANNERS = ("fast_downward", "fast_downward_stock", "symk")
SMALL_CUPS = 4
SETTLE_SECONDS = 0.5
"""Pause between building a planner and its first call, as a run's earlier stages
give it: ``fast_downward`` starts its fork server (about 0.1 s) when it is built."""
TARGET_SMALL_SECONDS = 0.1
TARGET_SECONDS = 1.0


def target(cups: int) -> float:
    """The most seconds a call may take for ``cups`` cups."""
    return TARGET_SMALL_SECONDS if cups <= SMALL_CUPS else TARGET_SECONDS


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


def build(name: str, time_limit: float) -> Any:
    """A planner with its default parameters and ``time_limit`` seconds per call."""
    if name == "fast_downward":
        from tampkit_plugins.fast_downward.params import FastDownwardParams
        from tampkit_plugins.fast_downward.planner import FastDownwardPlanner

        return FastDownwardPlanner(FastDownwardParams(time_limit=time_limit))
    if name == "fast_downward_stock":
        return stock_planner(time_limit)
    from tampkit_plugins.fast_downward.params import SymkParams
    from tampkit_plugins.symk.planner import SymkPlanner

    return SymkPlanner(SymkParams(time_limit=time_limit))


def stock_planner(time_limit: float) -> Any:
    """tampkit's ``fast_downward`` planner with its engine replaced by
    unified-planning's stock Fast Downward engine (same search and translator options)."""
    from tampkit_plugins.fast_downward.compile import constrain
    from tampkit_plugins.fast_downward.params import FastDownwardParams
    from tampkit_plugins.fast_downward.planner import FastDownwardPlanner
    from unified_planning.shortcuts import OneshotPlanner, get_environment

    class StockPlanner(FastDownwardPlanner):
        """Plans with ``OneshotPlanner(name="fast-downward")``."""

        def __init__(self, params: FastDownwardParams) -> None:
            super().__init__(params)
            options = {
                "fast_downward_search_config": "".join(params.search.split()),
                "fast_downward_translate_options": list(params.translate_options),
            }
            get_environment().credits_stream = None
            self.stock = OneshotPlanner(name="fast-downward", params=options)

        def search(self, task: Any, request: Any, seconds: float) -> Any:
            problem = constrain(task.problem, task.patterns, self.placements) if task.patterns else task.problem
            return self.outcome(task, self.stock.solve(problem, timeout=seconds), request)

    return StockPlanner(FastDownwardParams(time_limit=time_limit))


def timed_plans(name: str, cups: int, time_limit: float) -> dict[str, Any]:
    """Seconds for the first and the second plan of a fresh planner, how the
    second call ended (``ok``, or a failure reason: for one cup no second
    placement exists), and the first plan's length."""
    planner = build(name, time_limit)
    problem = tray_problem(cups)
    planner.check(problem)  # as a run builds its planner: the domain is parsed and checked
    time.sleep(SETTLE_SECONDS)
    start = time.perf_counter()
    first = planner.plan(SymbolicPlanRequest(problem))
    middle = time.perf_counter()
    if first.failure is not None:
        return {"first": middle - start, "outcome": first.failure.reason}
    second = planner.plan(SymbolicPlanRequest(problem, (first.plan,)))
    end = time.perf_counter()
    return {
        "first": middle - start,
        "outcome": "ok",
        "actions": len(first.plan.actions),
        "second": end - middle,
        "second_outcome": "ok" if second.failure is None else second.failure.reason,
    }


def process_seconds(name: str, cups: int, time_limit: float) -> float:
    """Wall-clock seconds of a fresh process that builds the planner and plans once."""
    code = (
        "import sys; sys.path.insert(0, 'benchmarks'); import bench_symbolic as b; "
        f"p = b.build({name!r}, {time_limit}); r = p.plan(b.SymbolicPlanRequest(b.tray_problem({cups})))"
    )
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], check=False)
    return time.perf_counter() - start


def main() -> None:
    """Run the comparison and print the figures."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--cups", type=int, nargs="+", default=[1, 2, 4, 8, 16])
    parser.add_argument("--time-limit", type=float, default=10.0, help="seconds per planner call")
    parser.add_argument("--planners", nargs="+", choices=PLANNERS, default=list(PLANNERS))
    args = parser.parse_args()
    figures: dict[str, Any] = {
        "unit": "seconds",
        "target": {f"<={SMALL_CUPS} cups": TARGET_SMALL_SECONDS, "more cups": TARGET_SECONDS},
        "repeats": args.repeats,
    }
    for name in args.planners:
        rows = {}
        for cups in args.cups:
            runs = [timed_plans(name, cups, args.time_limit) for _ in range(args.repeats)]
            row = dict(runs[0])
            for key in ("first", "second"):
                if key in row:
                    row[key] = round(statistics.median(r.get(key, 0.0) for r in runs), 3)
            row["process"] = round(process_seconds(name, cups, args.time_limit), 3)
            rows[str(cups)] = row
            print(f"{name:14s} {cups:2d} cups: {row}", flush=True)
        figures[name] = rows
    figures["meets_target"] = {
        name: all(
            figures[name][str(c)]["outcome"] == "ok"
            and figures[name][str(c)]["first"] <= target(c)
            and (figures[name][str(c)]["second_outcome"] != "ok" or figures[name][str(c)]["second"] <= target(c))
            for c in args.cups
        )
        for name in args.planners
    }
    print(json.dumps(figures))


if __name__ == "__main__":
    main()
