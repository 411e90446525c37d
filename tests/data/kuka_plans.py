"""Plans for the real KUKA KR5 (``+robot=kuka``) in ``tray_a``, without a motion planner.

Top grasps and straight joint-space segments between inverse-kinematics
solutions of the ompl plugin's kinematics: above the cup, down to it; up,
over the target, down; back up. Used by the simulator's tests and benchmark.
"""

from __future__ import annotations

import itertools

import numpy as np
from scipy.spatial.transform import Rotation
from tampkit_plugins.ompl.grasps import top_grasps
from tampkit_plugins.ompl.ik import solve_ik
from tampkit_plugins.ompl.kinematics import ArmKinematics
from tampkit_plugins.ompl.robot_model import load_robot_model

from tampkit.loading import robot_from_config, scene_from_config
from tampkit.model import (
    GeometricPlan,
    GeometricStep,
    Pose,
    Primitive,
    PrimitiveKind,
    Scene,
    SymbolicAction,
    Trajectory,
)
from tampkit.robot import RobotSpec
from tampkit.testing import compose

TRAY_TOP = 0.74
NEST = 0.03
GRASP_DEPTH = 0.005
"""How far below the rim the tool grips (the fingertips reach 2 cm lower)."""
HOVER = 0.12
PLACE_CLEARANCE = 0.003
SPEED = 1.0
"""Joint speed of the segments, rad/s."""
MIN_SEGMENT = 0.3
SEGMENT_POINTS = 8

TWO_STACKS = (
    ("cup1", "tray", (-0.05, 0.05, TRAY_TOP)),
    ("cup2", "cup1", (-0.05, 0.05, TRAY_TOP + NEST)),
    ("cup3", "tray", (0.15, -0.05, TRAY_TOP)),
    ("cup4", "cup3", (0.15, -0.05, TRAY_TOP + NEST)),
)
"""Four cups onto the tray as two nested pairs: (cup, support, position)."""


def kuka_in_tray_a(cups: int = 4) -> tuple[Scene, RobotSpec]:
    """The bundled ``tray_a`` scene with ``cups`` cups and the bundled KUKA."""
    config = compose(["+robot=kuka", "+scene=tray_a", f"scene.cups={cups}"])
    return scene_from_config(config.scene), robot_from_config(config.robot)


def _matrix(pose: Pose) -> np.ndarray:
    w, x, y, z = pose.orientation
    matrix = np.eye(4)
    matrix[:3, :3] = Rotation.from_quat([x, y, z, w]).as_matrix()
    matrix[:3, 3] = pose.position
    return matrix


class KukaPlanner:
    """Builds grasp, move and release steps with trajectories for the KUKA."""

    def __init__(self, scene: Scene, robot: RobotSpec) -> None:
        self.scene = scene
        self.arm = robot.arms[0]
        self.kinematics = ArmKinematics(
            load_robot_model(robot.urdf), self.arm.joints, self.arm.tool_link, _matrix(robot.base)
        )

    def _ik(self, target: np.ndarray, seed: np.ndarray) -> np.ndarray:
        q, converged = solve_ik(self.kinematics, target[None], seed[None])
        if not converged[0]:
            raise ValueError(f"the KUKA cannot reach {target[:3, 3]}")
        return q[0]

    def _trajectory(self, keyframes: list[np.ndarray], straight: tuple[int, ...] = ()) -> Trajectory:
        """Through the keyframes at :data:`SPEED`; the segments listed in ``straight``
        (short vertical moves) are split into :data:`SEGMENT_POINTS` pieces."""
        points, times = [keyframes[0]], [0.0]
        for index, (a, b) in enumerate(itertools.pairwise(keyframes)):
            duration = max(float(np.max(np.abs(b - a))) / SPEED, MIN_SEGMENT)
            pieces = SEGMENT_POINTS if index in straight else 1
            start = times[-1]
            for s in np.linspace(0.0, 1.0, pieces + 1)[1:]:
                points.append(a + (b - a) * s)
                times.append(start + duration * s)
        return Trajectory(self.arm.joints, tuple(tuple(map(float, p)) for p in points), tuple(times))

    def plan(self, placements: tuple[tuple[str, str, tuple[float, float, float]], ...] = TWO_STACKS) -> GeometricPlan:
        """One grasp, move (or stack) and release per placement, in order."""
        grasp = top_grasps(self.scene.object(placements[0][0]), [0.0], GRASP_DEPTH)[0].tool_in_object
        state, q = self.scene.initial, np.array(self.arm.home)
        steps = []
        for cup, support, position in placements:
            pick = _matrix(state[cup]) @ grasp
            place = _matrix(Pose(position)) @ grasp
            place[2, 3] += PLACE_CLEARANCE
            above_pick, above_place = pick.copy(), place.copy()
            above_pick[2, 3] += HOVER
            above_place[2, 3] += HOVER
            q_above_pick = self._ik(above_pick, q)
            q_pick = self._ik(pick, q_above_pick)
            q_above_place = self._ik(above_place, q_above_pick)
            q_place = self._ik(place, q_above_place)
            placed = state.with_poses({cup: Pose(position)})
            action = "move" if support == "tray" else "stack"
            for name, args, after, path in (
                ("grasp", (cup,), state, self._trajectory([q, q_above_pick, q_pick], straight=(1,))),
                (
                    action,
                    (cup, support),
                    placed,
                    self._trajectory([q_pick, q_above_pick, q_above_place, q_place], straight=(0, 2)),
                ),
                ("release", (cup,), placed, self._trajectory([q_place, q_above_place], straight=(0,))),
            ):
                kind = PrimitiveKind.MOVE if name in ("move", "stack") else PrimitiveKind(name)
                steps.append(GeometricStep(SymbolicAction(name, args), Primitive(kind), after, None, path))
            state, q = placed, q_above_place
        return GeometricPlan(self.scene.initial, tuple(steps))
