"""Conversions between :class:`tampkit.model.Pose` and 4x4 homogeneous matrices."""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial.transform import Rotation
from tampkit_plugins.ompl.robot_model import FloatArray

from tampkit.model import Pose


def pose_matrix(pose: Pose) -> FloatArray:
    """The 4x4 matrix of a pose (quaternion ``(w, x, y, z)``, normalised here)."""
    norm = math.sqrt(sum(float(v) * float(v) for v in pose.orientation))
    w, x, y, z = (float(v) / norm for v in pose.orientation)
    matrix = np.eye(4)
    matrix[:3, :3] = (
        (1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)),
        (2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)),
        (2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)),
    )
    matrix[:3, 3] = pose.position
    return matrix


def matrix_pose(matrix: FloatArray) -> Pose:
    """The pose of a 4x4 rigid transform (quaternion with ``w >= 0``)."""
    r = np.asarray(matrix, dtype=float)[:3, :3]
    diagonal = np.diag(r)
    # From the largest of 4 w^2, 4 x^2, 4 y^2, 4 z^2 (each 1 plus or minus the diagonal), for precision.
    largest = int(np.argmax([diagonal.sum(), *diagonal]))
    if largest == 0:
        s = 2.0 * np.sqrt(1.0 + diagonal.sum())
        quaternion = (0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s)
    elif largest == 1:
        s = 2.0 * np.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2])
        quaternion = ((r[2, 1] - r[1, 2]) / s, 0.25 * s, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s)
    elif largest == 2:
        s = 2.0 * np.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2])
        quaternion = ((r[0, 2] - r[2, 0]) / s, (r[0, 1] + r[1, 0]) / s, 0.25 * s, (r[1, 2] + r[2, 1]) / s)
    else:
        s = 2.0 * np.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1])
        quaternion = ((r[1, 0] - r[0, 1]) / s, (r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, 0.25 * s)
    q = np.array(quaternion) / np.linalg.norm(quaternion)
    if q[0] < 0.0:
        q = -q
    return Pose(tuple(float(v) for v in matrix[:3, 3]), tuple(float(v) for v in q))


def rotation_error(target: FloatArray, current: FloatArray) -> FloatArray:
    """Rotation vectors (N, 3) taking ``current`` (N, 3, 3) to ``target`` (N, 3, 3), in the world frame."""
    relative = target @ np.swapaxes(current, 1, 2)
    skew = 0.5 * np.stack(
        [
            relative[:, 2, 1] - relative[:, 1, 2],
            relative[:, 0, 2] - relative[:, 2, 0],
            relative[:, 1, 0] - relative[:, 0, 1],
        ],
        axis=1,
    )
    sine = np.linalg.norm(skew, axis=1)
    cosine = 0.5 * (np.trace(relative, axis1=1, axis2=2) - 1.0)
    angle = np.arctan2(sine, cosine)
    out = skew * (angle / np.maximum(sine, 1e-12))[:, None]
    near_half_turn = (sine < 1e-6) & (cosine < 0.0)
    if near_half_turn.any():
        out[near_half_turn] = Rotation.from_matrix(relative[near_half_turn]).as_rotvec()
    return out
