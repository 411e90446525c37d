"""Benchmark of the ``ompl`` motion planner on the tray scenes with the KUKA and with Justin.

Compares, in the same run, the plugin's way against the previous one where there is one:

* full-arm validity checks per second: the batched checker (spheres, boxes, then
  python-fcl) against a naive python-fcl check that updates every shape's
  transform and tests every pair, one configuration at a time (the answers must agree);
* IK per tool target on the tray scenes' grasps and places: the closed form
  (every solution; for Justin's 7-DOF arms, for several values of the third joint)
  against the damped-least-squares solver from six seeds that the planner used before;
* building the planner: the first build of the process (reading the URDF) against
  later ones (the robot's kinematics, IK solver and collision shapes cached);
* the median solve per free motion for RRTConnect against RRT (direct and via-point
  motions included, as the planner sees them);
* a whole 4-cup plan of tray_a per robot, and per placed cup;
* a one-cup plan of tray_a per robot (a one-cup run's motion stage), with and without
  the clearance from the obstacles.

Targets (issue 8): >= 20,000 checks/s; per placed cup <= 0.03 s with the KUKA and
<= 0.06 s with Justin; a one-cup plan with Justin <= 0.04 s. The last line of output is JSON.

    .venv/bin/python benchmarks/bench_motion.py
"""

from __future__ import annotations

import importlib
import json
import statistics
import sys
import time
from dataclasses import asdict
from pathlib import Path

import fcl
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "data"))
from motion_plans import TRAY_PLACES, TRAY_TOP, load, tray_plan
from tampkit_plugins.ompl import build
from tampkit_plugins.ompl.collision import CollisionChecker, adjacent_pairs, scene_obstacles, self_collision_pairs
from tampkit_plugins.ompl.grasps import top_grasps
from tampkit_plugins.ompl.ik import solve_ik
from tampkit_plugins.ompl.params import OmplParams
from tampkit_plugins.ompl.planning import JointSpacePlanner
from tampkit_plugins.ompl.transforms import pose_matrix

from tampkit.components import ComponentContext, MotionRequest, StageStatus
from tampkit.model import Pose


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
        self.pairs = self_collision_pairs(names, excluded)
        self.static_pairs = [
            (i, obj) for i, name in enumerate(names) for link, obj in static if frozenset((name, link)) not in excluded
        ]

    def valid(self, q: np.ndarray) -> bool:
        """Whether ``q`` is within the limits and collision-free, one FCL call per pair."""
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
    """Configurations checked per second by the planner's checker and by the one-pair-at-a-time baseline."""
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


def _best_of(repeats: int, run: object) -> float:
    """The shortest of ``repeats`` timings of ``run()`` (seconds)."""
    timings = []
    for _ in range(repeats):
        started = time.perf_counter()
        run()  # type: ignore[operator]
        timings.append(time.perf_counter() - started)
    return min(timings)


def ik_comparison(robot_name: str, repeats: int = 5) -> dict[str, float]:
    """Milliseconds per tool target and the fraction of targets reached, closed form against
    the numeric solver from six seeds (the reference, home and four random ones), on top
    grasps of every cup where it stands and at the tray's places."""
    scene, robot = load("tray_a", robot_name)
    arm = build(ComponentContext(asdict(OmplParams()), scene, robot, 0)).arms[0]
    cup = scene.movable[0]
    places = [scene.initial[c.name] for c in scene.movable] + [Pose((x, y, TRAY_TOP)) for x, y in TRAY_PLACES]
    grasps = top_grasps(cup, [0.0, 90.0, 45.0, 135.0], 0.03)
    targets = np.array([pose_matrix(p) @ g.tool_in_object for p in places for g in grasps])
    kinematics, home = arm.open, arm.home
    rng = np.random.default_rng(0)
    seeds = np.vstack([home, home, rng.uniform(kinematics.lower, kinematics.upper, size=(4, len(home)))])
    closed = arm.solver.candidates(targets, home, seeds)[1].any(axis=1)
    numeric = solve_ik(kinematics, np.repeat(targets, len(seeds), axis=0), np.tile(seeds, (len(targets), 1)))[1]
    per_target = 1000.0 / len(targets)
    return {
        "targets": len(targets),
        "closed_form_ms_per_target": per_target
        * _best_of(repeats, lambda: arm.solver.candidates(targets, home, seeds)),
        "numeric_ms_per_target": per_target
        * _best_of(
            repeats,
            lambda: solve_ik(kinematics, np.repeat(targets, len(seeds), axis=0), np.tile(seeds, (len(targets), 1))),
        ),
        "closed_form_reached": float(closed.mean()),
        "numeric_reached": float(numeric.reshape(len(targets), -1).any(axis=1).mean()),
    }


def build_seconds(robot_name: str, repeats: int = 5) -> dict[str, float]:
    """Seconds to build the planner: the first time in the process (imports done), and later
    (cached)."""
    for module in ("ompl.geometric", "yourdfpy"):
        importlib.import_module(module)
    scene, robot = load("tray_b", robot_name)
    context = ComponentContext(asdict(OmplParams()), scene, robot, 0)
    return {"first": _best_of(1, lambda: build(context)), "later": _best_of(repeats, lambda: build(context))}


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


def whole_plan(
    robot_name: str = "kuka", cups: int = 4, repeats: int = 3, **params: object
) -> tuple[list[float], list[float]]:
    """Seconds (wall clock, and this process's CPU time: the machine may be shared) to plan
    the tray_a plan of ``cups`` cups, once per seed, with ``params`` over the defaults."""
    scene, robot = load("tray_a", robot_name)
    wall, cpu = [], []
    for seed in range(repeats):
        planner = build(ComponentContext({**asdict(OmplParams()), **params}, scene, robot, seed))
        started, used = time.perf_counter(), time.process_time()
        result = planner.plan(MotionRequest(tray_plan(scene, cups)))
        wall.append(time.perf_counter() - started)
        cpu.append(time.process_time() - used)
        assert result.status is StageStatus.OK, result.failure
    return wall, cpu


def robot_figures(robot_name: str) -> dict[str, object]:
    """IK, free motions and the 4-cup plan of one robot."""
    figures: dict[str, object] = {"ik": ik_comparison(robot_name)}
    for name in ("RRTConnect", "RRT"):
        times, outcome = motion_solves(name, "tray_a", robot_name)
        figures[name] = {
            "plan": outcome,
            "median_motion_s": statistics.median(times),
            "max_motion_s": max(times),
            "motions": len(times),
        }
    wall, cpu = whole_plan(robot_name)
    figures["four_cup_plan_s"] = statistics.median(wall)
    figures["four_cup_plan_s_max"] = max(wall)
    figures["per_cup_s"] = statistics.median(wall) / 4
    figures["per_cup_cpu_s"] = statistics.median(cpu) / 4
    # A one-cup plan is what a one-cup run's motion stage plans; side by side, without the
    # clearance from the obstacles (what it costs).
    for name, params in (("one_cup_plan", {}), ("one_cup_plan_no_clearance", {"clearance": 0.0})):
        wall, cpu = whole_plan(robot_name, cups=1, repeats=7, **params)
        figures[f"{name}_s"] = statistics.median(wall)
        figures[f"{name}_cpu_s"] = statistics.median(cpu)
    return figures


def main() -> None:
    """Time the motion planner's cases and print the figures, the last line as JSON."""
    figures: dict[str, object] = {"build_s": {name: build_seconds(name) for name in ("kuka", "justin")}}
    figures["validity"] = validity_rates()
    for robot_name in ("kuka", "justin"):
        figures[robot_name] = robot_figures(robot_name)
    figures["targets"] = {
        "checks_per_s": 20000,
        "per_cup_s": {"kuka": 0.03, "justin": 0.06},
        "one_cup_plan_s": {"justin": 0.04},
    }
    print(json.dumps(figures))


if __name__ == "__main__":
    main()
