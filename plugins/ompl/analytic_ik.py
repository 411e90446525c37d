"""Closed-form inverse kinematics for arms whose last three axes meet in a spherical wrist.

The arm is described by its joint screws at the zero configuration (product of
exponentials), read off :class:`ArmKinematics`, and solved with Paden-Kahan
subproblems:

* a 6-DOF arm whose first axis is not parallel to the second and whose second
  and third axes are parallel (the usual industrial arm: the KUKA KR5) has up
  to eight solutions per tool pose;
* a 7-DOF arm whose first three axes meet in a spherical shoulder (the LWR
  style arms of Justin) has up to eight solutions per pose for every value of
  its third joint, which the caller chooses.

:func:`analytic_solver` recognises the structure and checks the solutions
against the forward kinematics; an arm it does not recognise gets ``None``
(and the numeric solver).
"""

from __future__ import annotations

import numpy as np
from tampkit_plugins.ompl.kinematics import ArmKinematics
from tampkit_plugins.ompl.robot_model import FloatArray

_TOLERANCE = 1e-6
"""How far a solution's tool pose may be from its target (largest difference of the 3x4 matrices)."""

_GEOMETRY_TOLERANCE = 1e-7
"""How far apart (m) axes may pass and still count as meeting."""


class _Axis:
    """A unit joint axis, for batched rotations about it and cross products with it."""

    def __init__(self, direction: FloatArray) -> None:
        self.w = np.asarray(direction, dtype=float)
        x, y, z = self.w
        self.k = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
        self.k2 = self.k @ self.k
        self._kt = self.k.T.copy()

    def cross(self, u: FloatArray) -> FloatArray:
        """``w x u`` for vectors ``u`` (..., 3)."""
        return u @ self._kt

    def rotations(self, angles: FloatArray) -> FloatArray:
        """Rotation matrices (..., 3, 3) about the axis by ``angles`` (...)."""
        sine, cosine = np.sin(angles)[..., None, None], 1.0 - np.cos(angles)[..., None, None]
        return np.eye(3) + sine * self.k + cosine * self.k2

    def angle(self, u: FloatArray, v: FloatArray) -> FloatArray:
        """Subproblem 1: the angle (...) about the axis that turns ``u`` (..., 3) towards ``v``."""
        sine = -np.sum(u * self.cross(v), axis=-1)
        cosine = np.sum(u * v, axis=-1) - (u @ self.w) * (v @ self.w)
        return np.arctan2(sine, cosine)


def _harmonic(a: FloatArray, b: FloatArray, c: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Both solutions (..., 2) of ``a cos t + b sin t = c``, and whether there are any."""
    ratio = c / np.maximum(np.hypot(a, b), 1e-12)
    spread = np.arccos(np.clip(ratio, -1.0, 1.0))[..., None] * (1.0, -1.0)
    ok = np.abs(ratio) <= 1.0 + 1e-9
    return np.arctan2(b, a)[..., None] + spread, np.stack([ok, ok], axis=-1)


def _two_axes(a: _Axis, b: _Axis, p: FloatArray, q: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Subproblem 2: angles (..., 2) with ``R(a, ta) R(b, tb) p = q`` for two axes through
    one point (``p``, ``q`` are offsets from it), and whether they exist."""
    cosine = float(a.w @ b.w)
    normal = a.cross(b.w)
    pb, qa = p @ b.w, q @ a.w
    alpha = (cosine * pb - qa) / (cosine**2 - 1.0)
    beta = (cosine * qa - pb) / (cosine**2 - 1.0)
    squared = (np.sum(p * p, axis=-1) - alpha**2 - beta**2 - 2.0 * alpha * beta * cosine) / (normal @ normal)
    gamma = np.sqrt(np.maximum(squared, 0.0))[..., None, None] * (1.0, -1.0)
    z = (alpha[..., None] * a.w + beta[..., None] * b.w)[..., None, :] + np.swapaxes(gamma, -1, -2) * normal
    ok = squared >= -1e-9
    return a.angle(z, q[..., None, :]), b.angle(p[..., None, :], z), np.stack([ok, ok], axis=-1)


def _closest_points(p1: FloatArray, w1: FloatArray, p2: FloatArray, w2: FloatArray) -> tuple[FloatArray, float]:
    """The midpoint of the closest points of two non-parallel lines, and their distance."""
    normal = np.cross(w1, w2)
    offset = p2 - p1
    t1 = np.cross(offset, w2) @ normal / (normal @ normal)
    t2 = np.cross(offset, w1) @ normal / (normal @ normal)
    a, b = p1 + t1 * w1, p2 + t2 * w2
    return 0.5 * (a + b), float(np.linalg.norm(a - b))


def _meet(points: FloatArray, axes: FloatArray) -> FloatArray | None:
    """The point where all the lines (point, axis) meet, or ``None``."""
    centre, gap = _closest_points(points[0], axes[0], points[1], axes[1])
    for point, axis in zip(points[1:], axes[1:], strict=True):
        away = centre - point
        if gap > _GEOMETRY_TOLERANCE or np.linalg.norm(away - (away @ axis) * axis) > _GEOMETRY_TOLERANCE:
            return None
    return centre


def _parallel(a: FloatArray, b: FloatArray) -> bool:
    return bool(np.linalg.norm(np.cross(a, b)) < _GEOMETRY_TOLERANCE)


class _Wrist:
    """The spherical wrist: its centre and the last three axes at the zero configuration."""

    def __init__(self, centre: FloatArray, axes: FloatArray) -> None:
        self.centre = centre
        self.axes = [_Axis(w) for w in axes]
        last = self.axes[2]
        self._side = last.cross(np.eye(3)[int(np.argmin(np.abs(last.w)))])

    def solve(self, rotation: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Wrist angles (..., 2, 3) with ``R(a4) R(a5) R(a6) = rotation`` (..., 3, 3), and whether they exist."""
        first, second, last = self.axes
        t4, t5, ok = _two_axes(first, second, np.broadcast_to(last.w, rotation.shape[:-1]), rotation @ last.w)
        rest = np.swapaxes(first.rotations(t4) @ second.rotations(t5), -1, -2) @ rotation[..., None, :, :]
        t6 = last.angle(np.broadcast_to(self._side, rest.shape[:-1]), rest @ self._side)
        return np.stack([t4, t5, t6], axis=-1), ok


class AnalyticIk:
    """Every closed-form solution of one arm (see the module docstring)."""

    def __init__(self, kinematics: ArmKinematics, points: FloatArray, axes: FloatArray, wrist: _Wrist) -> None:
        self.kinematics = kinematics
        self._points, self._wrist = points, wrist
        self._axes = [_Axis(w) for w in axes]
        self._zero_tool_inverse = np.linalg.inv(kinematics.tool(np.zeros(len(axes)))[0])
        self.redundant = len(axes) == 7

    def solve(self, targets: FloatArray, redundant: FloatArray | None = None) -> tuple[FloatArray, np.ndarray]:
        """All solutions (N, K, n) for tool ``targets`` (N, 4, 4), and which of them reach
        their target; a 7-DOF arm takes the value of its third joint per target (N,)."""
        targets = np.asarray(targets, dtype=float)
        motion = targets @ self._zero_tool_inverse
        wrist_target = motion[:, :3, :3] @ self._wrist.centre + motion[:, :3, 3]
        if self.redundant:
            assert redundant is not None, "a 7-DOF arm needs its third joint's values"
            arm, ok = self._shoulder_elbow(wrist_target, np.asarray(redundant, dtype=float))
        else:
            arm, ok = self._planar(wrist_target)
        count = 2 * arm.shape[1]
        if not ok.any():  # every wrist centre out of reach
            return np.zeros((len(targets), count, len(self._axes))), np.zeros((len(targets), count), dtype=bool)
        rotation = self._axes[0].rotations(arm[..., 0])
        for j in range(1, arm.shape[-1]):
            rotation = rotation @ self._axes[j].rotations(arm[..., j])
        wrist, wrist_ok = self._wrist.solve(np.swapaxes(rotation, -1, -2) @ motion[:, None, :3, :3])
        q = np.concatenate([np.repeat(arm[:, :, None], 2, axis=2), wrist], axis=-1).reshape(len(targets), count, -1)
        q = np.mod(q + np.pi, 2.0 * np.pi) - np.pi
        reached = (ok[:, :, None] & wrist_ok).reshape(len(targets), -1)
        return q, reached & self._reaches(q, targets)

    def _planar(self, wrist_target: FloatArray) -> tuple[FloatArray, np.ndarray]:
        """Joints 1-3 (N, 4, 3) of a 6-DOF arm putting the wrist centre at ``wrist_target``."""
        (p1, p2, p3), (a1, a2, a3) = self._points[:3], self._axes[:3]
        centre, w1, w2 = self._wrist.centre, a1.w, a2.w
        r = wrist_target - p1
        along = (r @ w1) * (w1 @ w2)
        # Turning the wrist centre back about axis 1 into the plane that axes 2 and 3 move it in.
        turns, ok1 = _harmonic(r @ w2 - along, -(r @ a1.cross(w2)), (centre - p1) @ w2 - along)
        in_plane = p1 + np.einsum("nkij,nj->nki", a1.rotations(turns), r)  # (N, 2, 3)
        shoulder = p2 + ((centre - p2) @ w2) * w2
        elbow = p3 + ((centre - p3) @ a3.w) * a3.w
        u, v = centre - elbow, shoulder - elbow
        reach = np.sum((in_plane - shoulder) ** 2, axis=-1)
        q3, ok3 = _harmonic(
            np.full(reach.shape, u @ v), np.full(reach.shape, a3.cross(u) @ v), 0.5 * (u @ u + v @ v - reach)
        )  # (N, 2, 2)
        placed = elbow + a3.rotations(q3) @ u
        q2 = a2.angle(placed - shoulder, in_plane[:, :, None] - shoulder)
        arm = np.stack([np.repeat(-turns[:, :, None], 2, axis=2), q2, q3], axis=-1).reshape(len(r), 4, 3)
        return arm, (ok1[:, :, None] & ok3).reshape(len(r), 4)

    def _shoulder_elbow(self, wrist_target: FloatArray, third: FloatArray) -> tuple[FloatArray, np.ndarray]:
        """Joints 1-4 (N, 4, 4) of a 7-DOF arm with its third joint at ``third`` (N,)."""
        shoulder, p4 = self._points[0], self._points[3]
        a1, a2, a3, a4 = self._axes[:4]
        centre = self._wrist.centre
        reach = np.sum((wrist_target - shoulder) ** 2, axis=-1)
        elbow = p4 + ((centre - p4) @ a4.w) * a4.w
        u, v = centre - elbow, shoulder - elbow
        q4, ok4 = _harmonic(
            np.full(reach.shape, u @ v), np.full(reach.shape, a4.cross(u) @ v), 0.5 * (u @ u + v @ v - reach)
        )  # (N, 2)
        placed = elbow + a4.rotations(q4) @ u  # (N, 2, 3)
        turned = np.einsum("nij,nkj->nki", a3.rotations(third), placed - shoulder)
        q1, q2, ok12 = _two_axes(a1, a2, turned, np.broadcast_to((wrist_target - shoulder)[:, None], turned.shape))
        n = len(reach)
        arm = np.stack(
            [q1, q2, np.broadcast_to(third[:, None, None], q1.shape), np.repeat(q4[:, :, None], 2, axis=2)], axis=-1
        ).reshape(n, 4, 4)
        return arm, (ok4[:, :, None] & ok12).reshape(n, 4)

    def _reaches(self, q: FloatArray, targets: FloatArray) -> np.ndarray:
        n, k, dof = q.shape
        tool = self.kinematics.tool(q.reshape(-1, dof)).reshape(n, k, 4, 4)
        return np.max(np.abs(tool[..., :3, :] - targets[:, None, :3, :]), axis=(2, 3)) < _TOLERANCE


def analytic_solver(kinematics: ArmKinematics) -> AnalyticIk | None:
    """The closed-form solver of an arm with a spherical wrist (see the module docstring), or ``None``."""
    dof = len(kinematics.joints)
    if dof not in (6, 7) or kinematics.prismatic.any():
        return None
    points, axes = kinematics.joint_axes(kinematics.forward(np.zeros(dof)))
    points, axes = points[0], axes[0]
    centre = _meet(points[-3:], axes[-3:])
    if centre is None or _parallel(axes[-3], axes[-2]) or _parallel(axes[-2], axes[-1]):
        return None
    if dof == 6:
        if _parallel(axes[0], axes[1]) or not _parallel(axes[1], axes[2]):
            return None
    else:
        shoulder = _meet(points[:3], axes[:3])
        if shoulder is None or _parallel(axes[0], axes[1]):
            return None
        points = points.copy()
        points[0] = shoulder
    solver = AnalyticIk(kinematics, points, axes, _Wrist(centre, axes[-3:]))
    return solver if _self_test(solver) else None


def _self_test(solver: AnalyticIk) -> bool:
    """Whether the solver finds the configurations of a few random poses (a mimic joint or a
    coupling that the screws miss would fail here)."""
    kinematics = solver.kinematics
    q = np.random.default_rng(0).uniform(kinematics.lower, kinematics.upper, size=(8, len(kinematics.joints)))
    q = np.mod(q + np.pi, 2.0 * np.pi) - np.pi
    solutions, reached = solver.solve(kinematics.tool(q), q[:, 2] if solver.redundant else None)
    gap = np.abs(np.mod(solutions - q[:, None] + np.pi, 2.0 * np.pi) - np.pi).max(axis=2)
    return bool(np.all(np.any(reached & (gap < 1e-5), axis=1)))
