"""Speed of the ``bfgs`` geometry optimiser, side by side with the budget a user would set instead.

Each case is solved for several seeds with the closed-world literals a plan's final state asks for
(as :mod:`tampkit.regression` builds them), every cup on the tray:

* one cup on each bundled tray (targets: median <= 0.04 s);
* four cups on ``tray_f``, the most cluttered tray with room for four (target: <= 10 s);
* four cups on ``tray_d``, which has room for three: the request must fail, and what that costs
  decides how soon the planner moves on to a plan that nests a cup.

Two settings, alternating seed by seed so that both see the same load: ``budget`` is
``conf/optimiser/bfgs.yaml`` (a count of objective evaluations per request); ``time_limit`` the
same optimiser with the earlier wall-clock budget instead (3 s, unbounded evaluations), whose
outcome on a failing request depends on how busy the machine is.

Prints its figures as JSON on the last line: ``.venv/bin/python benchmarks/bench_geometry.py``
"""

from __future__ import annotations

import json
import statistics
import time
from typing import Any

from omegaconf import OmegaConf
from tampkit_plugins.bfgs import build as build_optimiser
from tampkit_plugins.kde import build as build_model

from tampkit import resources, testing
from tampkit.components import ComponentContext, GeometryOptimiser, GeometryRequest, PredicateModel, StageStatus
from tampkit.mapping import literals_for
from tampkit.model import Atom, GeometricState, Scene, SymbolicState

SEEDS = range(5)
TRAYS = ("tray_a", "tray_b", "tray_c", "tray_d", "tray_e", "tray_f")
TARGETS = {"one_cup_median_s": 0.04, "four_cups_tray_f_median_s": 10.0}
TIME_LIMITED = {"evaluations": 10**9, "time_limit": 3.0}
"""The earlier settings: no evaluation budget, three seconds per request."""


def _requests(scene: Scene, model: PredicateModel) -> list[GeometryRequest]:
    """One request per seed placing every cup on the tray."""
    cups = [o.name for o in scene.objects if o.type == "cup"]
    goal = SymbolicState.of([Atom("above", (c, "tray")) for c in cups] + [Atom("touching", (c, "tray")) for c in cups])
    literals = tuple(literals_for(model, scene, goal, cups))
    fixed = GeometricState({n: p for n, p in scene.initial.poses.items() if n not in cups})
    return [GeometryRequest(scene, model, tuple(cups), fixed, literals, seed=seed) for seed in SEEDS]


def _time_case(requests: list[GeometryRequest], optimisers: dict[str, GeometryOptimiser]) -> dict[str, object]:
    """Median and largest seconds per setting, with how many requests each solved."""
    times: dict[str, list[float]] = {name: [] for name in optimisers}
    solved = dict.fromkeys(optimisers, 0)
    for request in requests:
        for name, optimiser in optimisers.items():
            start = time.perf_counter()
            result = optimiser.solve(request)
            times[name].append(time.perf_counter() - start)
            solved[name] += result.status is StageStatus.OK
    return {
        "literals": len(requests[0].literals),
        **{
            name: {
                "median_s": round(statistics.median(seconds), 4),
                "max_s": round(max(seconds), 4),
                "solved": f"{solved[name]}/{len(requests)}",
            }
            for name, seconds in times.items()
        },
    }


def main() -> None:
    """Time every case with both budgets and print the figures, the last line as JSON."""
    params = OmegaConf.to_container(OmegaConf.load(resources.config_dir() / "predicates" / "kde.yaml").params)
    bfgs_params: dict[str, Any] = OmegaConf.to_container(  # type: ignore[assignment]
        OmegaConf.load(resources.config_dir() / "optimiser" / "bfgs.yaml").params
    )
    first = testing.scene(["+scene=tray_a", "scene.cups=1"])
    model = build_model(ComponentContext(params=params, scene=first, robot=None, seed=0))  # type: ignore[arg-type]
    optimisers = {
        name: build_optimiser(ComponentContext(params=settings, scene=first, robot=None, seed=0))  # type: ignore[arg-type]
        for name, settings in (("budget", bfgs_params), ("time_limit", {**bfgs_params, **TIME_LIMITED}))
    }
    for optimiser in optimisers.values():
        optimiser.solve(GeometryRequest(first, model, (), first.initial, ()))
    figures: dict[str, object] = {
        f"one_cup_{tray}": _time_case(_requests(testing.scene([f"+scene={tray}", "scene.cups=1"]), model), optimisers)
        for tray in TRAYS
    }
    figures["four_cups_tray_f"] = _time_case(
        _requests(testing.scene(["+scene=tray_f", "scene.cups=4"]), model), optimisers
    )
    figures["four_cups_tray_d_no_room"] = _time_case(
        _requests(testing.scene(["+scene=tray_d", "scene.cups=4"]), model), optimisers
    )
    for case, numbers in figures.items():
        print(f"{case}: {numbers}")
    figures["targets"] = TARGETS
    print(json.dumps(figures))


if __name__ == "__main__":
    main()
