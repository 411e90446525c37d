"""unified-planning's SymK engine, bounded in memory and time, with its
intermediate files kept out of the working directory. (Fast Downward itself
runs without its driver: :mod:`tampkit_plugins.fast_downward.downward`.)"""

from __future__ import annotations

import os
from typing import Any

from unified_planning.engines import PlanGenerationResultStatus as Status
from up_symk import SymKPDDLPlanner


def _driver_options(plan_filename: str, memory_limit_mb: int, time_limit: float) -> list[str]:
    """Options of SymK's driver (Fast Downward's): the translator's
    output goes beside the plan file, in unified-planning's temporary directory,
    and the whole planner is bounded."""
    return [
        "--sas-file",
        os.path.join(os.path.dirname(plan_filename), "output.sas"),
        "--overall-memory-limit",
        f"{memory_limit_mb}M",
        "--overall-time-limit",
        f"{max(1, round(time_limit))}s",
    ]


class BoundedSymk(SymKPDDLPlanner):  # type: ignore[misc]
    """SymK top-k search with translator options and bounds; the driver's exit
    codes for running out of memory or time become typed statuses."""

    def __init__(self, *, search: str, translate_options: list[str], memory_limit_mb: int) -> None:
        super().__init__(symk_anytime_search_config="".join(search.split()), symk_translate_options=translate_options)
        self.memory_limit_mb = memory_limit_mb
        self.time_limit = 60.0

    def _base_cmd(self, plan_filename: str) -> list[str]:
        options = _driver_options(plan_filename, self.memory_limit_mb, self.time_limit)
        return [*super()._base_cmd(plan_filename), *options]

    def _result_status(self, problem: Any, plan: Any, retval: int | None = None, log_messages: Any = None) -> Status:
        if retval in (20, 22, 24):
            return Status.MEMOUT
        if retval in (21, 23):
            return Status.TIMEOUT
        return super()._result_status(problem, plan, retval, log_messages)
