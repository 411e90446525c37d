"""Geometric plans for the motion planner's tests and benchmark, with poses taken by hand.

Each cup is grasped where the scene puts it, moved to a hand-chosen place and
released: the steps a symbolic plan ``(grasp c) (move c tray) (release c)``
per cup would ask for.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from tampkit import testing
from tampkit.loading import robot_from_config, scene_from_config
from tampkit.model import (
    GeometricPlan,
    GeometricState,
    GeometricStep,
    Pose,
    Primitive,
    PrimitiveKind,
    Scene,
    SymbolicAction,
)
from tampkit.robot import RobotSpec

TRAY_TOP = 0.74
SAUCER_TOP = 0.735
TRAY_PLACES = ((-0.07, -0.07), (0.17, -0.07), (-0.07, 0.07), (0.17, 0.07))
"""Four places on the tray of ``tray_a`` (x, y of the cup's centre)."""


def load(scene: str, robot: str = "kuka", overrides: Sequence[str] = ()) -> tuple[Scene, RobotSpec]:
    """The scene and robot of the bundled configs."""
    config = testing.compose([f"+robot={robot}", f"+scene={scene}", *overrides])
    return scene_from_config(config.scene), robot_from_config(config.robot)


def pick_and_place(scene: Scene, targets: Mapping[str, Pose], support: str = "tray") -> GeometricPlan:
    """grasp, move onto ``support`` and release each object of ``targets``, in order."""
    poses = dict(scene.initial.poses)
    steps = []
    for name, target in targets.items():
        for action, kind in (
            ("grasp", PrimitiveKind.GRASP),
            ("move", PrimitiveKind.MOVE),
            ("release", PrimitiveKind.RELEASE),
        ):
            if kind is PrimitiveKind.MOVE:
                poses[name] = target
            args = (name, support) if kind is PrimitiveKind.MOVE else (name,)
            steps.append(GeometricStep(SymbolicAction(action, args), Primitive(kind, 0), GeometricState(poses)))
    return GeometricPlan(scene.initial, tuple(steps))


def tray_plan(scene: Scene, cups: int = 4) -> GeometricPlan:
    """The first ``cups`` cups of a tray scene onto :data:`TRAY_PLACES`."""
    names = [o.name for o in scene.movable][:cups]
    return pick_and_place(scene, {n: Pose((x, y, TRAY_TOP)) for n, (x, y) in zip(names, TRAY_PLACES, strict=False)})


def saucer_plan(scene: Scene, gap: float) -> GeometricPlan:
    """cup1 then cup2 onto the saucer of ``saucer``, side by side along y, ``gap`` apart (metres between walls)."""
    offset = 0.5 * (0.08 + gap)
    return pick_and_place(
        scene,
        {"cup1": Pose((0.05, -offset, SAUCER_TOP)), "cup2": Pose((0.05, offset, SAUCER_TOP))},
        support="saucer",
    )
