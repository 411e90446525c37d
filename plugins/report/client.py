"""The report worker as the main process sees it: one per process, reused by every run.

The pictures import matplotlib (most of a second); the worker
(:mod:`tampkit_plugins.report.worker`), started when a run is set up, imports
it on another core while the run plans, without contending for this
process's interpreter, at a lower priority, and draws when the run ends.
"""

from __future__ import annotations

import json
import os
import pickle
import signal
import tempfile
import threading
import time
import weakref
from contextlib import suppress

from tampkit_plugins.report.job import PicturesJob

from tampkit.child_processes import start_module, stop_own_process

WORKER_MODULE = "tampkit_plugins.report.worker"
WORKER_NICENESS = 10
"""How much lower the worker's CPU priority is than this process's: its import
shares the other core with the planner's worker during set-up, and the pictures
are needed only at the run's end, when this process waits for them."""
DRAW_SECONDS = 120.0
"""How long the worker may take to finish importing and draw one run's pictures."""


class DrawingWorker:
    """A report worker process that has started importing what the pictures
    are drawn with; it is stopped when this is collected or the interpreter exits."""

    def __init__(self) -> None:
        self._stderr = tempfile.TemporaryFile()  # noqa: SIM115  (open as long as the worker lives)
        self.process = start_module(WORKER_MODULE, self._stderr)
        with suppress(OSError):  # a system that refuses it draws at the same priority
            os.setpriority(os.PRIO_PROCESS, self.process.pid, os.getpriority(os.PRIO_PROCESS, 0) + WORKER_NICENESS)
        self.owner = os.getpid()
        self._sent = 0.0
        self._watchdog: threading.Timer | None = None
        self._finalizer = weakref.finalize(self, stop_own_process, self.process, self.owner, 0.0)

    @property
    def alive(self) -> bool:
        """Whether the process runs (and belongs to this process, not to a fork of it)."""
        return self._finalizer.alive and self.owner == os.getpid() and self.process.poll() is None

    def send(self, job: PicturesJob) -> None:
        """Have the worker start drawing ``job``; it must have finished
        :data:`DRAW_SECONDS` from now, or it is stopped (see :meth:`answer`)."""
        assert self.process.stdin is not None
        self._sent = time.monotonic()
        self._watchdog = threading.Timer(DRAW_SECONDS, self.process.kill)
        self._watchdog.start()
        with suppress(BrokenPipeError):  # the worker has ended: the answer says how
            pickle.dump(job, self.process.stdin)
            self.process.stdin.flush()

    def answer(self) -> list[str]:
        """The failures of the job last sent, once it is drawn, or one line
        saying how the worker was lost (it is then stopped)."""
        assert self.process.stdout is not None
        try:
            answer = self.process.stdout.readline()
        finally:
            if self._watchdog is not None:
                self._watchdog.cancel()
        if answer:
            failures: list[str] = json.loads(answer)
            return failures
        self._finalizer.detach()
        stop_own_process(self.process, self.owner, grace=1.0)
        if time.monotonic() - self._sent >= DRAW_SECONDS:
            return [f"the report worker drew nothing within {DRAW_SECONDS:.0f} s and was stopped"]
        return [f"the report worker ended ({self._exit()})"]

    def _exit(self) -> str:
        """How the worker ended, with the last line it wrote to standard error."""
        code = self.process.returncode
        how = f"killed by {signal.Signals(-code).name}" if code < 0 else f"exit status {code}"
        self._stderr.seek(0)
        lines = self._stderr.read().decode(errors="replace").strip().splitlines()
        return f"{how}: {lines[-1]}" if lines else how


_current: DrawingWorker | None = None


def worker() -> DrawingWorker:
    """This process's report worker, started if it has none or it has ended;
    raises :class:`OSError` if it cannot start."""
    global _current
    if _current is None or not _current.alive:
        _current = DrawingWorker()
    return _current
