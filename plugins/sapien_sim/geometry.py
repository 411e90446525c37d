"""Collision geometry of the scene's objects as plain boxes and cylinders.

An open cup is a bottom plate and a ring of tapered wall slabs. The taper is
what lets an identical cup nest: its outer wall meets the lower cup's inner
wall when its bottom is ``nest_offset`` above the lower cup's bottom.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

from scipy.spatial.transform import Rotation

from tampkit.model import Quaternion, Shape, Vector3, WorldObject

_TAPER_ITERATIONS = 20


@dataclass(frozen=True)
class BoxPart:
    """A box in the object's frame: its centre, orientation and half extents."""

    centre: Vector3
    orientation: Quaternion
    half_size: Vector3


@dataclass(frozen=True)
class CylinderPart:
    """An upright cylinder in the object's frame: its centre, radius and half height."""

    centre: Vector3
    radius: float
    half_height: float


Part = BoxPart | CylinderPart


@dataclass(frozen=True)
class CupProfile:
    """The radii of a cup's outer wall (apothems of its polygon) at the bottom and the top."""

    bottom_radius: float
    top_radius: float
    height: float
    wall: float
    walls: int

    @property
    def taper(self) -> float:
        """The angle between a wall and the vertical, in radians."""
        return math.atan2(self.top_radius - self.bottom_radius, self.height)


def cup_profile(size: Vector3, *, walls: int, wall: float, nest_offset: float) -> CupProfile:
    """The profile of a cup of bounding box ``size`` that nests an identical cup
    ``nest_offset`` above its own bottom.

    The outer corners of the wall polygon lie on the bounding box's inscribed
    circle. The upper cup's corners, ``1/cos(pi/walls)`` farther out than its
    faces, touch the lower cup's inner faces first, near the lower cup's rim;
    the slope solves for that contact.
    """
    height = size[2]
    corner = 1.0 / math.cos(math.pi / walls)
    top = 0.5 * min(size[0], size[1]) / corner
    slope = 0.0
    for _ in range(_TAPER_ITERATIONS):
        thickness = wall / math.cos(math.atan(slope))
        slope = (thickness + (corner - 1.0) * top) / (corner * nest_offset)
    bottom = top - slope * height
    if bottom <= 2.0 * wall:
        raise ValueError(
            f"a cup {height:g} m high and {2 * top:g} m wide cannot nest {nest_offset:g} m up with {wall:g} m walls"
        )
    return CupProfile(bottom, top, height, wall, walls)


def _quaternion(rotation: Rotation) -> Quaternion:
    x, y, z, w = rotation.as_quat()
    return (float(w), float(x), float(y), float(z))


def cup_parts(profile: CupProfile, nest_offset: float) -> tuple[Part, ...]:
    """The bottom plate and wall slabs of an open cup, its frame at the centre of its bottom."""
    plate = profile.wall
    parts: list[Part] = [CylinderPart((0.0, 0.0, plate / 2), profile.bottom_radius - profile.wall, plate / 2)]
    taper = profile.taper
    slant = profile.height / math.cos(taper)
    mid_radius = 0.5 * (profile.bottom_radius + profile.top_radius) - 0.5 * profile.wall * math.cos(taper)
    # Slabs as wide as the polygon's sides where the rim of a lower cup meets them.
    rim_radius = profile.top_radius - (profile.top_radius - profile.bottom_radius) * nest_offset / profile.height
    half_width = rim_radius * math.tan(math.pi / profile.walls)
    for index in range(profile.walls):
        angle = 2.0 * math.pi * index / profile.walls
        rotation = Rotation.from_euler("z", angle) * Rotation.from_euler("y", taper)
        centre = (mid_radius * math.cos(angle), mid_radius * math.sin(angle), profile.height / 2)
        parts.append(BoxPart(centre, _quaternion(rotation), (profile.wall / 2, half_width, slant / 2)))
    return tuple(parts)


def solid_parts(obj: WorldObject) -> tuple[Part, ...]:
    """A box or cylinder filling the object's bounding box, its frame at the centre of the bottom face."""
    sx, sy, sz = obj.size
    if obj.shape is Shape.CYLINDER:
        return (CylinderPart((0.0, 0.0, sz / 2), min(sx, sy) / 2, sz / 2),)
    return (BoxPart((0.0, 0.0, sz / 2), (1.0, 0.0, 0.0, 0.0), (sx / 2, sy / 2, sz / 2)),)


@functools.lru_cache(maxsize=256)
def object_parts(obj: WorldObject, *, walls: int, wall: float, nest_offset: float) -> tuple[Part, ...]:
    """The collision parts of any scene object (worked out once per object and cup design)."""
    if obj.shape is Shape.CUP:
        return cup_parts(cup_profile(obj.size, walls=walls, wall=wall, nest_offset=nest_offset), nest_offset)
    return solid_parts(obj)
