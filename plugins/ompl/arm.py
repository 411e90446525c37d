"""One arm as the motion planner uses it: its kinematics with the gripper open
or holding, collision-aware IK, and straight Cartesian moves."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from tampkit_plugins.ompl.collision import CollisionChecker
from tampkit_plugins.ompl.ik import REDUNDANT_SPREAD, IkSolver
from tampkit_plugins.ompl.kinematics import ArmKinematics
from tampkit_plugins.ompl.planning import densify
from tampkit_plugins.ompl.robot_model import FloatArray, RobotModel

from tampkit.robot import ArmSpec

MAX_STRAIGHT_JUMP = 0.3
"""The largest joint change (rad) between two steps of a straight move: more is a branch switch."""

MAX_CHECKED = 8
"""How many IK candidates per target, nearest the reference first, are checked for collisions."""


@dataclass(frozen=True)
class IkOutcome:
    """Collision-free solutions per target, nearest the reference first, and for
    targets reached only in collision, what collided."""

    solutions: list[list[FloatArray]]
    reached: list[bool]
    collisions: list[list[tuple[str, str]]] = field(default_factory=list)


_ARMS: dict[tuple[object, ...], Arm] = {}  # the arms hold their model: an id is not reused while cached


class Arm:
    """An arm of the robot standing at ``base``; the other joints are fixed at ``fixed``."""

    def __init__(self, model: RobotModel, spec: ArmSpec, base: FloatArray, fixed: Mapping[str, float]) -> None:
        self.spec = spec
        self.home = np.array(spec.home, dtype=float)
        opened = {j: spec.gripper_open for j in spec.gripper_joints}
        self.open = ArmKinematics(model, spec.joints, spec.tool_link, base, {**fixed, **opened})
        self.solver = IkSolver(self.open)  # the fingers do not move the tool (check_robot_spec)
        self._holding: dict[float, ArmKinematics] = {}

    @property
    def name(self) -> str:
        """The arm's name in the robot config."""
        return self.spec.name

    def holding(self, width: float) -> ArmKinematics:
        """The arm's kinematics with the fingers closed on an object ``width`` from the centre line."""
        low, high = sorted((self.spec.gripper_open, self.spec.gripper_closed))
        value = float(np.clip(width, low, high))
        if value not in self._holding:
            self._holding[value] = self.open.with_values({j: value for j in self.spec.gripper_joints})
        return self._holding[value]

    @staticmethod
    def of(model: RobotModel, spec: ArmSpec, base: FloatArray, fixed: Mapping[str, float]) -> Arm:
        """The arm, built once per process for each robot model, arm, base and fixed joints
        (the kinematics, IK solver and collision shapes depend on nothing else)."""
        key = (id(model), spec, np.asarray(base, dtype=float).tobytes(), tuple(sorted(fixed.items())))
        if key not in _ARMS:
            _ARMS[key] = Arm(model, spec, base, fixed)
        return _ARMS[key]

    def shoulder(self) -> FloatArray:
        """The world position of the arm's first moving link at home."""
        return self.open.forward(self.home)[0, 0, :3, 3]

    def ik(
        self,
        checker: CollisionChecker,
        targets: FloatArray,
        reference: FloatArray,
        seeds: FloatArray,
        spread: Sequence[float] = REDUNDANT_SPREAD,
    ) -> IkOutcome:
        """Collision-free IK solutions for each tool target (T, 4, 4) (``seeds`` (S, n) and
        ``spread`` as :meth:`IkSolver.candidates` takes them), at most :data:`MAX_CHECKED`
        of the nearest per target checked."""
        q, reached = self.solver.candidates(targets, reference, seeds, spread)
        return self.collision_free(checker, q, reached, reference)

    def nearest(
        self, checker: CollisionChecker, target: FloatArray, reference: FloatArray, seeds: FloatArray
    ) -> FloatArray | None:
        """The collision-free IK solution for the tool ``target`` (4, 4) nearest ``reference``, or
        ``None``. A 7-DOF arm with a closed form tries its third joint at the reference's value
        first (an eighth of the candidates), then others as :meth:`ik` does."""
        analytic = self.solver.analytic
        if analytic is not None and analytic.redundant:
            kept = self.ik(checker, target[None], reference, reference[None], spread=(0.0,)).solutions[0]
            if kept:
                return kept[0]
        solutions = self.ik(checker, target[None], reference, seeds).solutions[0]
        return solutions[0] if solutions else None

    def collision_free(
        self, checker: CollisionChecker, q: FloatArray, reached: np.ndarray, reference: FloatArray
    ) -> IkOutcome:
        """:meth:`ik` for candidates (T, K, n) that :meth:`IkSolver.candidates` found."""
        distance = np.where(reached, np.linalg.norm(q - reference, axis=2), np.inf)
        order = np.argsort(distance, axis=1, kind="stable")[:, :MAX_CHECKED]
        chosen = np.take_along_axis(q, order[..., None], axis=1)
        usable = np.take_along_axis(reached, order, axis=1)
        valid = usable.copy()
        valid[usable] = checker.valid(chosen[usable])
        solutions, collisions = [], []
        for t in range(len(q)):
            free = chosen[t][valid[t]]
            close = np.linalg.norm(free[:, None] - free[None], axis=2) <= 1e-2
            distinct: list[int] = []
            for i in range(len(free)):
                if not close[i, distinct].any():
                    distinct.append(i)
            solutions.append(list(free[distinct]))
            blocked = chosen[t][usable[t] & ~valid[t]]
            collisions.append(checker.collisions(blocked[0]) if len(blocked) and not distinct else [])
        return IkOutcome(solutions, [bool(r) for r in reached.any(axis=1)], collisions)

    def straight(
        self,
        checker: CollisionChecker,
        start: FloatArray,
        offset: FloatArray,
        steps: int,
        resolution: float,
    ) -> FloatArray | None:
        """Joint configurations (steps + 1, n) moving the tool in a straight line by
        ``offset`` (world, metres) from ``start`` at fixed orientation, or ``None``
        when that line leaves the reach, switches branch or collides."""
        found = self.straight_by((checker,), start, offset, steps, resolution)
        return None if found is None else found[0]

    def straight_by(
        self,
        checkers: Sequence[CollisionChecker],
        start: FloatArray,
        offset: FloatArray,
        steps: int,
        resolution: float,
        numeric: bool = True,
    ) -> tuple[FloatArray, int] | None:
        """:meth:`straight` free for the first of ``checkers`` that passes the whole line,
        and that checker's index (``numeric``: as :meth:`IkSolver.along` takes it)."""
        tool = self.open.tool(start)[0]
        targets = np.repeat(tool[None], steps, axis=0)
        targets[:, :3, 3] += np.linspace(1.0 / steps, 1.0, steps)[:, None] * offset
        q = self.solver.along(targets, start, numeric)
        if q is None:
            return None
        path = np.vstack([start[None], q])
        if np.max(np.abs(np.diff(path, axis=0))) > MAX_STRAIGHT_JUMP:
            return None
        states = densify(path, resolution)
        for index, checker in enumerate(checkers):
            if checker.valid(states).all():
                return path, index
        return None
