"""What a run produces, what observers are told along the way, and ``result.json``."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import IntEnum, StrEnum
from typing import Any

from tampkit.components import SimulationResult, StageStatus
from tampkit.model import Failure, GeometricPlan, Stage, SymbolicPlan

RESULT_SCHEMA = 1


class RunStatus(StrEnum):
    """How a whole run ended."""

    SOLVED = "solved"
    NO_PLAN = "no_plan"
    TIMEOUT = "timeout"
    ERROR = "error"


class ExitCode(IntEnum):
    """The process exit code of ``tampkit`` for each outcome."""

    SOLVED = 0
    ERROR = 1
    BAD_INPUT = 2
    NO_PLAN = 3
    TIMEOUT = 4

    @classmethod
    def for_status(cls, status: RunStatus) -> ExitCode:
        """The exit code of a run that ended with ``status``."""
        return {
            RunStatus.SOLVED: cls.SOLVED,
            RunStatus.NO_PLAN: cls.NO_PLAN,
            RunStatus.TIMEOUT: cls.TIMEOUT,
            RunStatus.ERROR: cls.ERROR,
        }[status]


class BacktrackKind(StrEnum):
    """Which level Algorithm 1 backtracks at: the geometry of the same plan, or another symbolic plan."""

    GEOMETRIC = "geometric"
    SYMBOLIC = "symbolic"


@dataclass(frozen=True)
class StageReport:
    """Told to observers after every stage call: which stage, how it ended,
    how long it took, and the failure if any. ``attempt`` is
    ``(symbolic attempt, geometric attempt)``, both counted from 0."""

    stage: Stage
    status: StageStatus
    seconds: float
    attempt: tuple[int, int]
    failure: Failure | None = None


@dataclass(frozen=True)
class BacktrackEvent:
    """Told to observers when the driver backtracks; ``count`` is the number
    of backtracks of this kind so far, ``cause`` the failure that forced it."""

    kind: BacktrackKind
    count: int
    cause: Failure


@dataclass(frozen=True)
class StageTimes:
    """Seconds spent per stage over the whole run, summed over attempts (the
    columns of the paper's Table 4, plus the forward classification)."""

    classify: float = 0.0
    symbolic: float = 0.0
    geometry: float = 0.0
    motion: float = 0.0
    simulation: float = 0.0
    total: float = 0.0

    def to_dict(self) -> dict[str, float]:
        """Seconds per stage as JSON."""
        return {
            "symbolic": self.symbolic,
            "geometry": self.geometry,
            "motion": self.motion,
            "simulation": self.simulation,
            "total": self.total,
            "classify": self.classify,
        }


@dataclass(frozen=True)
class RunResult:
    """The outcome of one run of Algorithm 1.

    ``symbolic_plan`` and ``geometric_plan`` are the solution when solved, or
    the last ones reached otherwise. ``failures`` lists every failure in the
    order it happened, the last one being the reason a run did not solve.
    ``simulation`` is the physics check that passed the solution, with the
    tracks of the objects and the robot (for the report; not in
    ``result.json``), or ``None`` when the run did not solve or simulated
    nothing.
    """

    status: RunStatus
    scene: str
    robot: str | None
    seed: int
    symbolic_plan: SymbolicPlan | None = None
    geometric_plan: GeometricPlan | None = None
    geometric_backtracks: int = 0
    symbolic_backtracks: int = 0
    times: StageTimes = field(default_factory=StageTimes)
    failures: tuple[Failure, ...] = ()
    components: Mapping[str, str] = field(default_factory=dict)
    object_types: Mapping[str, str] = field(default_factory=dict)
    simulation: SimulationResult | None = field(default=None, compare=False, repr=False)

    @property
    def reason(self) -> Failure | None:
        """The failure that ended an unsolved run."""
        return self.failures[-1] if self.failures and self.status is not RunStatus.SOLVED else None

    def to_dict(self) -> dict[str, Any]:
        """The ``result.json`` document; its top-level keys are a stable interface."""
        return {
            "schema": RESULT_SCHEMA,
            "status": self.status.value,
            "scene": self.scene,
            "robot": self.robot,
            "seed": self.seed,
            "components": dict(self.components),
            "objects": dict(self.object_types),
            "plan": _plan_to_dict(self.symbolic_plan, self.geometric_plan),
            "backtracks": {"geometric": self.geometric_backtracks, "symbolic": self.symbolic_backtracks},
            "times": self.times.to_dict(),
            "failures": [f.to_dict() for f in self.failures],
        }

    def summary(self) -> str:
        """One line for a person: what happened."""
        counts = f"{self.geometric_backtracks} geometric / {self.symbolic_backtracks} symbolic backtracks"
        head = f"{self.scene}" + (f" with {self.robot}" if self.robot else "")
        if self.status is RunStatus.SOLVED and self.symbolic_plan is not None:
            return (
                f"{head}: solved with {len(self.symbolic_plan.actions)} actions in {self.times.total:.2f} s ({counts})"
            )
        why = self.reason
        because = f": {why.stage.value} failed ({why.reason}): {why.message}" if why else ""
        earlier = [f for f in self.failures[:-1] if f.stage is not Stage.SYMBOLIC]
        if why is not None and why.stage is Stage.SYMBOLIC and earlier:
            because += f"; the last plan's {earlier[-1].stage.value} failed ({earlier[-1].reason})"
        return f"{head}: {self.status.value} after {self.times.total:.2f} s ({counts}){because}"


def _plan_to_dict(symbolic: SymbolicPlan | None, geometric: GeometricPlan | None) -> dict[str, Any] | None:
    if symbolic is None:
        return None
    return {
        "actions": [str(a) for a in symbolic.actions],
        "states": [s.to_list() for s in symbolic.states],
        "geometric": None
        if geometric is None
        else {"initial": geometric.initial.to_dict(), "steps": [s.to_dict() for s in geometric.steps]},
    }
