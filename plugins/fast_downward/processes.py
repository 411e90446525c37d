"""Ending the helper processes the planners start (the worker, the fork servers)."""

from __future__ import annotations

import subprocess


def stop_process(process: subprocess.Popen[bytes], grace: float) -> None:
    """End ``process``: closing its stdin ends it; kill it if it has not ended after ``grace`` seconds."""
    if process.stdin is not None:
        process.stdin.close()
    try:
        process.wait(timeout=grace)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()
    if process.stdout is not None:
        process.stdout.close()
