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
import threading
import time
from contextlib import suppress

from tampkit_plugins.report.job import PicturesJob

from tampkit.child_processes import HelperProcess, PerProcess

WORKER_MODULE = "tampkit_plugins.report.worker"
WORKER_NICENESS = 10
"""How much lower the worker's CPU priority is than this process's: its import
shares the other core with the planner's worker during set-up, and the pictures
are needed only at the run's end, when this process waits for them."""
DRAW_SECONDS = 120.0
"""How long the worker may take to finish importing and draw one run's pictures."""
LOG_CHARACTERS = 2000


class DrawingWorker(HelperProcess):
    """A report worker process that has started importing what the pictures
    are drawn with; it is stopped when this is collected or the interpreter exits."""

    def __init__(self) -> None:
        super().__init__(WORKER_MODULE, grace=0.0)
        with suppress(OSError):  # a system that refuses it draws at the same priority
            os.setpriority(os.PRIO_PROCESS, self.process.pid, os.getpriority(os.PRIO_PROCESS, 0) + WORKER_NICENESS)
        self._sent = 0.0
        self._watchdog: threading.Timer | None = None

    def send(self, job: PicturesJob) -> None:
        """Have the worker start drawing ``job``; it must have finished
        :data:`DRAW_SECONDS` from now, or it is stopped (see :meth:`answer`)."""
        assert self.process.stdin is not None
        data = pickle.dumps(job)  # what does not pickle raises here, before anything is sent
        self._sent = time.monotonic()
        self._watchdog = threading.Timer(DRAW_SECONDS, self.process.kill)
        self._watchdog.daemon = True  # a process that ends sooner does not wait for it
        self._watchdog.start()
        with suppress(BrokenPipeError):  # the worker has ended: the answer says how
            self.process.stdin.write(data)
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
        self.stop(grace=1.0)
        if time.monotonic() - self._sent >= DRAW_SECONDS:
            return [f"the report worker drew nothing within {DRAW_SECONDS:.0f} s and was stopped"]
        how = self.how_it_ended()
        lines = self.stderr_tail(LOG_CHARACTERS).strip().splitlines()
        return [f"the report worker ended ({how}: {lines[-1]})" if lines else f"the report worker ended ({how})"]


worker = PerProcess(DrawingWorker)
"""This process's report worker (``worker()``), started if it has none or it
has ended; starting one raises :class:`OSError` if it cannot start."""
