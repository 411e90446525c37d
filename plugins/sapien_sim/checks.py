"""Judging where the objects ended up against where the plan put them."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from tampkit_plugins.sapien_sim.params import SapienParams

from tampkit.model import GeometricState, Pose


@dataclass(frozen=True)
class PoseProblem:
    """An object that fell, tipped over or missed its planned pose."""

    reason: str
    object: str
    message: str
    details: dict[str, Any]


def up_axis(pose: Pose) -> np.ndarray:
    """The object's z axis in the world (the third column of its rotation matrix)."""
    w, x, y, z = pose.orientation
    return np.array([2.0 * (x * z + w * y), 2.0 * (y * z - w * x), 1.0 - 2.0 * (x * x + y * y)])


def tilt_between(a: Pose, b: Pose) -> float:
    """The angle between the up axes of two poses, in radians."""
    return float(math.acos(float(np.clip(np.dot(up_axis(a), up_axis(b)), -1.0, 1.0))))


def pose_problems(
    simulated: GeometricState, planned: GeometricState, names: tuple[str, ...], params: SapienParams
) -> list[PoseProblem]:
    """Every problem with the named objects, the worst kind first: falls, then
    tipping, then missed poses."""
    fell, tipped, missed = [], [], []
    for name in names:
        if name not in planned:
            continue
        sim, plan = simulated[name], planned[name]
        drop = plan.position[2] - sim.position[2]
        tilt = tilt_between(sim, plan)
        error = float(np.linalg.norm(np.subtract(sim.position, plan.position)))
        facts = {
            "object": name,
            "simulated": list(sim.position),
            "planned": list(plan.position),
            "error": error,
            "tilt": tilt,
        }
        if drop > params.fall_drop:
            fell.append(PoseProblem("fell", name, f"{name} fell {drop:.3f} m below its planned height", facts))
        elif tilt > params.max_tilt:
            tipped.append(
                PoseProblem(
                    "tipped", name, f"{name} tipped over ({math.degrees(tilt):.0f} degrees from upright)", facts
                )
            )
        elif error > params.position_tolerance:
            missed.append(
                PoseProblem(
                    "pose_deviation",
                    name,
                    f"{name} ended {error:.3f} m from its planned pose (tolerance {params.position_tolerance:g} m)",
                    facts,
                )
            )
    return fell + tipped + missed
