"""Benchmark of the ``ompl`` motion planner on the tray scenes with the KUKA and with Justin.

Compares, in the same run:

* full-arm validity checks per second: the plugin's batched two-phase checker
  against a naive python-fcl check that updates every shape's transform and
  tests every pair, one configuration at a time (the answers must agree);
* the median solve per free motion (OMPL call, or direct connection) for
  RRTConnect against RRT;
* a whole 4-cup plan (tray_a) end to end;
* for Justin (``arm: auto``, two 7-DOF arms), the median solve per free motion
  with RRTConnect and the whole 4-cup plan of tray_a.

Targets (issue 6): >= 20,000 checks/s, <= 50 ms median per motion, <= 3 s per
4-cup plan. The last line of output is JSON.

    .venv/bin/python benchmarks/bench_motion.py
"""

from __future__ import annotations

import json
import statistics
import sys
import time
from dataclasses import asdict
from pathlib import Path

import fcl
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "data"))
from motion_plans import load, tray_plan
from tampkit_plugins.ompl import build
from tampkit_plugins.ompl.collision import CollisionChecker, adjacent_pairs, scene_obstacles
from tampkit_plugins.ompl.params import OmplParams
from tampkit_plugins.ompl.planning import JointSpacePlanner

from tampkit.components import ComponentContext, MotionRequest, StageStatus


class NaiveChecker:
    """One configuration at a time: forward kinematics, every shape's transform
    set, every shape against every obstacle and every non-adjacent shape pair."""

    def __init__(self, checker: CollisionChecker) -> None:
        self.kinematics = checker.kinematics
        model = self.kinematics.model
        self.shapes = []
        for index, link in enumerate(self.kinematics.moving_links):
            for shape in model.shapes.get(link, ()):
                geometry = {
                    "box": lambda d: fcl.Box(*d),
                    "cylinder": lambda d: fcl.Cylinder(*d),
                    "sphere": lambda d: fcl.Sphere(*d),
                }
                self.shapes.append((link, index, shape.origin, fcl.CollisionObject(geometry[shape.kind](shape.dims))))
        self.obstacles = [
            fcl.CollisionObject(
                fcl.Box(*o.dims) if o.kind == "box" else fcl.Cylinder(*o.dims),
                fcl.Transform(o.centre[:3, :3], o.centre[:3, 3]),
            )
            for o in checker.obstacles
        ]
        static = []
        for link, transform in self.kinematics.static_links.items():
            for shape in model.shapes.get(link, ()):
                world = transform @ shape.origin
                geometry = fcl.Box(*shape.dims) if shape.kind == "box" else fcl.Cylinder(*shape.dims)
                static.append((link, fcl.CollisionObject(geometry, fcl.Transform(world[:3, :3], world[:3, 3]))))
        excluded = adjacent_pairs(model)
        names = [s[0] for s in self.shapes]
        self.pairs = [
            (i, j)
            for i in range(len(names))
            for j in range(i + 1, len(names))
            if names[i] != names[j] and frozenset((names[i], names[j])) not in excluded
        ]
        self.static_pairs = [
            (i, obj) for i, name in enumerate(names) for link, obj in static if frozenset((name, link)) not in excluded
        ]

    def valid(self, q: np.ndarray) -> bool:
        if not self.kinematics.within_limits(q)[0]:
            return False
        frames = self.kinematics.forward(q)[0]
        for _link, index, origin, obj in self.shapes:
            world = frames[index] @ origin
            obj.setTransform(fcl.Transform(world[:3, :3], world[:3, 3]))
        request = fcl.CollisionRequest()
        objects = [s[3] for s in self.shapes]
        for obj in objects:
            for obstacle in self.obstacles:
                if fcl.collide(obj, obstacle, request, fcl.CollisionResult()):
                    return False
        for i, j in self.pairs:
            if fcl.collide(objects[i], objects[j], request, fcl.CollisionResult()):
                return False
        return not any(fcl.collide(objects[i], other, request, fcl.CollisionResult()) for i, other in self.static_pairs)


def validity_rates(samples: int = 20000) -> dict[str, float]:
    scene, robot = load("tray_a")
    planner = build(ComponentContext(asdict(OmplParams()), scene, robot, 0))
    arm = planner.arms[0]
    checker = CollisionChecker(arm.open, scene_obstacles(scene, dict(scene.initial.poses)))
    rng = np.random.default_rng(0)
    q = np.array(arm.home) + rng.normal(0.0, 0.6, size=(samples, 6))
    started = time.perf_counter()
    fast = np.concatenate(
        [checker.valid(chunk) for chunk in np.array_split(q, samples // 50)]
    )  # 50-state edges (1 rad at 0.02)
    fast_rate = samples / (time.perf_counter() - started)
    naive = NaiveChecker(checker)
    subset = q[: samples // 10]
    started = time.perf_counter()
    slow = np.array([naive.valid(row[None]) for row in subset])
    naive_rate = len(subset) / (time.perf_counter() - started)
    agree = float(np.mean(slow == fast[: len(subset)]))
    return {
        "checks_per_s": fast_rate,
        "naive_checks_per_s": naive_rate,
        "agreement": agree,
        "valid_fraction": float(fast.mean()),
    }


def motion_solves(planner_name: str, scene_name: str, robot_name: str = "kuka") -> tuple[list[float], str]:
    """Seconds per free motion of the tray plan (cups onto the tray) for one OMPL planner, and how the plan ended."""
    scene, robot = load(scene_name, robot_name)
    planner = build(ComponentContext({**asdict(OmplParams()), "planner": planner_name}, scene, robot, 0))
    times: list[float] = []
    original = JointSpacePlanner.plan

    def timed(self: JointSpacePlanner, *args: object, **kwargs: object) -> object:
        result = original(self, *args, **kwargs)
        times.append(result.seconds)
        return result

    JointSpacePlanner.plan = timed  # type: ignore[method-assign]
    try:
        result = planner.plan(MotionRequest(tray_plan(scene)))
    finally:
        JointSpacePlanner.plan = original  # type: ignore[method-assign]
    return times, result.status.value if result.failure is None else result.failure.reason


def whole_plan(robot_name: str = "kuka", repeats: int = 3) -> list[float]:
    """Seconds to plan the 4-cup tray_a plan, once per seed."""
    scene, robot = load("tray_a", robot_name)
    seconds = []
    for seed in range(repeats):
        planner = build(ComponentContext(asdict(OmplParams()), scene, robot, seed))
        started = time.perf_counter()
        result = planner.plan(MotionRequest(tray_plan(scene)))
        seconds.append(time.perf_counter() - started)
        assert result.status is StageStatus.OK, result.failure
    return seconds


def main() -> None:
    figures: dict[str, object] = {"validity": validity_rates()}
    for name in ("RRTConnect", "RRT"):
        times, outcome = motion_solves(name, "tray_a")
        figures[f"plan_{name}"] = outcome
        figures[f"median_motion_s_{name}"] = statistics.median(times)
        figures[f"max_motion_s_{name}"] = max(times)
        figures[f"motions_{name}"] = len(times)
    plans = whole_plan()
    figures["four_cup_plan_s"] = statistics.median(plans)
    figures["four_cup_plan_s_max"] = max(plans)
    times, outcome = motion_solves("RRTConnect", "tray_a", "justin")
    plans = whole_plan("justin")
    figures["justin"] = {
        "plan": outcome,
        "median_motion_s": statistics.median(times),
        "max_motion_s": max(times),
        "motions": len(times),
        "four_cup_plan_s": statistics.median(plans),
        "four_cup_plan_s_max": max(plans),
    }
    figures["targets"] = {"checks_per_s": 20000, "median_motion_s": 0.05, "four_cup_plan_s": 3.0}
    print(json.dumps(figures))


if __name__ == "__main__":
    main()
