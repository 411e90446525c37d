"""The bundled robots: URDFs, forward and inverse kinematics, and bad robot input."""

from __future__ import annotations

import math
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yourdfpy
from tampkit_plugins.ompl.collision import CollisionChecker, scene_obstacles
from tampkit_plugins.ompl.grasps import top_grasps
from tampkit_plugins.ompl.ik import solve_ik
from tampkit_plugins.ompl.kinematics import ArmKinematics
from tampkit_plugins.ompl.planner import OmplMotionPlanner
from tampkit_plugins.ompl.robot_model import check_robot_spec, load_robot_model
from tampkit_plugins.ompl.transforms import pose_matrix

from tampkit.errors import InputError
from tampkit.model import Pose

sys.path.insert(0, str(Path(__file__).with_name("data")))
from motion_plans import TRAY_TOP, load

from tampkit.components import ComponentContext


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


def test_a_urdf_that_does_not_parse_names_the_file(tmp_path: Path) -> None:
    broken = tmp_path / "broken.urdf"
    broken.write_text("<robot name='x'><link name='a'>")
    with pytest.raises(InputError, match=r"broken\.urdf"):
        load_robot_model(broken)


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
