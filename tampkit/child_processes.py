"""Helper processes a plugin starts for a whole tampkit process (a planner worker,
a report worker, fork servers): starting one on a module, keeping one per
process, and ending it."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import time
import weakref
from collections.abc import Callable, Mapping
from contextlib import suppress
from typing import IO, Generic, Protocol, TypeVar


def start_module(
    module: str,
    stderr: IO[bytes],
    cwd: str | None = None,
    *,
    own_group: bool = False,
    environment: Mapping[str, str] | None = None,
) -> subprocess.Popen[bytes]:
    """``python -P -m module`` with the same interpreter, its stdin and stdout
    piped to this process, and this process's environment plus ``environment``;
    with ``own_group``, in a process group of its own (its id the process's),
    which :func:`kill_group` ends with every process the helper started."""
    return subprocess.Popen(
        [sys.executable, "-P", "-m", module],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=stderr,
        cwd=cwd,
        process_group=0 if own_group else None,
        env={**os.environ, **environment} if environment else None,
    )


def kill_group(process: subprocess.Popen[bytes], grace: float = 0.0) -> None:
    """Give ``process`` (started with ``own_group``) up to ``grace`` seconds to
    end, then kill every process left in its group. It is not reaped meanwhile,
    so the group's id stays its own; one already reaped is left alone."""
    if process.returncode is not None:
        return
    deadline = time.monotonic() + grace
    while time.monotonic() < deadline:
        if os.waitid(os.P_PID, process.pid, os.WEXITED | os.WNOHANG | os.WNOWAIT) is not None:
            break
        time.sleep(0.01)
    with suppress(ProcessLookupError, PermissionError):
        os.killpg(process.pid, signal.SIGKILL)


def stop_process(process: subprocess.Popen[bytes], grace: float) -> None:
    """End ``process``: closing its stdin ends it; kill it if it has not ended after ``grace`` seconds."""
    if process.stdin is not None:
        with suppress(BrokenPipeError):
            process.stdin.close()
    try:
        process.wait(timeout=grace)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()
    if process.stdout is not None:
        process.stdout.close()


def _stop_helper(
    process: subprocess.Popen[bytes], owner: int, grace: float, cleanup: Callable[[], object] | None
) -> None:
    if owner == os.getpid():
        stop_process(process, grace)
        if cleanup is not None:
            cleanup()


class HelperProcess:
    """A helper process running ``python -P -m module`` (:func:`start_module`) for
    as long as this object lives: it is stopped (:func:`stop_process` with
    ``grace``, then ``cleanup``) when this is collected, when the interpreter
    exits, or by :meth:`stop`. A fork of the process that started it neither
    uses it (:attr:`alive` is false there) nor stops it. Its standard error
    goes to a temporary file, whose end :meth:`stderr_tail` reads."""

    def __init__(
        self,
        module: str,
        *,
        grace: float,
        cleanup: Callable[[], object] | None = None,
        cwd: str | None = None,
        own_group: bool = False,
        environment: Mapping[str, str] | None = None,
    ) -> None:
        self._stderr = tempfile.TemporaryFile()  # noqa: SIM115  (open as long as the process lives)
        self.process = start_module(module, self._stderr, cwd, own_group=own_group, environment=environment)
        self.owner = os.getpid()
        self._grace, self._cleanup = grace, cleanup
        self._finalizer = weakref.finalize(self, _stop_helper, self.process, self.owner, grace, cleanup)

    @property
    def alive(self) -> bool:
        """Whether the process runs (and belongs to this process, not to a fork of it)."""
        return self._finalizer.alive and self.owner == os.getpid() and self.process.poll() is None

    def stop(self, grace: float | None = None) -> None:
        """Stop the process now, giving it ``grace`` seconds (by default the one
        it was started with) to end; nothing if it has been stopped already."""
        if self._finalizer.detach() is not None:
            _stop_helper(self.process, self.owner, self._grace if grace is None else grace, self._cleanup)

    def how_it_ended(self) -> str:
        """How the process ended ("killed by SIGKILL", "exit status 1"), once it has been reaped."""
        code = self.process.returncode
        return f"killed by {signal.Signals(-code).name}" if code < 0 else f"exit status {code}"

    def stderr_tail(self, characters: int) -> str:
        """The last ``characters`` the process wrote to its standard error."""
        descriptor = self._stderr.fileno()  # shared with the process: read it without moving its offset
        size = os.fstat(descriptor).st_size
        return os.pread(descriptor, characters, max(0, size - characters)).decode(errors="replace")


class _Helper(Protocol):
    @property
    def alive(self) -> bool: ...


HelperT = TypeVar("HelperT", bound=_Helper)


class PerProcess(Generic[HelperT]):
    """This process's one helper: calling it returns :attr:`current`, started
    with ``start`` first if there is none yet or it is no longer alive (it
    ended, or this is a fork of the process that started it)."""

    def __init__(self, start: Callable[[], HelperT]) -> None:
        self._start = start
        self.current: HelperT | None = None

    def __call__(self) -> HelperT:
        """The helper, started first where there is none alive."""
        if self.current is None or not self.current.alive:
            self.current = self._start()
        return self.current
