"""Fast Downward without its driver: unified-planning writes the PDDL, a fork
server (:mod:`tampkit_plugins.fast_downward.forkserver`) translates it in a
child that already has the translator imported, and the same child becomes
the ``downward`` search binary, both under a memory and a time bound.

This saves the two Python interpreters that unified-planning's engine starts
per call (its ``fast-downward.py`` driver, and the translator the driver
runs), about 0.2 s a call. The translator and the search binary are the ones
the driver runs, with the same options, so the plans are the same.
"""

from __future__ import annotations

import importlib.util
import json
import os
import select
import signal
import subprocess
import sys
import tempfile
import time
import weakref
from pathlib import Path
from typing import IO, Any

from unified_planning.engines import LogLevel, LogMessage, PlanGenerationResult
from unified_planning.engines import PlanGenerationResultStatus as Status
from unified_planning.io import PDDLReader, PDDLWriter
from unified_planning.model import Problem

ENGINE_NAME = "Fast Downward (tampkit fork server)"
STARTUP_SECONDS = 30.0
"""How long the fork server may take to import the translator (it needs about 0.1 s)."""
REPLY_GRACE_SECONDS = 5.0
"""How long past a request's time bound the server may take to answer."""
LOG_CHARACTERS = 4000


def bin_dir() -> Path:
    """up-fast-downward's build directory: the ``downward`` binary and the
    ``fast_downward.translate`` package its driver runs (found without
    importing up-fast-downward, which would import unified-planning's engines)."""
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        raise RuntimeError("up-fast-downward is not installed")
    return Path(next(iter(spec.submodule_search_locations))) / "downward" / "builds" / "release" / "bin"


def _status(code: int, killed_for_time: bool, cpu_seconds: float, cpu_limit: float, solved: bool) -> Status:
    """unified-planning's status for how the translate-and-search child ended
    (Fast Downward's exit codes, https://www.fast-downward.org/ExitCodes)."""
    if killed_for_time or code in (21, 23) or code == -signal.SIGXCPU:
        return Status.TIMEOUT
    if code == -signal.SIGKILL and cpu_seconds >= cpu_limit:
        return Status.TIMEOUT
    if code in (20, 22, 24):
        return Status.MEMOUT
    if code in (0, 1, 2, 3):
        return Status.SOLVED_SATISFICING if solved else Status.UNSOLVABLE_INCOMPLETELY
    if code in (10, 11):
        return Status.UNSOLVABLE_PROVEN
    if code == 12:
        return Status.UNSOLVABLE_INCOMPLETELY
    if code == 34:
        return Status.UNSUPPORTED_PROBLEM
    return Status.INTERNAL_ERROR


class ServerLost(Exception):
    """The fork server gave no answer; ``timed_out`` if it was still running."""

    def __init__(self, message: str, timed_out: bool) -> None:
        super().__init__(message)
        self.timed_out = timed_out


class ForkServer:
    """The fork server process: started when this is made, so that its start
    overlaps with whatever the caller does before the first request; restarted
    if it dies; ended when this object is collected or the interpreter exits."""

    def __init__(self) -> None:
        self._process: subprocess.Popen[bytes] | None = None
        self._buffer = b""
        self._start()

    def _start(self) -> None:
        script = Path(__file__).with_name("forkserver.py")
        self._process = subprocess.Popen(
            [sys.executable, "-I", "-S", str(script), str(bin_dir())],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            cwd=tempfile.gettempdir(),
            bufsize=0,
        )
        self._buffer = b""
        self._ready = False
        self._finalizer = weakref.finalize(self, _stop, self._process)

    def _line(self, seconds: float) -> dict[str, Any] | None:
        """The server's next reply, or ``None`` if none comes within ``seconds``."""
        assert self._process is not None and self._process.stdout is not None
        deadline = time.monotonic() + seconds
        while b"\n" not in self._buffer:
            remaining = deadline - time.monotonic()
            if remaining <= 0 or not select.select([self._process.stdout], [], [], remaining)[0]:
                return None
            chunk = os.read(self._process.stdout.fileno(), 4096)
            if not chunk:
                return None
            self._buffer += chunk
        line, self._buffer = self._buffer.split(b"\n", 1)
        reply: dict[str, Any] = json.loads(line)
        return reply

    def run(self, request: dict[str, Any]) -> dict[str, Any]:
        """Send ``request`` and wait for the reply; :class:`ServerLost` (and the
        server stopped, to be restarted on the next request) if it does not come."""
        if self._process is None or self._process.poll() is not None:
            self._start()
        assert self._process is not None and self._process.stdin is not None
        if not self._ready:
            self._ready = self._line(STARTUP_SECONDS) is not None
            if not self._ready:
                raise self._lost("the fork server did not start")
        try:
            self._process.stdin.write((json.dumps(request) + "\n").encode())
        except BrokenPipeError:
            raise self._lost("the fork server ended") from None
        reply = self._line(float(request["time_s"]) + REPLY_GRACE_SECONDS)
        if reply is None:
            ended = self._process.poll() is not None
            raise self._lost("the fork server ended" if ended else "the fork server gave no answer in time", not ended)
        return reply

    def _lost(self, message: str, timed_out: bool = False) -> ServerLost:
        """Stop the server (the next request starts a new one); the error to raise."""
        self._finalizer()
        self._process = None
        return ServerLost(message, timed_out)


def _stop(process: subprocess.Popen[bytes]) -> None:
    """End the fork server: closing its stdin ends it; kill it if it does not."""
    stdin: IO[bytes] | None = process.stdin
    if stdin is not None:
        stdin.close()
    try:
        process.wait(timeout=1.0)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()
    if process.stdout is not None:
        process.stdout.close()


class DirectFastDownward:
    """Fast Downward on unified-planning problems through a fork server.

    ``search`` is a search configuration (``eager(tiebreaking([ff(),g()]))``),
    ``translate_options`` the translator's options; each call is bounded by
    ``memory_limit_mb`` (the address space of the translator and, separately,
    of the search) and by its ``seconds`` (CPU time of both together, and wall
    time). Its files live in a temporary directory that is removed after the call.
    """

    def __init__(self, *, translate_options: list[str], memory_limit_mb: int) -> None:
        self.translate_options = list(translate_options)
        self.memory_limit_mb = memory_limit_mb
        self._server = ForkServer()
        self._reader: tuple[Any, PDDLReader] | None = None

    def _plan_reader(self, problem: Problem) -> PDDLReader:
        """A plan reader for ``problem``'s environment, kept (building its grammar takes milliseconds)."""
        if self._reader is None or self._reader[0] is not problem.environment:
            self._reader = (problem.environment, PDDLReader(problem.environment))
        return self._reader[1]

    def solve(self, problem: Problem, search: str, seconds: float) -> PlanGenerationResult:
        """A plan for ``problem`` with search configuration ``search``, or why there is none."""
        writer = PDDLWriter(problem, needs_requirements=True, rewrite_bool_assignments=False)
        with tempfile.TemporaryDirectory(prefix="tampkit-fd-") as directory:
            folder = Path(directory)
            writer.write_domain(str(folder / "domain.pddl"))
            writer.write_problem(str(folder / "problem.pddl"))
            request = {
                "dir": directory,
                "translate": self.translate_options,
                "search": ["--search", "".join(search.split())],
                "memory_mb": self.memory_limit_mb,
                "time_s": seconds,
            }
            status, note = self._run(request, folder / "sas_plan")
            plan = None
            if status is Status.SOLVED_SATISFICING:
                text = (folder / "sas_plan").read_text()
                plan = self._plan_reader(problem).parse_plan_string(problem, text, writer.get_item_named)
            log = note + _tail(folder / "log.txt")
        return PlanGenerationResult(status, plan, ENGINE_NAME, log_messages=[_message(log)])

    def _run(self, request: dict[str, Any], plan_file: Path) -> tuple[Status, str]:
        """How the fork server's child for ``request`` ended, and a note for the log."""
        try:
            reply = self._server.run(request)
        except ServerLost as error:
            return (Status.TIMEOUT if error.timed_out else Status.INTERNAL_ERROR), f"{error}\n"
        status = _status(
            int(reply["code"]),
            bool(reply["killed_for_time"]),
            float(reply["cpu_s"]),
            float(request["time_s"]),
            plan_file.is_file(),
        )
        return status, ""


def _tail(path: Path) -> str:
    """The end of the file at ``path``, if there is one."""
    try:
        text = path.read_text(errors="replace")
    except OSError:
        return ""
    return text[-LOG_CHARACTERS:]


def _message(text: str) -> LogMessage:
    """``text`` as a unified-planning log message."""
    return LogMessage(LogLevel.INFO, text)
