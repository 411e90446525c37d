"""The ``ompl`` motion planner: grasps and arm trajectories for every step of a geometric plan.

A grasp step plans a free motion to above the object, a straight approach and
the gripper's closing; the grasp is chosen so that the object can be lifted
from it and every later placement of the object with it is reachable and
collision-free (a grasp that cannot put the object down is useless). A move
step lifts the object, plans a free motion to above its new place and lowers
it; a release step opens the gripper and retreats along the tool axis. On a
robot with several arms (Justin) each arm is planned with the others at home,
so a release also takes the arm back home, and with ``arm: auto`` each object
is grasped by the first arm, nearest shoulder first, whose grasp reaches every
later placement of it.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Any, NamedTuple

import numpy as np
from tampkit_plugins.ompl.arm import Arm, IkOutcome
from tampkit_plugins.ompl.collision import CollisionChecker, HeldObject, Obstacle, object_solid, scene_obstacles
from tampkit_plugins.ompl.grasps import GraspCandidate, side_grasps, top_grasps
from tampkit_plugins.ompl.params import OmplParams, check_params
from tampkit_plugins.ompl.planning import JointSpacePlanner
from tampkit_plugins.ompl.robot_model import FloatArray, check_robot_spec, load_robot_model
from tampkit_plugins.ompl.transforms import matrix_pose, pose_matrix

from tampkit.components import ComponentContext, MotionRequest, MotionResult, StageStatus
from tampkit.errors import InputError
from tampkit.model import Failure, GeometricPlan, GeometricStep, Grasp, Pose, PrimitiveKind, Stage, Trajectory

GRASP_BATCH = 4
"""How many grasp candidates get their IK solved together (in the candidates' order)."""


def _failure(reason: str, message: str, **details: Any) -> Failure:
    return Failure(Stage.MOTION, reason, message, details)


class _Checkers:
    """A motion's collision checker, ``plain``, and the same keeping ``clearance`` from
    the obstacles, ``padded`` (built from ``padding`` when first needed): the motion
    keeps the clearance wherever it can."""

    def __init__(self, plain: CollisionChecker, padding: Callable[[], CollisionChecker]) -> None:
        self.plain = plain
        self._padding = padding

    @cached_property
    def padded(self) -> CollisionChecker:
        """The checker keeping the clearance."""
        return self._padding()

    def allowed(self, strict: bool) -> tuple[CollisionChecker, ...]:
        """The padded checker, then, unless ``strict``, the plain one."""
        return (self.padded,) if strict else (self.padded, self.plain)

    def clear(self, solutions: list[FloatArray]) -> list[FloatArray]:
        """Those of ``solutions`` that keep the clearance."""
        if not solutions:
            return solutions
        keeps = self.padded.valid(np.array(solutions))
        return [q for q, ok in zip(solutions, keeps, strict=True) if ok]


@dataclass(frozen=True)
class _Placement:
    q: FloatArray
    lowering: FloatArray  # from above the place down to it
    retreat: FloatArray  # the opened hand's, from the place
    clear: bool  # the lowering, the opening and the retreat keep the clearance


@dataclass
class _Held:
    arm: Arm
    name: str
    grasp: GraspCandidate
    object_in_tool: FloatArray
    placements: dict[int, _Placement] = field(default_factory=dict)  # by move step, found with the grasp
    lifts: dict[int, FloatArray] = field(default_factory=dict)  # by move step, found with the grasp
    retreat: FloatArray | None = None  # the retreat from where the last move put the object down


class OmplMotionPlanner:
    """Plans a run's motions with OMPL for its robot and scene (see the module docstring)."""

    def __init__(self, context: ComponentContext) -> None:
        self.params = OmplParams(**context.params)
        check_params(self.params)
        if context.robot is None:
            raise InputError("motion=ompl needs a robot: add +robot=kuka or +robot=justin")
        self.scene = context.scene
        self.robot = context.robot
        self.model = load_robot_model(self.robot.urdf)
        check_robot_spec(self.model, self.robot, f"robot config {self.robot.name!r}")
        base = pose_matrix(self.robot.base)
        self.arms = []
        for spec in self.robot.arms:
            others = [other for other in self.robot.arms if other is not spec]
            fixed = {j: v for other in others for j, v in zip(other.joints, other.home, strict=True)}
            self.arms.append(Arm.of(self.model, spec, base, {**fixed, **self.robot.posture}))
        self._check_base()
        _seed_ompl(context.seed)
        self.rng = np.random.default_rng(context.seed)
        self.paths = JointSpacePlanner(self.params.planner, self.params.planner_range, self.rng, self.params.shortcuts)

    def _check_base(self) -> None:
        obstacles = scene_obstacles(
            self.scene, dict(self.scene.initial.poses), skip=[o.name for o in self.scene.movable]
        )
        for arm in self.arms:
            blocked = CollisionChecker(arm.open, obstacles).static_collisions()
            if blocked:
                link, name = blocked[0]
                raise InputError(
                    f"robot.base {list(self.robot.base.position)}: the link {link!r} of {self.robot.urdf} is inside "
                    f"the scene's {name!r}; move the robot's base"
                )

    # --- the plan ---------------------------------------------------------------

    def plan(self, request: MotionRequest) -> MotionResult:
        """Fill in every step's grasp and trajectory, or say which step fails and why."""
        plan = request.plan
        self._deadline = request.deadline
        poses = dict(plan.initial.poses)
        self._q = {arm.name: arm.home.copy() for arm in self.arms}
        self._held: _Held | None = None
        self._holding: dict[tuple[object, ...], CollisionChecker] = {}
        self._supports = self._surfaces(plan)
        steps: list[GeometricStep] = []
        for index, step in enumerate(plan.steps):
            if self._deadline.expired:
                return MotionResult(
                    StageStatus.TIMEOUT,
                    failure=_failure("timeout", f"the run's time ran out at step {index + 1}", step=index + 1),
                )
            planned = self._step(plan, index, step, poses)
            if isinstance(planned, Failure) and self._deadline.expired:  # it failed for want of time
                message = f"the run's time ran out during step {index + 1} ({planned.message})"
                return MotionResult(StageStatus.TIMEOUT, failure=_failure("timeout", message, step=index + 1))
            if isinstance(planned, Failure):
                return MotionResult(StageStatus.FAILED, failure=planned)
            steps.append(planned)
            poses = dict(step.state.poses)
        return MotionResult(StageStatus.OK, plan=plan.with_steps(steps))

    def _step(
        self, plan: GeometricPlan, index: int, step: GeometricStep, poses: dict[str, Pose]
    ) -> GeometricStep | Failure:
        """``step`` with its grasp and trajectory, or why it cannot be done."""
        kind = step.primitive.kind
        if kind is PrimitiveKind.NONE:
            return step
        if not 0 <= step.primitive.object_arg < len(step.action.args):
            message = f"step {index + 1} ({step.action}) has no argument {step.primitive.object_arg}"
            return _failure("bad_step", message, step=index + 1)
        name = step.action.args[step.primitive.object_arg]
        if kind is PrimitiveKind.GRASP:
            grasped = self._grasp(plan, index, name, poses)
            if isinstance(grasped, Failure):
                return grasped
            grasp, trajectory = grasped
            return replace(step, grasp=grasp, trajectory=trajectory)
        held = self._held
        if held is None or held.name != name:
            message = f"step {index + 1} ({step.action}) needs {name} in the hand, but it holds {held and held.name}"
            return _failure("not_holding", message, step=index + 1, object=name)
        moved = (
            self._move(plan, index, held, poses)
            if kind is PrimitiveKind.MOVE
            else self._release(index, held, dict(step.state.poses))
        )
        if isinstance(moved, Failure):
            return moved
        return replace(step, grasp=Grasp(name, matrix_pose(held.object_in_tool)), trajectory=moved)

    # --- grasp ------------------------------------------------------------------

    def _arms_for(self, position: FloatArray) -> list[Arm]:
        if self.robot.active_arm != "auto":
            return [a for a in self.arms if a.name == self.robot.active_arm]
        return sorted(self.arms, key=lambda a: float(np.linalg.norm(a.shoulder() - position)))

    def _candidates(self, name: str, pose: Pose, arm: Arm) -> list[GraspCandidate]:
        obj = self.scene.object(name)
        params = self.params
        yaws = list(params.top_grasp_yaws)
        wrist = arm.open.upper[-1] - arm.open.lower[-1]
        if wrist < 2.0 * math.pi:
            # A parallel gripper turned half a turn about its approach axis holds the object the
            # same way; a wrist that cannot turn a full circle may reach only one of the two.
            yaws += [yaw + 180.0 for yaw in params.top_grasp_yaws]
        # The deepest top grasps first, then the side grasps, then the shallower top grasps
        # (which keep the fingers above what the object is put into).
        depths = list(params.top_grasp_depths)
        grasps = top_grasps(obj, yaws, depths[0]) if depths else []
        if params.side_grasps:
            towards = pose_matrix(pose)[:3, 3] - self.robot.base.position
            local = pose_matrix(pose)[:3, :3].T @ towards
            heading = math.atan2(local[1], local[0])
            azimuths = [heading + math.radians(a) for a in params.side_grasp_azimuths]
            grasps += side_grasps(obj, azimuths, params.side_grasp_height)
        for depth in depths[1:]:
            grasps += top_grasps(obj, yaws, depth)
        widest = max(arm.spec.gripper_open, arm.spec.gripper_closed)  # from the centre line, as in Arm.holding
        return [g for g in grasps if g.width < widest]

    def _seeds(self, arm: Arm, reference: FloatArray) -> FloatArray:
        extra = max(0, self.params.ik_seeds - 2)
        kin = arm.open
        return np.vstack([reference, arm.home, self.rng.uniform(kin.lower, kin.upper, size=(extra, len(reference)))])

    def _grasp(
        self, plan: GeometricPlan, index: int, name: str, poses: dict[str, Pose]
    ) -> tuple[Grasp, Trajectory] | Failure:
        """The grasp of ``name`` at step ``index`` and the trajectory to it, or why there is none."""
        if self._held is not None:
            message = f"step {index + 1}: grasping {name} while holding {self._held.name}"
            return _failure("hand_full", message, step=index + 1, object=name)
        object_matrix = pose_matrix(poses[name])
        problems: list[Failure] = []
        for arm in self._arms_for(object_matrix[:3, 3]):
            checker = CollisionChecker(arm.open, scene_obstacles(self.scene, poses))
            start = self._q[arm.name]
            if not checker.valid(start)[0]:
                problems.append(self._start_in_collision(index, name, checker, start))
                continue
            checks = self._checkers(checker, name)
            candidates = self._candidates(name, poses[name], arm)
            seeds = self._seeds(arm, start)
            placements: dict[tuple[int, int], _Placement | Failure] = {}
            outcomes: dict[int, IkOutcome] = {}
            reached, blocked, solved = False, set(), False
            # IK for a few candidates at a time: the first that works ends the search, first
            # among the grasps whose every motion keeps the clearance, then among all.
            for strict in (True, False):
                for first in range(0, len(candidates), GRASP_BATCH):
                    batch = candidates[first : first + GRASP_BATCH]
                    if first not in outcomes:
                        targets = np.array([object_matrix @ g.tool_in_object for g in batch])
                        outcomes[first] = outcome = arm.ik(checker, targets, start, seeds)
                        reached |= any(outcome.reached)
                        blocked |= {b for pairs in outcome.collisions for _a, b in pairs}
                    for grasp, solutions in zip(batch, outcomes[first].solutions, strict=True):
                        solved |= bool(solutions)
                        for q_grasp in (checks.clear(solutions) if strict else solutions)[:2]:
                            found = self._try_grasp(
                                plan, index, arm, checks, grasp, q_grasp, placements, strict, [] if strict else problems
                            )
                            if found is not None:
                                return found
            if not solved:
                problems.append(
                    _failure(
                        "ik_unreachable",
                        f"step {index + 1}: no collision-free grasp of {name} is within reach of arm {arm.name}",
                        step=index + 1,
                        object=name,
                        arm=arm.name,
                        reached=reached,
                        blocked_by=sorted(blocked),
                    )
                )
        return _most_telling(problems)

    def _try_grasp(
        self,
        plan: GeometricPlan,
        index: int,
        arm: Arm,
        checks: _Checkers,
        grasp: GraspCandidate,
        q_grasp: FloatArray,
        placements: dict[tuple[int, int], _Placement | Failure],
        strict: bool,
        problems: list[Failure],
    ) -> tuple[Grasp, Trajectory] | None:
        """The grasp at ``q_grasp``, if the hand gets there, can put the object down at every
        later move and lift it from there (with ``strict``, each of these keeping the
        clearance). The object sits in the hand the same way whichever configuration reaches
        the grasp, so ``placements`` keeps each placement by (move step, grasp)."""
        params = self.params
        name = plan.steps[index].action.args[plan.steps[index].primitive.object_arg]
        laters = _later_moves(plan, index, name)
        known = [placements.get((later, id(grasp))) for later in laters]
        failed = [placed for placed in known if isinstance(placed, Failure)]
        if failed:
            problems.append(failed[0])
            return None
        tool = arm.open.tool(q_grasp)[0]
        back = -tool[:3, 2] * params.approach_distance
        approach = self._straight(arm, checks, q_grasp, back, strict)
        if approach is None:
            problems.append(
                _failure(
                    "ik_unreachable",
                    f"step {index + 1}: no straight approach to {name} ({grasp.describe()})",
                    step=index + 1,
                    object=name,
                    arm=arm.name,
                    grasp=grasp.describe(),
                )
            )
            return None
        retreat = approach[0]
        object_in_tool = np.linalg.inv(tool) @ pose_matrix(plan_pose(plan, index, name))
        held = _Held(arm, name, grasp, object_in_tool)
        for later in laters:
            key = (later, id(grasp))
            if key not in placements:
                placements[key] = self._placement(plan, later, held, q_grasp)
            placed = placements[key]
            if isinstance(placed, Failure):
                problems.append(placed)
                return None
            if strict and not placed.clear:
                return None
            held.placements[later] = placed
        if laters:
            lift = self._lift(plan, laters[0], held, q_grasp, strict=strict)
            if isinstance(lift, Failure):
                problems.append(lift)
                return None
            held.lifts[laters[0]] = lift
        path = self._free_path(index, name, arm, checks, self._q[arm.name], retreat[-1], problems)
        if path is None:
            return None
        self._held = held
        self._q[arm.name] = q_grasp
        opened, closed = arm.spec.gripper_open, arm.spec.gripper_closed
        free, near = self._speeds(arm)
        waypoints = [
            *((q, opened, free) for q in path),
            *((q, opened, near) for q in retreat[::-1][1:]),
            (q_grasp, closed, near),
        ]
        return Grasp(name, matrix_pose(object_in_tool)), self._trajectory(arm, waypoints)

    def _free_path(
        self,
        index: int,
        name: str,
        arm: Arm,
        checks: _Checkers,
        start: FloatArray,
        goal: FloatArray,
        problems: list[Failure],
    ) -> FloatArray | None:
        """A free motion from ``start`` to ``goal``, keeping the clearance where both ends do
        and a path that does is found, else without it."""
        params = self.params
        clear = checks.padded.valid(np.vstack([start, goal])).all()
        for checker in checks.allowed(strict=False) if clear else (checks.plain,):
            result = self.paths.plan(
                checker,
                start,
                goal,
                time_limit=self._deadline.bounded(params.time_limit),
                simplify_time=self._deadline.bounded(params.simplify_time),
                resolution=params.resolution,
                vias=lambda checker=checker: self._vias(arm, checker, start, goal),
                speed=self._speeds(arm)[0].joints,
                detour=params.via_detour,
            )
            if result.path is not None:
                return result.path
        problems.append(
            _failure(
                "no_path",
                f"step {index + 1}: {params.planner} found no path for {name} in {params.time_limit:g} s",
                step=index + 1,
                object=name,
                arm=arm.name,
                planner_status=result.planner_status,
            )
        )
        return None

    def _vias(
        self, arm: Arm, checker: CollisionChecker, start: FloatArray, goal: FloatArray
    ) -> Iterator[list[FloatArray]]:
        """Via points for a free motion, with the tool ``via_height`` above the higher end:
        midway between the ends, then above the goal, then above the start, then above both
        (a lift over what lies between is often all it takes); above the start first where
        the motion rises (out of a place that the straight motion would sweep the hand back
        through, to home). Each is solved only when the one before does not do
        (:meth:`Arm.nearest` solves them)."""
        if self.params.via_height <= 0:
            return
        ends = arm.open.tool(np.vstack([start, goal]))
        height = max(ends[0, 2, 3], ends[1, 2, 3]) + self.params.via_height

        def above(position: FloatArray, turned_as: FloatArray, reference: FloatArray) -> FloatArray | None:
            target = turned_as.copy()
            target[:3, 3] = (position[0], position[1], height)
            return arm.nearest(checker, target, reference, self._seeds(arm, reference))

        rising = ends[0, 2, 3] < ends[1, 2, 3]
        over_start = above(ends[0, :3, 3], ends[0], start) if rising else None
        if over_start is not None:
            yield [over_start]
        middle = above(0.5 * (ends[0, :3, 3] + ends[1, :3, 3]), ends[0], 0.5 * (start + goal))
        if middle is not None:
            yield [middle]
        over_goal = above(ends[1, :3, 3], ends[1], goal)
        if over_goal is not None:
            yield [over_goal]
        if not rising:
            over_start = above(ends[0, :3, 3], ends[0], start)
            if over_start is None:
                return
            yield [over_start]
        if over_start is not None and over_goal is not None:
            yield [over_start, over_goal]

    # --- move -------------------------------------------------------------------

    def _holding_checker(
        self, plan: GeometricPlan, index: int, held: _Held, exempt_ends: bool = True
    ) -> CollisionChecker:
        """The checker for carrying ``held`` during step ``index``: the other objects at
        their poses before the step, and the held one in the hand; with ``exempt_ends``,
        not checked against what it rests in or on at either end (a nested cup), which
        only the straight lift and lowering may come close to. Built once per plan for each
        step, arm, object in the hand and exemption (a placement and the lift and the move
        of the same step share it)."""
        key = (index, held.arm.name, held.name, held.object_in_tool.tobytes(), held.grasp.width, exempt_ends)
        if key not in self._holding:
            self._holding[key] = self._new_holding_checker(plan, index, held, exempt_ends)
        return self._holding[key]

    def _new_holding_checker(self, plan: GeometricPlan, index: int, held: _Held, exempt_ends: bool) -> CollisionChecker:
        before = dict(plan_state_before(plan, index))
        after = dict(plan.steps[index].state.poses)
        others = scene_obstacles(self.scene, before, skip=[held.name])
        obj = self.scene.object(held.name)
        margin = self.params.held_margin
        ignores = set()
        for pose in (before[held.name], after[held.name]) if exempt_ends else ():
            solid = object_solid(obj, pose, shrink=margin)
            ignores |= {o.name for o in others if _overlaps(solid, o)}
        local = object_solid(obj, Pose((0.0, 0.0, 0.0)), shrink=margin)
        in_tool = held.object_in_tool @ local.centre
        gripper_links = frozenset(_gripper_links(held.arm))
        attached = HeldObject(held.name, local.kind, local.dims, in_tool, gripper_links)
        kinematics = held.arm.holding(held.grasp.width)
        return CollisionChecker(kinematics, others, held=attached, held_ignores=ignores)

    def _placement(self, plan: GeometricPlan, index: int, held: _Held, reference: FloatArray) -> _Placement | Failure:
        """Where the arm puts ``held`` down at step ``index``, with the lowering, and
        checked that the gripper can open and retreat there. Where the object goes into
        another one (a nested cup), the gripper keeps ``nest_clearance`` from that one."""
        arm = held.arm
        after = dict(plan.steps[index].state.poses)
        into = self._containers(held.name, after)
        placed = pose_matrix(after[held.name])
        if into:
            placed = self._on_axis(placed, after, into)
        target = placed @ np.linalg.inv(held.object_in_tool)
        candidates, reached = arm.solver.candidates(target[None], reference, self._seeds(arm, reference))
        blocked: set[str] = set()
        if reached.any():
            checker = self._holding_checker(plan, index, held)
            release_checker = CollisionChecker(arm.open, scene_obstacles(self.scene, after))
            if into:
                checker, release_checker = (
                    self._grown_checker(checker, into),
                    self._grown_checker(release_checker, into),
                )
            checks = self._checkers(checker, held.name, after[held.name])
            releases = self._checkers(release_checker, held.name)
            outcome = arm.collision_free(checker, candidates, reached, reference)
            found = self._put_down(arm, checks, releases, outcome, blocked)
            if found is not None:
                return found
        detail = f"; the gripper would hit {', '.join(sorted(blocked))}" if blocked else ""
        return _failure(
            "ik_unreachable",
            f"step {index + 1}: {held.name} cannot be placed with the grasp {held.grasp.describe()}"
            + (detail or ("" if reached.any() else ": out of reach")),
            step=index + 1,
            object=held.name,
            arm=arm.name,
            grasp=held.grasp.describe(),
            reached=bool(reached.any()),
            blocked_by=sorted(blocked),
        )

    def _put_down(
        self,
        arm: Arm,
        checks: _Checkers,
        releases: _Checkers,
        outcome: IkOutcome,
        blocked: set[str],
    ) -> _Placement | None:
        """The first placement of ``outcome`` from which the hand rises with the object and,
        opened, retreats, all keeping the clearance, else the first doing so at all; what
        the gripper would hit goes into ``blocked``."""
        params = self.params
        blocked |= {b for _a, b in outcome.collisions[0]}
        up = np.array([0.0, 0.0, params.lift_distance])
        for strict in (True, False):
            for q_place in checks.clear(outcome.solutions[0]) if strict else outcome.solutions[0]:
                rise = self._straight(arm, checks, q_place, up, strict)
                if rise is None:
                    continue
                opened = (releases.padded if strict else releases.plain).collisions(q_place)
                if opened:
                    blocked |= set() if strict else {b for _a, b in opened}
                    continue
                back = -arm.open.tool(q_place)[0, :3, 2] * params.approach_distance
                retreat = self._straight(arm, releases, q_place, back, strict)
                if retreat is None:
                    continue
                return _Placement(q_place, rise[0][::-1], retreat[0], strict)
        return None

    def _lift(
        self,
        plan: GeometricPlan,
        index: int,
        held: _Held,
        start: FloatArray,
        checker: CollisionChecker | None = None,
        strict: bool = False,
    ) -> FloatArray | Failure:
        """The straight lift of ``held`` from ``start`` at the beginning of move step ``index``
        (``checker``: that step's holding checker, if built), keeping the clearance where it
        can (and else failing, with ``strict``)."""
        checker = checker or self._holding_checker(plan, index, held)
        checks = self._checkers(checker, held.name, plan_pose(plan, index, held.name))
        lift = self._straight(held.arm, checks, start, np.array([0.0, 0.0, self.params.lift_distance]), strict)
        if lift is None:
            message = f"step {index + 1}: {held.name} cannot be lifted straight up"
            return _failure("no_path", message, step=index + 1, object=held.name, arm=held.arm.name)
        return lift[0]

    def _containers(self, name: str, poses: dict[str, Pose]) -> list[str]:
        """The movable objects that ``name`` is inside at ``poses`` (their solids overlap,
        as a cup's nested in another)."""
        solid = object_solid(self.scene.object(name), poses[name], shrink=self.params.held_margin)
        others = [object_solid(o, poses[o.name]) for o in self.scene.movable if o.name != name]
        return sorted(o.name for o in others if _overlaps(solid, o))

    def _on_axis(self, placed: FloatArray, poses: dict[str, Pose], into: list[str]) -> FloatArray:
        """``placed`` moved onto the axis of the innermost object it goes into, where it is
        within ``nest_alignment`` of it: a nested object is lowered along its container's
        axis, which the geometry meets only to within a few millimetres."""
        inner = max(into, key=lambda name: float(pose_matrix(poses[name])[2, 3]))
        container = pose_matrix(poses[inner])
        axis, origin = container[:3, 2], container[:3, 3]
        offset = placed[:3, 3] - origin
        on_axis = origin + float(offset @ axis) * axis
        if np.linalg.norm(placed[:3, 3] - on_axis) > self.params.nest_alignment:
            return placed
        aligned = placed.copy()
        aligned[:3, 3] = on_axis
        return aligned

    def _grown_checker(self, checker: CollisionChecker, names: list[str]) -> CollisionChecker:
        """``checker`` with the obstacles ``names`` grown by ``nest_clearance``."""
        grow = self.params.nest_clearance
        return checker.with_obstacles(_grown(o, grow) if o.name in names else o for o in checker.obstacles)

    def _move(self, plan: GeometricPlan, index: int, held: _Held, poses: dict[str, Pose]) -> Trajectory | Failure:
        """The trajectory that carries the held object to its placement at step
        ``index`` (the lift, the free path and the lowering), or why there is none."""
        arm = held.arm
        start = self._q[arm.name]
        checker = self._holding_checker(plan, index, held)
        if not checker.valid(start)[0]:
            return self._start_in_collision(index, held.name, checker, start)
        placed = held.placements[index] if index in held.placements else self._placement(plan, index, held, start)
        if isinstance(placed, Failure):
            return placed
        lift = held.lifts[index] if index in held.lifts else self._lift(plan, index, held, start, checker)
        if isinstance(lift, Failure):
            return lift
        problems: list[Failure] = []
        transit = checker
        if checker.held_ignores:
            # Between the lift and the lowering the held cup must clear the cup it nests in.
            strict = self._holding_checker(plan, index, held, exempt_ends=False)
            if strict.valid(lift[-1])[0] and strict.valid(placed.lowering[0])[0]:
                transit = strict
        checks = self._checkers(transit, held.name)
        path = self._free_path(index, held.name, arm, checks, lift[-1], placed.lowering[0], problems)
        if path is None:
            return problems[0]
        self._q[arm.name] = placed.q
        held.retreat = placed.retreat
        closed = arm.spec.gripper_closed
        free, near = self._speeds(arm)
        waypoints = [
            *((q, closed, near) for q in lift),
            *((q, closed, free) for q in path[1:]),
            *((q, closed, near) for q in placed.lowering[1:]),
        ]
        return self._trajectory(arm, waypoints)

    # --- release ------------------------------------------------------------------

    def _release(self, index: int, held: _Held, poses: dict[str, Pose]) -> Trajectory | Failure:
        """The trajectory that lets the held object go and retreats (and, with more
        than one arm, goes home), or why there is none."""
        params, arm = self.params, held.arm
        start = self._q[arm.name]
        checker = CollisionChecker(arm.open, scene_obstacles(self.scene, poses))
        if not checker.valid(start)[0]:
            return self._start_in_collision(index, held.name, checker, start)
        checks = self._checkers(checker, held.name)
        if held.retreat is not None and np.array_equal(held.retreat[0], start):
            path = held.retreat  # checked with the placement, in this state
        else:
            back = -arm.open.tool(start)[0, :3, 2] * params.approach_distance
            retreat = self._straight(arm, checks, start, back)
            if retreat is None:
                message = f"step {index + 1}: the hand cannot retreat from {held.name}"
                return _failure("no_path", message, step=index + 1, object=held.name, arm=arm.name)
            path = retreat[0]
        opened, closed = arm.spec.gripper_open, arm.spec.gripper_closed
        free, near = self._speeds(arm)
        waypoints = [(start, closed, near), *((q, opened, near) for q in path)]
        if len(self.arms) > 1:
            # Every arm but the one in use is planned around at its home: go back there,
            # keeping the clearance from the cup just let go too (a hand that cuts a corner
            # beside it knocks it over).
            problems: list[Failure] = []
            away = self._checkers(checker, None)
            home = self._free_path(index, held.name, arm, away, path[-1], arm.home, problems)
            if home is None:
                return problems[0]
            waypoints += [(q, opened, free) for q in home[1:]]
        self._held = None
        self._q[arm.name] = waypoints[-1][0]
        return self._trajectory(arm, waypoints)

    # --- helpers ------------------------------------------------------------------

    def _straight(
        self, arm: Arm, checks: _Checkers, start: FloatArray, offset: FloatArray, strict: bool = False
    ) -> tuple[FloatArray, bool] | None:
        """The straight move of :meth:`Arm.straight` keeping the clearance where it can (and
        else none, with ``strict``, which also takes a closed form's solutions alone: the
        search for a grasp keeping the clearance tries many that cannot), and whether it
        keeps it."""
        params = self.params
        found = arm.straight_by(
            checks.allowed(strict), start, offset, params.straight_steps, params.resolution, numeric=not strict
        )
        return None if found is None else (found[0], found[1] == 0)

    def _checkers(self, checker: CollisionChecker, name: str | None, rest: Pose | None = None) -> _Checkers:
        """``checker`` and the same with the obstacles grown by ``clearance``, but ``name`` (the
        object the motion handles, if any) and the surfaces objects stand on (:meth:`_surfaces`).
        Where the object in the hand moves from or to ``rest`` (a straight lift or lowering), it
        keeps the clearance only from the obstacles it is not within the clearance of there (the
        geometry put it there)."""
        kept = {*self._supports} if name is None else {name, *self._supports}

        def padding() -> CollisionChecker:
            grow, margin = self.params.clearance, self.params.held_margin
            grown = [o if o.name in kept else _grown(o, grow) for o in checker.obstacles]
            if not checker.holds:
                return checker.with_obstacles(grown)
            near = None if rest is None or name is None else object_solid(self.scene.object(name), rest, shrink=-grow)
            # The held object's solid is shrunk by held_margin: its obstacles grow by that too.
            held = [
                o if o.name in kept or (near is not None and _overlaps(near, o)) else _grown(o, grow + margin)
                for o in checker.obstacles
            ]
            return checker.with_obstacles(grown, held)

        return _Checkers(checker, padding)

    def _surfaces(self, plan: GeometricPlan) -> frozenset[str]:
        """The fixed objects that a movable one stands on at the start or the end of ``plan``
        (the table, the tray): their top lies within ``clearance`` of its bottom, under its
        footprint shrunk by ``clearance`` (an obstacle it stands beside is no surface)."""
        fixed = [o for o in self.scene.objects if not o.movable]
        ends = (plan.initial.poses, plan.steps[-1].state.poses if plan.steps else plan.initial.poses)
        resting = [object_solid(o, poses[o.name]) for poses in ends for o in self.scene.movable]
        if not fixed or not resting:
            return frozenset()
        clearance = self.params.clearance
        low, high = (corners[:, None] for corners in _world_boxes(resting))
        fixed_low, fixed_high = (
            corners[None] for corners in _world_boxes([object_solid(o, plan.initial.poses[o.name]) for o in fixed])
        )
        under = np.all(
            (low[..., :2] + clearance < fixed_high[..., :2]) & (fixed_low[..., :2] < high[..., :2] - clearance), axis=2
        )
        stands_on = under & (np.abs(fixed_high[..., 2] - low[..., 2]) <= clearance)
        return frozenset(o.name for o, rests in zip(fixed, stands_on.any(axis=0), strict=True) if rests)

    def _start_in_collision(self, index: int, name: str, checker: CollisionChecker, q: FloatArray) -> Failure:
        pairs = checker.collisions(q)
        within = bool(checker.kinematics.within_limits(q)[0])
        what = ", ".join(f"{a}-{b}" for a, b in pairs) if pairs else "joint limits"
        return _failure(
            "start_in_collision",
            f"step {index + 1}: the arm starts in collision ({what})",
            step=index + 1,
            object=name,
            collisions=[list(p) for p in pairs],
            within_limits=within,
        )

    def _speeds(self, arm: Arm) -> tuple[_SpeedLimit, _SpeedLimit]:
        """How fast free motions and straight moves beside objects may go."""
        params, rated = self.params, arm.open.velocity
        free = _SpeedLimit(rated * params.transit_velocity_scale, np.inf)
        return free, _SpeedLimit(rated * params.velocity_scale, params.straight_speed)

    def _trajectory(self, arm: Arm, waypoints: list[tuple[FloatArray, float, _SpeedLimit]]) -> Trajectory:
        """Timed waypoints ``(q, gripper, limit)``: on the way to each, no joint and not the
        tool go faster than ``limit`` allows; a gripper change takes ``gripper_time``."""
        names = (*arm.spec.joints, *arm.spec.gripper_joints)
        tools = arm.open.tool(np.array([q for q, _, _ in waypoints]))[:, :3, 3]
        rows, times = [], []
        previous: tuple[FloatArray, float, FloatArray] | None = None
        clock = 0.0
        for (q, grip, limit), tool in zip(waypoints, tools, strict=True):
            if previous is not None:
                moved = max(
                    float(np.max(np.abs(q - previous[0]) / limit.joints)),
                    float(np.linalg.norm(tool - previous[2])) / limit.tool,
                )
                changed = self.params.gripper_time if grip != previous[1] else 0.0
                if moved < 1e-9 and not changed:
                    continue
                clock += max(moved, changed)
            rows.append(tuple(float(v) for v in q) + (float(grip),) * len(arm.spec.gripper_joints))
            times.append(clock)
            previous = (q, grip, tool)
        return Trajectory(names, tuple(rows), tuple(times))


class _SpeedLimit(NamedTuple):
    """The highest speed of each joint (rad/s or m/s) and of the tool (m/s) on a segment."""

    joints: FloatArray
    tool: float


def _seed_ompl(seed: int) -> None:
    """Restart OMPL's seed sequence from ``seed``. Every sampler OMPL makes takes its seed
    from that sequence, and this planner makes its samplers afresh for every path, so a
    run draws the same random numbers whatever planned before it in this process (a
    sweep's earlier jobs). OMPL logs an error when the sequence restarts after its first
    use, since samplers made before then keep their streams; it is silenced here."""
    from ompl import util as ou

    ou.setLogLevel(ou.LOG_NONE)
    ou.RNG.setSeed(seed % 2**31 + 1)
    ou.setLogLevel(ou.LOG_ERROR)


def plan_state_before(plan: GeometricPlan, index: int) -> Any:
    """The poses before step ``index``."""
    return plan.initial.poses if index == 0 else plan.steps[index - 1].state.poses


def plan_pose(plan: GeometricPlan, index: int, name: str) -> Pose:
    """The pose of ``name`` before step ``index``."""
    return plan_state_before(plan, index)[name]  # type: ignore[no-any-return]


def _later_moves(plan: GeometricPlan, index: int, name: str) -> list[int]:
    """The move steps of ``name`` after the grasp at ``index``, up to its release."""
    moves = []
    for later in range(index + 1, len(plan.steps)):
        step = plan.steps[later]
        kind = step.primitive.kind
        args = step.action.args
        if (
            kind is PrimitiveKind.NONE
            or step.primitive.object_arg >= len(args)
            or args[step.primitive.object_arg] != name
        ):
            continue
        if kind is PrimitiveKind.MOVE:
            moves.append(later)
        elif kind is PrimitiveKind.RELEASE:
            break
    return moves


def _gripper_links(arm: Arm) -> set[str]:
    model = arm.open.model
    links = {model.joints[j].child for j in arm.spec.gripper_joints}
    links |= {model.joints[j].parent for j in arm.spec.gripper_joints}
    return links | {arm.spec.tool_link}


def _grown(obstacle: Obstacle, by: float) -> Obstacle:
    """``obstacle`` grown by ``by`` on every side."""
    if obstacle.kind == "box":
        dims = tuple(d + 2.0 * by for d in obstacle.dims)
    else:
        dims = (obstacle.dims[0] + by, obstacle.dims[1] + 2.0 * by)
    return Obstacle(obstacle.name, obstacle.kind, dims, obstacle.centre)


def _world_boxes(solids: list[Obstacle]) -> tuple[FloatArray, FloatArray]:
    """The lowest and highest corners (N, 3) of the solids' world axis-aligned bounding boxes."""
    centres = np.array([s.centre[:3, 3] for s in solids])
    half = np.array([np.abs(s.centre[:3, :3]) @ s.half_extents for s in solids])
    return centres - half, centres + half


def _overlaps(a: Obstacle, b: Obstacle) -> bool:
    import fcl

    def solid(o: Obstacle) -> fcl.CollisionObject:
        geometry = fcl.Box(*o.dims) if o.kind == "box" else fcl.Cylinder(*o.dims)
        return fcl.CollisionObject(geometry, fcl.Transform(o.centre[:3, :3], o.centre[:3, 3]))

    return bool(fcl.collide(solid(a), solid(b), fcl.CollisionRequest(), fcl.CollisionResult()))


_PRIORITY = {"no_path": 0, "ik_unreachable": 1, "start_in_collision": 2}


def _most_telling(problems: list[Failure]) -> Failure:
    """The failure that got furthest: a missing path, then a grasp or placement
    out of reach (``ik_unreachable``), then a start in collision, then anything
    else; among equals, the one at the latest step."""
    assert problems, "a step fails for at least one reason"

    def rank(failure: Failure) -> tuple[int, int]:
        return _PRIORITY.get(failure.reason, 3), -int(failure.details.get("step", 0))

    return min(problems, key=rank)
