"""The SAPIEN simulator with the bundled robots: the KUKA KR5 executes 4-cup
plans in tray_a (hand-made, and planned by the ompl plugin); Justin's URDF
loads as an articulation that stands where the planner's kinematics puts it
(its coupled torso joint included), and executes a 2-cup plan of the ompl planner."""

from __future__ import annotations

from dataclasses import asdict, replace

import numpy as np
import pytest
import sapien
import sapien.physx as physx
from data import kuka_plans, motion_plans
from tampkit_plugins.ompl import build as build_motion_planner
from tampkit_plugins.ompl.params import OmplParams
from tampkit_plugins.sapien_sim.arm_control import ArmControl, idle_joints, rest_positions
from tampkit_plugins.sapien_sim.params import SapienParams
from tampkit_plugins.sapien_sim.simulator import make_simulator
from tampkit_plugins.sapien_sim.urdf import robot_model, stripped_urdf
from tampkit_plugins.sapien_sim.world import build_world

from tampkit.components import ComponentContext, MotionRequest, SimulationRequest, StageStatus
from tampkit.loading import robot_from_config, scene_from_config
from tampkit.model import GeometricPlan, GeometricState, GeometricStep, Pose, Primitive, PrimitiveKind, SymbolicAction
from tampkit.robot import ArmSpec
from tampkit.testing import compose


def test_the_kuka_nests_four_cups_in_two_stacks_on_the_tray() -> None:
    scene, robot = kuka_plans.kuka_in_tray_a(cups=4)
    plan = kuka_plans.KukaPlanner(scene, robot).plan()
    result = make_simulator(ComponentContext({}, scene, robot, seed=0)).simulate(SimulationRequest(plan))
    assert result.status is StageStatus.OK, result.failure
    final = result.states[-1]
    for lower, upper in (("cup1", "cup2"), ("cup3", "cup4")):
        assert abs(final[upper].position[2] - final[lower].position[2] - kuka_plans.NEST) < 0.005
        assert abs(final[lower].position[2] - kuka_plans.TRAY_TOP) < 0.002


def _swing(articulation: physx.PhysxArticulation, scene: sapien.Scene, arm: ArmSpec) -> np.ndarray:
    """Drive the arm's joints along a sine from home for a second; where they end."""
    joints = {joint.name: joint for joint in articulation.active_joints}
    for link in articulation.links:
        link.disable_gravity = True
    for joint in joints.values():
        joint.set_drive_property(1.0e5, 2.0e3, 1.0e6, "force")
    qpos = np.zeros(articulation.dof)
    order = [list(joints).index(name) for name in arm.joints]
    qpos[order] = arm.home
    articulation.set_qpos(qpos)
    for tick in range(240):
        for name, home in zip(arm.joints, arm.home, strict=True):
            joints[name].set_drive_target(home + 0.8 * np.sin(tick / 40))
            joints[name].set_drive_velocity_target(0.8 * 6 * np.cos(tick / 40))
        scene.step()
    return np.asarray(articulation.qpos)[order]


def test_merging_the_links_of_fixed_joints_keeps_the_arm_s_dynamics(tmp_path) -> None:
    scene_spec, robot = kuka_plans.kuka_in_tray_a(cups=1)
    ends = []
    for merged in (False, True):
        build_world(scene_spec, None, SapienParams())  # the process-wide PhysX settings of a simulation
        scene = sapien.Scene([physx.PhysxCpuSystem()])
        scene.set_timestep(1.0 / 240.0)
        if merged:
            articulation = robot_model(robot.urdf).build(scene, {}, sapien.Pose()).articulation
            assert "gripper_base" not in {link.name for link in articulation.links}
        else:
            stripped = tmp_path / "robot.urdf"
            stripped.write_text(stripped_urdf(robot.urdf))
            articulation = scene.create_urdf_loader().load(str(stripped))
        ends.append(_swing(articulation, scene, robot.arms[0]))
    assert np.allclose(ends[0], ends[1], atol=1e-5)


@pytest.mark.parametrize("name", ["kuka", "justin"])
def test_only_the_hand_may_touch_the_cup_it_grasps_or_lets_go(name: str) -> None:
    scene, robot = motion_plans.load("tray_a", name, ["scene.cups=1"])
    world = build_world(scene, robot, SapienParams())
    control = ArmControl(world.robot, robot, SapienParams())
    for arm in robot.arms:
        hand = control.hand_links(arm)
        assert f"{name}/{arm.tool_link}" in hand and len(hand) == 5  # last link, gripper base, fingers, tool
        assert not {link for other in robot.arms if other is not arm for link in control.hand_links(other)} & hand
        assert len(world.robot_names - hand) > 5  # the arm's other links and the mount may not


def test_justin_loads_with_both_arms_and_grippers() -> None:
    config = compose(["+robot=justin", "+scene=tray_a"])
    robot = robot_from_config(config.robot)
    simulator = make_simulator(ComponentContext({}, scene_from_config(config.scene), robot, seed=0))
    assert {arm.name for arm in simulator.robot.arms} == {"left", "right"}


@pytest.mark.parametrize("posture", [{}, {"torso1": 0.3, "torso2": -0.2}], ids=["rest", "turned-torso"])
def test_simulated_justin_puts_its_hands_where_the_planner_computes_them(posture: dict[str, float]) -> None:
    scene, robot = motion_plans.load("tray_a", "justin", ["scene.cups=1"])
    robot = replace(robot, posture=posture)
    planner = build_motion_planner(ComponentContext(asdict(OmplParams()), scene, robot, seed=0))
    world = build_world(scene, robot, SapienParams())
    control = ArmControl(world.robot, robot, SapienParams())
    rng = np.random.default_rng(0)
    for arm in planner.arms:
        for q in rng.uniform(arm.open.lower, arm.open.upper, size=(3, len(arm.home))):
            control.reset(dict(zip(arm.spec.joints, q, strict=True)))
            planned = arm.open.tool(q)[0]
            simulated = control.tool_pose(arm.spec).to_transformation_matrix()
            assert np.allclose(simulated, planned, atol=1e-4), arm.name


def test_justin_with_its_idle_joints_welded_stands_where_the_driven_joints_put_it() -> None:
    scene, robot = motion_plans.load("tray_a", "justin", ["scene.cups=1"])
    model, left = robot_model(robot.urdf), robot.arms[0]
    rng = np.random.default_rng(0)
    given = {name: float(rng.uniform(low, high)) for name, (low, high) in model.limits.items()}
    rest = rest_positions(model, robot, given)
    locked = {name: rest[name] for name in idle_joints(model, (*left.joints, *left.gripper_joints))}
    assert {"torso1", "torso4", "right_arm1"} <= set(locked) and "left_arm1" not in locked
    poses = []
    for welded in ({}, locked):
        world = build_world(scene, robot, SapienParams(), welded)
        ArmControl(world.robot, robot, SapienParams()).reset(given)
        poses.append({name: world.robot.pose(name).to_transformation_matrix() for name in model.links})
    for name, pose in poses[0].items():
        assert np.allclose(pose, poses[1][name], atol=1e-5), name


@pytest.mark.slow
def test_justin_executes_a_two_cup_tray_plan_of_the_ompl_planner() -> None:
    scene, robot = motion_plans.load("tray_a", "justin", ["scene.cups=2"])
    planner = build_motion_planner(ComponentContext(asdict(OmplParams()), scene, robot, seed=0))
    motion = planner.plan(MotionRequest(motion_plans.tray_plan(scene, cups=2)))
    assert motion.status is StageStatus.OK, motion.failure
    result = make_simulator(ComponentContext({}, scene, robot, seed=0)).simulate(SimulationRequest(motion.plan))
    assert result.status is StageStatus.OK, result.failure
    for name in ("cup1", "cup2"):
        planned, simulated = motion.plan.steps[-1].state[name].position, result.states[-1][name].position
        assert max(abs(a - b) for a, b in zip(planned, simulated, strict=True)) < 0.02
    # the robot track: at the end of each grasp a tool holds the cup as the grasp says
    track = result.robot_track
    assert track is not None and set(track.links) >= {arm.tool_link for arm in robot.arms}
    for index, step in enumerate(motion.plan.steps):
        if step.primitive.kind is PrimitiveKind.GRASP:
            sample = int(np.searchsorted(track.times, result.step_starts[index + 1])) - 1
            cups = result.tracks[step.action.args[0]]
            cup = cups.poses[cups.times.index(track.times[sample])].position
            gaps = [np.linalg.norm(track.positions[sample, track.links.index(a.tool_link)] - cup) for a in robot.arms]
            assert abs(min(gaps) - np.linalg.norm(step.grasp.object_in_tool.position)) < 0.02


def test_trajectories_of_the_ompl_planner_that_drive_the_gripper_execute_cleanly() -> None:
    scene, robot = motion_plans.load("tray_a", overrides=["scene.cups=2"])
    planner = build_motion_planner(ComponentContext(asdict(OmplParams()), scene, robot, seed=0))
    motion = planner.plan(MotionRequest(motion_plans.tray_plan(scene, cups=2)))
    assert motion.status is StageStatus.OK, motion.failure
    assert set(robot.arms[0].gripper_joints) <= set(motion.plan.steps[0].trajectory.joint_names)
    result = make_simulator(ComponentContext({}, scene, robot, seed=0)).simulate(SimulationRequest(motion.plan))
    assert result.status is StageStatus.OK, result.failure
    for name in ("cup1", "cup2"):
        planned, simulated = motion.plan.steps[-1].state[name].position, result.states[-1][name].position
        assert max(abs(a - b) for a, b in zip(planned, simulated, strict=True)) < 0.02


def _nest_plan(plan: GeometricPlan, upper: str, lower: str, nest: float) -> GeometricPlan:
    """``plan`` followed by grasping ``upper``, stacking it ``nest`` up into ``lower`` and releasing it."""
    poses = dict(plan.steps[-1].state.poses)
    x, y, z = poses[lower].position
    steps = list(plan.steps)
    for action, kind, args in (
        ("grasp", PrimitiveKind.GRASP, (upper,)),
        ("stack", PrimitiveKind.MOVE, (upper, lower)),
        ("release", PrimitiveKind.RELEASE, (upper,)),
    ):
        if kind is PrimitiveKind.MOVE:
            poses[upper] = Pose((x, y, z + nest))
        steps.append(GeometricStep(SymbolicAction(action, args), Primitive(kind, 0), GeometricState(dict(poses))))
    return GeometricPlan(plan.initial, tuple(steps))


def test_justin_nests_a_cup_planned_by_the_ompl_planner_in_tray_d_without_slip() -> None:
    """The paper's tray D case in small: cup1 onto the tray where the nested 4-cup plan
    puts it, cup2 into it; the carried cup must come down into the lower one from above."""
    scene, robot = motion_plans.load("tray_d", "justin", ["scene.cups=2"])
    first = motion_plans.pick_and_place(scene, {"cup1": Pose((-0.09, 0.07, 0.7405))})
    plan = _nest_plan(first, "cup2", "cup1", 0.0326)
    planner = build_motion_planner(ComponentContext(asdict(OmplParams()), scene, robot, seed=0))
    motion = planner.plan(MotionRequest(plan))
    assert motion.status is StageStatus.OK, motion.failure
    result = make_simulator(ComponentContext({}, scene, robot, seed=0)).simulate(SimulationRequest(motion.plan))
    assert result.status is StageStatus.OK, result.failure
    final = result.states[-1]
    lower, upper = final["cup1"].position, final["cup2"].position
    assert abs(upper[0] - lower[0]) < 0.005 and abs(upper[1] - lower[1]) < 0.005
    assert 0.015 < upper[2] - lower[2] < 0.035
