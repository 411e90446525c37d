"""Candidate grasps of an upright object by a parallel gripper, from above and from the side.

The tool frame's z axis is the approach direction (from the palm towards the
object) and its y axis the fingers' closing axis.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from tampkit_plugins.ompl.robot_model import FloatArray

from tampkit.model import WorldObject


@dataclass(frozen=True)
class GraspCandidate:
    """A grasp: ``tool_in_object`` (4x4, the tool frame in the object's frame),
    ``kind`` (``top`` or ``side``), and the finger opening it needs."""

    kind: str
    tool_in_object: FloatArray
    width: float

    def describe(self) -> str:
        """A short label: ``top 90`` (the yaw of the tool's x axis) or ``side 180``
        (the azimuth of the approach), in degrees in the object's frame."""
        column = 0 if self.kind == "top" else 2
        angle = math.degrees(math.atan2(self.tool_in_object[1, column], self.tool_in_object[0, column]))
        return f"{self.kind} {angle:.0f}"


def _rotation_z(angle: float) -> FloatArray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def top_grasps(obj: WorldObject, yaws_deg: Sequence[float], depth: float) -> list[GraspCandidate]:
    """Grasps from above: the tool points down, ``depth`` below the object's top,
    its closing axis turned by each yaw about the object's z axis."""
    grasps = []
    flip = np.diag([1.0, -1.0, -1.0])
    height = max(obj.size[2] - depth, 0.5 * obj.size[2])
    for yaw in yaws_deg:
        angle = math.radians(yaw)
        matrix = np.eye(4)
        matrix[:3, :3] = _rotation_z(angle) @ flip
        matrix[:3, 3] = (0.0, 0.0, height)
        width = abs(math.sin(angle)) * obj.size[0] + abs(math.cos(angle)) * obj.size[1]
        grasps.append(GraspCandidate("top", matrix, 0.5 * width if obj.shape == "box" else 0.5 * min(obj.size[:2])))
    return grasps


def side_grasps(obj: WorldObject, azimuths: Sequence[float], height_fraction: float) -> list[GraspCandidate]:
    """Grasps from the side: the tool horizontal, pointing along each azimuth
    (radians, in the object's frame) at ``height_fraction`` of the object's height,
    the fingers closing horizontally."""
    grasps = []
    for azimuth in azimuths:
        approach = np.array([math.cos(azimuth), math.sin(azimuth), 0.0])
        closing = np.array([-math.sin(azimuth), math.cos(azimuth), 0.0])
        matrix = np.eye(4)
        matrix[:3, :3] = np.column_stack([np.cross(closing, approach), closing, approach])
        matrix[:3, 3] = (0.0, 0.0, height_fraction * obj.size[2])
        grasps.append(GraspCandidate("side", matrix, 0.5 * min(obj.size[:2])))
    return grasps
