"""Benchmark of the SAPIEN simulator: a 4-cup plan of the KUKA KR5 in tray_a.

The plan grasps, moves and releases four cups onto the tray as two nested
pairs (12 steps, trajectories from inverse kinematics; see
tests/data/kuka_plans.py). It is simulated side by side, in the same run,
with tampkit's physics settings and with the settings a user would pick
otherwise: SAPIEN's own defaults (a 10 ms step, 10/1 solver iterations) and a
fine 1 ms step, both checking contacts every step. For each: wall time, the
outcome, and how well the physics kept the plan (the nested cups' offset,
the worst final pose error). Target (issue 7): at most 10 s on 2 cores.

    .venv/bin/python benchmarks/bench_simulation.py [--repeats N]

The last line of the output is the figures as JSON.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from data import kuka_plans
from tampkit_plugins.sapien_sim.simulator import make_simulator

from tampkit.components import ComponentContext, SimulationRequest

TARGET_SECONDS = 10.0
SETTINGS = {
    "tampkit": {},
    "sapien_defaults": {
        "timestep": 0.01,
        "solver_position_iterations": 10,
        "solver_velocity_iterations": 1,
        "contact_every": 1,
    },
    "fine_step": {
        "timestep": 0.001,
        "solver_position_iterations": 10,
        "solver_velocity_iterations": 1,
        "contact_every": 1,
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
        figures["nest_offsets_m"] = [
            round(final[upper].position[2] - final[lower].position[2], 4)
            for lower, upper in (("cup1", "cup2"), ("cup3", "cup4"))
        ]
    return figures


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=1, help="runs per setting (the median is reported)")
    args = parser.parse_args()
    scene, robot = kuka_plans.kuka_in_tray_a(cups=4)
    plan = kuka_plans.KukaPlanner(scene, robot).plan()
    results = {}
    for name, params in SETTINGS.items():
        results[name] = measure(scene, robot, plan, params, args.repeats)
        print(f"{name:16s} {json.dumps(results[name])}")
    ours = results["tampkit"]
    summary = {
        "benchmark": "simulation",
        "plan": f"kuka tray_a, 4 cups, {len(plan.steps)} steps",
        "target_s": TARGET_SECONDS,
        "tampkit_s": ours["wall_s"],
        "meets_target": ours["status"] == "ok" and ours["wall_s"] <= TARGET_SECONDS,
        "speedup_vs_fine_step": round(results["fine_step"]["wall_s"] / ours["wall_s"], 2),
        "settings": results,
    }
    print(json.dumps(summary))


if __name__ == "__main__":
    main()
