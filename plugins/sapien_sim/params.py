"""The parameters of the SAPIEN simulator (the keys of ``simulator.params``)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class SapienParams:
    """How the plan is simulated and how strictly its outcome is judged.

    Physics: a PhysX step is ``timestep`` long while the robot is within
    contact offset of an object it does not hold and some object's centre
    moves faster than ``impact_speed`` (a knock); ``object_timestep`` long while
    the robot is that near one (closes on it) or such an object moves by
    itself (falls, slides, tips, nests); short enough that a hand moves at most
    ``near_travel`` per step while it is (or at its speed may soon be)
    within ``near_distance`` of one; and ``robot_timestep`` long while only
    the robot and what it holds move in free space (see
    :mod:`tampkit_plugins.sapien_sim.pace`). ``solver_position_iterations``
    and ``solver_velocity_iterations`` set the contact solver's effort per
    step for the objects (and for the robot while it holds or touches one);
    ``robot_solver_position_iterations`` and
    ``robot_solver_velocity_iterations`` for the robot on its own, whose
    stiff drives need little. ``friction`` is the static and dynamic
    friction of every surface.

    Robot: arm joints follow the trajectories through PD drives
    (``arm_stiffness``, ``arm_damping``) with gravity compensated; gripper
    joints close with at most ``gripper_force`` newtons over
    ``gripper_seconds``. ``grasp`` is ``attach`` (the default: after the
    fingers close, a stiff 6-D spring also joins the cup to the tool until
    the gripper opens, so the release still lets the cup settle under
    physics; the fingers then stay where they closed rather than squeeze
    on) or ``friction`` (the fingers' friction alone holds the cup).
    Friction alone lets cups slip several centimetres under fast moves
    such as the ompl planner's, which makes fingers hit lower cups when
    nesting (see benchmarks/bench_simulation.py, setting
    ``friction_grasp``).

    Cups: an open cup is a bottom plate and ``cup_walls`` tapered wall slabs
    ``cup_wall`` thick; the taper is chosen so an identical cup nests with
    its bottom at most ``nest_offset`` above the lower cup's bottom. That is
    a little below where the geometry nests cups (about 0.03 m), so a cup
    lowered to its planned nest does not land on the lower cup's walls
    while still in the hand; it drops the few millimetres when released.

    Checks after each step: a planned pose is missed when an object ends
    farther than ``position_tolerance`` from it; an object has tipped over
    when its up axis leans more than ``max_tilt`` radians from the planned
    one, and fell when it ends more than ``fall_drop`` below its planned
    height. Contacts count when the bodies are closer than
    ``contact_distance``; they are looked at after every step that ends
    ``contact_interval`` seconds or more after the last look. Releases and
    the start settle for ``settle_min_seconds`` to ``settle_max_seconds``,
    until no object's centre of mass moves faster than ``rest_speed`` (m/s).
    Tracks sample the objects every ``track_interval`` seconds and the robot
    (for the animation) every ``robot_track_interval``;
    ``hold_seconds`` lets the arm converge at the end of each trajectory,
    and the arm's final joints must be within ``joint_tolerance`` radians
    (or metres) of the trajectory's end.
    """

    timestep: float = 1.0 / 240.0
    object_timestep: float = 1.0 / 120.0
    robot_timestep: float = 1.0 / 30.0
    near_distance: float = 0.01
    near_travel: float = 0.005
    solver_position_iterations: int = 16
    solver_velocity_iterations: int = 2
    robot_solver_position_iterations: int = 4
    robot_solver_velocity_iterations: int = 1
    friction: float = 0.8
    arm_stiffness: float = 1.0e5
    arm_damping: float = 2.0e3
    gripper_force: float = 40.0
    gripper_seconds: float = 0.4
    grasp: str = "attach"
    cup_walls: int = 16
    cup_wall: float = 0.004
    nest_offset: float = 0.027
    position_tolerance: float = 0.03
    max_tilt: float = 0.35
    fall_drop: float = 0.03
    contact_distance: float = 0.001
    contact_interval: float = 1.0 / 60.0
    settle_min_seconds: float = 0.5
    settle_max_seconds: float = 2.0
    rest_speed: float = 0.005
    impact_speed: float = 0.1
    track_interval: float = 0.02
    robot_track_interval: float = 0.1
    hold_seconds: float = 0.15
    joint_tolerance: float = 0.05
