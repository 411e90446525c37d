"""Helper processes a plugin starts for a whole tampkit process (a planner worker,
a report worker, fork servers): starting one on a module, and ending it."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Mapping
from contextlib import suppress
from typing import IO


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


def stop_own_process(process: subprocess.Popen[bytes], owner: int, grace: float) -> None:
    """:func:`stop_process`, unless this is a fork of ``owner``, the process that started it."""
    if owner == os.getpid():
        stop_process(process, grace)
