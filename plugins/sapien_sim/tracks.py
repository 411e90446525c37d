"""Sampling every object's pose over simulated time."""

from __future__ import annotations

from tampkit_plugins.sapien_sim.world import World

from tampkit.components import ObjectTrack
from tampkit.model import GeometricState, Pose


class TrackRecorder:
    """Samples the dynamic bodies' poses; fixed objects keep their given pose."""

    def __init__(self, world: World, fixed: GeometricState) -> None:
        self._world = world
        self._fixed = {name: pose for name, pose in fixed.poses.items() if name not in world.bodies}
        self._times: list[float] = []
        self._poses: dict[str, list[Pose]] = {name: [] for name in world.bodies}
        self._raw: dict[str, tuple[list[float], list[float]]] = {}

    def sample(self, time: float) -> None:
        """Record the poses at ``time`` (once per instant); a body that has not
        moved (or sleeps) keeps the same :class:`Pose` object."""
        if self._times and time <= self._times[-1]:
            return
        self._times.append(time)
        for name, body in self._world.bodies.items():
            poses = self._poses[name]
            if poses and body.is_sleeping and not body.kinematic:
                poses.append(poses[-1])
                continue
            pose = body.entity_pose
            raw = (pose.p.tolist(), pose.q.tolist())
            if raw != self._raw.get(name):
                self._raw[name] = raw
                poses.append(Pose(tuple(raw[0]), tuple(raw[1])))
            else:
                poses.append(poses[-1])

    def tracks(self) -> dict[str, ObjectTrack]:
        """One track per object, all on the same times."""
        times = tuple(self._times)
        tracks = {name: ObjectTrack(times, tuple(poses)) for name, poses in self._poses.items()}
        tracks.update({name: ObjectTrack(times, (pose,) * len(times)) for name, pose in self._fixed.items()})
        return tracks
