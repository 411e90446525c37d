"""The bundled robots: URDFs, forward and inverse kinematics, and bad robot input."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yourdfpy
from data.motion_plans import TRAY_TOP, load
from tampkit_plugins.ompl.analytic_ik import analytic_solver
from tampkit_plugins.ompl.collision import CollisionChecker, scene_obstacles
from tampkit_plugins.ompl.grasps import top_grasps
from tampkit_plugins.ompl.ik import IkSolver, nearest_turns, solve_ik
from tampkit_plugins.ompl.kinematics import ArmKinematics
from tampkit_plugins.ompl.planner import OmplMotionPlanner
from tampkit_plugins.ompl.robot_model import check_robot_spec, load_robot_model
from tampkit_plugins.ompl.transforms import matrix_pose, pose_matrix

from tampkit.components import ComponentContext
from tampkit.errors import InputError
from tampkit.model import Pose


def _arm(robot: str = "kuka", arm: int = 0) -> tuple[ArmKinematics, object]:
    _scene, spec = load("tray_a", robot)
    model = load_robot_model(spec.urdf)
    arm_spec = spec.arms[arm]
    opened = {j: arm_spec.gripper_open for j in arm_spec.gripper_joints}
    return ArmKinematics(model, arm_spec.joints, arm_spec.tool_link, pose_matrix(spec.base), opened), arm_spec


def test_kuka_urdf_has_the_documented_joints_and_limits() -> None:
    _scene, spec = load("tray_a", "kuka")
    model = load_robot_model(spec.urdf)
    limits = {
        "a1": (-170, 170),
        "a2": (-190, 45),
        "a3": (-119, 165),
        "a4": (-190, 190),
        "a5": (-120, 120),
        "a6": (-358, 358),
    }
    for name, (low, high) in limits.items():
        joint = model.joints[name]
        assert (math.degrees(joint.lower), math.degrees(joint.upper)) == pytest.approx((low, high), abs=1e-3)
    assert {"finger_left", "finger_right"} <= set(model.joints)
    assert "tool" in model.links


def test_justin_urdf_has_torso_two_arms_and_hands() -> None:
    _scene, spec = load("tray_a", "justin")
    model = load_robot_model(spec.urdf)
    names = set(model.joints)
    assert {f"{side}_arm{i}" for side in ("left", "right") for i in range(1, 8)} <= names
    assert {"torso1", "torso2", "torso3", "torso4", "left_finger_a", "left_finger_b", "right_finger_a"} <= names
    assert {"left_tool", "right_tool"} <= set(model.links)
    assert [a.name for a in spec.arms] == ["left", "right"]


@pytest.mark.parametrize("robot", ["kuka", "justin"])
def test_forward_kinematics_matches_yourdfpy(robot: str) -> None:
    kinematics, _arm_spec = _arm(robot)
    model = kinematics.model
    reference = yourdfpy.URDF.load(str(model.urdf))
    q = np.random.default_rng(3).uniform(kinematics.lower, kinematics.upper, size=(4, len(kinematics.joints)))
    frames = kinematics.forward(q)
    for i in range(len(q)):
        values = {j: model.rest_position(j) for j in reference.actuated_joint_names}
        values.update({j: 0.045 for j in values if "finger" in j})
        values.update(dict(zip(kinematics.joints, q[i], strict=True)))
        reference.update_cfg(np.array([values[j] for j in reference.actuated_joint_names]))
        for link in kinematics.moving_links:
            expected = kinematics.base @ reference.get_transform(link, model.root)
            np.testing.assert_allclose(kinematics.link_transform(frames, link)[i], expected, atol=1e-9)


def test_jacobian_matches_finite_differences() -> None:
    kinematics, _arm_spec = _arm()
    q = np.random.default_rng(1).uniform(kinematics.lower, kinematics.upper, size=(3, 6))
    jacobian = kinematics.jacobian(kinematics.forward(q))
    for j in range(6):
        step = np.zeros(6)
        step[j] = 1e-6
        moved = (kinematics.tool(q + step)[:, :3, 3] - kinematics.tool(q)[:, :3, 3]) / 1e-6
        np.testing.assert_allclose(moved, jacobian[:, :3, j], atol=1e-5)


def test_home_points_the_kuka_tool_down() -> None:
    kinematics, arm_spec = _arm()
    tool = kinematics.tool(np.array(arm_spec.home))[0]
    np.testing.assert_allclose(tool[:3, 2], [0, 0, -1], atol=1e-4)
    assert tool[2, 3] > 1.0


@pytest.mark.parametrize("scene_name", ["tray_a", "saucer"])
def test_every_cup_and_tray_place_is_reachable_from_above(scene_name: str) -> None:
    scene, _spec = load(scene_name, "kuka")
    kinematics, arm_spec = _arm()
    checker = CollisionChecker(
        kinematics, scene_obstacles(scene, dict(scene.initial.poses), skip=[c.name for c in scene.movable])
    )
    cup = scene.movable[0]
    places = [scene.initial[c.name] for c in scene.movable]
    places += [Pose((x, y, TRAY_TOP)) for x in (-0.11, 0.05, 0.21) for y in (-0.11, 0.0, 0.11)]
    grasp = top_grasps(cup, [0.0], 0.03)[0]
    targets = np.array([pose_matrix(p) @ grasp.tool_in_object for p in places])
    seeds = np.repeat(np.array(arm_spec.home)[None], len(targets), axis=0)
    q, converged = solve_ik(kinematics, targets, seeds)
    assert converged.all()
    assert checker.valid(q).all()


def test_ik_reports_an_unreachable_target() -> None:
    kinematics, arm_spec = _arm()
    target = (
        pose_matrix(Pose((1.2, 0.0, 0.8))) @ top_grasps(load("tray_a")[0].movable[0], [0.0], 0.03)[0].tool_in_object
    )
    _q, converged = solve_ik(kinematics, target[None], np.array(arm_spec.home)[None])
    assert not converged[0]


@pytest.mark.parametrize(("robot", "arm"), [("kuka", 0), ("justin", 0), ("justin", 1)])
def test_the_closed_form_finds_the_configuration_of_random_poses(robot: str, arm: int) -> None:
    kinematics, _arm_spec = _arm(robot, arm)
    solver = analytic_solver(kinematics)
    assert solver is not None and solver.redundant == (robot == "justin")
    q = np.random.default_rng(7).uniform(kinematics.lower, kinematics.upper, size=(40, len(kinematics.joints)))
    targets = kinematics.tool(q)
    solutions, reached = solver.solve(targets, q[:, 2] if solver.redundant else None)
    # every solution it reports reaches its target ...
    tools = kinematics.tool(solutions[reached])
    np.testing.assert_allclose(tools, np.repeat(targets, reached.sum(axis=1), axis=0), atol=1e-6)
    # ... and one of them is the configuration the pose came from, up to whole turns
    turned, _inside = nearest_turns(solutions, q[:, None], kinematics.lower, kinematics.upper)
    assert np.all(np.any(reached & (np.abs(turned - q[:, None]).max(axis=2) < 1e-6), axis=1))


def test_ik_candidates_are_within_the_limits_and_nearest_the_reference_turn() -> None:
    kinematics, arm_spec = _arm()
    home = np.array(arm_spec.home)
    target = kinematics.tool(home + 0.1)
    q, reached = IkSolver(kinematics).candidates(target, home, home[None])
    assert reached.any()
    assert kinematics.within_limits(q[reached]).all()
    # a6 turns almost two full turns: the solution at home + 0.1 is found as it is, not a turn away
    assert np.abs(q[reached] - (home + 0.1)).max(axis=1).min() < 1e-6


def test_an_arm_without_a_spherical_wrist_gets_the_numeric_solver(tmp_path: Path) -> None:
    _scene, spec = load("tray_a", "kuka")
    text = spec.urdf.read_text()
    wrist = '<joint name="a6" type="revolute">\n    <origin xyz="0.08 0 0" rpy="0 0 0"/>'
    assert wrist in text
    offset = tmp_path / "offset_wrist.urdf"
    offset.write_text(text.replace(wrist, wrist.replace("0.08 0 0", "0.08 0.03 0")))
    arm_spec = spec.arms[0]
    opened = {j: arm_spec.gripper_open for j in arm_spec.gripper_joints}
    model = load_robot_model(offset)
    kinematics = ArmKinematics(model, arm_spec.joints, arm_spec.tool_link, pose_matrix(spec.base), opened)
    solver = IkSolver(kinematics)
    assert solver.analytic is None
    home = np.array(arm_spec.home)
    q, reached = solver.candidates(kinematics.tool(home + 0.05), home, home[None])
    assert reached.any()
    np.testing.assert_allclose(kinematics.tool(q[reached])[0], kinematics.tool(home + 0.05)[0], atol=1e-3)


@pytest.mark.parametrize("robot", ["kuka", "justin"])
def test_a_straight_tool_line_is_followed_without_jumps(robot: str) -> None:
    kinematics, arm_spec = _arm(robot)
    start = np.array(arm_spec.home)
    line = np.repeat(kinematics.tool(start), 8, axis=0)
    line[:, 2, 3] -= np.linspace(0.01, 0.08, 8)
    path = IkSolver(kinematics).along(line, start)
    assert path is not None
    np.testing.assert_allclose(kinematics.tool(path), line, atol=1e-6)
    assert np.abs(np.diff(np.vstack([start, path]), axis=0)).max() < 0.1
    if robot == "justin":
        np.testing.assert_allclose(path[:, 2], start[2], atol=1e-12)  # the redundant joint keeps its value


def test_poses_and_matrices_convert_both_ways() -> None:
    rng = np.random.default_rng(4)
    for _ in range(50):
        pose = Pose(tuple(rng.normal(size=3)), tuple(rng.normal(size=4)))
        matrix = pose_matrix(pose)
        np.testing.assert_allclose(matrix[:3, :3] @ matrix[:3, :3].T, np.eye(3), atol=1e-12)
        back = matrix_pose(matrix)
        assert back.orientation[0] >= 0.0
        np.testing.assert_allclose(pose_matrix(back), matrix, atol=1e-12)
    half_turn = np.diag([1.0, -1.0, -1.0, 1.0])
    np.testing.assert_allclose(pose_matrix(matrix_pose(half_turn)), half_turn, atol=1e-12)


def test_a_urdf_that_does_not_parse_names_the_file(tmp_path: Path) -> None:
    broken = tmp_path / "broken.urdf"
    broken.write_text("<robot name='x'><link name='a'>")
    with pytest.raises(InputError, match=r"broken\.urdf"):
        load_robot_model(broken)


@pytest.mark.parametrize(
    ("limit", "message"),
    [
        ("lower='1' upper='-1' effort='1' velocity='1'", "'j' has its lower limit 1 above its upper -1"),
        ("lower='-1' upper='1' effort='1' velocity='-2'", "'j' has the velocity limit -2; it must be positive"),
    ],
)
def test_a_joint_limit_that_cannot_be_planned_with_is_named(tmp_path: Path, limit: str, message: str) -> None:
    urdf = tmp_path / "limits.urdf"
    urdf.write_text(
        "<robot name='r'><link name='a'/><link name='b'/><joint name='j' type='revolute'><parent link='a'/>"
        f"<child link='b'/><axis xyz='0 0 1'/><limit {limit}/></joint></robot>"
    )
    with pytest.raises(InputError, match=message):
        load_robot_model(urdf)


def test_a_missing_mesh_names_the_file_and_link(tmp_path: Path) -> None:
    urdf = tmp_path / "meshy.urdf"
    urdf.write_text(
        "<robot name='m'><link name='base'><collision><geometry><mesh filename='parts/gone.stl'/></geometry>"
        "</collision></link></robot>"
    )
    with pytest.raises(InputError, match=r"meshy.urdf.*gone.stl.*base"):
        load_robot_model(urdf)


def test_a_joint_the_urdf_lacks_is_named() -> None:
    _scene, spec = load("tray_a", "kuka")
    arm = replace(spec.arms[0], joints=("a1", "a2", "a3", "a4", "a5", "a7"))
    with pytest.raises(InputError, match=r"'a7'.*kr5_sixx_r850.urdf"):
        check_robot_spec(load_robot_model(spec.urdf), replace(spec, arms=(arm,)), "conf/robot/kuka.yaml")


def test_a_base_inside_the_table_is_refused() -> None:
    scene, spec = load("tray_a", "kuka")
    inside = replace(spec, base=Pose((-0.1, 0.0, 0.5)))
    with pytest.raises(InputError, match=r"robot.base.*'table'"):
        OmplMotionPlanner(ComponentContext({}, scene, inside, 0))
