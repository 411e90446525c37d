"""The parameters of the ``ompl`` motion planner (``motion.params``)."""

from __future__ import annotations

from dataclasses import dataclass, field

from tampkit.errors import InputError

_POSITIVE = (
    "time_limit",
    "simplify_time",
    "resolution",
    "straight_steps",
    "ik_seeds",
    "velocity_scale",
    "transit_velocity_scale",
    "straight_speed",
    "approach_distance",
    "lift_distance",
)
_NOT_NEGATIVE = (
    "shortcuts",
    "planner_range",
    "via_height",
    "held_margin",
    "gripper_time",
    "clearance",
    "nest_clearance",
    "nest_alignment",
)


@dataclass
class OmplParams:
    """How the ``ompl`` motion planner plans.

    ``planner`` names an OMPL geometric planner; ``time_limit`` bounds each
    free motion. Its path is shortened: the vertices a straight segment can
    skip are dropped, then ``shortcuts`` straight cuts between random points
    of the path are tried (``simplify_time`` seconds bound that only as a
    safety net, so that a seed gives the same path however busy the machine
    is). Edges are
    checked every ``resolution`` radians (joint-space distance). Grasps are
    tried from above at ``top_grasp_yaws`` (degrees about the object's axis,
    each of ``top_grasp_depths`` metres below its top, deepest first) and, when ``side_grasps``, from
    the side at ``side_grasp_azimuths`` (degrees from the direction of the
    robot's base to the object). The hand approaches and retreats
    ``approach_distance`` along the tool axis and lifts and lowers objects
    ``lift_distance`` vertically, in ``straight_steps`` Cartesian steps.
    Before planning a free motion, the planner tries via points with the tool
    ``via_height`` metres above the higher end (midway, above the goal, above
    the start, above both ends; above the start first where the motion rises;
    0: never). A free path through via points that takes more than
    ``via_detour`` times as long as the straight motion would (a wrist turned
    over to reach above the start) is kept only where OMPL's path is no quicker.
    Free motions move each joint at up to ``transit_velocity_scale`` of its
    URDF speed (faster, the simulator's drives cut the path's corners: at full
    speed the KUKA overshoots into the cups it stops beside, and Justin's hand
    swept a cup it had just released), the straight moves beside objects
    (approach, lift, lowering, retreat) at up to ``velocity_scale`` of it and
    with the tool at most ``straight_speed`` m/s (a fast hand that stops beside
    a cup overshoots into it); opening or closing the gripper takes
    ``gripper_time`` seconds.
    Joints no arm moves (a torso) stand where the robot config's ``posture``
    puts them. Every motion keeps
    ``clearance`` metres from the obstacles, fixed or movable, that it does
    not handle (the simulator counts a touch within a millimetre) wherever it
    can: a grasp is chosen first among those whose approach, lifts, lowerings
    and releases all keep it; the object in the hand is exempt, while lifted
    or lowered, from what it stands on or next to; and a free motion whose
    start or goal is closer than that is planned without it.

    Nesting: where a placement puts the held object into another one (their
    solids overlap there), the gripper keeps ``nest_clearance`` metres from
    that one; a shallower top grasp (a later entry of ``top_grasp_depths``)
    is what keeps the fingers above the lower cup's rim. The hand lowers the
    object onto the axis of what it goes into where the planned pose is within
    ``nest_alignment`` metres of that axis (the geometry meets it only to
    within a few millimetres, and a cup lowered off the axis lands on the
    lower cup's rim and shoves it).
    """

    planner: str = "RRTConnect"
    time_limit: float = 1.0
    simplify_time: float = 1.0
    shortcuts: int = 10
    resolution: float = 0.02
    planner_range: float = 0.0
    top_grasp_yaws: list[float] = field(default_factory=lambda: [0.0, 90.0, 45.0, 135.0])
    top_grasp_depths: list[float] = field(default_factory=lambda: [0.03, 0.015, 0.0])
    side_grasps: bool = True
    side_grasp_azimuths: list[float] = field(default_factory=lambda: [0.0, -30.0, 30.0])
    side_grasp_height: float = 0.5
    approach_distance: float = 0.08
    lift_distance: float = 0.08
    straight_steps: int = 8
    via_height: float = 0.12
    via_detour: float = 2.0
    ik_seeds: int = 6
    held_margin: float = 0.003
    velocity_scale: float = 0.5
    transit_velocity_scale: float = 0.5
    straight_speed: float = 0.5
    gripper_time: float = 0.5
    clearance: float = 0.01
    nest_clearance: float = 0.005
    nest_alignment: float = 0.01


def check_params(params: OmplParams) -> None:
    """Raise :class:`InputError` naming the first ``motion.params`` value out of its range."""
    for name in _POSITIVE:
        if not getattr(params, name) > 0:
            raise InputError(f"motion.params.{name}={getattr(params, name)}: must be positive")
    for name in _NOT_NEGATIVE:
        if not getattr(params, name) >= 0:
            raise InputError(f"motion.params.{name}={getattr(params, name)}: must be 0 or more")
    if not params.via_detour >= 1:
        raise InputError(f"motion.params.via_detour={params.via_detour}: must be 1 or more")
    if not 0 <= params.side_grasp_height <= 1:
        raise InputError(f"motion.params.side_grasp_height={params.side_grasp_height}: must lie in [0, 1]")
    if any(not depth >= 0 for depth in params.top_grasp_depths):
        raise InputError(f"motion.params.top_grasp_depths={params.top_grasp_depths}: must be 0 or more")
    if not (params.top_grasp_yaws and params.top_grasp_depths) and not params.side_grasps:
        raise InputError("motion.params: top_grasp_yaws, top_grasp_depths and side_grasps leave no grasp to try")
