"""Interpenetration between upright objects: a smooth penalty for the search
and an exact FCL check of the result.

Cups and cylinders are round in plan view, everything else is a box. A cup
the state puts inside another (``above`` a cup) may sink into it down to the
nesting height of :mod:`tampkit_plugins.kde.labelling`, no further, and must
keep on the lower cup's axis (within :data:`NEST_SLACK`).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from tampkit_plugins.kde.labelling import NEST_RISE, ROUND_SHAPES

from tampkit.model import Atom, Pose, WorldObject

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]

NEST_SLACK = 0.003
"""How far (metres) a nested cup's axis may stray from the lower cup's: identical cups fit closely."""

RESTING_GAP = 2e-4
"""The gap (metres) below an object at which it counts as resting on what is beneath it."""


def nesting_pairs(objects: Sequence[WorldObject], atoms: Iterable[Atom]) -> set[tuple[int, int]]:
    """The (inner, outer) index pairs of the cups that ``atoms`` (holding) put
    ``above`` another cup, that is, inside it: their overlap is no collision."""
    index = {o.name: i for i, o in enumerate(objects)}
    cups = {o.name for o in objects if o.type == "cup"}
    return {
        (index[atom.args[0]], index[atom.args[1]])
        for atom in atoms
        if atom.predicate == "above" and len(atom.args) == 2 and set(atom.args) <= cups
    }


@dataclass(frozen=True)
class ContactPairs:
    """The object pairs that must not interpenetrate, as index arrays into a
    (n_objects, 3) position array, with their shapes; ``nested`` marks pairs
    where the first cup sits inside the second."""

    first: IntArray
    second: IntArray
    half_first: FloatArray
    half_second: FloatArray
    height_first: FloatArray
    height_second: FloatArray
    round_pair: npt.NDArray[np.bool_]
    nested: npt.NDArray[np.bool_]

    @classmethod
    def build(
        cls, objects: Sequence[WorldObject], movable: Sequence[int], nested: set[tuple[int, int]]
    ) -> ContactPairs:
        """Every pair with at least one movable object; ``nested`` holds (inner, outer) index pairs."""
        pairs = []
        moving = set(movable)
        for i in range(len(objects)):
            for j in range(i + 1, len(objects)):
                if i in moving or j in moving:
                    pairs.append((j, i) if (j, i) in nested else (i, j))
        first = np.array([p[0] for p in pairs], dtype=np.intp)
        second = np.array([p[1] for p in pairs], dtype=np.intp)
        sizes = np.array([o.size for o in objects]).reshape(-1, 3)
        round_flags = np.array([o.shape in ROUND_SHAPES for o in objects], dtype=bool)
        return cls(
            first,
            second,
            sizes[first, :2] / 2,
            sizes[second, :2] / 2,
            sizes[first, 2],
            sizes[second, 2],
            round_flags[first] & round_flags[second],
            np.array([p in nested for p in pairs], dtype=bool),
        )

    def overlaps(self, positions: FloatArray) -> FloatArray:
        """How deep (metres, at least 0) each pair interpenetrates, nesting aside: (..., n_pairs)
        for positions (..., n_objects, 3), a batch of scenes at once."""
        return np.maximum(self._candidates(positions)[0].min(axis=-1), 0.0)

    def _candidates(self, positions: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """Per pair the overlap along each axis that could part it ((..., n_pairs, 3): x, y and z,
        or for two round objects the radial overlap twice and z), the horizontal offset of the first
        from the second, its length, and the vertical overlap's derivative in the first's height."""
        a, b = positions[..., self.first, :], positions[..., self.second, :]
        delta = a[..., :2] - b[..., :2]
        overlap_xy = self.half_first + self.half_second - np.abs(delta)
        distance = np.maximum(np.hypot(delta[..., 0], delta[..., 1]), 1e-9)
        overlap_round = self.half_first[:, 0] + self.half_second[:, 0] - distance
        top_a, top_b = a[..., 2] + self.height_first, b[..., 2] + self.height_second
        overlap_z = np.minimum(top_a, top_b) - np.maximum(a[..., 2], b[..., 2])
        candidates = np.where(
            self.round_pair[:, None],
            np.stack([overlap_round, overlap_round, overlap_z], axis=-1),
            np.concatenate([overlap_xy, overlap_z[..., None]], axis=-1),
        )
        d_z = (top_a < top_b).astype(float) - (a[..., 2] > b[..., 2]).astype(float)
        return candidates, delta, distance, d_z

    def penalty(self, positions: FloatArray) -> tuple[float, FloatArray]:
        """Sum of squared interpenetration depths and its gradient (n_objects, 3)."""
        gradient = np.zeros_like(positions)
        if len(self.first) == 0:
            return 0.0, gradient
        candidates, delta, distance, d_z = self._candidates(positions)
        axis = np.argmin(candidates, axis=1)
        depth = candidates[np.arange(len(axis)), axis]
        # d overlap / d position of the first object, along the axis that parts the pair.
        direction = np.zeros((len(axis), 3))
        horizontal = axis < 2
        round_h = horizontal & self.round_pair
        box_h = horizontal & ~self.round_pair
        direction[round_h, :2] = -delta[round_h] / distance[round_h, None]
        direction[box_h, axis[box_h]] = -np.sign(delta[box_h, axis[box_h]])
        direction[~horizontal, 2] = d_z[~horizontal]
        # A nested cup has to stay above its nesting height and, inside the lower cup's walls,
        # on its axis within NEST_SLACK (a second term, horizontal).
        nest_depth = positions[self.second, 2] + NEST_RISE - positions[self.first, 2]
        depth = np.where(self.nested, nest_depth, depth)
        direction[self.nested] = (0.0, 0.0, -1.0)
        depth = np.where(depth > 0, depth, 0.0)
        off_axis = np.where(self.nested, np.maximum(distance - NEST_SLACK, 0.0), 0.0)
        value = float((depth**2).sum() + (off_axis**2).sum())
        contribution = (2 * depth)[:, None] * direction
        contribution[:, :2] += (2 * off_axis / distance)[:, None] * delta
        np.add.at(gradient, self.first, contribution)
        np.add.at(gradient, self.second, -contribution)
        return value, gradient


def _fcl_object(obj: WorldObject, pose: Pose, margin: float) -> object:
    import fcl

    sx, sy, sz = (max(s - 2 * margin, 1e-4) for s in obj.size)
    x, y, z = pose.position
    geometry = fcl.Cylinder(min(sx, sy) / 2, sz) if obj.shape in ROUND_SHAPES else fcl.Box(sx, sy, sz)
    w, qx, qy, qz = pose.orientation
    # An fcl primitive is centred on its origin; a tampkit pose is at the bottom face.
    transform = fcl.Transform(np.array([w, qx, qy, qz]), np.array([x, y, z + obj.size[2] / 2]))
    return fcl.CollisionObject(geometry, transform)


def collisions(
    objects: Sequence[WorldObject],
    poses: Sequence[Pose],
    movable: Sequence[int],
    nested: set[tuple[int, int]],
    margin: float,
) -> list[tuple[str, str]]:
    """The pairs (with a movable object) that FCL finds colliding once every
    object is shrunk by ``margin``; a nested cup collides with its outer cup
    only if it sits below the nesting height or off its axis."""
    import fcl

    bodies = [_fcl_object(o, p, margin) for o, p in zip(objects, poses, strict=True)]
    moving = set(movable)
    found = []
    for i in range(len(objects)):
        for j in range(i + 1, len(objects)):
            if i not in moving and j not in moving:
                continue
            if (i, j) in nested or (j, i) in nested:
                inner, outer = (i, j) if (i, j) in nested else (j, i)
                (xi, yi, zi), (xo, yo, zo) = poses[inner].position, poses[outer].position
                if zi < zo + NEST_RISE - margin or np.hypot(xi - xo, yi - yo) > NEST_SLACK + margin:
                    found.append((objects[inner].name, objects[outer].name))
                continue
            if fcl.collide(bodies[i], bodies[j], fcl.CollisionRequest(), fcl.CollisionResult()) > 0:
                found.append((objects[i].name, objects[j].name))
    return found


def drop_onto_support(objects: Sequence[WorldObject], poses: Sequence[Pose], index: int, limit: float) -> float:
    """How far object ``index`` can be lowered, at most ``limit`` metres, until it rests on
    the objects beneath it (those whose top is below its bottom): steps as long as the
    FCL distance to the nearest of them, which no vertical step can pass."""
    import fcl

    bottom = poses[index].position[2]
    beneath = [
        _fcl_object(o, p, 0.0)
        for k, (o, p) in enumerate(zip(objects, poses, strict=True))
        if k != index and p.position[2] + o.size[2] <= bottom + RESTING_GAP
    ]
    x, y, z = poses[index].position
    drop = 0.0
    while beneath and drop < limit:
        body = _fcl_object(objects[index], Pose((x, y, z - drop), poses[index].orientation), 0.0)
        gap = min(fcl.distance(body, other, fcl.DistanceRequest(), fcl.DistanceResult()) for other in beneath)
        if gap < RESTING_GAP:
            break
        drop = min(limit, drop + gap)
    return drop
