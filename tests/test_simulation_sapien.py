"""The SAPIEN simulator against real (CPU) physics: nesting cups, good plans,
cups placed half off the tray, trajectories through obstacles."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from data import sim_plans
from tampkit_plugins.sapien_sim.geometry import cup_profile
from tampkit_plugins.sapien_sim.simulator import SapienSimulator, make_simulator

from tampkit.components import ComponentContext, SimulationRequest, StageStatus
from tampkit.errors import InputError
from tampkit.model import GeometricPlan, Pose, Stage
from tampkit.robot import RobotSpec
from tampkit.timing import Deadline

TRAY_EDGE_X = 0.25
ON_TRAY = sim_plans.Placement("cup1", "tray", Pose((-0.05, 0.05, sim_plans.TRAY_TOP)))
NESTED = sim_plans.Placement("cup2", "cup1", Pose((-0.05, 0.05, sim_plans.TRAY_TOP + 0.03)), "stack")
HALF_OFF = sim_plans.Placement("cup1", "tray", Pose((TRAY_EDGE_X + 0.005, 0.0, sim_plans.TRAY_TOP)))


def simulator(scene, robot: RobotSpec | None = None, **params) -> SapienSimulator:
    return make_simulator(ComponentContext(params, scene, robot, seed=0))


def test_an_identical_cup_nests_with_its_bottom_above_the_lower_cups_bottom() -> None:
    scene = sim_plans.tray_scene(cups=2)
    plan = sim_plans.plan(scene, sim_plans.robot(), [ON_TRAY, NESTED], motion=False)
    result = simulator(scene).simulate(SimulationRequest(plan))
    assert result.status is StageStatus.OK, result.failure
    final = result.states[-1]
    lower, upper = final["cup1"].position, final["cup2"].position
    assert upper[2] - lower[2] == pytest.approx(0.03, abs=0.005)
    assert np.hypot(upper[0] - lower[0], upper[1] - lower[1]) < 0.005
    assert lower[2] == pytest.approx(sim_plans.TRAY_TOP, abs=0.002)
    assert result.robot_track is None and len(result.step_starts) == len(plan.steps)  # objects moved alone


def test_the_cup_profile_tapers_so_that_the_nest_offset_holds() -> None:
    profile = cup_profile(sim_plans.CUP_SIZE, walls=16, wall=0.004, nest_offset=0.03)
    assert 0.0 < profile.bottom_radius < profile.top_radius <= 0.04
    with pytest.raises(ValueError, match="cannot nest"):
        cup_profile(sim_plans.CUP_SIZE, walls=16, wall=0.004, nest_offset=0.005)


def test_a_good_plan_passes_with_the_arm_and_returns_states_and_tracks() -> None:
    scene, robot = sim_plans.tray_scene(cups=2), sim_plans.robot()
    plan = sim_plans.plan(scene, robot, [ON_TRAY, NESTED])
    result = simulator(scene, robot).simulate(SimulationRequest(plan))
    assert result.status is StageStatus.OK, result.failure
    assert len(result.states) == len(plan.steps) == 6
    for simulated, step in zip(result.states, plan.steps, strict=True):
        for name in ("cup1", "cup2"):
            assert np.linalg.norm(np.subtract(simulated[name].position, step.state[name].position)) < 0.01
    assert set(result.tracks) == {o.name for o in scene.objects}
    track = result.tracks["cup2"]
    assert len(track.times) == len(track.poses) > 100
    heights = [p.position[2] for p in track.poses]
    assert max(heights) > sim_plans.TRAY_TOP + 0.1
    assert result.tracks["table"].poses[0] == result.tracks["table"].poses[-1]
    robot_track = result.robot_track
    assert robot_track is not None and 10 < len(robot_track.times) < len(track.times) / 2  # sampled less often
    assert set(robot_track.times) <= set(track.times) and robot_track.times[-1] == track.times[-1]
    assert robot_track.positions.shape == (len(robot_track.times), len(robot_track.links), 3)
    assert robot_track.parents[0] == -1 and all(0 <= p < i for i, p in enumerate(robot_track.parents) if i)
    starts = result.step_starts
    assert len(starts) == len(plan.steps) and starts[0] > 0.0 and list(starts) == sorted(set(starts))
    # the tool keeps its hold on cup2 from the end of its grasp (step 4) to its release (step 6)
    tool = robot_track.links.index(robot.arms[0].tool_link)
    cup2 = dict(zip(track.times, track.poses, strict=True))
    held = [i for i, t in enumerate(robot_track.times) if starts[4] <= t <= starts[5]]
    gaps = [np.linalg.norm(robot_track.positions[i, tool] - cup2[robot_track.times[i]].position) for i in held]
    assert held and max(gaps) - min(gaps) < 0.01 and max(gaps) < 0.12


def test_a_friction_grasp_and_an_attached_grasp_both_carry_the_cup() -> None:
    scene, robot = sim_plans.tray_scene(cups=1), sim_plans.robot()
    plan = sim_plans.plan(scene, robot, [ON_TRAY])
    for grasp in ("friction", "attach"):
        result = simulator(scene, robot, grasp=grasp).simulate(SimulationRequest(plan))
        assert result.status is StageStatus.OK, (grasp, result.failure)


def test_a_grasp_that_closes_on_nothing_fails_as_missed() -> None:
    scene, robot = sim_plans.tray_scene(cups=1), sim_plans.robot()
    plan = sim_plans.plan(scene, robot, [ON_TRAY])
    x, y, z = scene.initial["cup1"].position
    moved = scene.initial.with_poses({"cup1": Pose((x, y - 0.12, z))})
    elsewhere = dataclasses.replace(plan, initial=moved)
    result = simulator(dataclasses.replace(scene, initial=moved), robot).simulate(SimulationRequest(elsewhere))
    assert result.status is StageStatus.FAILED and result.failure.reason == "grasp_missed"
    assert result.failure.details["step"] == 1 and result.failure.details["object"] == "cup1"


def test_a_cup_that_ends_away_from_its_planned_pose_fails_as_a_deviation() -> None:
    scene, robot = sim_plans.tray_scene(cups=1), sim_plans.robot()
    plan = sim_plans.plan(scene, robot, [ON_TRAY])
    last = plan.steps[-1]
    x, y, z = last.state["cup1"].position
    claimed = dataclasses.replace(last, state=last.state.with_poses({"cup1": Pose((x + 0.05, y, z))}))
    result = simulator(scene, robot).simulate(SimulationRequest(plan.with_steps([*plan.steps[:-1], claimed])))
    assert result.status is StageStatus.FAILED and result.failure.reason == "pose_deviation"
    assert result.failure.details["step"] == 3 and 0.04 < result.failure.details["error"] < 0.06


def test_a_cup_released_half_off_the_tray_edge_tips_and_fails() -> None:
    scene, robot = sim_plans.tray_scene(cups=1), sim_plans.robot()
    plan = sim_plans.plan(scene, robot, [HALF_OFF])
    result = simulator(scene, robot).simulate(SimulationRequest(plan))
    assert result.status is StageStatus.FAILED
    failure = result.failure
    assert failure.stage is Stage.SIMULATION
    assert failure.reason in ("tipped", "fell")
    assert failure.details["step"] == 3 and failure.details["object"] == "cup1"
    assert "step 3" in failure.message and "cup1" in failure.message
    assert len(result.states) == 2


def test_a_cup_placed_half_off_the_tray_fails_without_a_robot_too() -> None:
    scene = sim_plans.tray_scene(cups=1)
    plan = sim_plans.plan(scene, sim_plans.robot(), [HALF_OFF], motion=False)
    result = simulator(scene).simulate(SimulationRequest(plan))
    assert result.status is StageStatus.FAILED and result.failure.reason in ("tipped", "fell")


def _through_obstacle() -> tuple[object, RobotSpec, GeometricPlan]:
    """A tall post on the table where the carrying move passes."""
    robot = sim_plans.robot()
    free = sim_plans.plan(sim_plans.tray_scene(cups=1), robot, [ON_TRAY])
    carry = free.steps[1].trajectory
    middle = np.mean(carry.waypoints[1:3], axis=0)
    yaw, reach = middle[0], middle[2]
    distance = reach + 0.455 - 0.05
    bx, by, _ = robot.base.position
    post = Pose((bx + distance * np.cos(yaw), by + distance * np.sin(yaw), sim_plans.TABLE_TOP))
    scene = sim_plans.tray_scene(cups=1, obstacles={"post": (post, (0.05, 0.05, 0.4))})
    return scene, robot, sim_plans.plan(scene, robot, [ON_TRAY])


def test_a_trajectory_through_a_fixed_obstacle_fails_naming_the_contact() -> None:
    scene, robot, plan = _through_obstacle()
    result = simulator(scene, robot).simulate(SimulationRequest(plan))
    assert result.status is StageStatus.FAILED
    failure = result.failure
    assert failure.reason == "unplanned_contact"
    assert failure.details["step"] == 2
    bodies = failure.details["bodies"]
    assert "post" in bodies
    other = next(b for b in bodies if b != "post")
    assert other.startswith("cylinder_arm/") or other == "cup1"
    assert "post" in failure.message


def test_a_plan_mixing_steps_with_and_without_trajectories_is_refused() -> None:
    scene, robot = sim_plans.tray_scene(cups=1), sim_plans.robot()
    plan = sim_plans.plan(scene, robot, [ON_TRAY])
    steps = list(plan.steps)
    steps[1] = dataclasses.replace(steps[1], trajectory=None)
    result = simulator(scene, robot).simulate(SimulationRequest(plan.with_steps(steps)))
    assert result.status is StageStatus.FAILED
    assert result.failure.reason == "incomplete_motion" and result.failure.details["steps"] == [2]


def test_an_expired_deadline_times_out() -> None:
    scene, robot = sim_plans.tray_scene(cups=1), sim_plans.robot()
    plan = sim_plans.plan(scene, robot, [ON_TRAY])
    result = simulator(scene, robot).simulate(SimulationRequest(plan, Deadline.after(0.0)))
    assert result.status is StageStatus.TIMEOUT and result.failure.reason == "timeout"


def test_bad_parameters_name_the_key() -> None:
    scene = sim_plans.tray_scene(cups=1)
    with pytest.raises(InputError, match=r"simulator\.params\.grasp"):
        simulator(scene, grasp="glue")
    with pytest.raises(InputError, match=r"simulator\.params\.timestep"):
        simulator(scene, timestep=0.0)


def test_a_robot_config_naming_a_joint_the_urdf_lacks_is_bad_input() -> None:
    robot = sim_plans.robot()
    arm = dataclasses.replace(robot.arms[0], gripper_joints=("thumb",))
    with pytest.raises(InputError, match="thumb"):
        simulator(sim_plans.tray_scene(cups=1), dataclasses.replace(robot, arms=(arm,)))


def test_a_urdf_that_does_not_parse_is_bad_input(tmp_path) -> None:
    broken = tmp_path / "broken.urdf"
    broken.write_text("<robot name='x'><link name=")
    with pytest.raises(InputError, match=r"broken\.urdf"):
        simulator(sim_plans.tray_scene(cups=1), dataclasses.replace(sim_plans.robot(), urdf=broken))
