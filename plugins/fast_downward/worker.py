"""The planner worker: ``python -m tampkit_plugins.fast_downward.worker``.

It reads messages (:mod:`tampkit_plugins.fast_downward.protocol`) on stdin
and writes the replies on stdout; nothing else may write there, so anything
printed goes to stderr. Each :class:`~tampkit_plugins.fast_downward.protocol.Open`
makes a planner for a session (a run's planner in the main process), and
each :class:`~tampkit_plugins.fast_downward.protocol.Plan` is answered by
that session's planner. Sessions share what this process has read or
started: the parsed domains, the written domain files and the fork servers.
The worker ends when stdin closes, and its fork servers with it; it removes
its working directory and exits without the interpreter's teardown, for
which the main process would wait at its own exit.
"""

from __future__ import annotations

import importlib
import os
import sys
import traceback
from typing import Any

from tampkit_plugins.fast_downward.protocol import Close, Open, Plan, Reply, frame, read

from tampkit.errors import InputError


def _factory(name: str) -> Any:
    """The class ``module:Class`` names (a planner of the tampkit plugins)."""
    module, _, attribute = name.partition(":")
    if not module.startswith("tampkit_plugins."):
        raise ValueError(f"not a tampkit planner: {name!r}")
    return getattr(importlib.import_module(module), attribute)


def _answer(seq: int, message: Open | Plan, sessions: dict[int, Any]) -> Reply:
    """The reply to ``message``; bad input and unexpected exceptions become replies too."""
    try:
        if isinstance(message, Open):
            planner = _factory(message.factory)(message.params, message.movable)
            sessions[message.session] = planner
            if message.check is not None:
                planner.check(message.check)
            return Reply(seq)
        return Reply(seq, result=sessions[message.session].plan(message.request))
    except InputError as error:
        return Reply(seq, bad_input=str(error))
    except Exception as error:
        return Reply(seq, error=f"{type(error).__name__}: {error}", traceback=traceback.format_exc())


def _framed(reply: Reply) -> bytes:
    """``reply`` as a frame, or an error reply if it cannot be sent."""
    try:
        return frame(reply)
    except Exception as error:
        return frame(Reply(reply.seq, error=f"the reply could not be sent: {error}", traceback=traceback.format_exc()))


def serve() -> None:
    """Answer messages until stdin closes; then end the fork servers and remove the working directory."""
    replies = os.fdopen(os.dup(sys.stdout.fileno()), "wb")
    os.dup2(sys.stderr.fileno(), sys.stdout.fileno())
    from tampkit_plugins.fast_downward import downward, planning  # noqa: F401  (the libraries, before the first message)

    sessions: dict[int, Any] = {}
    while (received := read(sys.stdin.buffer)) is not None:
        seq, message = received
        if isinstance(message, Close):
            sessions.pop(message.session, None)
            continue
        replies.write(_framed(_answer(seq, message, sessions)))
        replies.flush()
    downward.close()


if __name__ == "__main__":
    serve()
    os._exit(0)  # the interpreter's teardown would keep the main process waiting at its exit for 0.2 s
