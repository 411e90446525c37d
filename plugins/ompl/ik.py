"""Inverse kinematics of one arm: closed form where the arm has one, else damped least squares.

:class:`IkSolver` gives every candidate configuration for a batch of tool
targets (no collision checking): the closed-form solutions of
:mod:`~tampkit_plugins.ompl.analytic_ik`, each joint turned by whole turns to
the value nearest a reference within its limits, or, for an arm without a
closed form, the numeric :func:`solve_ik` from a set of seeds.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from tampkit_plugins.ompl.analytic_ik import analytic_solver
from tampkit_plugins.ompl.kinematics import ArmKinematics
from tampkit_plugins.ompl.robot_model import FloatArray
from tampkit_plugins.ompl.transforms import rotation_error

REDUNDANT_SPREAD = (0.0, 0.35, -0.35, 0.8, -0.8, 1.4, -1.4)
"""Offsets (rad) from the reference of the third joint's values tried on a 7-DOF arm (besides the seeds')."""


@dataclass(frozen=True)
class IkSettings:
    """Convergence settings: position (m) and orientation (rad) tolerances,
    iterations, damping, and the largest joint step per iteration (rad)."""

    position_tolerance: float = 1e-4
    rotation_tolerance: float = 1e-3
    iterations: int = 100
    damping: float = 0.02
    max_step: float = 0.4


def solve_ik(
    kinematics: ArmKinematics, targets: FloatArray, seeds: FloatArray, settings: IkSettings = IkSettings()
) -> tuple[FloatArray, np.ndarray]:
    """Configurations (N, n) reaching the tool ``targets`` (N, 4, 4) from ``seeds`` (N, n)
    within the joint limits, and whether each converged (damped least squares)."""
    q = kinematics.clip(np.array(seeds, dtype=float))
    targets = np.asarray(targets, dtype=float)
    n = q.shape[0]
    converged = np.zeros(n, dtype=bool)
    active = np.arange(n)
    eye = np.eye(6)
    for _ in range(settings.iterations):
        frames = kinematics.forward(q[active])
        tool = frames[:, kinematics.tool_index]
        goal = targets[active]
        position_error = goal[:, :3, 3] - tool[:, :3, 3]
        angle_error = rotation_error(goal[:, :3, :3], tool[:, :3, :3])
        done = (np.linalg.norm(position_error, axis=1) < settings.position_tolerance) & (
            np.linalg.norm(angle_error, axis=1) < settings.rotation_tolerance
        )
        converged[active[done]] = True
        keep = ~done
        if not keep.any():
            break
        active, frames = active[keep], frames[keep]
        error = np.concatenate([position_error[keep], angle_error[keep]], axis=1)
        jacobian = kinematics.jacobian(frames)
        jjt = jacobian @ np.swapaxes(jacobian, 1, 2) + settings.damping**2 * eye
        step = np.einsum("nij,nj->ni", np.swapaxes(jacobian, 1, 2), np.linalg.solve(jjt, error[:, :, None])[..., 0])
        largest = np.max(np.abs(step), axis=1, keepdims=True)
        step *= np.minimum(1.0, settings.max_step / np.maximum(largest, 1e-12))
        q[active] = kinematics.clip(q[active] + step)
    return q, converged


def nearest_turns(
    q: FloatArray, reference: FloatArray, lower: FloatArray, upper: FloatArray
) -> tuple[FloatArray, np.ndarray]:
    """``q`` (..., n) with each joint moved by whole turns to the value within ``[lower, upper]``
    nearest ``reference`` (broadcast against ``q``), and whether every joint has one."""
    turns = 2.0 * np.pi * np.arange(-2, 3)
    shifted = q[..., None] + turns
    inside = (shifted >= lower[:, None] - 1e-9) & (shifted <= upper[:, None] + 1e-9)
    distance = np.where(inside, np.abs(shifted - np.asarray(reference)[..., None]), np.inf)
    best = np.argmin(distance, axis=-1)
    chosen = np.take_along_axis(shifted, best[..., None], axis=-1)[..., 0]
    return chosen, np.all(np.any(inside, axis=-1), axis=-1)


class IkSolver:
    """Candidate configurations of one arm for tool targets (see the module docstring)."""

    def __init__(self, kinematics: ArmKinematics) -> None:
        self.kinematics = kinematics
        self.analytic = analytic_solver(kinematics)

    def candidates(
        self,
        targets: FloatArray,
        reference: FloatArray,
        seeds: FloatArray,
        spread: Sequence[float] = REDUNDANT_SPREAD,
    ) -> tuple[FloatArray, np.ndarray]:
        """Configurations (T, K, n) for the targets (T, 4, 4), and which reach their target
        within the limits. A closed form gives every solution (on a 7-DOF arm, for the
        third joint at the seeds' values and at ``spread`` about the reference's); the
        numeric solver starts from every seed (S, n)."""
        kin = self.kinematics
        count = len(targets)
        if self.analytic is None:
            per = len(seeds)
            q, converged = solve_ik(kin, np.repeat(targets, per, axis=0), np.tile(seeds, (count, 1)))
            return q.reshape(count, per, -1), converged.reshape(count, per)
        if not self.analytic.redundant:
            return self._closed_form(targets, reference, None)
        thirds = np.unique(np.clip([reference[2] + d for d in spread] + list(seeds[:, 2]), kin.lower[2], kin.upper[2]))
        q, ok = self._closed_form(np.repeat(targets, len(thirds), axis=0), reference, np.tile(thirds, count))
        return q.reshape(count, -1, q.shape[-1]), ok.reshape(count, -1)

    def _closed_form(
        self, targets: FloatArray, reference: FloatArray, thirds: FloatArray | None
    ) -> tuple[FloatArray, np.ndarray]:
        assert self.analytic is not None
        q, reached = self.analytic.solve(targets, thirds)
        q, inside = nearest_turns(q, reference, self.kinematics.lower, self.kinematics.upper)
        return q, reached & inside

    def along(self, targets: FloatArray, start: FloatArray, numeric: bool = True) -> FloatArray | None:
        """Configurations (T, n) for a sequence of nearby targets, each the solution nearest the
        one before (``start`` before the first), or ``None`` where a target is out of reach.
        A 7-DOF arm keeps its third joint where it can, else (if ``numeric``) the numeric
        solver moves it too; an arm without a closed form always takes the numeric one."""
        path = None if self.analytic is None else self._closed_form_along(targets, start)
        if path is None and (self.analytic is None or (numeric and self.analytic.redundant)):
            # Damped least squares, which may also move a 7-DOF arm's third joint.
            q, converged = solve_ik(self.kinematics, targets, np.repeat(start[None], len(targets), axis=0))
            path = q if converged.all() else None
        return path

    def _closed_form_along(self, targets: FloatArray, start: FloatArray) -> FloatArray | None:
        assert self.analytic is not None
        thirds = np.full(len(targets), start[2]) if self.analytic.redundant else None
        solutions, reached = self.analytic.solve(targets, thirds)
        # Whole turns nearest the start are those nearest each step unless a joint travels half
        # a turn along the line, which is a jump that the caller refuses anyway.
        options, inside = nearest_turns(solutions, start, self.kinematics.lower, self.kinematics.upper)
        usable = reached & inside
        if not usable.any(axis=1).all():
            return None
        branch = int(np.argmin(_distances(options[0], start, usable[0])))
        path = options[:, branch]
        previous = np.vstack([start[None], path[:-1]])
        nearest = np.argmin(_distances(options, previous[:, None], usable), axis=1)
        if usable[:, branch].all() and (nearest == branch).all():
            return path  # the same solution of the closed form is the nearest one at every step
        steps, last = [], start
        for step, ok in zip(options, usable, strict=True):
            last = step[np.argmin(_distances(step, last, ok))]
            steps.append(last)
        return np.array(steps)


def _distances(options: FloatArray, reference: FloatArray, usable: np.ndarray) -> FloatArray:
    """Squared distances (..., K) of the options (..., K, n) from ``reference``; infinite where not usable."""
    return np.where(usable, np.sum((options - reference) ** 2, axis=-1), np.inf)
