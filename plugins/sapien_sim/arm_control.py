"""Driving the robot articulation: joint drives that follow trajectories,
grippers that close and open, and the attachment of a grasped object.

SAPIEN's URDF loader couples a ``<mimic>`` joint (Justin's torso4, which
follows torso3) to its leader only by a soft tendon. The control keeps it at
``multiplier * leader + offset`` itself, as the motion planner's kinematics
does, so the simulated robot stands in the posture that was planned. Joints
that a plan does not move are welded where :func:`rest_positions` puts them."""

from __future__ import annotations

import bisect
from collections.abc import Collection, Mapping
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import sapien
import sapien.physx as physx
from tampkit_plugins.sapien_sim.params import SapienParams
from tampkit_plugins.sapien_sim.urdf import BuiltRobot, Mimic, RobotModel, robot_model

from tampkit.errors import InputError
from tampkit.model import Trajectory
from tampkit.robot import ArmSpec, RobotSpec

FloatArray = npt.NDArray[np.float64]

# The attachment's spring: stiff enough to carry a cup without visible sag.
_ATTACH_STIFFNESS = 1.0e5
_ATTACH_DAMPING = 1.0e3
_GRIPPER_STIFFNESS = 1.0e4
_GRIPPER_DAMPING = 1.0e2


class TrajectoryProfile:
    """A trajectory as piecewise-linear functions of time, starting at 0."""

    def __init__(self, trajectory: Trajectory) -> None:
        self.names = trajectory.joint_names
        times = np.asarray(trajectory.times, dtype=np.float64) - trajectory.times[0]
        self._points = np.asarray(trajectory.waypoints, dtype=np.float64).reshape(len(times), len(self.names))
        spans = np.diff(times)
        steps = np.diff(self._points, axis=0)
        moving = spans > 0
        self._velocities = np.zeros_like(steps)
        self._velocities[moving] = steps[moving] / spans[moving, None]
        self._times = times.tolist()
        self.duration = self._times[-1]

    @property
    def times(self) -> list[float]:
        """The time of each waypoint."""
        return self._times

    @property
    def start(self) -> FloatArray:
        """The first waypoint."""
        return self._points[0]

    @property
    def end(self) -> FloatArray:
        """The last waypoint."""
        return self._points[-1]

    def segment(self, t: float) -> int:
        """The index of the segment that holds time ``t``; ``-1`` once the trajectory is over."""
        if t >= self.duration or len(self._times) < 2:
            return -1
        return min(max(bisect.bisect_right(self._times, t) - 1, 0), len(self._times) - 2)

    def at(self, t: float, segment: int) -> tuple[list[float], list[float]]:
        """The positions at time ``t`` and the velocities of ``segment``, which holds ``t``."""
        if segment < 0:
            return self._points[-1].tolist(), [0.0] * len(self.names)
        velocity = self._velocities[segment]
        return (self._points[segment] + velocity * (t - self._times[segment])).tolist(), velocity.tolist()


class TrajectoryDrive:
    """Sets the drive targets of a trajectory's joints, and of the joints coupled
    to them, to where the trajectory is at a given time; a gripper joint with a
    stop is not driven closer than its stop."""

    def __init__(
        self,
        profile: TrajectoryProfile,
        joints: list[physx.PhysxArticulationJoint],
        followers: list[_Follower],
        stops: list[_Stop],
    ) -> None:
        self._profile = profile
        self._joints = joints
        self._followers = followers
        self._stops = stops
        self._segment: int | None = None

    def __call__(self, t: float) -> None:
        """Drive towards the trajectory's positions at ``t`` (its end after it is over)."""
        segment = self._profile.segment(t)
        positions, velocities = self._profile.at(t, segment)
        for stop in self._stops:
            if (positions[stop.index] - stop.position) * stop.opening < 0:
                positions[stop.index], velocities[stop.index] = stop.position, 0.0
        for joint, position in zip(self._joints, positions, strict=True):
            joint.set_drive_target(position)
        for follower in self._followers:
            follower.joint.set_drive_target(follower.multiplier * positions[follower.leader] + follower.offset)
        if segment != self._segment:
            self._segment = segment
            for joint, velocity in zip(self._joints, velocities, strict=True):
                joint.set_drive_velocity_target(velocity)
            for follower in self._followers:
                follower.joint.set_drive_velocity_target(follower.multiplier * velocities[follower.leader])


@dataclass(frozen=True)
class _Stop:
    """How far a trajectory's gripper joint (its index) may close: to ``position``,
    ``opening`` being the sign of the direction in which the gripper opens."""

    index: int
    position: float
    opening: float


@dataclass(frozen=True)
class _Follower:
    """A coupled joint, its leader's index in a trajectory, and the coupling."""

    joint: physx.PhysxArticulationJoint
    leader: int
    multiplier: float
    offset: float


def check_robot(model: RobotModel, spec: RobotSpec) -> None:
    """Raise :class:`InputError` when the URDF lacks a joint or link the robot config names,
    or couples a joint to one that does not move."""
    for mimic in model.mimics:
        if mimic.joint in model.limits and mimic.leader not in model.limits:
            raise InputError(
                f"robot URDF {spec.urdf}: joint {mimic.joint!r} mimics {mimic.leader!r}, which is not a moving joint"
            )
    for arm in spec.arms:
        for joint in (*arm.joints, *arm.gripper_joints):
            if joint not in model.limits:
                raise InputError(
                    f"robot {spec.name!r}, arm {arm.name!r}: joint {joint!r} is not a moving joint of {spec.urdf}"
                )
        if arm.tool_link not in model.links:
            raise InputError(
                f"robot {spec.name!r}, arm {arm.name!r}: tool link {arm.tool_link!r} is not in {spec.urdf}"
            )


def rest_positions(model: RobotModel, spec: RobotSpec, given: Mapping[str, float]) -> dict[str, float]:
    """Every moving joint's start: each arm joint at ``given`` (home where not
    given), grippers open, every other joint (a torso, say) at ``given``, else
    where the robot's posture holds it, else at 0 within its limits, and every
    coupled joint where its ``<mimic>`` puts it."""
    positions = {
        name: given.get(name, spec.posture.get(name, float(np.clip(0.0, low, high))))
        for name, (low, high) in model.limits.items()
    }
    for arm in spec.arms:
        for name, home in zip(arm.joints, arm.home, strict=True):
            positions[name] = given.get(name, home)
        for name in arm.gripper_joints:
            positions[name] = arm.gripper_open
    for mimic in model.mimics:
        if mimic.joint in positions and mimic.leader in positions:
            positions[mimic.joint] = mimic.multiplier * positions[mimic.leader] + mimic.offset
    return positions


def idle_joints(model: RobotModel, moving: Collection[str]) -> frozenset[str]:
    """The moving joints of the URDF that are not in ``moving`` and follow none of them."""
    followers = {m.joint for m in model.mimics if m.leader in moving}
    return frozenset(model.limits) - set(moving) - followers


class ArmControl:
    """The robot's drives: arm joints track targets, grippers close with a
    bounded force, and a grasped object may be attached to the tool."""

    def __init__(self, robot: BuiltRobot, spec: RobotSpec, params: SapienParams) -> None:
        self.model = robot_model(spec.urdf)
        check_robot(self.model, spec)
        self.robot = robot
        self.articulation = articulation = robot.articulation
        self.spec = spec
        self._joints = {j.name: j for j in articulation.active_joints}
        self._index = {j.name: i for i, j in enumerate(articulation.active_joints)}
        self.gripper_joints = frozenset(name for arm in spec.arms for name in arm.gripper_joints)
        self._mimics: dict[str, list[Mimic]] = {}
        for mimic in self.model.mimics:
            if mimic.joint in self._joints and mimic.leader in self._joints:
                self._mimics.setdefault(mimic.leader, []).append(mimic)
        for name, joint in self._joints.items():
            if name in self.gripper_joints:
                joint.set_drive_property(_GRIPPER_STIFFNESS, _GRIPPER_DAMPING, params.gripper_force, "force")
            else:
                joint.set_drive_property(params.arm_stiffness, params.arm_damping, 1.0e6, "force")
        self._moving_tools = [arm.tool_link for arm in spec.arms if set(arm.joints) <= self._joints.keys()]
        self._opening = {
            name: float(np.sign(arm.gripper_open - arm.gripper_closed))
            for arm in spec.arms
            for name in arm.gripper_joints
        }
        self._stops: dict[str, float] = {}
        self._attachment: physx.PhysxDriveComponent | None = None
        self._hands: dict[str, frozenset[str]] = {}  # by arm, found when first asked (an idle arm may be welded)

    def reset(self, positions: Mapping[str, float]) -> None:
        """Put every joint where :func:`rest_positions` puts it, at rest."""
        rest = rest_positions(self.model, self.spec, positions)
        qpos = np.array([rest[j.name] for j in self.articulation.active_joints], dtype=np.float64)
        self.articulation.set_qpos(qpos)
        self.articulation.set_qvel(np.zeros_like(qpos))
        for name, joint in self._joints.items():
            joint.set_drive_target(float(qpos[self._index[name]]))
            joint.set_drive_velocity_target(0.0)

    def unknown_joints(self, names: tuple[str, ...]) -> list[str]:
        """The names among ``names`` that are no moving joint of the robot."""
        return [n for n in names if n not in self._joints]

    def hand_links(self, arm: ArmSpec) -> frozenset[str]:
        """The contact names of the arm's hand: the link its last joint moves and every
        link below it (fingers, tool frames, whatever the URDF fixes to them)."""
        if arm.name not in self._hands:
            self._hands[arm.name] = self._hand_of(arm)
        return self._hands[arm.name]

    def _hand_of(self, arm: ArmSpec) -> frozenset[str]:
        children: dict[str, list[str]] = {}
        for link, parent in self.robot.parents.items():
            children.setdefault(parent, []).append(link)
        hand, below = [], [self.articulation.find_joint_by_name(arm.joints[-1]).child_link.name]
        while below:
            link = below.pop()
            hand.append(link)
            below += children.get(link, [])
        return frozenset(f"{self.spec.name}/{link}" for link in hand)

    def arm_for(self, names: tuple[str, ...]) -> ArmSpec | None:
        """The arm whose joints a trajectory over ``names`` moves (all of them), if any."""
        given = set(names)
        return next((arm for arm in self.spec.arms if set(arm.joints) <= given), None)

    def drive(self, profile: TrajectoryProfile) -> TrajectoryDrive:
        """What drives the joints along ``profile`` (all of them must be moving joints)."""
        followers = [
            _Follower(self._joints[mimic.joint], index, mimic.multiplier, mimic.offset)
            for index, name in enumerate(profile.names)
            for mimic in self._mimics.get(name, ())
        ]
        stops = [
            _Stop(index, self._stops[name], opening)
            for index, name in enumerate(profile.names)
            if name in self._stops
            for opening in [self._opening[name]]
        ]
        return TrajectoryDrive(profile, [self._joints[name] for name in profile.names], followers, stops)

    def positions(self, names: tuple[str, ...]) -> FloatArray:
        """The current positions of the named joints."""
        qpos = self.articulation.qpos
        return np.array([qpos[self._index[n]] for n in names], dtype=np.float64)

    def set_gripper(self, arm: ArmSpec, closed: bool) -> None:
        """Drive the arm's gripper joints to closed (force-limited) or open (which lifts their stops)."""
        target = arm.gripper_closed if closed else arm.gripper_open
        if not closed:
            self.lift_stops(arm)
        for name in arm.gripper_joints:
            self._joints[name].set_drive_target(float(target))
            self._joints[name].set_drive_velocity_target(0.0)

    def tool_pose(self, arm: ArmSpec) -> sapien.Pose:
        """The tool link's pose in the world."""
        return self.robot.pose(arm.tool_link)

    def tool_positions(self) -> list[FloatArray]:
        """The position in the world of the tool link of every arm that can move (is not welded)."""
        return [self.robot.pose(link).p for link in self._moving_tools]

    def lift_stops(self, arm: ArmSpec) -> None:
        """Let the arm's gripper joints close freely again."""
        for name in arm.gripper_joints:
            self._stops.pop(name, None)

    def attach(self, arm: ArmSpec, body: physx.PhysxRigidDynamicComponent) -> sapien.Pose:
        """Hold ``body`` where it is relative to the tool with a stiff 6-D spring,
        and stop the arm's fingers where they are (the spring holds the object, so
        they need not squeeze it until the gripper opens past them); returns the
        object's pose in the tool frame."""
        for name, position in zip(arm.gripper_joints, self.positions(arm.gripper_joints), strict=True):
            self._stops[name] = float(position)
            self._joints[name].set_drive_target(float(position))
            self._joints[name].set_drive_velocity_target(0.0)
        link, offset = self.robot.frames[arm.tool_link]
        in_tool = self.tool_pose(arm).inv() * body.entity_pose
        drive = physx.PhysxDriveComponent(body)
        drive.parent = link
        drive.pose_in_parent = offset * in_tool
        drive.pose_in_child = sapien.Pose()
        for axis in ("x", "y", "z"):
            getattr(drive, f"set_drive_property_{axis}")(_ATTACH_STIFFNESS, _ATTACH_DAMPING)
        drive.set_drive_property_slerp(_ATTACH_STIFFNESS, _ATTACH_DAMPING)
        drive.set_drive_target(sapien.Pose())
        body.entity.add_component(drive)
        self._attachment = drive
        return in_tool

    def detach(self) -> None:
        """Remove the attachment, if any."""
        if self._attachment is not None:
            self._attachment.entity.remove_component(self._attachment)
            self._attachment = None
