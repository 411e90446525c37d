"""Plan regression: which placements are optimised in which state, and with what fixed."""

from __future__ import annotations

from fake_plugin import FakePredicates

from tampkit import testing
from tampkit.components import ComponentContext, GeometryRequest, GeometryResult, StageStatus
from tampkit.model import (
    Atom,
    Failure,
    GeometricState,
    Pose,
    PrimitiveKind,
    Scene,
    Stage,
    SymbolicAction,
    SymbolicPlan,
    SymbolicState,
    WorldObject,
)
from tampkit.regression import placements, regress
from tampkit.timing import Deadline

CUP = (0.08, 0.08, 0.10)
SCENE = Scene(
    name="two cups",
    objects=(
        WorldObject("table", "table", (1.0, 0.8, 0.72)),
        WorldObject("tray", "tray", (0.4, 0.3, 0.02)),
        WorldObject("cup1", "cup", CUP, movable=True),
        WorldObject("cup2", "cup", CUP, movable=True),
    ),
    initial=GeometricState(
        {
            "table": Pose((0, 0, 0)),
            "tray": Pose((0, 0, 0.72)),
            "cup1": Pose((-0.3, 0.3, 0.72)),
            "cup2": Pose((0.3, 0.3, 0.72)),
        }
    ),
    goal="(above cup1 cup2)",
)
DOMAIN = testing.domain()
MODEL = FakePredicates(ComponentContext({}, SCENE, None, 0))


def plan_of(*steps: tuple[str, ...], states: list[set[str]]) -> SymbolicPlan:
    return SymbolicPlan(
        tuple(SymbolicAction(s[0], s[1:]) for s in steps),
        tuple(SymbolicState(frozenset(Atom.parse(a) for a in state)) for state in states),
    )


ON_TABLE = {"(touching cup1 table)", "(touching cup2 table)"}
CUP1_ON_TRAY = {"(touching cup2 table)", "(above cup1 tray)", "(touching cup1 tray)"}
BOTH_ON_TRAY = {"(above cup1 tray)", "(touching cup1 tray)", "(above cup2 tray)", "(touching cup2 tray)"}
NESTED = {"(above cup2 tray)", "(touching cup2 tray)", "(above cup1 cup2)", "(above cup1 tray)"}
NESTED |= {"(touching cup1 cup2)", "(touching cup2 cup1)"}

# cup1 goes onto the tray, cup2 too, then cup1 is moved again into cup2.
PLAN = plan_of(
    ("grasp", "cup1"),
    ("move", "cup1", "tray"),
    ("release", "cup1"),
    ("grasp", "cup2"),
    ("move", "cup2", "tray"),
    ("release", "cup2"),
    ("grasp", "cup1"),
    ("stack", "cup1", "cup2"),
    ("release", "cup1"),
    states=[ON_TABLE, ON_TABLE, CUP1_ON_TRAY, CUP1_ON_TRAY, CUP1_ON_TRAY] + [BOTH_ON_TRAY] * 3 + [NESTED, NESTED],
)


class Recorder:
    """Answers each request with distinct poses and remembers the requests."""

    def __init__(self, fail_at_call: int | None = None) -> None:
        self.requests: list[GeometryRequest] = []
        self.fail_at_call = fail_at_call

    def solve(self, request: GeometryRequest) -> GeometryResult:
        self.requests.append(request)
        if len(self.requests) == self.fail_at_call:
            return GeometryResult(StageStatus.FAILED, failure=Failure(Stage.GEOMETRY, "no_geometry", "no room"))
        call = len(self.requests)
        return GeometryResult(
            StageStatus.OK,
            poses={name: Pose((0.01 * call, 0.1 * i, 0.74)) for i, name in enumerate(request.place)},
        )


def run(optimiser: Recorder, avoid=None):
    return regress(
        PLAN,
        scene=SCENE,
        domain=DOMAIN,
        model=MODEL,
        optimiser=optimiser,
        avoid=avoid or {},
        seed=(3,),
        deadline=Deadline.never(),
    )


def test_placements_are_the_move_primitives():
    assert placements(PLAN, DOMAIN) == [("cup1", 1), ("cup2", 4), ("cup1", 7)]


def test_last_state_optimises_final_placements_jointly_then_earlier_ones():
    optimiser = Recorder()
    result = run(optimiser)
    assert result.status is StageStatus.OK
    first, second = optimiser.requests
    assert first.place == ("cup1", "cup2")
    assert set(first.fixed.poses) == {"table", "tray"}
    assert "(above cup1 cup2)" in {str(lit) for lit in first.literals}
    # cup1's first placement is solved in the last state where it holds, with cup2 fixed where it ends up
    assert second.place == ("cup1",)
    assert second.fixed["cup2"] == Pose((0.01, 0.1, 0.74))
    assert "(not (touching cup1 cup2))" in {str(lit) for lit in second.literals}


def test_object_moved_twice_gets_a_pose_for_each_placement():
    result = run(Recorder())
    steps = result.plan.steps
    assert steps[0].state["cup1"] == SCENE.initial["cup1"]
    assert steps[1].state["cup1"] == Pose((0.02, 0.0, 0.74))  # first placement
    assert steps[3].state["cup2"] == SCENE.initial["cup2"]  # not moved yet
    assert steps[7].state["cup1"] == Pose((0.01, 0.0, 0.74))  # final placement
    assert all(step.state["tray"] == SCENE.initial["tray"] for step in steps)
    assert [s.primitive.kind for s in steps[:3]] == [PrimitiveKind.GRASP, PrimitiveKind.MOVE, PrimitiveKind.RELEASE]


def test_earlier_solutions_are_handed_back_to_avoid():
    first = run(Recorder())
    history = {batch: (solution,) for batch, solution in first.solutions.items()}
    optimiser = Recorder()
    run(optimiser, avoid=history)
    assert [len(r.avoid) for r in optimiser.requests] == [1, 1]
    assert optimiser.requests[0].avoid[0]["cup2"] == Pose((0.01, 0.1, 0.74))


def test_failure_names_the_state_and_objects():
    result = run(Recorder(fail_at_call=2))
    assert result.status is StageStatus.FAILED
    assert result.failure.details["state"] == 7
    assert result.failure.details["objects"] == ["cup1"]
    assert "(grasp cup1)" in result.failure.message
