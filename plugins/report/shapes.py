"""Footprints and outlines of scene objects, and the robot's link chains, shared by the pictures and the animation."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tampkit.model import Pose, Shape, WorldObject

COLOURS = {"table": "#d9d4c7", "tray": "#a0785a", "saucer": "#c9b79c", "obstacle": "#555b66"}
CUP_COLOURS = ("#2a7ab9", "#d1495b", "#3f9e4d", "#e09f3e", "#7b4fa0", "#1b998b")


def colours(objects: tuple[WorldObject, ...]) -> dict[str, str]:
    """The colour of each object: by type, and each cup its own, the same in every picture."""
    cups = [o.name for o in objects if o.type == "cup"]
    return {
        o.name: CUP_COLOURS[cups.index(o.name) % len(CUP_COLOURS)]
        if o.type == "cup"
        else COLOURS.get(o.type, "#8a8a8a")
        for o in objects
    }


def yaw(pose: Pose) -> float:
    """The rotation about z of a pose (objects on the tray stay upright)."""
    w, x, y, z = pose.orientation
    return float(np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))


def footprint(obj: WorldObject, pose: Pose, segments: int = 24) -> np.ndarray:
    """The object's outline seen from above, as (N, 2) world x-y points."""
    sx, sy, _ = obj.size
    if obj.shape in (Shape.CUP, Shape.CYLINDER):
        angles = np.linspace(0, 2 * np.pi, segments, endpoint=False)
        local = np.stack([sx / 2 * np.cos(angles), sy / 2 * np.sin(angles)], axis=1)
    else:
        local = np.array([[-sx / 2, -sy / 2], [sx / 2, -sy / 2], [sx / 2, sy / 2], [-sx / 2, sy / 2]])
    c, s = np.cos(yaw(pose)), np.sin(yaw(pose))
    return local @ np.array([[c, s], [-s, c]]) + np.array(pose.position[:2])


def chains(parents: Sequence[int]) -> list[list[int]]:
    """The link tree as chains of link indices that together draw each link
    joined to its parent: a chain follows first children, and each further
    child starts a chain at its parent."""
    children: list[list[int]] = [[] for _ in parents]
    for link, parent in enumerate(parents):
        if parent >= 0:
            children[parent].append(link)
    pending = [[link] for link, parent in enumerate(parents) if parent < 0]
    found = []
    while pending:
        chain = pending.pop()
        while children[chain[-1]]:
            first, *others = children[chain[-1]]
            pending.extend([chain[-1], other] for other in reversed(others))
            chain.append(first)
        found.append(chain)
    return found
