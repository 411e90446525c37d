"""The symbolic planners' typed failures (cheap to import: no planner libraries)."""

from __future__ import annotations

from tampkit.components import StageStatus, SymbolicPlanResult
from tampkit.model import Failure, Stage


def planner_failure(
    planner: str, status: StageStatus, reason: str, message: str, plans_so_far: int, log: str = ""
) -> SymbolicPlanResult:
    """A failed or timed-out result of ``planner``: the message names the
    planner, the details say how many plans it had returned and, when there
    is one, end with the planner's log."""
    details: dict[str, object] = {"planner": planner, "plans_so_far": plans_so_far}
    if log:
        details["log"] = log
    return SymbolicPlanResult(status, failure=Failure(Stage.SYMBOLIC, reason, f"{planner}: {message}", details))
