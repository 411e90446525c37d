"""The geometric state vectors of the paper (Section 3, Eqs. 2 and 3).

For a predicate over objects A and B the vector is 17-D::

    [ S_A (3) | S_B (3) | T (3) | R_A (4) | R_B (4) ]

with S the bounding-box sizes, T = p_A - p_B the position of A relative to B
in the world frame, and R the unit quaternions ``(w, x, y, z)`` with ``w >= 0``
(q and -q are the same rotation; one sign keeps the densities continuous).
For a unary predicate the vector is 10-D: ``[ S (3) | P (3) | R (4) ]``.

The vectors depend linearly on the poses, so the derivative of a feature
with respect to a position is the identity (or its negation for p_B), which
is all a gradient-based optimiser needs for the chain rule.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import numpy.typing as npt

from tampkit.model import GeometricState, Pose, WorldObject

FloatArray = npt.NDArray[np.float64]

PAIR_SIZE = 17
UNARY_SIZE = 10

SIZE_A = slice(0, 3)
SIZE_B = slice(3, 6)
SIZES = slice(SIZE_A.start, SIZE_B.stop)
TRANSLATION = slice(6, 9)

UNARY_POSITION = slice(3, 6)


def canonical_quaternions(quaternions: FloatArray) -> FloatArray:
    """Unit quaternions (N, 4) with a non-negative scalar part."""
    q = np.asarray(quaternions, dtype=np.float64)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    canonical: FloatArray = np.where(q[..., :1] < 0.0, -q, q)
    return canonical


def _stack_rows(*parts: FloatArray) -> FloatArray:
    """Concatenate (N, k) blocks side by side, broadcasting single rows to N."""
    blocks = [np.atleast_2d(np.asarray(p, dtype=np.float64)) for p in parts]
    rows = max(b.shape[0] for b in blocks)
    features: FloatArray = np.concatenate([np.broadcast_to(b, (rows, b.shape[1])) for b in blocks], axis=1)
    return features


def pair_features(
    size_a: FloatArray,
    position_a: FloatArray,
    rotation_a: FloatArray,
    size_b: FloatArray,
    position_b: FloatArray,
    rotation_b: FloatArray,
) -> FloatArray:
    """17-D vectors for N pairs; every argument has N rows (or broadcasts)."""
    return _stack_rows(
        size_a,
        size_b,
        np.atleast_2d(position_a) - np.atleast_2d(position_b),
        canonical_quaternions(np.atleast_2d(rotation_a)),
        canonical_quaternions(np.atleast_2d(rotation_b)),
    )


def unary_features(size: FloatArray, position: FloatArray, rotation: FloatArray) -> FloatArray:
    """10-D vectors for N objects."""
    return _stack_rows(size, position, canonical_quaternions(np.atleast_2d(rotation)))


def object_pair_features(a: WorldObject, pose_a: Pose, b: WorldObject, pose_b: Pose) -> FloatArray:
    """The 17-D vector of one ordered pair, shape (17,)."""
    features = pair_features(
        np.array(a.size),
        np.array(pose_a.position),
        np.array(pose_a.orientation),
        np.array(b.size),
        np.array(pose_b.position),
        np.array(pose_b.orientation),
    )
    row: FloatArray = features[0]
    return row


def atom_features(
    objects: Mapping[str, WorldObject],
    state: GeometricState,
    args: tuple[str, ...],
    positions: Mapping[str, FloatArray] | None = None,
) -> FloatArray:
    """The feature rows of a predicate applied to ``args`` in ``state``: one row,
    or, where ``positions`` gives an argument N positions (N, 3) in place of its
    pose's, N rows."""
    where = {name: np.array(state[name].position) for name in args} | dict(positions or {})
    sizes = [np.array(objects[name].size) for name in args]
    rotations = [np.array(state[name].orientation) for name in args]
    if len(args) == 1:
        return unary_features(sizes[0], where[args[0]], rotations[0])
    a, b = args
    return pair_features(sizes[0], where[a], rotations[0], sizes[1], where[b], rotations[1])
