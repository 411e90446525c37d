"""The symbolic planners as a run sees them: thin clients of a planner worker.

Process layout::

    main process               planner worker                        fork server, one per toolchain
    PlannerClient, one    ->   python -m tampkit_plugins.        ->   forkserver.py; per call a child
    per run; imports no        fast_downward.worker: unified-         translates, then becomes the
    unified-planning           planning, domains, problems, plan      search binary
                               checks; a session per client

The main process never imports unified-planning, and the worker not its
engines (over a second to import: :func:`~tampkit_plugins.fast_downward.domain.environment`).
Building a planner returns at once: it starts the
worker if this process has none yet and opens a session there, and the
worker imports its libraries, parses and checks the domain and starts its
fork server while the main process builds the other components (on the
other core). The worker then lives as long as the main process and serves
every planner built later (the runs of a sweep, a test session), so that
they do not pay for its start and the domain parse again; each planner has
its own session, so that a run's plans do not depend on the runs before it.

Requests and results are the plain dataclasses of :mod:`tampkit.components`,
pickled (:mod:`tampkit_plugins.fast_downward.protocol`). Bad input found in
the worker is raised here as :class:`tampkit.errors.InputError` by
:meth:`PlannerClient.plan`. Every wait is bounded by the request's time plus
a grace (and, until the worker first answers, its startup allowance); a
worker that ends or gives no answer in time is stopped, the call fails with
reason ``planner_error``, and the next call starts a new worker.
"""

from __future__ import annotations

import functools
import itertools
import os
import shutil
import tempfile
import threading
import time
import weakref
from contextlib import suppress
from dataclasses import replace
from pathlib import Path

from tampkit_plugins.fast_downward.params import PlannerParams
from tampkit_plugins.fast_downward.protocol import (
    WORKSPACE_VARIABLE,
    Close,
    FrameReader,
    Open,
    Plan,
    Reply,
    frame,
    write,
)
from tampkit_plugins.fast_downward.results import planner_failure

from tampkit import resources
from tampkit.child_processes import HelperProcess, PerProcess, kill_group
from tampkit.components import ComponentContext, StageStatus, SymbolicPlanRequest, SymbolicPlanResult, SymbolicProblem
from tampkit.errors import InputError
from tampkit.model import SymbolicState

WORKER_MODULE = "tampkit_plugins.fast_downward.worker"
STARTUP_SECONDS = 60.0
"""How long the worker may take to import its libraries and answer its first message (about 1 s)."""
GRACE_SECONDS = 10.0
"""How long past a request's time the worker may take to answer: more than
its fork server may take (:data:`~tampkit_plugins.fast_downward.downward.REPLY_GRACE_SECONDS`),
so that a lost fork server is reported by the worker rather than ending it."""
LOG_CHARACTERS = 2000


class WorkerLost(Exception):
    """The worker ended or gave no answer in time (it has been stopped); ``log`` is the end of its stderr."""

    def __init__(self, message: str, log: str) -> None:
        super().__init__(message)
        self.log = log


class Worker(HelperProcess):
    """A planner worker process, started when this is made and stopped, its
    workspace removed, when this is collected or the interpreter exits. One
    request at a time: callers hold :attr:`lock` from sending to reading the reply."""

    def __init__(self) -> None:
        workspace = tempfile.mkdtemp(prefix="tampkit-fd-")
        super().__init__(
            WORKER_MODULE,
            grace=2.0,
            # killed, the worker cannot remove its workspace itself
            cleanup=functools.partial(shutil.rmtree, workspace, ignore_errors=True),
            cwd=tempfile.gettempdir(),
            own_group=True,
            environment={WORKSPACE_VARIABLE: workspace},
        )
        assert self.process.stdin is not None and self.process.stdout is not None
        os.set_blocking(self.process.stdin.fileno(), False)
        self.lock = threading.Lock()
        self._reader = FrameReader(self.process.stdout.fileno())
        self._started = time.monotonic()
        self._answered = False
        self._seq = itertools.count()
        self._replies: dict[int, Reply] = {}

    def _startup_left(self) -> float:
        return 0.0 if self._answered else max(0.0, STARTUP_SECONDS - (time.monotonic() - self._started))

    def send(self, message: Open | Plan) -> int:
        """Send ``message`` (after closing the sessions of collected clients); its ``seq``."""
        seq = next(self._seq)
        closing = [_closed.pop() for _ in range(len(_closed))]
        data = b"".join(frame((next(self._seq), Close(s))) for s in closing) + frame((seq, message))
        assert self.process.stdin is not None
        try:
            write(self.process.stdin.fileno(), data, time.monotonic() + GRACE_SECONDS + self._startup_left())
        except TimeoutError:
            raise self._lost("the planner worker took no request", hung=True) from None
        except BrokenPipeError:
            raise self._lost("the planner worker ended") from None
        return seq

    def reply(self, seq: int, seconds: float) -> Reply:
        """The reply to message ``seq`` within ``seconds`` (plus what is left
        of the startup allowance until the worker first answers)."""
        if seq in self._replies:
            return self._replies.pop(seq)
        limit = seconds + self._startup_left()
        deadline = time.monotonic() + limit
        while True:
            try:
                reply: Reply = self._reader.read(deadline)
            except TimeoutError:
                raise self._lost(f"the planner worker gave no answer within {limit:.1f} s", hung=True) from None
            except EOFError:
                raise self._lost("the planner worker ended") from None
            self._answered = True
            if reply.seq == seq:
                return reply
            self._replies[reply.seq] = reply

    def _lost(self, what: str, hung: bool = False) -> WorkerLost:
        """Kill the process (it ``hung``, or it ended) and whatever it started
        (its fork servers and their planner runs); the error saying what happened."""
        kill_group(self.process, grace=0.0 if hung else 1.0)
        self.stop()
        if hung:
            what += " and was stopped"
        elif self.process.returncode:
            what += f" ({self.how_it_ended()})"
        return WorkerLost(f"{what}; the next call starts a new one", self.stderr_tail(LOG_CHARACTERS))


_closed: list[int] = []
"""Sessions whose clients were collected; closed with the next message (a
finalizer must not write to the pipe, where another message may be half written)."""
_sessions = itertools.count(1)

worker = PerProcess(Worker)
"""This process's planner worker (``worker()``), started if it has none or it has ended."""


class PlannerClient:
    """A :class:`tampkit.components.SymbolicPlanner` that plans in the
    planner worker, with the worker-side planner class ``factory``
    (``module:Class``), ``params`` and the scene's ``movable`` objects;
    ``check``, if given, is checked against its domain as soon as the worker
    is up, and what is wrong with it is raised by the first :meth:`plan`."""

    def __init__(
        self,
        name: str,
        factory: str,
        params: PlannerParams,
        movable: frozenset[str] = frozenset(),
        check: SymbolicProblem | None = None,
    ) -> None:
        self.name = name
        self.params = params
        self._open = Open(next(_sessions), factory, params, movable, check)
        self._worker: Worker | None = None
        self._opened: int | None = None
        self._refusal: Reply | None = None
        weakref.finalize(self, _closed.append, self._open.session)
        current = worker()
        with current.lock, suppress(WorkerLost):
            self._connect(current)

    @classmethod
    def from_context(
        cls, name: str, factory: str, params_type: type[PlannerParams], context: ComponentContext
    ) -> PlannerClient:
        """The planner for one run: the scene's movable objects may be marked
        ``(movable x)``, and the configured domain is checked against the scene."""
        params = params_type(**context.params)
        problems = params.problems()
        if problems:
            raise InputError("; ".join(problems))
        check = None
        if params.domain:
            try:
                path = resources.resolve(params.domain, resources.config_dir())
            except FileNotFoundError as error:
                raise InputError(f"planner.params.domain: {error}") from None
            objects = {o.name: o.type for o in context.scene.objects}
            check = SymbolicProblem(path, objects, SymbolicState(), context.scene.goal)
        return cls(name, factory, params, frozenset(o.name for o in context.scene.objects if o.movable), check)

    def _connect(self, current: Worker) -> None:
        """Open this planner's session on ``current``."""
        self._worker, self._opened, self._refusal = current, None, None
        self._opened = current.send(self._open)

    def plan(self, request: SymbolicPlanRequest) -> SymbolicPlanResult:
        """The worker's answer to ``request``; :class:`InputError` for bad
        input, a ``planner_error`` failure if the worker fails."""
        try:
            reply = self._exchange(request)
        except WorkerLost as lost:
            return self._failure(str(lost), request, lost.log)
        if reply.bad_input is not None:
            raise InputError(reply.bad_input)
        if reply.error is not None:
            return self._failure(f"the planner failed: {reply.error}", request, reply.traceback)
        assert reply.result is not None
        return reply.result

    def _exchange(self, request: SymbolicPlanRequest) -> Reply:
        current = worker()
        with current.lock:
            if self._worker is not current:
                self._connect(current)
            if self._opened is not None:
                opened = current.reply(self._opened, GRACE_SECONDS)
                self._opened = None
                if opened.bad_input is not None or opened.error is not None:
                    self._refusal = opened
            if self._refusal is not None:
                return self._refusal
            seconds = max(0.0, request.deadline.bounded(self.params.time_limit))
            return current.reply(current.send(Plan(self._open.session, _absolute(request))), seconds + GRACE_SECONDS)

    def _failure(self, message: str, request: SymbolicPlanRequest, log: str) -> SymbolicPlanResult:
        return planner_failure(self.name, StageStatus.FAILED, "planner_error", message, len(request.previous), log)


def _absolute(request: SymbolicPlanRequest) -> SymbolicPlanRequest:
    """``request`` with an absolute domain path (the worker runs elsewhere)."""
    domain = Path(request.problem.domain)
    if domain.is_absolute():
        return request
    return replace(request, problem=replace(request.problem, domain=domain.absolute()))
