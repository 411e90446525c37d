"""A live progress line on the terminal: the stage running, attempts and backtracks so far.

Shown only when standard error is a terminal; disable it with
``TAMPKIT_DISABLE_PLUGINS=progress``.
"""

from __future__ import annotations

import atexit
from pathlib import Path
from typing import TYPE_CHECKING

from tampkit import hookimpl

if TYPE_CHECKING:
    from rich.status import Status

    from tampkit.results import BacktrackEvent, RunResult, StageReport
    from tampkit.run_context import RunInfo

_NEXT_STAGE = {
    "classify": "planning symbolically",
    "symbolic": "generating geometry",
    "geometry": "planning motions",
    "motion": "simulating",
    "simulation": "the plan passed the physics check",
}


class ProgressDisplay:
    """Observer that keeps one rich status line up to date during a run."""

    def __init__(self) -> None:
        self._status: Status | None = None
        self._backtracks = {"geometric": 0, "symbolic": 0}
        self._title = ""

    def _show(self, text: str) -> None:
        if self._status is not None:
            counts = f"backtracks: {self._backtracks['geometric']} geometric, {self._backtracks['symbolic']} symbolic"
            self._status.update(f"[bold]{self._title}[/bold]: {text} ({counts})")

    @hookimpl
    def tampkit_on_run_start(self, run: RunInfo) -> None:
        """Show the status line, on a terminal only."""
        from rich.console import Console

        console = Console(stderr=True)
        self._backtracks = {"geometric": 0, "symbolic": 0}
        if not console.is_terminal:
            self._status = None
            return
        robot = f" with {run.robot.name}" if run.robot else ""
        self._title = f"{run.scene.name}{robot}"
        self._status = console.status(f"[bold]{self._title}[/bold]: classifying the scene")
        self._status.start()
        atexit.register(self._status.stop)  # a run that never ends (Ctrl-C) leaves no line or hidden cursor

    @hookimpl
    def tampkit_on_stage_end(self, report: StageReport) -> None:
        """Say what failed, or which stage comes next."""
        if report.failure is not None:
            self._show(f"{report.stage.value} failed ({report.failure.reason}) after {report.seconds:.2f} s")
        else:
            self._show(_NEXT_STAGE[report.stage.value])

    @hookimpl
    def tampkit_on_backtrack(self, event: BacktrackEvent) -> None:
        """Count the backtrack and say which kind is running."""
        self._backtracks[event.kind.value] = event.count
        self._show(f"backtracking {event.kind.value}ally")

    @hookimpl
    def tampkit_on_run_end(self, result: RunResult, output_dir: Path | None) -> None:
        """Take the status line down before the run's summary is printed."""
        if self._status is not None:
            self._status.stop()
            atexit.unregister(self._status.stop)
            self._status = None


progress = ProgressDisplay()
"""The plugin object the entry point names."""
