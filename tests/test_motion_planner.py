"""The ``ompl`` motion planner on hand-made geometric plans with the KUKA."""

from __future__ import annotations

import itertools
from dataclasses import asdict, replace
from typing import Any

import fcl
import numpy as np
import pytest
from data.motion_plans import load, pick_and_place, saucer_plan, tray_plan
from tampkit_plugins.ompl import build
from tampkit_plugins.ompl.collision import (
    CollisionChecker,
    HeldObject,
    Obstacle,
    adjacent_pairs,
    interpolate,
    object_solid,
    scene_obstacles,
)
from tampkit_plugins.ompl.grasps import top_grasps
from tampkit_plugins.ompl.kinematics import ArmKinematics
from tampkit_plugins.ompl.params import OmplParams
from tampkit_plugins.ompl.planning import PathSource, densify, duration, shortcut
from tampkit_plugins.ompl.transforms import pose_matrix

from tampkit import testing
from tampkit.components import ComponentContext, MotionRequest, StageStatus
from tampkit.errors import InputError
from tampkit.model import Pose, PrimitiveKind, Scene, WorldObject
from tampkit.results import RunStatus
from tampkit.timing import Deadline


def _planner(scene: Scene, robot: Any, **params: Any) -> Any:
    return build(ComponentContext({**asdict(OmplParams()), **params}, scene, robot, 0))


def _with_obstacle(
    scene: Scene, name: str, position: tuple[float, float, float], size: tuple[float, float, float]
) -> Scene:
    obstacle = WorldObject(name, "obstacle", size)
    return replace(scene, objects=(*scene.objects, obstacle), initial=scene.initial.with_poses({name: Pose(position)}))


@pytest.fixture(scope="module")
def tray_result() -> Any:
    scene, robot = load("tray_a")
    plan = tray_plan(scene)
    return scene, robot, plan, _planner(scene, robot).plan(MotionRequest(plan))


def test_a_four_cup_plan_gets_grasps_and_continuous_trajectories(tray_result: Any) -> None:
    _scene, robot, plan, result = tray_result
    assert result.status is StageStatus.OK, result.failure
    arm = robot.arms[0]
    steps = result.plan.steps
    assert len(steps) == len(plan.steps) == 12
    np.testing.assert_allclose(steps[0].trajectory.waypoints[0][:6], arm.home)
    previous = None
    for step in steps:
        trajectory = step.trajectory
        assert trajectory.joint_names == (*arm.joints, *arm.gripper_joints)
        assert all(b > a for a, b in zip(trajectory.times, trajectory.times[1:], strict=False))
        assert step.grasp is not None and step.grasp.object == step.action.args[0]
        if previous is not None:
            np.testing.assert_allclose(trajectory.waypoints[0][:6], previous[:6], atol=1e-9)
        previous = trajectory.waypoints[-1]
    grasp = steps[0].trajectory.waypoints[-1]
    assert grasp[6:] == (arm.gripper_closed, arm.gripper_closed)
    # a top grasp holds the cup below the tool, 3 cm under its rim
    assert steps[0].grasp.object_in_tool.position[2] == pytest.approx(0.07, abs=1e-3)


def test_the_open_hand_moves_free_of_collisions_to_each_grasp_and_away_from_each_release(tray_result: Any) -> None:
    scene, _robot, plan, result = tray_result
    planner = _planner(scene, _robot)
    arm = planner.arms[0]
    poses = dict(plan.initial.poses)
    checked = set()
    for step in result.plan.steps:
        waypoints = np.array(step.trajectory.waypoints)[:, :6] if step.trajectory is not None else None
        if step.primitive.kind is PrimitiveKind.GRASP:
            path = waypoints[:-1]  # before the fingers close, among the objects where they were
            checker = CollisionChecker(arm.open, scene_obstacles(scene, poses))
        elif step.primitive.kind is PrimitiveKind.RELEASE:
            path = waypoints[1:]  # once the fingers are open, among the objects where they now are
            checker = CollisionChecker(arm.open, scene_obstacles(scene, dict(step.state.poses)))
        else:
            poses = dict(step.state.poses)
            continue
        assert checker.valid(densify(path, 0.02)).all(), step.action
        checked.add(step.primitive.kind)
        poses = dict(step.state.poses)
    assert checked == {PrimitiveKind.GRASP, PrimitiveKind.RELEASE}


def test_two_cups_very_close_on_the_saucer_make_the_second_placement_fail() -> None:
    """The paper's example, with its robot program's one grasp (fingers closing along the line of the cups)."""
    scene, robot = load("saucer")
    planner = _planner(scene, robot, top_grasp_yaws=[0.0], side_grasps=False)
    result = planner.plan(MotionRequest(saucer_plan(scene, gap=0.005)))
    assert result.status is StageStatus.FAILED
    failure = result.failure
    assert failure.reason == "ik_unreachable"
    assert failure.details["step"] == 5 and failure.details["object"] == "cup2"
    assert failure.details["blocked_by"] == ["cup1"]
    assert "gripper would hit cup1" in failure.message
    apart = planner.plan(MotionRequest(saucer_plan(scene, gap=0.06)))
    assert apart.status is StageStatus.OK, apart.failure


def test_with_more_grasps_the_close_cups_are_placed_with_a_turned_grasp() -> None:
    scene, robot = load("saucer")
    result = _planner(scene, robot).plan(MotionRequest(saucer_plan(scene, gap=0.005)))
    assert result.status is StageStatus.OK, result.failure
    held = result.plan.steps[4].grasp.object_in_tool.orientation
    assert abs(held[0]) < 0.99  # not the yaw-0 grasp


def test_a_start_in_collision_is_reported() -> None:
    scene, robot = load("tray_a")
    tool_at_home = (-0.07, 0.0, 1.28)
    blocked = _with_obstacle(scene, "lamp", tool_at_home, (0.1, 0.1, 0.1))
    result = _planner(blocked, robot).plan(MotionRequest(tray_plan(blocked, cups=1)))
    assert result.failure.reason == "start_in_collision"
    assert result.failure.details["step"] == 1
    assert any("lamp" in pair for pair in result.failure.details["collisions"])


def test_a_place_out_of_reach_is_ik_unreachable() -> None:
    scene, robot = load("tray_a")
    plan = pick_and_place(scene, {"cup1": Pose((0.6, 0.0, 0.72))}, support="table")
    result = _planner(scene, robot).plan(MotionRequest(plan))
    assert result.failure.reason == "ik_unreachable"
    assert result.failure.details == {**result.failure.details, "step": 2, "object": "cup1", "reached": False}


def _walled() -> tuple[Scene, Any, Any]:
    scene, robot = load("tray_a")
    walled = _with_obstacle(scene, "wall", (0.05, 0.12, 0.72), (0.3, 0.04, 0.24))
    plan = pick_and_place(walled, {"cup3": Pose((0.05, -0.05, 0.74))})
    return walled, robot, plan


def test_no_path_in_time_is_reported() -> None:
    scene, robot, plan = _walled()
    result = _planner(scene, robot, time_limit=1e-4).plan(MotionRequest(plan))
    assert result.failure.reason == "no_path"
    assert result.failure.details["step"] == 2 and result.failure.details["object"] == "cup3"
    assert result.failure.details["planner_status"] in {"Timeout", "Approximate solution"}


@pytest.mark.parametrize("seconds", [0.0, 0.02])
def test_a_run_whose_time_runs_out_in_motion_is_a_timeout_not_a_missing_path(seconds: float) -> None:
    scene, robot, plan = _walled()
    result = _planner(scene, robot, time_limit=30.0).plan(MotionRequest(plan, Deadline.after(seconds)))
    assert result.status is StageStatus.TIMEOUT and result.failure.reason == "timeout"


@pytest.mark.parametrize("name", ["RRTConnect", "PRM", "KPIECE1"])
def test_planners_by_name_find_a_path_around_a_wall(name: str) -> None:
    scene, robot, plan = _walled()
    result = _planner(scene, robot, planner=name, time_limit=20.0).plan(MotionRequest(plan))
    assert result.status is StageStatus.OK, result.failure


def test_an_unknown_planner_is_bad_input() -> None:
    scene, robot = load("tray_a")
    with pytest.raises(InputError, match=r"motion\.params\.planner=.Dijkstra."):
        _planner(scene, robot, planner="Dijkstra")


def test_justin_places_a_cup_on_the_tray() -> None:
    scene, robot = load("tray_a", "justin")
    plan = pick_and_place(scene, {"cup3": Pose((0.05, 0.05, 0.74))})
    result = _planner(scene, robot).plan(MotionRequest(plan))
    assert result.status is StageStatus.OK, result.failure
    assert result.plan.steps[0].trajectory.joint_names[0] in ("left_arm1", "right_arm1")


def test_side_grasps_alone_place_a_cup() -> None:
    scene, robot = load("tray_a", overrides=["scene.cups=1"])
    x, y, z = scene.initial["cup1"].position
    plan = pick_and_place(scene, {"cup1": Pose((x - 0.1, y, z))}, support="table")
    result = _planner(scene, robot, top_grasp_depths=[]).plan(MotionRequest(plan))
    assert result.status is StageStatus.OK, result.failure  # without top grasps: a side grasp


def test_state_poses_are_untouched(tray_result: Any) -> None:
    _scene, _robot, plan, result = tray_result
    assert [s.state for s in result.plan.steps] == [s.state for s in plan.steps]
    assert result.plan.initial == plan.initial


def _solid(kind: str, dims: tuple[float, ...], transform: np.ndarray) -> fcl.CollisionObject:
    geometry = {
        "box": lambda: fcl.Box(*dims),
        "cylinder": lambda: fcl.Cylinder(*dims),
        "sphere": lambda: fcl.Sphere(*dims),
    }
    return fcl.CollisionObject(geometry[kind](), fcl.Transform(transform[:3, :3], transform[:3, 3]))


def _exhaustive_valid(
    kinematics: ArmKinematics, obstacles: list[Obstacle], q: np.ndarray, held: HeldObject | None, ignores: set[str]
) -> bool:
    """Every shape against every obstacle and every other shape, with python-fcl alone."""
    if not kinematics.within_limits(q)[0]:
        return False
    model = kinematics.model
    frames = kinematics.forward(q)
    moving = [
        (link, _solid(shape.kind, shape.dims, kinematics.link_transform(frames, link)[0] @ shape.origin))
        for link in kinematics.moving_links
        for shape in model.shapes.get(link, ())
    ]
    if held is not None:
        moving.append(("held", _solid(held.kind, held.dims, kinematics.tool(q)[0] @ held.in_tool)))
    static = [
        (link, _solid(shape.kind, shape.dims, transform @ shape.origin))
        for link, transform in kinematics.static_links.items()
        for shape in model.shapes.get(link, ())
    ]
    world = [(o.name, _solid(o.kind, o.dims, o.centre)) for o in obstacles]
    excluded = adjacent_pairs(model)

    def collide(a: fcl.CollisionObject, b: fcl.CollisionObject) -> bool:
        return bool(fcl.collide(a, b, fcl.CollisionRequest(), fcl.CollisionResult()))

    for i, (link, solid) in enumerate(moving):
        is_held = link == "held"
        if any(collide(solid, other) for name, other in world if not (is_held and name in ignores)):
            return False
        if any(collide(solid, other) for name, other in static if is_held or frozenset((link, name)) not in excluded):
            return False
        for name, other in moving[i + 1 :]:
            touching = name == "held" and held is not None and link in held.touching_links
            if name != link and not touching and frozenset((link, name)) not in excluded and collide(solid, other):
                return False
    return True


@pytest.mark.parametrize("robot", ["kuka", "justin"])
@pytest.mark.parametrize("holding", [False, True])
def test_the_checker_agrees_with_python_fcl_on_every_pair(robot: str, holding: bool) -> None:
    scene, spec = load("tray_a", robot)
    arm = _planner(scene, spec).arms[0]
    cup = scene.movable[0]
    held, ignores = None, {"tray"}
    kinematics = arm.open
    if holding:
        local = object_solid(cup, Pose((0.0, 0.0, 0.0)), shrink=0.003)
        in_tool = np.linalg.inv(top_grasps(cup, [0.0], 0.03)[0].tool_in_object) @ local.centre
        links = {kinematics.model.joints[j].child for j in arm.spec.gripper_joints} | {arm.spec.tool_link}
        held = HeldObject(cup.name, local.kind, local.dims, in_tool, frozenset(links))
        kinematics = arm.holding(0.5 * cup.size[0])
    obstacles = scene_obstacles(scene, dict(scene.initial.poses), skip=[cup.name] if holding else [])
    checker = CollisionChecker(kinematics, obstacles, held=held, held_ignores=ignores)
    rng = np.random.default_rng(11)
    q = arm.home + rng.normal(0.0, 0.7, size=(400, len(arm.home)))
    expected = np.array([_exhaustive_valid(kinematics, obstacles, row[None], held, ignores) for row in q])
    assert 0.1 < expected.mean() < 0.9  # both kinds of configuration are tested
    np.testing.assert_array_equal(checker.valid(q), expected)


def test_shortcutting_straightens_a_free_detour_and_keeps_a_path_free() -> None:
    scene, robot = load("tray_a")
    arm = _planner(scene, robot).arms[0]
    checker = CollisionChecker(arm.open, scene_obstacles(scene, dict(scene.initial.poses)))
    turns = np.array([[0.0, 0, 0, 0, 0, 0], [0.3, 0, 0, 0, 0, 0], [0.3, 0, 0, 0.3, 0, 0], [0, 0, 0, 0.3, 0, 0]])
    detour = arm.home + turns
    assert checker.valid(densify(detour, 0.02)).all()
    rng = np.random.default_rng(0)
    np.testing.assert_allclose(shortcut(checker, detour, 0.02, rng, 10, np.inf), detour[[0, -1]])
    walled, _robot, plan = _walled()
    result = _planner(walled, robot, via_height=0.0).plan(MotionRequest(plan))
    assert result.status is StageStatus.OK, result.failure
    wall = CollisionChecker(arm.open, scene_obstacles(walled, dict(plan.initial.poses)))
    path = np.array(result.plan.steps[0].trajectory.waypoints)[:-1, :6]
    assert wall.valid(densify(path, 0.02)).all()


def test_densify_gives_the_states_of_each_segment() -> None:
    path = np.random.default_rng(2).normal(size=(5, 6))
    pieces = [interpolate(a, b, 0.05)[:-1] for a, b in itertools.pairwise(path)]
    np.testing.assert_allclose(densify(path, 0.05), np.vstack([*pieces, path[-1:]]))


def test_a_seed_gives_the_same_plan(tray_result: Any) -> None:
    scene, robot, _plan, _result = tray_result
    plan = tray_plan(scene, cups=1)
    first, second = (_planner(scene, robot).plan(MotionRequest(plan)) for _ in range(2))
    assert [s.trajectory for s in first.plan.steps] == [s.trajectory for s in second.plan.steps]


def _clearances(planner: Any, result: Any, scene: Scene, obstacle: str) -> list[tuple[float, float]]:
    """Per step, the smallest python-fcl distance from the arm's links, and from the held object
    before it is lowered (``inf`` if none), to ``obstacle`` over the step's trajectory
    interpolated at the planner's resolution."""
    arm = planner.arms[0]
    solid = object_solid(scene.object(obstacle), scene.initial.poses[obstacle])
    target = _solid(solid.kind, solid.dims, solid.centre)
    model, dof, lowering = arm.open.model, len(arm.spec.joints), planner.params.straight_steps

    def distance(kind: str, dims: tuple[float, ...], transform: np.ndarray) -> float:
        return float(fcl.distance(_solid(kind, dims, transform), target, fcl.DistanceRequest(), fcl.DistanceResult()))

    smallest = []
    for step in result.plan.steps:
        rows = np.array(step.trajectory.waypoints)
        links, held = [np.inf], [np.inf]
        for grip, group in itertools.groupby(rows, key=lambda row: tuple(row[dof:])):
            kinematics = arm.open.with_values(dict(zip(arm.spec.gripper_joints, grip, strict=True)))
            q = densify(np.array(list(group))[:, :dof], planner.params.resolution)
            frames = kinematics.forward(q)
            for n in range(len(q)):
                links += [
                    distance(
                        shape.kind, shape.dims, kinematics.link_transform(frames[n : n + 1], link)[0] @ shape.origin
                    )
                    for link in kinematics.moving_links
                    for shape in model.shapes.get(link, ())
                ]
        if step.primitive.kind.value == "move":
            local = object_solid(scene.object(step.action.args[0]), Pose((0.0, 0.0, 0.0)))
            in_tool = pose_matrix(step.grasp.object_in_tool) @ local.centre
            carried = densify(rows[: len(rows) - lowering, :dof], planner.params.resolution)
            held += [distance(local.kind, local.dims, tool @ in_tool) for tool in arm.open.tool(carried)]
        smallest.append((min(links), min(held)))
    return smallest


@pytest.mark.parametrize("gap", [0.005, 0.0], ids=["5mm", "touching"])
def test_every_motion_keeps_the_clearance_from_a_fixed_block_beside_the_place(gap: float) -> None:
    """A fixed block 5 mm beside where a cup is put down, or touching it (no surface the cup
    stands on, for all that): the grasp, the carry, the lowering and the release keep
    ``clearance`` from it, and so does the cup until it is lowered (the geometry put it next to
    the block)."""
    scene, robot = load("tray_a")
    blocked = _with_obstacle(scene, "block", (0.05 + 0.04 + gap + 0.05, 0.0, 0.74), (0.1, 0.1, 0.05))
    plan = pick_and_place(blocked, {"cup3": Pose((0.05, 0.0, 0.74))})
    clearance = OmplParams().clearance
    planner = _planner(blocked, robot)
    result = planner.plan(MotionRequest(plan))
    assert result.status is StageStatus.OK, result.failure
    kept = _clearances(planner, result, blocked, "block")
    assert min(min(step) for step in kept) >= clearance - 1e-9, kept


def test_free_motions_go_at_transit_speed_and_straight_moves_beside_objects_slower(tray_result: Any) -> None:
    scene, robot, _plan, result = tray_result
    params = OmplParams()
    kinematics = _planner(scene, robot).arms[0].open
    rated = kinematics.velocity
    free = rated * params.transit_velocity_scale
    grasp = result.plan.steps[0].trajectory
    q, times = np.array(grasp.waypoints)[:, : len(rated)], np.array(grasp.times)
    seconds = np.diff(times)
    joint_speeds = np.abs(np.diff(q, axis=0)) / seconds[:, None]
    tool_speeds = np.linalg.norm(np.diff(kinematics.tool(q)[:, :3, 3], axis=0), axis=1) / seconds
    assert np.max(joint_speeds[0] / free) == pytest.approx(1.0)
    approach = slice(-1 - params.straight_steps, -1)
    joint_share = np.max(joint_speeds[approach] / (rated * params.velocity_scale), axis=1)
    tool_share = tool_speeds[approach] / params.straight_speed
    assert np.all(joint_share <= 1 + 1e-9) and np.all(tool_share <= 1 + 1e-9)
    np.testing.assert_allclose(np.maximum(joint_share, tool_share), 1.0)
    assert tool_speeds[0] > params.straight_speed


def test_a_via_path_making_a_long_detour_gives_way_to_a_quicker_planned_path() -> None:
    scene, robot = load("tray_a")
    planner = _planner(scene, robot)
    arm = planner.arms[0]
    start, goal = arm.home, arm.home + np.array([1.0, 0, 0, 0, 0, 0])
    between = arm.open.tool((start + goal)[None] / 2)[0, :3, 3]
    blocked = _with_obstacle(scene, "lamp", tuple(between - [0, 0, 0.05]), (0.1, 0.1, 0.1))
    checker = CollisionChecker(arm.open, scene_obstacles(blocked, dict(blocked.initial.poses)))
    assert checker.valid(np.array([start, goal])).all() and not checker.motion_valid(start, goal, 0.02)

    def paths(vias: Any, detour: float) -> Any:
        return planner.paths.plan(
            checker, start, goal, time_limit=10.0, simplify_time=10.0, resolution=0.02, vias=vias, detour=detour
        )

    planned = paths(tuple, np.inf)
    assert planned.source is PathSource.PLANNED and planned.planner_status == "Exact solution"
    planned = planned.path
    there, back = list(planned[1:-1]), list(planned[-2:0:-1])
    detour = [[*there, goal, *back, start] * 3 + there]  # three times there and back: far over 2x
    via = paths(lambda: detour, np.inf)
    assert via.source is PathSource.VIA and via.path.tolist() == np.array([start, *detour[0], goal]).tolist()
    quicker = paths(lambda: detour, 2.0)
    assert quicker.source is PathSource.PLANNED
    assert duration(quicker.path, 1.0) < duration(np.array([start, *detour[0], goal]), 1.0)
    assert checker.valid(densify(quicker.path, 0.02)).all()


@pytest.mark.parametrize("gap", [0.005, 0.0, -0.001], ids=["5mm", "touching", "pressed"])
def test_an_obstacle_beside_a_placed_cup_is_no_surface_it_stands_on(gap: float) -> None:
    scene, robot = load("tray_a")
    blocked = _with_obstacle(scene, "block", (0.05 + 0.04 + gap + 0.05, 0.0, 0.74), (0.1, 0.1, 0.05))
    plan = pick_and_place(blocked, {"cup3": Pose((0.05, 0.0, 0.74))})
    assert _planner(blocked, robot)._surfaces(plan) == {"table", "tray"}


def test_a_cup_put_down_against_a_fixed_block_leaves_the_fingers_clear_of_it() -> None:
    """The geometry puts cup3 against tray B's block; a plan that took the block for a surface
    the cup stands on let a finger touch it in the physics check, a geometric backtrack."""
    result = testing.run(["+robot=kuka", "+scene=tray_b", "scene.cups=3", "seed=3"])
    assert result.status is RunStatus.SOLVED and result.geometric_backtracks == 0, result.failures
