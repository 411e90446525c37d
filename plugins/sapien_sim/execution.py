"""Executing one geometric plan, step by step, in a fresh physics scene.

Per step (``kind`` of its primitive, ``x`` its object):

* ``grasp``: the arm follows the trajectory to ``x``, then the gripper closes
  on it (and, with ``grasp=attach``, a spring joins ``x`` to the tool).
* ``move``: the arm carries ``x`` along the trajectory; ``x`` may touch what
  it stood on and the action's other arguments (where it is put).
* ``release``: the gripper opens, the arm follows the (retreat) trajectory,
  and everything settles under physics.
* ``none``: everything settles.

A trajectory that names the gripper's joints (as the ``ompl`` planner's do)
opens and closes the gripper itself; the gripper is driven separately only
when it does not. Gripper joints are never held to their trajectory values
(fingers stop on the object), only the arm's joints are.

Without a robot or trajectories the objects are moved alone: a grasped
object turns kinematic, a move puts it at its planned pose, a release hands
it back to physics to settle. Throughout, the robot (and the held object)
may touch only what the step allows; after each step every movable object
must stand, upright, near its planned pose.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import sapien
from tampkit_plugins.sapien_sim.arm_control import ArmControl, TrajectoryProfile
from tampkit_plugins.sapien_sim.checks import pose_problems
from tampkit_plugins.sapien_sim.contacts import ContactRules, ContactWatch
from tampkit_plugins.sapien_sim.pace import Pace
from tampkit_plugins.sapien_sim.params import SapienParams
from tampkit_plugins.sapien_sim.tracks import TrackRecorder
from tampkit_plugins.sapien_sim.world import World, to_sapien

from tampkit.components import ObjectTrack, RobotTrack
from tampkit.model import Failure, GeometricPlan, GeometricState, GeometricStep, PrimitiveKind, Stage
from tampkit.robot import ArmSpec
from tampkit.timing import Deadline

HOLD_UNTIL_WITHIN = 0.1
"""The hold at a trajectory's end stops once every arm joint is within this share of ``joint_tolerance``."""

_DEADLINE_EVERY = 64
_NO_CONTACTS = ContactRules(None, frozenset())


@dataclass(frozen=True)
class Outcome:
    """The simulated state after each completed step, the tracks of the
    objects and the robot, the simulated time at which each executed step
    began, the failure that stopped it, and whether that was the deadline."""

    states: tuple[GeometricState, ...]
    tracks: dict[str, ObjectTrack]
    robot_track: RobotTrack | None
    step_starts: tuple[float, ...]
    failure: Failure | None
    timed_out: bool = False


@dataclass
class _Held:
    name: str
    arm: ArmSpec | None
    in_tool: sapien.Pose | None = None


class Execution:
    """One run of a plan in one world; :meth:`run` may be called once."""

    def __init__(
        self,
        world: World,
        control: ArmControl | None,
        fixed: GeometricState,
        params: SapienParams,
        deadline: Deadline,
    ) -> None:
        self.world = world
        self.control = control
        self.fixed = fixed
        self.params = params
        self.deadline = deadline
        self.robot_links = world.robot_names
        static = (
            frozenset(world.names.values())
            - set(world.bodies)
            - frozenset(world.names[link] for link in world.robot_links)
        )
        self.watch = ContactWatch(world, params.contact_distance, static)
        self.recorder = TrackRecorder(world, fixed, params.robot_track_interval)
        self.pace = Pace(world, params, control.tool_positions if control is not None else list)
        self.time = 0.0
        self.ticks = 0
        self._next_sample = params.track_interval
        self._next_look = params.contact_interval
        self.held: _Held | None = None
        self.step_index = 0
        self.action = "start"
        self.timed_out = False

    # --- the plan ------------------------------------------------------------------

    def run(self, plan: GeometricPlan) -> Outcome:
        """Settle the initial scene, then execute every step and check its outcome."""
        self.recorder.sample(0.0)
        states: list[GeometricState] = []
        starts: list[float] = []
        failure = self._settle(_NO_CONTACTS) or self._check_poses(self.world.state(self.fixed), plan.initial)
        for index, step in enumerate(plan.steps, start=1):
            if failure is not None:
                break
            self.step_index, self.action = index, str(step.action)
            starts.append(self.time)
            failure = self._execute(step)
            state = self.world.state(self.fixed)
            if failure is None:
                failure = self._check_poses(state, step.state)
            if failure is None:
                states.append(state)
        self.recorder.sample(self.time, last=True)
        tracks, robot_track = self.recorder.tracks(), self.recorder.robot_track()
        return Outcome(tuple(states), tracks, robot_track, tuple(starts), failure, self.timed_out)

    def _execute(self, step: GeometricStep) -> Failure | None:
        kind = step.primitive.kind
        if kind is PrimitiveKind.NONE:
            return self._settle(_NO_CONTACTS)
        args = step.action.args
        if not 0 <= step.primitive.object_arg < len(args) or args[step.primitive.object_arg] not in self.world.bodies:
            return self._fail("bad_step", f"{self.action} does not name a movable object to {kind.value}")
        name = args[step.primitive.object_arg]
        if kind is PrimitiveKind.GRASP:
            return self._grasp(name, step)
        if self.held is None or self.held.name != name:
            return self._fail("not_held", f"{self.action} needs {name} in the gripper, but it is not held")
        if kind is PrimitiveKind.MOVE:
            return self._move(name, step)
        return self._release(name, step)

    def _grasp(self, name: str, step: GeometricStep) -> Failure | None:
        if self.held is not None:
            return self._fail("hand_full", f"{self.action}: the gripper already holds {self.held.name}")
        if self.control is None or step.trajectory is None:
            self.world.bodies[name].kinematic = True
            self.held = _Held(name, None)
            return None
        profile = TrajectoryProfile(step.trajectory)
        arm = self.control.arm_for(profile.names)
        if arm is None:
            return self._fail(
                "bad_trajectory", f"the trajectory of {self.action} moves no whole arm", joints=list(profile.names)
            )
        rules = self._hand_may_touch(name, arm)
        failure = self._follow(profile, rules)
        if failure is not None:
            return failure
        if not self._drives_gripper(profile, arm):
            self.control.set_gripper(arm, closed=True)
            failure = self._advance(self.params.gripper_seconds, rules)
            if failure is not None:
                return failure
        if not self.watch.touching(name) & self.robot_links:
            return self._fail("grasp_missed", f"{self.action}: the gripper closed without touching {name}", object=name)
        body = self.world.bodies[name]
        if self.params.grasp == "attach":
            in_tool = self.control.attach(arm, body)
        else:
            in_tool = self.control.tool_pose(arm).inv() * body.entity_pose
        self.held = _Held(name, arm, in_tool)
        return None

    def _move(self, name: str, step: GeometricStep) -> Failure | None:
        assert self.held is not None
        planned = step.state.poses.get(name)
        if self.control is None or step.trajectory is None or self.held.arm is None:
            if planned is not None:
                self.world.bodies[name].entity_pose = to_sapien(planned)
            return self._advance(self.params.timestep, _NO_CONTACTS)
        supports = self.watch.touching(name) - self.robot_links
        destinations = set(step.action.args) - {name}
        allowed = self._robot_may_touch(name).allowed | {frozenset((name, other)) for other in supports | destinations}
        failure = self._follow(TrajectoryProfile(step.trajectory), ContactRules(name, frozenset(allowed)))
        if failure is not None:
            return failure
        in_tool = self.control.tool_pose(self.held.arm).inv() * self.world.bodies[name].entity_pose
        assert self.held.in_tool is not None
        slip = float(np.linalg.norm(np.subtract(in_tool.p, self.held.in_tool.p)))
        if slip > self.params.position_tolerance:
            return self._fail(
                "grasp_slipped",
                f"{name} slipped {slip:.3f} m in the gripper during {self.action}",
                object=name,
                slip=slip,
            )
        return None

    def _release(self, name: str, step: GeometricStep) -> Failure | None:
        assert self.held is not None
        arm, self.held = self.held.arm, None
        body = self.world.bodies[name]
        if self.control is None or arm is None or step.trajectory is None:
            body.kinematic = False
            body.wake_up()
            return self._settle(_NO_CONTACTS)
        self.control.detach()
        rules = self._hand_may_touch(name, arm)
        profile = TrajectoryProfile(step.trajectory)
        if not self._drives_gripper(profile, arm):
            self.control.set_gripper(arm, closed=False)
            failure = self._advance(self.params.gripper_seconds, rules)
            if failure is not None:
                return failure
        failure = self._follow(profile, rules)
        self.control.lift_stops(arm)
        return failure or self._settle(rules)

    # --- physics ---------------------------------------------------------------------

    def _robot_may_touch(self, name: str) -> ContactRules:
        return ContactRules(None, frozenset(frozenset((link, name)) for link in self.robot_links))

    def _hand_may_touch(self, name: str, arm: ArmSpec) -> ContactRules:
        """While the hand grasps or lets go of ``name``: only the hand may touch it."""
        assert self.control is not None
        return ContactRules(None, frozenset(frozenset((link, name)) for link in self.control.hand_links(arm)))

    @staticmethod
    def _drives_gripper(profile: TrajectoryProfile, arm: ArmSpec) -> bool:
        return bool(set(arm.gripper_joints) & set(profile.names))

    def _follow(self, profile: TrajectoryProfile, rules: ContactRules) -> Failure | None:
        """Drive the arm along the trajectory, then hold its end for a moment."""
        control = self.control
        assert control is not None
        unknown = control.unknown_joints(profile.names)
        if unknown:
            return self._fail("bad_trajectory", f"the trajectory of {self.action} names unknown joints", joints=unknown)
        arm_joints = [i for i, n in enumerate(profile.names) if n not in control.gripper_joints]
        arm_names = tuple(profile.names[i] for i in arm_joints)
        gap = float(np.max(np.abs(control.positions(arm_names) - profile.start[arm_joints]), initial=0.0))
        if gap > self.params.joint_tolerance:
            return self._fail(
                "trajectory_gap",
                f"the trajectory of {self.action} starts {gap:.3f} away from where the arm is",
                gap=gap,
            )
        start, drive = self.time, control.drive(profile)
        finish, target = start + profile.duration, profile.end[arm_joints]
        converged = self.params.joint_tolerance * HOLD_UNTIL_WITHIN
        failure = self._advance(
            profile.duration + self.params.hold_seconds,
            rules,
            lambda end: drive(end - start),
            until=lambda: (
                self.time >= finish and bool(np.all(np.abs(control.positions(arm_names) - target) < converged))
            ),
            breaks=[start + t for t in profile.times],
        )
        if failure is not None:
            return failure
        errors = np.abs(control.positions(arm_names) - profile.end[arm_joints])
        worst = int(np.argmax(errors)) if len(errors) else 0
        if len(errors) and errors[worst] > self.params.joint_tolerance:
            return self._fail(
                "tracking_error",
                f"joint {arm_names[worst]} ended {errors[worst]:.3f} short of its target in {self.action}",
                joint=arm_names[worst],
                error=float(errors[worst]),
            )
        return None

    def _settle(self, rules: ContactRules) -> Failure | None:
        """Let physics run until every object is at rest (within the settle bounds)."""
        start = self.time
        return self._advance(
            self.params.settle_max_seconds,
            rules,
            until=lambda: self.pace.quiet and self.time - start >= self.params.settle_min_seconds,
        )

    def _advance(
        self,
        seconds: float,
        rules: ContactRules,
        before_step: Callable[[float], None] | None = None,
        until: Callable[[], bool] | None = None,
        breaks: Sequence[float] = (),
    ) -> Failure | None:
        """Step the physics for ``seconds`` (or until ``until`` holds), watching contacts;
        ``before_step`` gets the time at which each step will end. No step
        spans one of the sorted times ``breaks`` (a trajectory's waypoints,
        whose corners a long step would cut)."""
        end = self.time + max(seconds, self.params.timestep)
        shortest = self.params.timestep / 2
        following = iter([*breaks, end])
        next_break = next(following)
        while end - self.time > shortest:
            while next_break - self.time < shortest:
                next_break = next(following)
            held = self.held.name if self.held else None
            step = min(self.pace.step(self.time, held, self.watch.robot_near_object), next_break - self.time)
            if before_step is not None:
                before_step(self.time + step)
            self.world.step(step)
            self.ticks += 1
            self.time += step
            failure = self._after_step(rules)
            if failure is not None:
                return failure
            if until is not None and until():
                return None
        return None

    def _after_step(self, rules: ContactRules) -> Failure | None:
        """Sample the tracks and look for unplanned contacts when they are due; check the deadline."""
        if self.time >= self._next_sample:
            self.recorder.sample(self.time)
            self._next_sample = self.time + self.params.track_interval
        if self.time >= self._next_look:
            self._next_look = self.time + self.params.contact_interval
            contact = self.watch.unplanned(rules, self.held.name if self.held else None)
            if contact is not None:
                return self._fail(
                    "unplanned_contact",
                    f"{contact.first} touched {contact.second} during {self.action}",
                    bodies=[contact.first, contact.second],
                    depth=contact.depth,
                )
        if self.ticks % _DEADLINE_EVERY == 0 and self.deadline.expired:
            self.timed_out = True
            return self._fail("timeout", f"the deadline passed while simulating {self.action}")
        return None

    # --- outcome ---------------------------------------------------------------------

    def _check_poses(self, simulated: GeometricState, planned: GeometricState) -> Failure | None:
        problems = pose_problems(simulated, planned, tuple(self.world.bodies), self.params)
        if not problems:
            return None
        first = problems[0]
        touching = sorted(self.watch.touching(first.object))
        return self._fail(
            first.reason,
            f"after {self.action}: {first.message}; it touches {', '.join(touching) or 'nothing'}",
            **first.details,
            touching=touching,
        )

    def _fail(self, reason: str, message: str, **details: Any) -> Failure:
        where = f"step {self.step_index}" if self.step_index else "the initial scene"
        return Failure(
            Stage.SIMULATION,
            reason,
            f"{where}: {message}",
            {"step": self.step_index, "action": self.action, "time": round(self.time, 4), **details},
        )
