"""Benchmark of the SAPIEN simulator: 4-cup plans of the KUKA KR5 and of Justin in tray_a.

Two plans of 12 steps: ``nested`` grasps, moves and releases four cups onto
the tray as two nested pairs (trajectories from inverse kinematics; see
tests/data/kuka_plans.py); ``ompl`` puts them side by side on the tray with
grasps and trajectories from the ompl motion planner (seed 0). Each is
simulated side by side, in the same run, with tampkit's physics settings and
with the settings a user would pick otherwise: SAPIEN's own defaults (a 10 ms
step, 10/1 solver iterations) and a fine 1 ms step, both checking contacts
every step; and tampkit's settings with a friction-only grasp. For each: wall
time, the outcome, and how well the physics kept the plan (the nested cups'
offset, the worst final pose error). ``justin_ompl`` is the same tray plan
for Justin (``arm: auto``) planned by the ompl planner, simulated with
tampkit's settings only. Target (issue 7): at most 10 s on 2 cores.

    .venv/bin/python benchmarks/bench_simulation.py [--repeats N]

The last line of the output is the figures as JSON.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from dataclasses import asdict
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from data import kuka_plans, motion_plans
from tampkit_plugins.ompl import build as build_motion_planner
from tampkit_plugins.ompl.params import OmplParams
from tampkit_plugins.sapien_sim.simulator import make_simulator

from tampkit.components import ComponentContext, MotionRequest, SimulationRequest

TARGET_SECONDS = 10.0
SETTINGS = {
    "tampkit": {},
    "friction_grasp": {"grasp": "friction"},
    "sapien_defaults": {
        "timestep": 0.01,
        "robot_timestep": 0.01,
        "solver_position_iterations": 10,
        "solver_velocity_iterations": 1,
        "contact_interval": 0.01,
    },
    "fine_step": {
        "timestep": 0.001,
        "robot_timestep": 0.001,
        "solver_position_iterations": 10,
        "solver_velocity_iterations": 1,
        "contact_interval": 0.001,
    },
}


def measure(scene, robot, plan, params: dict, repeats: int) -> dict:
    """Simulate ``plan`` ``repeats`` times with ``params``; the median wall time and the outcome."""
    walls, result = [], None
    for _ in range(repeats):
        simulator = make_simulator(ComponentContext(params, scene, robot, seed=0))
        started = time.perf_counter()
        result = simulator.simulate(SimulationRequest(plan))
        walls.append(time.perf_counter() - started)
    assert result is not None
    figures = {
        "status": result.status.value,
        "failure": None if result.failure is None else result.failure.message,
        "wall_s": round(statistics.median(walls), 3),
        "steps_done": len(result.states or ()),
        "simulated_s": round(result.tracks["cup1"].times[-1], 3) if result.tracks else 0.0,
    }
    if result.states and len(result.states) == len(plan.steps):
        final, planned = result.states[-1], plan.steps[-1].state
        errors = [
            np.linalg.norm(np.subtract(final[c].position, planned[c].position))
            for c in ("cup1", "cup2", "cup3", "cup4")
        ]
        figures["worst_pose_error_m"] = round(float(max(errors)), 4)
        nested = [
            (a, b) for a, b in (("cup1", "cup2"), ("cup3", "cup4")) if planned[b].position[2] > planned[a].position[2]
        ]
        if nested:
            figures["nest_offsets_m"] = [round(final[b].position[2] - final[a].position[2], 4) for a, b in nested]
    return figures


def ompl_plan(scene, robot):
    """The 4-cup tray plan with the ompl planner's grasps and trajectories."""
    planner = build_motion_planner(ComponentContext(asdict(OmplParams()), scene, robot, seed=0))
    result = planner.plan(MotionRequest(motion_plans.tray_plan(scene, cups=4)))
    if result.plan is None:
        raise SystemExit(f"the ompl planner failed: {result.failure}")
    return result.plan


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=1, help="runs per setting (the median is reported)")
    args = parser.parse_args()
    scene, robot = kuka_plans.kuka_in_tray_a(cups=4)
    plans = {"nested": kuka_plans.KukaPlanner(scene, robot).plan(), "ompl": ompl_plan(scene, robot)}
    results: dict[str, dict] = {}
    for plan_name, plan in plans.items():
        results[plan_name] = {}
        for name, params in SETTINGS.items():
            results[plan_name][name] = measure(scene, robot, plan, params, args.repeats)
            print(f"{plan_name:7s} {name:16s} {json.dumps(results[plan_name][name])}")
    scene, robot = motion_plans.load("tray_a", "justin")
    plans["justin_ompl"] = ompl_plan(scene, robot)
    results["justin_ompl"] = {"tampkit": measure(scene, robot, plans["justin_ompl"], {}, args.repeats)}
    print(f"justin_ompl tampkit          {json.dumps(results['justin_ompl']['tampkit'])}")
    ours = [results[p]["tampkit"] for p in plans]
    summary = {
        "benchmark": "simulation",
        "plans": "tray_a, 4 cups, 12 steps: kuka nested (two stacks, IK), kuka ompl and justin_ompl (side by side)",
        "target_s": TARGET_SECONDS,
        "tampkit_s": {p: results[p]["tampkit"]["wall_s"] for p in plans},
        "meets_target": all(r["status"] == "ok" and r["wall_s"] <= TARGET_SECONDS for r in ours),
        "speedup_vs_fine_step": {
            p: round(results[p]["fine_step"]["wall_s"] / results[p]["tampkit"]["wall_s"], 2)
            for p in plans
            if "fine_step" in results[p]
        },
        "results": results,
    }
    print(json.dumps(summary))


if __name__ == "__main__":
    main()
