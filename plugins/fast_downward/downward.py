"""Fast Downward and SymK without their driver, through fork servers.

A fork server (:mod:`tampkit_plugins.fast_downward.forkserver`) is a small
process with a toolchain's translator already imported. For each call it
forks a child that translates the PDDL and becomes the toolchain's search
binary, both under a memory and a time bound. This saves the two Python
interpreters that unified-planning's engines start per call (the driver, and
the translator the driver runs), about 0.2 s a call; the translator and the
search binary are the ones the driver runs, with the same options, so the
plans are the same.

A process (in a run, the planner worker: the process layout is described in
:mod:`tampkit_plugins.fast_downward.client`) has one fork server per
toolchain, started when a planner for it is made, restarted if it dies, and
ended when the process exits; all calls write their files into one working
directory of the process (the domain once per text, the problem per call),
removed at exit.
"""

from __future__ import annotations

import importlib.util
import json
import os
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import weakref
from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum
from functools import cache
from pathlib import Path
from typing import Any

from tampkit_plugins.fast_downward.domain import DomainText
from tampkit_plugins.fast_downward.evaluate import Step
from tampkit_plugins.fast_downward.pddl import read_plan
from tampkit_plugins.fast_downward.protocol import WORKSPACE_VARIABLE

from tampkit.child_processes import stop_process

STARTUP_SECONDS = 30.0
"""How long a fork server may take to import its translator (it needs about 0.1 s)."""
REPLY_GRACE_SECONDS = 5.0
"""How long past a request's time bound the server may take to answer."""
LOG_CHARACTERS = 4000


class Outcome(StrEnum):
    """How a translate-and-search call ended."""

    SOLVED = "solved"
    UNSOLVABLE = "unsolvable"
    TIMEOUT = "timeout"
    MEMOUT = "memout"
    UNSUPPORTED = "unsupported"
    ERROR = "error"


@dataclass(frozen=True)
class SearchResult:
    """The plans a call found (SymK may find some before it runs out of
    time), how it ended, and the end of its log."""

    outcome: Outcome
    plans: tuple[tuple[Step, ...], ...] = ()
    log: str = ""


@dataclass(frozen=True)
class Toolchain:
    """A Fast Downward build shipped in a Python distribution: ``bin`` (below
    the package ``module``) holds the ``downward`` search binary and the
    ``translator`` package."""

    name: str
    module: str
    bin: tuple[str, ...]
    translator: str

    def bin_dir(self) -> Path:
        """Where the build is (found without importing ``module``, which
        would import unified-planning's engines)."""
        spec = importlib.util.find_spec(self.module)
        if spec is None or not spec.submodule_search_locations:
            raise RuntimeError(f"{self.module} ({self.name}) is not installed")
        return Path(next(iter(spec.submodule_search_locations)), *self.bin)


FAST_DOWNWARD = Toolchain(
    "Fast Downward", "up_fast_downward", ("downward", "builds", "release", "bin"), "fast_downward.translate"
)


def _outcome(code: int, killed_for_time: bool, cpu_seconds: float, cpu_limit: float, solved: bool) -> Outcome:
    """How the translate-and-search child ended (Fast Downward's exit codes,
    https://www.fast-downward.org/ExitCodes)."""
    if killed_for_time or code in (21, 23) or code == -signal.SIGXCPU:
        return Outcome.TIMEOUT
    if code == -signal.SIGKILL and cpu_seconds >= cpu_limit:
        return Outcome.TIMEOUT
    if code in (20, 22, 24):
        return Outcome.MEMOUT
    if code in (0, 1, 2, 3):
        return Outcome.SOLVED if solved else Outcome.UNSOLVABLE
    if code in (10, 11, 12):
        return Outcome.UNSOLVABLE
    if code == 34:
        return Outcome.UNSUPPORTED
    return Outcome.ERROR


class ServerLost(Exception):
    """The fork server gave no answer; ``timed_out`` if it was still running."""

    def __init__(self, message: str, timed_out: bool) -> None:
        super().__init__(message)
        self.timed_out = timed_out


class ForkServer:
    """The fork server process of a toolchain: started when this is made, so
    that its start overlaps with whatever the caller does before the first
    request; restarted if it dies; ended when this object is collected or
    the interpreter exits."""

    def __init__(self, toolchain: Toolchain) -> None:
        self.toolchain = toolchain
        self._process: subprocess.Popen[bytes] | None = None
        self._buffer = b""
        self._start()

    def _start(self) -> None:
        script = Path(__file__).with_name("forkserver.py")
        bin_dir = self.toolchain.bin_dir()
        self._process = subprocess.Popen(
            [sys.executable, "-I", "-S", str(script), str(bin_dir), self.toolchain.translator],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            cwd=tempfile.gettempdir(),
            bufsize=0,
        )
        self._buffer = b""
        self._ready = False
        self._finalizer = weakref.finalize(self, stop_process, self._process, 1.0)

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
        self.stop()
        return ServerLost(message, timed_out)

    def stop(self) -> None:
        """End the server process now."""
        self._finalizer()
        self._process = None


_servers: dict[Toolchain, ForkServer] = {}


def server(toolchain: Toolchain) -> ForkServer:
    """This process's fork server for ``toolchain``."""
    found = _servers.get(toolchain)
    if found is None:
        found = _servers[toolchain] = ForkServer(toolchain)
    return found


class Workspace:
    """The directory where this process's calls write their files
    (``$TAMPKIT_FD_WORKSPACE``, else a new temporary one); removed when this
    is collected or the interpreter exits."""

    def __init__(self) -> None:
        given = os.environ.get(WORKSPACE_VARIABLE)
        self.path = Path(given) if given else Path(tempfile.mkdtemp(prefix="tampkit-fd-"))
        self._domains: dict[str, str] = {}
        self._written = 0
        self.remove = weakref.finalize(self, shutil.rmtree, self.path, ignore_errors=True)

    def prepare(self, domain: str, problem: str) -> tuple[str, str]:
        """Write ``problem`` (and ``domain``, unless it is already there) and
        clear the last call's plans and log; the two file names."""
        self.path.mkdir(exist_ok=True)
        name = self._domains.get(domain)
        if name is None or not (self.path / name).is_file():
            self._written += 1
            name = f"domain{self._written}.pddl"  # a new name each time: no two domains share one
            (self.path / name).write_text(domain)
            self._domains[domain] = name
        for stale in [*self.path.glob("sas_plan*"), self.path / "log.txt"]:
            stale.unlink(missing_ok=True)
        (self.path / "problem.pddl").write_text(problem)
        return name, "problem.pddl"

    def plans(self) -> list[Path]:
        """The plan files of the last call in the order they were found:
        ``sas_plan`` (Fast Downward), ``sas_plan.1``, ``sas_plan.2``, ... (SymK)."""
        files = list(self.path.glob("sas_plan*"))
        return sorted(files, key=lambda p: int(p.suffix[1:]) if p.suffix[1:].isdigit() else 0)

    def log(self) -> str:
        """The end of the last call's log."""
        try:
            text = (self.path / "log.txt").read_text(errors="replace")
        except OSError:
            return ""
        return text[-LOG_CHARACTERS:]


@cache
def workspace() -> Workspace:
    """This process's working directory for planner calls."""
    return Workspace()


def close() -> None:
    """End this process's fork servers and remove its working directory, as
    happens at exit (for a process that exits without running finalizers)."""
    for found in _servers.values():
        found.stop()
    _servers.clear()
    workspace().remove()


def solve(
    toolchain: Toolchain,
    domain: DomainText,
    problem: str,
    *,
    search: str,
    translate_options: Sequence[str],
    memory_limit_mb: int,
    seconds: float,
) -> SearchResult:
    """Translate and search ``problem`` of ``domain`` with search configuration
    ``search`` (``eager(tiebreaking([ff(),g()]))``), bounded by
    ``memory_limit_mb`` (the address space of the translator and, separately,
    of the search) and by ``seconds`` (CPU time of both together, and wall time)."""
    files = workspace()
    domain_file, problem_file = files.prepare(domain.text, problem)
    request = {
        "dir": str(files.path),
        "domain": domain_file,
        "problem": problem_file,
        "translate": list(translate_options),
        "search": ["--search", "".join(search.split())],
        "memory_mb": memory_limit_mb,
        "time_s": seconds,
    }
    try:
        reply = server(toolchain).run(request)
    except ServerLost as error:
        return SearchResult(Outcome.TIMEOUT if error.timed_out else Outcome.ERROR, log=f"{toolchain.name}: {error}")
    plans = tuple(read_plan(domain, path.read_text()) for path in files.plans())
    outcome = _outcome(int(reply["code"]), bool(reply["killed_for_time"]), float(reply["cpu_s"]), seconds, bool(plans))
    return SearchResult(outcome, plans, files.log())
