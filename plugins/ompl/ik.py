"""Inverse kinematics of one arm: damped least squares, many targets and seeds at once."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from tampkit_plugins.ompl.kinematics import ArmKinematics
from tampkit_plugins.ompl.robot_model import FloatArray
from tampkit_plugins.ompl.transforms import rotation_error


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
    within the joint limits, and whether each converged."""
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
