"""Benchmark of the SAPIEN simulator: the simulation stage's time per plan, KUKA KR5 and Justin, 1 and 4 cups.

Plans in tray_a: ``kuka_1``, ``kuka_4``, ``justin_1`` and ``justin_4`` take
the first 1 or 4 cups onto the tray side by side, with grasps and
trajectories from the ompl motion planner (seed 0; Justin with ``arm:
auto``); ``kuka_nested`` puts four cups on the tray as two nested pairs
(trajectories from inverse kinematics, see tests/data/kuka_plans.py).

Each plan is simulated side by side, in the same run and process, with
tampkit's settings (adaptive steps: 1/240 s while the robot knocks an
object, 1/120 s while it touches one or objects move, 1/30 s while only the
robot moves in free space) and with ``uniform``: every step 1/240 s,
contacts looked at every other step and the robot solved with the objects'
16/2 iterations, as the simulator stepped before issue 8 (the rest as now:
the URDF parsed once per process, idle joints welded, fixed links merged).
``kuka_nested`` also runs with the settings a user would pick otherwise
(SAPIEN's own 10 ms step and 10/1 solver iterations, and a fine 1 ms step)
and with a friction-only grasp. Every run builds its simulator afresh,
as a sweep does per job, in a warm process (the URDFs parsed once).

For each: the median wall and CPU time, the physics steps taken, the
outcome, and how well the physics kept the plan (the worst final pose
error, the nested cups' offset). Targets (issue 8, 30x the paper's Table 3):
at most 0.05 s per placed cup for the KUKA, 0.08 s for Justin; the machine
this is checked on has 2 shared cores, so compare the columns of one run.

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
from tampkit_plugins.sapien_sim import world
from tampkit_plugins.sapien_sim.simulator import make_simulator

from tampkit.components import ComponentContext, MotionRequest, SimulationRequest

TARGET_PER_CUP_S = {"kuka": 0.05, "justin": 0.08}
UNIFORM = {
    "timestep": 1 / 240,
    "object_timestep": 1 / 240,
    "robot_timestep": 1 / 240,
    "contact_interval": 1 / 120,
    "robot_solver_position_iterations": 16,
    "robot_solver_velocity_iterations": 2,
}
SETTINGS = {"tampkit": {}, "uniform": UNIFORM}
OTHER_SETTINGS = {
    "friction_grasp": {"grasp": "friction"},
    "sapien_defaults": {
        "timestep": 0.01,
        "object_timestep": 0.01,
        "robot_timestep": 0.01,
        "solver_position_iterations": 10,
        "solver_velocity_iterations": 1,
        "contact_interval": 0.01,
    },
    "fine_step": {
        "timestep": 0.001,
        "object_timestep": 0.001,
        "robot_timestep": 0.001,
        "solver_position_iterations": 10,
        "solver_velocity_iterations": 1,
        "contact_interval": 0.001,
    },
}


class StepCounter:
    """Counts the physics steps of the simulations run inside it."""

    def __init__(self) -> None:
        self.steps = 0
        self._step = world.World.step

    def __enter__(self) -> StepCounter:
        counter, step = self, self._step

        def counted(self: world.World, timestep: float) -> None:
            counter.steps += 1
            step(self, timestep)

        world.World.step = counted  # type: ignore[method-assign]
        return self

    def __exit__(self, *_: object) -> None:
        world.World.step = self._step  # type: ignore[method-assign]


def measure(scene, robot, plan, params: dict, repeats: int) -> dict:
    """Simulate ``plan`` ``repeats`` times with ``params`` (a fresh simulator each
    time); the median wall and CPU times, the steps and the outcome."""
    walls, cpus, result = [], [], None
    for _ in range(repeats):
        with StepCounter() as counter:
            started, cpu = time.perf_counter(), time.process_time()
            simulator = make_simulator(ComponentContext(params, scene, robot, seed=0))
            result = simulator.simulate(SimulationRequest(plan))
            walls.append(time.perf_counter() - started)
            cpus.append(time.process_time() - cpu)
    assert result is not None
    figures = {
        "status": result.status.value,
        "failure": None if result.failure is None else result.failure.message,
        "wall_s": round(statistics.median(walls), 4),
        "cpu_s": round(statistics.median(cpus), 4),
        "steps": counter.steps,
        "simulated_s": round(result.tracks["cup1"].times[-1], 2) if result.tracks else 0.0,
    }
    if result.states and len(result.states) == len(plan.steps):
        final, planned = result.states[-1], plan.steps[-1].state
        cups = [o.name for o in scene.movable]
        errors = [np.linalg.norm(np.subtract(final[c].position, planned[c].position)) for c in cups]
        figures["worst_pose_error_m"] = round(float(max(errors)), 4)
        nested = [(a, b) for a in cups for b in cups if a != b and _nested(planned, a, b)]
        if nested:
            figures["nest_offsets_m"] = [round(final[b].position[2] - final[a].position[2], 4) for a, b in nested]
    return figures


def _nested(state, lower: str, upper: str) -> bool:
    a, b = state[lower].position, state[upper].position
    return b[2] > a[2] + 0.01 and np.hypot(a[0] - b[0], a[1] - b[1]) < 0.01


def ompl_plan(scene, robot, cups: int):
    """A tray plan of ``cups`` cups with the ompl planner's grasps and trajectories."""
    planner = build_motion_planner(ComponentContext(asdict(OmplParams()), scene, robot, seed=0))
    result = planner.plan(MotionRequest(motion_plans.tray_plan(scene, cups=cups)))
    if result.plan is None:
        raise SystemExit(f"the ompl planner failed: {result.failure}")
    return result.plan


def plans() -> dict[str, tuple]:
    """Every benchmarked plan, by name, with its scene and robot."""
    found = {}
    for robot_name in ("kuka", "justin"):
        for cups in (1, 4):
            scene, robot = motion_plans.load("tray_a", robot_name, [f"scene.cups={cups}"])
            found[f"{robot_name}_{cups}"] = (scene, robot, ompl_plan(scene, robot, cups))
    scene, robot = kuka_plans.kuka_in_tray_a(cups=4)
    found["kuka_nested"] = (scene, robot, kuka_plans.KukaPlanner(scene, robot).plan())
    return found


def main() -> None:
    """Time the physics check of each case and print the figures, the last line as JSON."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3, help="runs per setting (the median is reported)")
    args = parser.parse_args()
    results: dict[str, dict] = {}
    cases = plans()
    for name, (scene, robot, plan) in cases.items():
        make_simulator(ComponentContext({}, scene, robot, seed=0)).simulate(SimulationRequest(plan))  # warm-up
        settings = SETTINGS | (OTHER_SETTINGS if name == "kuka_nested" else {})
        results[name] = {}
        for setting, params in settings.items():
            results[name][setting] = measure(scene, robot, plan, params, args.repeats)
            print(f"{name:12s} {setting:16s} {json.dumps(results[name][setting])}", flush=True)
    per_cup = {}
    for name, (scene, _, _) in cases.items():
        ours = results[name]["tampkit"]
        per_cup[name] = round(ours["wall_s"] / len(scene.movable), 4)
    summary = {
        "benchmark": "simulation",
        "plans": "tray_a: kuka and justin with 1 and 4 cups side by side (ompl), kuka 4 cups in two nests (IK)",
        "target_per_cup_s": TARGET_PER_CUP_S,
        "tampkit_wall_s": {name: results[name]["tampkit"]["wall_s"] for name in cases},
        "tampkit_wall_per_cup_s": per_cup,
        "meets_target": {
            name: results[name]["tampkit"]["status"] == "ok" and per_cup[name] <= TARGET_PER_CUP_S[name.split("_")[0]]
            for name in cases
        },
        "speedup_vs_uniform": {
            name: round(results[name]["uniform"]["wall_s"] / results[name]["tampkit"]["wall_s"], 2) for name in cases
        },
        "results": results,
    }
    print(json.dumps(summary))


if __name__ == "__main__":
    main()
