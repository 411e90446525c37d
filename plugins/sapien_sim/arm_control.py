"""Driving the robot articulation: joint drives that follow trajectories,
grippers that close and open, and the attachment of a grasped object.

SAPIEN's URDF loader couples a ``<mimic>`` joint (Justin's torso4, which
follows torso3) to its leader only by a soft tendon. The control keeps it at
``multiplier * leader + offset`` itself, as the motion planner's kinematics
does, so the simulated robot stands in the posture that was planned. Joints
that a plan does not move are welded where :func:`rest_positions` puts them."""

from __future__ import annotations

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


@dataclass(frozen=True)
class JointTargets:
    """Positions and velocities for named joints at one instant."""

    names: tuple[str, ...]
    positions: FloatArray
    velocities: FloatArray


class TrajectoryProfile:
    """A trajectory as piecewise-linear functions of time, starting at 0."""

    def __init__(self, trajectory: Trajectory) -> None:
        self.names = trajectory.joint_names
        self._times = np.asarray(trajectory.times, dtype=np.float64) - trajectory.times[0]
        self._points = np.asarray(trajectory.waypoints, dtype=np.float64).reshape(len(self._times), len(self.names))
        self.duration = float(self._times[-1])

    @property
    def start(self) -> FloatArray:
        """The first waypoint."""
        return self._points[0]

    @property
    def end(self) -> FloatArray:
        """The last waypoint."""
        return self._points[-1]

    def at(self, t: float) -> JointTargets:
        """The interpolated positions at time ``t`` and the velocity of the segment there."""
        times, points = self._times, self._points
        if t >= self.duration or len(times) < 2:
            return JointTargets(self.names, points[-1], np.zeros(len(self.names)))
        index = int(np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2))
        span = times[index + 1] - times[index]
        velocity = (points[index + 1] - points[index]) / span if span > 0 else np.zeros(len(self.names))
        position = points[index] + velocity * (t - times[index])
        return JointTargets(self.names, position, velocity)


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
    given), grippers open, every other joint (a torso, say) at ``given`` or 0
    within its limits, and every coupled joint where its ``<mimic>`` puts it."""
    positions = {name: given.get(name, float(np.clip(0.0, low, high))) for name, (low, high) in model.limits.items()}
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
        self._attachment: physx.PhysxDriveComponent | None = None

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

    def arm_for(self, names: tuple[str, ...]) -> ArmSpec | None:
        """The arm whose joints a trajectory over ``names`` moves (all of them), if any."""
        given = set(names)
        return next((arm for arm in self.spec.arms if set(arm.joints) <= given), None)

    def drive(self, targets: JointTargets) -> None:
        """Set the drive targets of the named joints."""
        for name, position, velocity in zip(targets.names, targets.positions, targets.velocities, strict=True):
            joint = self._joints[name]
            joint.set_drive_target(float(position))
            joint.set_drive_velocity_target(float(velocity))
            for mimic in self._mimics.get(name, ()):
                follower = self._joints[mimic.joint]
                follower.set_drive_target(float(mimic.multiplier * position + mimic.offset))
                follower.set_drive_velocity_target(float(mimic.multiplier * velocity))

    def positions(self, names: tuple[str, ...]) -> FloatArray:
        """The current positions of the named joints."""
        qpos = self.articulation.qpos
        return np.array([qpos[self._index[n]] for n in names], dtype=np.float64)

    def set_gripper(self, arm: ArmSpec, closed: bool) -> None:
        """Drive the arm's gripper joints to closed (force-limited) or open."""
        target = arm.gripper_closed if closed else arm.gripper_open
        for name in arm.gripper_joints:
            self._joints[name].set_drive_target(float(target))
            self._joints[name].set_drive_velocity_target(0.0)

    def tool_pose(self, arm: ArmSpec) -> sapien.Pose:
        """The tool link's pose in the world."""
        return self.robot.pose(arm.tool_link)

    def attach(self, arm: ArmSpec, body: physx.PhysxRigidDynamicComponent) -> sapien.Pose:
        """Hold ``body`` where it is relative to the tool with a stiff 6-D spring;
        returns the object's pose in the tool frame."""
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
