"""The ``sapien`` simulator component: builds a fresh physics scene for each
plan and executes it (see :mod:`tampkit_plugins.sapien_sim.execution`).

The robot's URDF is parsed once per process; each plan gets a new
articulation in which the joints no trajectory of the plan moves are welded
at their rest positions, which saves the solver their work."""

from __future__ import annotations

import dataclasses

from tampkit_plugins.sapien_sim.arm_control import ArmControl, check_robot, idle_joints, rest_positions
from tampkit_plugins.sapien_sim.execution import Execution
from tampkit_plugins.sapien_sim.geometry import object_parts
from tampkit_plugins.sapien_sim.params import SapienParams
from tampkit_plugins.sapien_sim.urdf import robot_model
from tampkit_plugins.sapien_sim.world import CONTACT_OFFSET, build_world

from tampkit.components import ComponentContext, SimulationRequest, SimulationResult, StageStatus
from tampkit.errors import InputError
from tampkit.model import Failure, GeometricPlan, PrimitiveKind, Scene, Shape, Stage
from tampkit.robot import RobotSpec

GRASP_MODES = ("friction", "attach")


def checked_params(values: dict[str, object]) -> SapienParams:
    """The parameters, with every value checked; raises :class:`InputError` naming the key."""
    params = SapienParams(**values)  # type: ignore[arg-type]
    if params.grasp not in GRASP_MODES:
        raise InputError(f"simulator.params.grasp={params.grasp!r}: choose one of {', '.join(GRASP_MODES)}")
    if params.cup_walls < 6:
        raise InputError(f"simulator.params.cup_walls={params.cup_walls}: a cup needs at least 6 walls")
    for field in dataclasses.fields(SapienParams):
        value = getattr(params, field.name)
        if field.name != "grasp" and not value > 0:
            raise InputError(f"simulator.params.{field.name}={value}: must be positive")
    if not params.settle_min_seconds <= params.settle_max_seconds:
        raise InputError(
            f"simulator.params.settle_min_seconds={params.settle_min_seconds} must not exceed"
            f" settle_max_seconds={params.settle_max_seconds}"
        )
    if not params.contact_distance < CONTACT_OFFSET:
        raise InputError(
            f"simulator.params.contact_distance={params.contact_distance}: must be under {CONTACT_OFFSET} m,"
            " the distance at which PhysX reports contacts"
        )
    return params


class SapienSimulator:
    """Executes geometric plans in SAPIEN physics (CPU only) and checks each step."""

    def __init__(self, scene: Scene, robot: RobotSpec | None, params: SapienParams) -> None:
        self.scene = scene
        self.robot = robot
        self.params = params
        if robot is not None:
            check_robot(robot_model(robot.urdf), robot)

    def simulate(self, request: SimulationRequest) -> SimulationResult:
        """Execute ``request.plan``; the result holds one simulated state per step
        and the tracks of the objects and the robot."""
        plan = request.plan
        use_robot = self._uses_robot(plan)
        if isinstance(use_robot, Failure):
            return SimulationResult(StageStatus.FAILED, failure=use_robot)
        robot = self.robot if use_robot else None
        start = self._start_positions(plan)
        locked = self._locked_joints(plan, robot, start) if robot is not None else None
        world = build_world(self.scene, robot, self.params, locked)
        control = None
        if robot is not None and world.robot is not None:
            control = ArmControl(world.robot, robot, self.params)
            control.reset(start)
        outcome = Execution(world, control, plan.initial, self.params, request.deadline).run(plan)
        status = StageStatus.OK
        if outcome.failure is not None:
            status = StageStatus.TIMEOUT if outcome.timed_out else StageStatus.FAILED
        return SimulationResult(
            status,
            states=outcome.states,
            tracks=outcome.tracks,
            failure=outcome.failure,
            robot_track=outcome.robot_track,
            step_starts=outcome.step_starts,
        )

    def _uses_robot(self, plan: GeometricPlan) -> bool | Failure:
        """Whether the plan drives the robot: it does when every motion step has a
        trajectory, and moves the objects alone when none has."""
        motion = [i for i, s in enumerate(plan.steps, start=1) if s.primitive.kind is not PrimitiveKind.NONE]
        missing = [i for i in motion if plan.steps[i - 1].trajectory is None]
        if not missing:
            return self.robot is not None and bool(motion)
        if len(missing) == len(motion):
            return False
        return Failure(
            Stage.SIMULATION,
            "incomplete_motion",
            f"steps {missing} of the plan have no trajectory while others have one",
            {"steps": missing},
        )

    @staticmethod
    def _locked_joints(plan: GeometricPlan, robot: RobotSpec, start: dict[str, float]) -> dict[str, float]:
        """The rest position of every joint that neither a trajectory of the plan
        moves nor belongs to the gripper of an arm that one moves."""
        model = robot_model(robot.urdf)
        moving: set[str] = set()
        for step in plan.steps:
            if step.trajectory is not None:
                names = set(step.trajectory.joint_names)
                moving |= names
                moving.update(g for arm in robot.arms if set(arm.joints) <= names for g in arm.gripper_joints)
        rest = rest_positions(model, robot, start)
        return {name: rest[name] for name in idle_joints(model, moving)}

    @staticmethod
    def _start_positions(plan: GeometricPlan) -> dict[str, float]:
        """Where the first trajectory of each joint starts."""
        positions: dict[str, float] = {}
        for step in plan.steps:
            if step.trajectory is not None:
                for name, value in zip(step.trajectory.joint_names, step.trajectory.waypoints[0], strict=True):
                    positions.setdefault(name, float(value))
        return positions


def make_simulator(context: ComponentContext) -> SapienSimulator:
    """The factory registered as simulator ``sapien``; every cup of the scene
    must be buildable with the cup design the parameters give."""
    params = checked_params(dict(context.params))
    for obj in context.scene.objects:
        if obj.shape is Shape.CUP:
            try:
                object_parts(obj, walls=params.cup_walls, wall=params.cup_wall, nest_offset=params.nest_offset)
            except ValueError as error:
                keys = f"simulator.params.cup_wall={params.cup_wall}, nest_offset={params.nest_offset}"
                raise InputError(f"{keys}: {obj.name}: {error}") from None
    return SapienSimulator(context.scene, context.robot, params)
