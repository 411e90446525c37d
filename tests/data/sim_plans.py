"""Plans for the simulator's tests and benchmark, made without a motion planner.

The robot is ``cylinder_arm.urdf`` (yaw, lift, reach and a parallel
gripper), whose inverse kinematics is closed-form, so trajectories are
straight lines in joint space between hand-placed waypoints: above the cup,
behind it, at it; lift, over the target, down; back off and up.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from pathlib import Path

from tampkit.model import (
    GeometricPlan,
    GeometricState,
    GeometricStep,
    Grasp,
    Pose,
    Primitive,
    PrimitiveKind,
    Scene,
    Shape,
    SymbolicAction,
    Trajectory,
    WorldObject,
)
from tampkit.robot import ArmSpec, RobotSpec

URDF = Path(__file__).with_name("cylinder_arm.urdf")
JOINTS = ("yaw", "lift", "reach")
ARM = ArmSpec("arm", JOINTS, "tool", ("left_finger_joint", "right_finger_joint"), 0.045, 0.0, (0.0, 0.3, 0.0))

# Geometry of cylinder_arm.urdf: the tool's height over the base is lift - 0.01,
# its distance from the yaw axis is reach + 0.455.
_TOOL_DROP = 0.01
_TOOL_OFFSET = 0.455
_SPEEDS = (1.0, 0.25, 0.25)
_MIN_SEGMENT = 0.25

GRASP_HEIGHT = 0.085
"""Where the fingers hold a cup, above its bottom (clear of a lower cup's rim)."""
CARRY_HEIGHT = 0.98
"""The tool's height when travelling."""
BACK_OFF = 0.09
PLACE_CLEARANCE = 0.003


TABLE_TOP = 0.72
TRAY_TOP = 0.74
CUP_SIZE = (0.08, 0.08, 0.10)


def tray_scene(cups: int = 4, obstacles: dict[str, tuple[Pose, tuple[float, float, float]]] | None = None) -> Scene:
    """The scene ``tray_a``: a table, an empty tray, ``cups`` cups beside it, and
    the given fixed obstacles (pose and size by name)."""
    objects = [
        WorldObject("table", "table", (1.0, 0.8, 0.72)),
        WorldObject("tray", "tray", (0.40, 0.30, 0.02)),
    ]
    poses = {"table": Pose((0.15, 0.0, 0.0)), "tray": Pose((0.05, 0.0, TABLE_TOP))}
    for index in range(cups):
        name = f"cup{index + 1}"
        objects.append(WorldObject(name, "cup", CUP_SIZE, Shape.CUP, True, ("stackable",)))
        poses[name] = Pose((-0.20 + 0.13 * index, 0.25, TABLE_TOP))
    for name, (pose, size) in (obstacles or {}).items():
        objects.append(WorldObject(name, "obstacle", size))
        poses[name] = pose
    return Scene("tray_a", tuple(objects), GeometricState(poses), "(forall (?c - cup) (not (touching ?c table)))")


def robot(base: tuple[float, float, float] = (-0.7, 0.0, 0.72)) -> RobotSpec:
    """The test arm standing at ``base``."""
    return RobotSpec("cylinder_arm", URDF, Pose(base), (ARM,), "arm")


def ik(spec: RobotSpec, tool: tuple[float, float, float], back: float = 0.0) -> tuple[float, float, float]:
    """Joint positions putting the tool at ``tool`` (x pointing away from the column),
    ``back`` metres short of it along the approach."""
    bx, by, bz = spec.base.position
    dx, dy = tool[0] - bx, tool[1] - by
    return (math.atan2(dy, dx), tool[2] - bz + _TOOL_DROP, math.hypot(dx, dy) - _TOOL_OFFSET - back)


def trajectory(waypoints: list[tuple[float, float, float]]) -> Trajectory:
    """Straight joint-space segments timed by the joints' speeds."""
    times = [0.0]
    for a, b in itertools.pairwise(waypoints):
        times.append(times[-1] + max(_MIN_SEGMENT, *(abs(q - p) / v for p, q, v in zip(a, b, _SPEEDS, strict=True))))
    return Trajectory(JOINTS, tuple(tuple(w) for w in waypoints), tuple(times))


@dataclass(frozen=True)
class Placement:
    """Put ``cup`` at ``pose`` on (or into) ``support``."""

    cup: str
    support: str
    pose: Pose
    action: str = "move"


def plan(scene: Scene, spec: RobotSpec, placements: list[Placement], *, motion: bool = True) -> GeometricPlan:
    """Grasp, move and release per placement, with trajectories when ``motion``."""
    state = scene.initial
    q = ARM.home
    steps = []
    for placement in placements:
        start = state[placement.cup].position
        grasp_at = (start[0], start[1], start[2] + GRASP_HEIGHT)
        end = placement.pose.position
        place_at = (end[0], end[1], end[2] + GRASP_HEIGHT + PLACE_CLEARANCE)
        carry = lambda p: (p[0], p[1], CARRY_HEIGHT)  # noqa: E731
        grasp_q = ik(spec, grasp_at)
        grasp = trajectory([q, ik(spec, carry(grasp_at), BACK_OFF), ik(spec, grasp_at, BACK_OFF), grasp_q])
        place_q = ik(spec, place_at)
        move = trajectory([grasp_q, ik(spec, carry(grasp_at)), ik(spec, carry(place_at)), place_q])
        q = ik(spec, carry(place_at), BACK_OFF)
        release = trajectory([place_q, ik(spec, place_at, BACK_OFF), q])
        held = Grasp(placement.cup, Pose((0.0, 0.0, -GRASP_HEIGHT)))
        placed = state.with_poses({placement.cup: placement.pose})
        for name, args, after, path in (
            ("grasp", (placement.cup,), state, grasp),
            (placement.action, (placement.cup, placement.support), placed, move),
            ("release", (placement.cup,), placed, release),
        ):
            steps.append(
                GeometricStep(
                    SymbolicAction(name, args),
                    Primitive(PrimitiveKind(name if name != "stack" else "move")),
                    after,
                    held if motion else None,
                    path if motion else None,
                )
            )
        state = placed
    return GeometricPlan(scene.initial, tuple(steps))
