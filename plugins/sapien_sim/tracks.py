"""Sampling every object's pose, and where the robot's links are, over simulated time."""

from __future__ import annotations

import numpy as np
import sapien.physx as physx
from tampkit_plugins.sapien_sim.world import World

from tampkit.components import FloatArray, ObjectTrack, RobotTrack
from tampkit.model import GeometricState, Pose


class TrackRecorder:
    """Samples the dynamic bodies' poses and, every ``robot_interval`` simulated
    seconds, the robot's joint positions; fixed objects keep their given pose."""

    def __init__(self, world: World, fixed: GeometricState, robot_interval: float) -> None:
        self._world = world
        self._robot_interval = robot_interval
        self._fixed = {name: pose for name, pose in fixed.poses.items() if name not in world.bodies}
        self._times: list[float] = []
        self._poses: dict[str, list[Pose]] = {name: [] for name in world.bodies}
        self._raw: dict[str, tuple[list[float], list[float]]] = {}
        self._articulation = world.robot.articulation if world.robot is not None else None
        self._robot_times: list[float] = []
        self._qpos: list[FloatArray] = []

    def sample(self, time: float, *, last: bool = False) -> None:
        """Record the poses at ``time`` (once per instant), and the robot's
        joints every ``robot_interval`` and at the ``last`` sample."""
        if not self._times or time > self._times[-1]:
            self._sample_objects(time)
        if self._articulation is None or (self._robot_times and time <= self._robot_times[-1]):
            return
        if last or not self._robot_times or time >= self._robot_times[-1] + self._robot_interval:
            self._robot_times.append(time)
            self._qpos.append(self._articulation.qpos)

    def _sample_objects(self, time: float) -> None:
        """A body that has not moved (or sleeps) keeps the same :class:`Pose` object."""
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

    def robot_track(self) -> RobotTrack | None:
        """Where every URDF link of the robot was at each of its samples (``None`` without a robot).

        Only the joint positions are sampled (one call per sample); the
        articulation's links are placed from them here, and each URDF link's
        frame at its offset from the articulation link that holds it (the
        links of fixed and welded joints are merged into their parents)."""
        robot = self._world.robot
        if robot is None or self._articulation is None:
            return None
        samples = len(self._robot_times)
        held = _link_frames(self._articulation, np.array(self._qpos).reshape(samples, -1))
        links = tuple(robot.frames)
        index = {name: i for i, name in enumerate(links)}
        parents = tuple(index.get(self._world.link_parents.get(name, ""), -1) for name in links)
        columns: dict[str, list[int]] = {}
        origins: dict[str, list[list[float]]] = {}
        for column, (body, offset) in enumerate(robot.frames.values()):
            columns.setdefault(body.name, []).append(column)
            origins.setdefault(body.name, []).append([*offset.p, 1.0])
        positions = np.empty((samples, len(links), 3))
        for body, held_links in columns.items():
            placed = (held[body].reshape(-1, 4) @ np.array(origins[body]).T).reshape(samples, 4, len(held_links))
            positions[:, held_links] = placed[:, :3].transpose(0, 2, 1)
        return RobotTrack(tuple(self._robot_times), links, parents, positions)


def _link_frames(articulation: physx.PhysxArticulation, qpos: FloatArray) -> dict[str, FloatArray]:
    """The world transform of each articulation link at each row of ``qpos``,
    ``(len(qpos), 4, 4)`` by link name: a child is its parent's transform times
    its joint's frame in the parent, the joint's motion (SAPIEN's joints turn
    about, or slide along, their frame's x axis) and the inverse of its frame
    in the child."""
    samples = len(qpos)
    column = {joint.name: i for i, joint in enumerate(articulation.active_joints)}
    frames: dict[str, FloatArray] = {}
    for link in articulation.links:
        parent = link.parent
        if parent is None:
            frames[link.name] = np.broadcast_to(link.entity_pose.to_transformation_matrix(), (samples, 4, 4))
            continue
        joint = link.joint
        frame = (frames[parent.name].reshape(-1, 4) @ joint.pose_in_parent.to_transformation_matrix()).reshape(-1, 4, 4)
        if joint.name in column:
            q = qpos[:, column[joint.name], None]
            if joint.type == "prismatic":
                frame[:, :, 3] += q * frame[:, :, 0]
            else:
                cos, sin = np.cos(q), np.sin(q)
                y, z = frame[:, :, 1].copy(), frame[:, :, 2].copy()
                frame[:, :, 1] = cos * y + sin * z
                frame[:, :, 2] = cos * z - sin * y
        to_child = joint.pose_in_child.inv().to_transformation_matrix()
        frames[link.name] = (frame.reshape(-1, 4) @ to_child).reshape(samples, 4, 4)
    return frames
