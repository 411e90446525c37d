"""One arm as the motion planner uses it: its kinematics with the gripper open
or holding, collision-aware IK, and straight Cartesian moves."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
from tampkit_plugins.ompl.collision import CollisionChecker
from tampkit_plugins.ompl.ik import solve_ik
from tampkit_plugins.ompl.kinematics import ArmKinematics
from tampkit_plugins.ompl.planning import densify
from tampkit_plugins.ompl.robot_model import FloatArray, RobotModel

from tampkit.robot import ArmSpec

MAX_STRAIGHT_JUMP = 0.3
"""The largest joint change (rad) between two steps of a straight move: more is a branch switch."""


@dataclass(frozen=True)
class IkOutcome:
    """Collision-free solutions per target, nearest the reference first, and for
    targets reached only in collision, what collided."""

    solutions: list[list[FloatArray]]
    reached: list[bool]
    collisions: list[list[tuple[str, str]]] = field(default_factory=list)


class Arm:
    """An arm of the robot standing at ``base``; the other joints are fixed at ``fixed``."""

    def __init__(self, model: RobotModel, spec: ArmSpec, base: FloatArray, fixed: Mapping[str, float]) -> None:
        self.spec = spec
        self.home = np.array(spec.home, dtype=float)
        opened = {j: spec.gripper_open for j in spec.gripper_joints}
        self.open = ArmKinematics(model, spec.joints, spec.tool_link, base, {**fixed, **opened})

    @property
    def name(self) -> str:
        """The arm's name in the robot config."""
        return self.spec.name

    def holding(self, width: float) -> ArmKinematics:
        """The arm's kinematics with the fingers closed on an object ``width`` from the centre line."""
        low, high = sorted((self.spec.gripper_open, self.spec.gripper_closed))
        value = float(np.clip(width, low, high))
        return self.open.with_values({j: value for j in self.spec.gripper_joints})

    def shoulder(self) -> FloatArray:
        """The world position of the arm's first moving link at home."""
        return self.open.forward(self.home)[0, 0, :3, 3]

    def ik(
        self,
        kinematics: ArmKinematics,
        checker: CollisionChecker,
        targets: FloatArray,
        reference: FloatArray,
        seeds: FloatArray,
    ) -> IkOutcome:
        """Collision-free IK solutions for each tool target (T, 4, 4), from ``seeds`` (S, n)."""
        count, per = len(targets), len(seeds)
        q, converged = solve_ik(kinematics, np.repeat(targets, per, axis=0), np.tile(seeds, (count, 1)))
        valid = converged & checker.valid(q)
        solutions, reached, collisions = [], [], []
        for t in range(count):
            block = slice(t * per, (t + 1) * per)
            candidates = q[block][valid[block]]
            order = np.argsort(np.linalg.norm(candidates - reference, axis=1))
            distinct: list[FloatArray] = []
            for solution in candidates[order]:
                if all(np.linalg.norm(solution - other) > 1e-2 for other in distinct):
                    distinct.append(solution)
            solutions.append(distinct)
            reached.append(bool(converged[block].any()))
            blocked = q[block][converged[block] & ~valid[block]]
            collisions.append(checker.collisions(blocked[0]) if len(blocked) and not distinct else [])
        return IkOutcome(solutions, reached, collisions)

    def straight(
        self,
        kinematics: ArmKinematics,
        checker: CollisionChecker,
        start: FloatArray,
        offset: FloatArray,
        steps: int,
        resolution: float,
    ) -> FloatArray | None:
        """Joint configurations (steps + 1, n) moving the tool in a straight line by
        ``offset`` (world, metres) from ``start`` at fixed orientation, or ``None``
        when that line leaves the reach, switches branch or collides."""
        tool = kinematics.tool(start)[0]
        targets = np.repeat(tool[None], steps, axis=0)
        targets[:, :3, 3] += np.linspace(1.0 / steps, 1.0, steps)[:, None] * offset
        q, converged = solve_ik(kinematics, targets, np.repeat(start[None], steps, axis=0))
        if not converged.all():
            return None
        path = np.vstack([start[None], q])
        if np.max(np.abs(np.diff(path, axis=0))) > MAX_STRAIGHT_JUMP:
            return None
        if not checker.valid(densify(path, resolution)).all():
            return None
        return path
