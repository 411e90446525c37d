"""Sampling every object's pose over simulated time."""

from __future__ import annotations

from tampkit_plugins.sapien_sim.world import World, from_sapien

from tampkit.components import ObjectTrack
from tampkit.model import GeometricState, Pose


class TrackRecorder:
    """Samples the dynamic bodies' poses; fixed objects keep their given pose."""

    def __init__(self, world: World, fixed: GeometricState) -> None:
        self._world = world
        self._fixed = {name: pose for name, pose in fixed.poses.items() if name not in world.bodies}
        self._times: list[float] = []
        self._poses: dict[str, list[Pose]] = {name: [] for name in world.bodies}

    def sample(self, time: float) -> None:
        """Record the poses at ``time`` (once per instant)."""
        if self._times and time <= self._times[-1]:
            return
        self._times.append(time)
        for name, body in self._world.bodies.items():
            self._poses[name].append(from_sapien(body.entity_pose))

    def tracks(self) -> dict[str, ObjectTrack]:
        """One track per object, all on the same times."""
        times = tuple(self._times)
        tracks = {name: ObjectTrack(times, tuple(poses)) for name, poses in self._poses.items()}
        tracks.update({name: ObjectTrack(times, (pose,) * len(times)) for name, pose in self._fixed.items()})
        return tracks
