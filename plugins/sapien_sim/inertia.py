"""Mass properties of rigid links merged into one body."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import sapien
from sapien.wrapper.actor_builder import ActorBuilder

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Inertial:
    """A body's mass, centre of mass and inertia tensor about that centre, in some frame."""

    mass: float
    centre: FloatArray
    tensor: FloatArray

    @staticmethod
    def of(builder: ActorBuilder, pose: sapien.Pose) -> Inertial | None:
        """The inertial of the link ``builder`` describes, in the frame where the link
        is at ``pose``; ``None`` when PhysX is to compute it from the link's shapes."""
        if builder._auto_inertial:
            if builder.collision_records:
                return None
            return Inertial(0.0, np.zeros(3), np.zeros((3, 3)))
        principal = pose * builder._cmass_local_pose
        rotation = principal.to_transformation_matrix()[:3, :3]
        tensor = rotation @ np.diag(builder._inertia) @ rotation.T
        return Inertial(float(builder._mass), np.asarray(principal.p, dtype=np.float64), tensor)

    def __add__(self, other: Inertial) -> Inertial:
        mass = self.mass + other.mass
        if mass <= 0.0:
            return self
        centre = (self.mass * self.centre + other.mass * other.centre) / mass
        return Inertial(mass, centre, self._about(centre) + other._about(centre))

    def _about(self, point: FloatArray) -> FloatArray:
        """The inertia tensor about ``point`` (parallel axis theorem)."""
        d = self.centre - point
        return self.tensor + self.mass * (float(d @ d) * np.eye(3) - np.outer(d, d))

    def apply(self, builder: ActorBuilder) -> None:
        """Give ``builder`` these mass properties (principal axes as SAPIEN wants them)."""
        moments, axes = np.linalg.eigh(self.tensor)
        if np.linalg.det(axes) < 0:
            axes[:, 0] = -axes[:, 0]
        frame = np.eye(4)
        frame[:3, :3], frame[:3, 3] = axes, self.centre
        builder.set_mass_and_inertia(self.mass, sapien.Pose(frame), np.maximum(moments, 0.0))
