"""The geometric labelling rule for ``above`` and ``touching``.

Used only to label training data and to evaluate, never at planning time
(planning sees the learned models). Objects are upright and axis-aligned:
cups and cylinders are round in plan view, boxes rectangular.

* ``above(A, B)``: A's centre lies over B's footprint and A's bottom is at
  least :data:`ABOVE_MARGIN` above B's bottom. So a cup nested in another is
  above it, and above whatever that one stands on (the paper's Table 1 (d)).
  Over a support that is not a cup (a tray, a saucer) the centre must lie
  :data:`SUPPORT_INSET` of A's radius inside the edge: a cup counts as on a
  tray only where it would stand safely on it, not teetering on the rim.
* ``touching(A, B)``: the surfaces are less than :data:`CONTACT_GAP` apart. A
  cup nested in another rests on its inner wall :data:`NEST_RISE` above the
  lower cup's bottom: it touches that cup, not the surface under it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from tampkit.model import Pose, Shape, WorldObject

ABOVE_MARGIN = 0.01
"""How far A's bottom must be above B's bottom for ``above`` (metres)."""

SUPPORT_INSET = 0.5
"""How far inside a support's edge (as a fraction of A's radius) A's centre must lie for ``above``."""

CONTACT_GAP = 0.003
"""Surfaces closer than this touch (metres)."""

NEST_RISE = 0.03
"""How high above the lower cup's bottom a nested cup's bottom rests (metres)."""

ROUND_SHAPES = frozenset({Shape.CUP, Shape.CYLINDER})


@dataclass(frozen=True)
class Body:
    """An upright object's extent in the world: plan-view centre, half extents, bottom and top."""

    x: float
    y: float
    half_x: float
    half_y: float
    bottom: float
    top: float
    round: bool
    cup: bool

    @classmethod
    def of(cls, obj: WorldObject, pose: Pose) -> Body:
        """The body of ``obj`` at ``pose`` (its rotation is taken as upright and axis-aligned)."""
        x, y, z = pose.position
        sx, sy, sz = obj.size
        return cls(x, y, sx / 2, sy / 2, z, z + sz, obj.shape in ROUND_SHAPES, obj.shape is Shape.CUP)

    @property
    def radius(self) -> float:
        """The largest radius that fits inside the footprint."""
        return min(self.half_x, self.half_y)


def centre_over(a: Body, b: Body, inset: float = 0.0) -> bool:
    """Whether A's plan-view centre lies within B's footprint shrunk by ``inset`` on every side."""
    dx, dy = a.x - b.x, a.y - b.y
    if b.round:
        return math.hypot(dx, dy) <= b.radius - inset
    return abs(dx) <= b.half_x - inset and abs(dy) <= b.half_y - inset


def horizontal_gap(a: Body, b: Body) -> float:
    """Plan-view distance between the footprints (negative when they overlap)."""
    dx, dy = abs(a.x - b.x), abs(a.y - b.y)
    if a.round and b.round:
        return math.hypot(dx, dy) - a.radius - b.radius
    if a.round or b.round:
        circle, box = (a, b) if a.round else (b, a)
        ox, oy = dx - box.half_x, dy - box.half_y
        if ox > 0 or oy > 0:
            return math.hypot(max(ox, 0.0), max(oy, 0.0)) - circle.radius
        return max(ox, oy) - circle.radius
    ox, oy = dx - a.half_x - b.half_x, dy - a.half_y - b.half_y
    if ox > 0 or oy > 0:
        return math.hypot(max(ox, 0.0), max(oy, 0.0))
    return max(ox, oy)


def vertical_gap(a: Body, b: Body) -> float:
    """Distance between the height intervals (negative when they overlap)."""
    return max(a.bottom - b.top, b.bottom - a.top)


def nested_in(a: Body, b: Body) -> bool:
    """Whether cup A is inside cup B's opening (centre over it, bottom above B's bottom)."""
    return a.cup and b.cup and centre_over(a, b) and b.bottom < a.bottom < b.top


def surface_distance(a: Body, b: Body) -> float:
    """How far apart the surfaces are; zero when they overlap."""
    if nested_in(a, b):
        return max(a.bottom - (b.bottom + NEST_RISE), 0.0)
    if nested_in(b, a):
        return max(b.bottom - (a.bottom + NEST_RISE), 0.0)
    return math.hypot(max(horizontal_gap(a, b), 0.0), max(vertical_gap(a, b), 0.0))


def above(a: Body, b: Body) -> bool:
    """The labelling rule of ``above(A, B)``."""
    inset = 0.0 if b.cup else SUPPORT_INSET * a.radius
    return centre_over(a, b, inset) and a.bottom >= b.bottom + ABOVE_MARGIN


def touching(a: Body, b: Body) -> bool:
    """The labelling rule of ``touching(A, B)`` (symmetric)."""
    return surface_distance(a, b) < CONTACT_GAP


def interpenetrate(a: Body, b: Body, tolerance: float = 1e-6) -> bool:
    """Whether two bodies overlap in volume, a nested cup resting on its nest excepted."""
    if nested_in(a, b):
        return a.bottom < b.bottom + NEST_RISE - tolerance
    if nested_in(b, a):
        return b.bottom < a.bottom + NEST_RISE - tolerance
    return horizontal_gap(a, b) < -tolerance and vertical_gap(a, b) < -tolerance


RULES = {"above": above, "touching": touching}
"""The labelling rule of each predicate the generator labels."""
