"""Justin's URDF against the published figures (/work/shared/reference/kinematics.md, cross-checked
with the nominal model of Agile Justin in DLR's rokin, ``Robots/Justin19/justin19_par.py``), and its
workspace over the tray scenes with the configured stance.

Run as a script (``.venv/bin/python tests/test_justin_model.py``) for the reachable fraction of
each arm over a fine grid of the tray's surface and the cup starts.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pytest
import yourdfpy
from data.motion_plans import load
from tampkit_plugins.ompl.arm import Arm
from tampkit_plugins.ompl.collision import CollisionChecker, scene_obstacles
from tampkit_plugins.ompl.grasps import top_grasps
from tampkit_plugins.ompl.robot_model import load_robot_model
from tampkit_plugins.ompl.transforms import pose_matrix

from tampkit.model import Pose

ARM_LIMITS = {
    1: (-2.967, 2.967),
    2: (-2.094, 2.094),
    3: (-2.967, 2.967),
    4: (-2.094, 2.094),
    5: (-2.967, 2.967),
    6: (-0.785, 1.396),
    7: (-0.785, 2.356),
}
TORSO_LIMITS = {"torso1": (-1.745, 3.316), "torso2": (-1.222, 0.524), "torso3": (0.175, 2.339), "torso4": (-1.57, 0.0)}
SIDES = {"left": 1.0, "right": -1.0}


@pytest.fixture(scope="module")
def urdf() -> yourdfpy.URDF:
    _scene, spec = load("tray_a", "justin")
    return yourdfpy.URDF.load(str(spec.urdf), build_collision_scene_graph=False, load_meshes=False)


def _rest_offset(robot: yourdfpy.URDF, name: str) -> float:
    """The angle that the joint's origin turns about the joint's axis: the published value of the
    joint at the URDF's zero (the working posture is built into the origins, see justin.urdf)."""
    joint = robot.joint_map[name]
    rotation = np.asarray(joint.origin)[:3, :3]
    axis = np.asarray(joint.axis, dtype=float)
    assert rotation @ axis == pytest.approx(axis, abs=1e-9), f"{name}: the origin turns about another axis"
    sine = 0.5 * np.array(
        [rotation[2, 1] - rotation[1, 2], rotation[0, 2] - rotation[2, 0], rotation[1, 0] - rotation[0, 1]]
    )
    return math.atan2(float(sine @ axis), 0.5 * (np.trace(rotation) - 1.0))


def _frames(robot: yourdfpy.URDF, values: dict[str, float]) -> dict[str, np.ndarray]:
    """World transforms (base at the origin) of every link at ``values`` (others at 0)."""
    robot.update_cfg({name: values.get(name, 0.0) for name in robot.actuated_joint_names})
    return {link: np.asarray(robot.get_transform(link)) for link in robot.link_map}


def _axis_point(frames: dict[str, np.ndarray], robot: yourdfpy.URDF, joint: str) -> tuple[np.ndarray, np.ndarray]:
    """A point on a joint's axis and the axis direction, in world coordinates."""
    info = robot.joint_map[joint]
    frame = frames[info.child]
    return frame[:3, 3], frame[:3, :3] @ np.asarray(info.axis, dtype=float)


def _line_distance(p: np.ndarray, w: np.ndarray, point: np.ndarray) -> float:
    away = point - p
    return float(np.linalg.norm(away - (away @ w) * w))


def test_arm_joint_limits_and_speeds_are_the_published_ones(urdf: yourdfpy.URDF) -> None:
    for side in SIDES:
        for i, (low, high) in ARM_LIMITS.items():
            limit = urdf.joint_map[f"{side}_arm{i}"].limit
            assert (limit.lower, limit.upper) == pytest.approx((low, high), abs=1e-6), f"{side}_arm{i}"
            assert limit.velocity == pytest.approx(0.85)


def test_torso_limits_are_the_published_ones_measured_from_the_published_zero(urdf: yourdfpy.URDF) -> None:
    for name, (low, high) in TORSO_LIMITS.items():
        joint = urdf.joint_map[name]
        offset = _rest_offset(urdf, name)
        assert (joint.limit.lower + offset, joint.limit.upper + offset) == pytest.approx((low, high), abs=1e-6), name
        assert joint.limit.lower <= 0.0 <= joint.limit.upper, f"{name}: the rest posture is outside the limits"


def test_torso_is_a_yaw_then_pitch_joints_with_0_3_m_links(urdf: yourdfpy.URDF) -> None:
    assert np.asarray(urdf.joint_map["torso1"].axis) == pytest.approx([0, 0, 1])
    for name in ("torso2", "torso3", "torso4"):
        assert np.asarray(urdf.joint_map[name].axis) == pytest.approx([0, 1, 0]), name
    for name in ("torso3", "torso4"):
        assert np.asarray(urdf.joint_map[name].origin)[:3, 3] == pytest.approx([0, 0, 0.3]), name


def test_the_coupled_torso4_keeps_the_chest_upright(urdf: yourdfpy.URDF) -> None:
    # Published coupling: torso4 = -(torso2 + torso3); the URDF's <mimic> follows torso3 with
    # torso2 at rest, as the planner and simulator keep it.
    mimic = urdf.joint_map["torso4"].mimic
    assert (mimic.joint, mimic.multiplier, mimic.offset or 0.0) == ("torso3", -1.0, 0.0)
    low, high = urdf.joint_map["torso3"].limit.lower, urdf.joint_map["torso3"].limit.upper
    for torso3 in np.linspace(low, min(high, 1.0), 5):
        chest = _frames(urdf, {"torso3": float(torso3)})["torso_link4"]
        assert chest[:3, :3] == pytest.approx(np.eye(3), abs=1e-9)
    torso2, torso3 = _rest_offset(urdf, "torso2"), _rest_offset(urdf, "torso3")
    assert _rest_offset(urdf, "torso4") == pytest.approx(-(torso2 + torso3))


@pytest.mark.parametrize("side", SIDES)
def test_the_shoulder_is_where_joints_1_2_and_3_meet_at_the_published_place(urdf: yourdfpy.URDF, side: str) -> None:
    # kinematics.md: (0.19, +-0.256, 0.088) from the last torso frame; rokin's F_LEFT_BASE and
    # F_RIGHT_BASE put the 0.19 along the torso (up) and the 0.088 forward: here x forward, z up.
    frames = _frames(urdf, {})
    chest = frames["torso_link4"]
    shoulder = np.linalg.inv(chest) @ frames[f"{side}_arm_link1"][:, 3]
    assert shoulder[:3] == pytest.approx([0.088, SIDES[side] * 0.256, 0.19], abs=1e-6)
    for joint in (f"{side}_arm1", f"{side}_arm2", f"{side}_arm3"):
        p, w = _axis_point(frames, urdf, joint)
        assert _line_distance(p, w, frames[f"{side}_arm_link1"][:3, 3]) < 1e-9, joint


@pytest.mark.parametrize("side", SIDES)
def test_the_first_arm_axis_points_out_and_up_by_0_52_rad(urdf: yourdfpy.URDF, side: str) -> None:
    frames = _frames(urdf, {})
    _p, w = _axis_point(frames, urdf, f"{side}_arm1")
    w = w if w[1] * SIDES[side] > 0 else -w  # the outward direction of the line
    assert w[0] == pytest.approx(0.0, abs=1e-6)
    assert math.atan2(w[2], abs(w[1])) == pytest.approx(0.5236, abs=2e-3)


@dataclass
class _ArmPoints:
    shoulder: np.ndarray
    elbow: np.ndarray
    wrist: np.ndarray
    flange: np.ndarray


def _arm_points(urdf: yourdfpy.URDF, side: str, q: np.ndarray) -> tuple[_ArmPoints, dict[str, np.ndarray]]:
    frames = _frames(urdf, {f"{side}_arm{i}": float(v) for i, v in enumerate(q, start=1)})
    at = {i: _axis_point(frames, urdf, f"{side}_arm{i}") for i in range(1, 8)}

    def meet(i: int, j: int) -> np.ndarray:
        (p1, w1), (p2, w2) = at[i], at[j]
        normal = np.cross(w1, w2)
        t = np.cross(p2 - p1, w2) @ normal / (normal @ normal)
        point = p1 + t * w1
        assert _line_distance(p2, w2, point) < 1e-9, f"axes {i} and {j} of the {side} arm do not meet"
        return point

    points = _ArmPoints(meet(1, 2), meet(3, 4), meet(6, 7), frames[f"{side}_gripper_base"][:3, 3])
    return points, {f"axis{i}": at[i][1] for i in at}


@pytest.mark.parametrize("side", SIDES)
def test_upper_arm_forearm_and_flange_have_the_published_lengths(urdf: yourdfpy.URDF, side: str) -> None:
    rng = np.random.default_rng(2)
    for q in [np.zeros(7), *rng.uniform(-1.0, 1.0, size=(3, 7))]:
        points, axes = _arm_points(urdf, side, q)
        assert np.linalg.norm(points.elbow - points.shoulder) == pytest.approx(0.40, abs=1e-9)
        assert np.linalg.norm(points.wrist - points.elbow) == pytest.approx(0.39, abs=1e-9)
        assert np.linalg.norm(points.flange - points.wrist) == pytest.approx(0.10, abs=1e-9)
        # The wrist (LWR-III style, as rokin's Justin19): joint 5 turns the forearm, joints 6 and 7
        # are two crossed axes at the wrist, and the hand points along the forearm at zero.
        forearm = (points.wrist - points.elbow) / 0.39
        assert abs(axes["axis5"] @ forearm) == pytest.approx(1.0, abs=1e-9)
        assert axes["axis6"] @ axes["axis7"] == pytest.approx(0.0, abs=1e-9)
        hand = (points.flange - points.wrist) / 0.10
        assert axes["axis7"] @ hand == pytest.approx(0.0, abs=1e-9)
        if not q.any():
            assert hand == pytest.approx(forearm, abs=1e-9)
            assert axes["axis6"] @ forearm == pytest.approx(0.0, abs=1e-9)


# --- the workspace over the tray scenes ---------------------------------------------------------

TRAYS = ("tray_a", "tray_b", "tray_c", "tray_d", "tray_e", "tray_f")
GRASP_YAWS = (0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0)
"""The top grasps the planner tries (``top_grasp_yaws`` and, for a wrist short of a full turn, the
same half a turn on), at its deepest ``top_grasp_depths`` entry."""
APPROACH = 0.08
"""The planner's ``approach_distance`` and ``lift_distance``: the hand comes and goes straight up."""


@dataclass(frozen=True)
class Workspace:
    """Which points each arm reaches: ``tray`` (cup centres on the tray's surface, row-major in
    x then y) and ``starts`` (every cup start of the tray scenes)."""

    tray_points: list[tuple[float, float, float]]
    start_points: list[tuple[float, float, float]]
    tray: dict[str, np.ndarray]
    starts: dict[str, np.ndarray]

    def fractions(self) -> dict[str, tuple[float, float]]:
        """Per arm and for ``either`` arm: the reached fractions of the tray and of the starts."""
        out = {arm: (float(self.tray[arm].mean()), float(self.starts[arm].mean())) for arm in self.tray}
        tray = np.logical_or.reduce(list(self.tray.values()))
        starts = np.logical_or.reduce(list(self.starts.values()))
        out["either"] = (float(tray.mean()), float(starts.mean()))
        return out


def workspace(grid: tuple[int, int] = (9, 7), margin: float = 0.03, overrides: Sequence[str] = ()) -> Workspace:
    """Reach from above with the configured stance: a point counts for an arm when a top grasp of a
    cup standing there has a collision-free IK solution (table, tray, the cup, the other arm at
    home) with a collision-free straight approach of :data:`APPROACH`, and the grasp of the cup
    ``margin`` away along x and along y (both ways) has a collision-free solution too."""
    scene, spec = load("tray_a", "justin", overrides)
    starts = sorted(
        {tuple(load(t, "justin", overrides)[0].initial[c.name].position) for t in TRAYS for c in scene.movable}
    )
    cup = scene.movable[0]
    radius = 0.5 * min(cup.size[:2])
    tray, tray_pose = scene.object("tray"), scene.initial["tray"].position
    xs = np.linspace(tray_pose[0] - 0.5 * tray.size[0] + radius, tray_pose[0] + 0.5 * tray.size[0] - radius, grid[0])
    ys = np.linspace(tray_pose[1] - 0.5 * tray.size[1] + radius, tray_pose[1] + 0.5 * tray.size[1] - radius, grid[1])
    top = tray_pose[2] + tray.size[2]
    tray_points = [(float(x), float(y), float(top)) for x in xs for y in ys]
    model = load_robot_model(spec.urdf)
    base = pose_matrix(spec.base)
    fixed = [o.name for o in scene.objects if o.name in ("table", "tray")]
    obstacles = scene_obstacles(
        scene, dict(scene.initial.poses), skip=[o.name for o in scene.objects if o.name not in fixed]
    )
    grasps = top_grasps(cup, GRASP_YAWS, 0.03)
    rng = np.random.default_rng(0)
    reached: dict[str, dict[str, np.ndarray]] = {"tray": {}, "starts": {}}
    for arm_spec in spec.arms:
        others = {
            j: v for other in spec.arms if other is not arm_spec for j, v in zip(other.joints, other.home, strict=True)
        }
        arm = Arm(model, arm_spec, base, others)
        seeds = np.vstack([arm.home, rng.uniform(arm.open.lower, arm.open.upper, size=(4, len(arm.home)))])

        def grasped(
            point: tuple[float, float, float], approach: bool, arm: Arm = arm, seeds: np.ndarray = seeds
        ) -> bool:
            pose = Pose(point)
            cup_solid = scene_obstacles(scene, {cup.name: pose}, skip=[o.name for o in scene.objects if o is not cup])
            checker = CollisionChecker(arm.open, [*obstacles, *cup_solid])
            targets = np.array([pose_matrix(pose) @ g.tool_in_object for g in grasps])
            outcome = arm.ik(checker, targets, arm.home, seeds)
            solutions = [q for per_grasp in outcome.solutions for q in per_grasp[:3]]
            if not approach:
                return bool(solutions)
            return any(
                arm.straight(checker, q, -arm.open.tool(q)[0, :3, 2] * APPROACH, 8, 0.02) is not None for q in solutions
            )

        def reaches(point: tuple[float, float, float], grasped=grasped) -> bool:
            shifted = [
                (point[0] + dx, point[1] + dy, point[2])
                for dx, dy in ((margin, 0), (-margin, 0), (0, margin), (0, -margin))
            ]
            return grasped(point, True) and all(grasped(p, False) for p in shifted)

        reached["tray"][arm_spec.name] = np.array([reaches(p) for p in tray_points])
        reached["starts"][arm_spec.name] = np.array([reaches(p) for p in starts])
    return Workspace(tray_points, starts, reached["tray"], reached["starts"])


@pytest.mark.slow
def test_every_cup_start_and_tray_place_is_reached_from_above_with_margin() -> None:
    reach = workspace(grid=(5, 4))
    tray, starts = reach.fractions()["either"]
    assert (tray, starts) == (1.0, 1.0), reach.fractions()
    # The cups start in a row on Justin's left: the left arm takes each of them.
    assert reach.starts["left"].all()


def main(argv: Sequence[str]) -> None:
    """Print each arm's reached fractions over a fine grid (Hydra overrides in ``argv``)."""
    reach = workspace(overrides=argv)
    for arm, (tray, starts) in reach.fractions().items():
        print(f"{arm:>6}: tray {tray:6.1%}   cup starts {starts:6.1%}")
    xs = sorted({p[0] for p in reach.tray_points})
    for arm, flags in reach.tray.items():
        rows = flags.reshape(len(xs), -1)
        print(f"{arm} arm over the tray (a row per x from {xs[0]:.2f} to {xs[-1]:.2f}, y rising; # reached):")
        for x, row in zip(xs, rows, strict=True):
            print(f"  x = {x:+.3f}  " + "".join("#" if v else "." for v in row))


if __name__ == "__main__":
    main(sys.argv[1:])
