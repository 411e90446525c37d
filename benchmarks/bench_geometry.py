"""Speed of the ``bfgs`` geometry optimiser.

Two cases, each solved for several seeds with the closed-world literals a plan's
final state asks for (as :mod:`tampkit.regression` builds them):

* one cup onto the empty tray of ``tray_a`` (targets: median <= 0.3 s);
* four cups onto the most cluttered tray: ``tray_f`` when it exists, else
  ``tray_a`` with the obstacles listed below put on its tray (target: <= 10 s).

Prints its figures as JSON on the last line: ``.venv/bin/python benchmarks/bench_geometry.py``
"""

from __future__ import annotations

import json
import statistics
import time

from omegaconf import OmegaConf
from tampkit_plugins.bfgs import build as build_optimiser
from tampkit_plugins.kde import build as build_model

from tampkit import resources
from tampkit.components import ComponentContext, GeometryRequest, StageStatus
from tampkit.loading import scene_from_config
from tampkit.mapping import literals_for
from tampkit.model import Atom, GeometricState, Scene, SymbolicState

SEEDS = range(5)
CLUTTER = {
    "obstacle1": {"size": [0.10, 0.10, 0.06], "position": [-0.08, 0.07, 0.74]},
    "obstacle2": {"size": [0.06, 0.06, 0.12], "position": [0.16, -0.08, 0.74]},
    "obstacle3": {"size": [0.16, 0.06, 0.08], "position": [0.02, -0.10, 0.74]},
}
TARGETS = {"one_cup_median_s": 0.3, "four_cups_cluttered_median_s": 10.0}


def _scene(name: str, cups: int, clutter: bool) -> Scene:
    config = OmegaConf.load(resources.config_dir() / "scene" / f"{name}.yaml")
    for base in config.pop("defaults", []):
        if base != "_self_":
            config = OmegaConf.merge(OmegaConf.load(resources.config_dir() / "scene" / f"{base}.yaml"), config)
    node = OmegaConf.to_container(config, resolve=True)
    assert isinstance(node, dict)
    for spec in node["objects"].values():
        spec.setdefault("shape", "box")
        spec.setdefault("movable", False)
        spec.setdefault("properties", [])
        spec["pose"] = {"orientation": [1.0, 0.0, 0.0, 0.0], **spec["pose"]}
    if clutter:
        for obstacle, spec in CLUTTER.items():
            node["objects"][obstacle] = {
                "type": "obstacle",
                "size": spec["size"],
                "shape": "box",
                "movable": False,
                "properties": [],
                "pose": {"position": spec["position"], "orientation": [1.0, 0.0, 0.0, 0.0]},
            }
    node["cups"] = cups
    return scene_from_config(node)


def _time_case(scene: Scene, model: object, optimiser: object) -> dict[str, object]:
    cups = [o.name for o in scene.objects if o.type == "cup"]
    goal = SymbolicState.of([Atom("above", (c, "tray")) for c in cups] + [Atom("touching", (c, "tray")) for c in cups])
    literals = tuple(literals_for(model, scene, goal, cups))  # type: ignore[arg-type]
    fixed = GeometricState({n: p for n, p in scene.initial.poses.items() if n not in cups})
    times, probabilities, solved = [], [], 0
    for seed in SEEDS:
        request = GeometryRequest(scene, model, tuple(cups), fixed, literals, seed=seed)  # type: ignore[arg-type]
        start = time.perf_counter()
        result = optimiser.solve(request)  # type: ignore[attr-defined]
        times.append(time.perf_counter() - start)
        probabilities.append(result.probability)
        solved += result.status is StageStatus.OK
    return {
        "literals": len(literals),
        "median_s": round(statistics.median(times), 4),
        "max_s": round(max(times), 4),
        "solved": f"{solved}/{len(SEEDS)}",
        "median_probability": round(statistics.median(probabilities), 4),
    }


def main() -> None:
    params = OmegaConf.to_container(OmegaConf.load(resources.config_dir() / "predicates" / "kde.yaml").params)
    bfgs_params = OmegaConf.to_container(OmegaConf.load(resources.config_dir() / "optimiser" / "bfgs.yaml").params)
    one = _scene("tray_a", 1, clutter=False)
    cluttered_name = "tray_f" if (resources.config_dir() / "scene" / "tray_f.yaml").exists() else "tray_a"
    four = _scene(cluttered_name, 4, clutter=cluttered_name == "tray_a")
    model = build_model(ComponentContext(params=params, scene=one, robot=None, seed=0))  # type: ignore[arg-type]
    optimiser = build_optimiser(ComponentContext(params=bfgs_params, scene=one, robot=None, seed=0))  # type: ignore[arg-type]
    optimiser.solve(GeometryRequest(one, model, (), one.initial, ()))
    figures = {
        "one_cup_empty_tray": _time_case(one, model, optimiser),
        "four_cups_cluttered": {
            "scene": cluttered_name + (" + clutter" if cluttered_name == "tray_a" else ""),
            **_time_case(four, model, optimiser),
        },
        "targets": TARGETS,
    }
    for case, numbers in figures.items():
        if case != "targets":
            print(f"{case}: {numbers}")
    print(json.dumps(figures))


if __name__ == "__main__":
    main()
