"""A fork server for Fast Downward: a small process with the translator imported.

Run as ``python -I -S forkserver.py BIN_DIR TRANSLATOR``, where ``BIN_DIR``
holds the ``downward`` search binary and the translator package
``TRANSLATOR`` (``fast_downward.translate`` in up-fast-downward, ``translate``
in up-symk). It reads one JSON request per line on stdin and answers one JSON
line on stdout. For each request it forks a child that, in the request's
directory, sets the memory bound (address space) and the time bound (CPU
seconds), translates the request's domain and problem files to
``output.sas`` in-process, and replaces itself with the search binary, which
writes ``sas_plan`` (SymK: ``sas_plan.1``, ``sas_plan.2``, ...); the output of
both goes to ``log.txt``. The server waits for the child at most the
time bound in wall-clock time (then kills it: the CPU bound, whole seconds,
is a backstop) and answers with the child's exit
``code`` (negative: the signal that ended it), ``killed_for_time`` and the CPU
seconds it used, ``cpu_s``. The exit codes are Fast Downward's (20/22 out of
memory, 21/23 out of time, 10-12 unsolvable, 31 bad input).

The server imports nothing of tampkit or unified-planning, so that it starts
in well under 0.1 s, and each child starts from its pristine state (the
translator keeps global options). It ends when stdin closes.
"""

from __future__ import annotations

import errno
import importlib
import json
import math
import os
import resource
import select
import signal
import sys
import traceback
from typing import Any

TRANSLATE_CRITICAL_ERROR = 30
TRANSLATE_INPUT_ERROR = 31
TRANSLATE_OUT_OF_MEMORY = 20
TRANSLATE_OUT_OF_TIME = 21
SEARCH_OUT_OF_MEMORY = 22
SEARCH_CRITICAL_ERROR = 32


def _out_of_time(signum: int, frame: Any) -> None:
    os._exit(TRANSLATE_OUT_OF_TIME)


def _child(request: dict[str, Any], downward: str, translator: str) -> None:
    """Translate and search for ``request``; never returns."""
    code = TRANSLATE_CRITICAL_ERROR
    try:
        os.chdir(request["dir"])
        log = os.open("log.txt", os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        os.dup2(log, 1)
        os.dup2(log, 2)
        memory = int(request["memory_mb"]) * 1024 * 1024
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
        seconds = max(1, math.ceil(float(request["time_s"])))
        resource.setrlimit(resource.RLIMIT_CPU, (seconds, seconds + 1))
        signal.signal(signal.SIGXCPU, _out_of_time)
        code = _translate(translator, [request["domain"], request["problem"], *request["translate"]])
        if code == 0:
            sys.stdout.flush()
            sas = os.open("output.sas", os.O_RDONLY)
            os.dup2(sas, 0)
            signal.signal(signal.SIGXCPU, signal.SIG_DFL)
            code = _search(downward, request["search"])
    except MemoryError:
        code = TRANSLATE_OUT_OF_MEMORY
    except BaseException:
        traceback.print_exc()
    finally:
        sys.stdout.flush()
        os._exit(code)


def _search(downward: str, options: list[str]) -> int:
    """Replace this process with the search binary; an exit code if that fails."""
    try:
        os.execv(downward, [downward, *options, "--internal-plan-file", "sas_plan"])
    except OSError as error:
        print(f"cannot start {downward}: {error}")
        return SEARCH_OUT_OF_MEMORY if error.errno == errno.ENOMEM else SEARCH_CRITICAL_ERROR


def _translate(translator: str, arguments: list[str]) -> int:
    """The translator on files of the working directory (``arguments``: the
    domain, the problem and options); its exit code."""
    main = importlib.import_module(f"{translator}.main").main
    pddl_parser = importlib.import_module(f"{translator}.pddl_parser")
    importlib.import_module(f"{translator}.options").set_options([*arguments, "--sas-file", "output.sas"])
    emergency_memory = b"x" * 10**6
    try:
        main()
    except MemoryError:
        del emergency_memory
        print("Translator ran out of memory")
        return TRANSLATE_OUT_OF_MEMORY
    except pddl_parser.ParseError as error:
        print(error)
        return TRANSLATE_INPUT_ERROR
    except SystemExit as error:
        return error.code if isinstance(error.code, int) else TRANSLATE_CRITICAL_ERROR
    return 0


def _wait(pid: int, seconds: float) -> dict[str, Any]:
    """Wait for child ``pid`` at most ``seconds`` (then kill it); how it ended."""
    killed = False
    pidfd = os.pidfd_open(pid)
    try:
        ready, _, _ = select.select([pidfd], [], [], seconds)
        if not ready:
            os.kill(pid, signal.SIGKILL)
            killed = True
    finally:
        os.close(pidfd)
    _, status, usage = os.wait4(pid, 0)
    return {
        "code": os.waitstatus_to_exitcode(status),
        "killed_for_time": killed,
        "cpu_s": usage.ru_utime + usage.ru_stime,
    }


def serve(bin_dir: str, translator: str) -> None:
    """Answer requests from stdin until it closes."""
    sys.path.insert(0, bin_dir)
    importlib.import_module(f"{translator}.main")  # imported once, before forking

    downward = os.path.join(bin_dir, "downward")
    replies = os.fdopen(os.dup(1), "w")
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    replies.write(json.dumps({"ready": True}) + "\n")
    replies.flush()
    for line in sys.stdin:
        request = json.loads(line)
        pid = os.fork()
        if pid == 0:
            _child(request, downward, translator)
        reply = _wait(pid, float(request["time_s"]))
        replies.write(json.dumps(reply) + "\n")
        replies.flush()


if __name__ == "__main__":
    serve(sys.argv[1], sys.argv[2])
