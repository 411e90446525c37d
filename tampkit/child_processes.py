"""Helper processes a plugin starts for a whole tampkit process (a planner worker,
a report worker, fork servers): starting one on a module, and ending it."""

from __future__ import annotations

import os
import subprocess
import sys
from contextlib import suppress
from typing import IO


def start_module(module: str, stderr: IO[bytes], cwd: str | None = None) -> subprocess.Popen[bytes]:
    """``python -P -m module`` with the same interpreter, its stdin and stdout piped to this process."""
    return subprocess.Popen(
        [sys.executable, "-P", "-m", module],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=stderr,
        cwd=cwd,
    )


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
