"""What the planner client and the planner worker say to each other.

Every message travels as a frame: its length (4 bytes, big-endian) and then
the message pickled. The client sends ``(seq, message)`` with ``seq``
counting up; the worker answers each :class:`Open` and :class:`Plan` with a
:class:`Reply` carrying the same ``seq``, in order, and :class:`Close` with
nothing. The messages hold only plain frozen dataclasses of
:mod:`tampkit.components` and :mod:`tampkit.model` (no planner library is
needed to read them), so the client never imports unified-planning.
"""

from __future__ import annotations

import os
import pickle
import select
import struct
import time
from dataclasses import dataclass
from typing import IO, Any

from tampkit.components import SymbolicPlanRequest, SymbolicPlanResult, SymbolicProblem

WORKSPACE_VARIABLE = "TAMPKIT_FD_WORKSPACE"
"""The directory a planner worker's calls write their files in, made (and
removed, however the worker ends) by the process that starts the worker."""

_LENGTH = struct.Struct(">I")


@dataclass(frozen=True)
class Open:
    """Starts session ``session``: a planner made by ``factory``
    (``module:Class``) with ``params`` and the scene's ``movable`` objects.
    ``check``, if given, is checked against the domain at once."""

    session: int
    factory: str
    params: Any
    movable: frozenset[str]
    check: SymbolicProblem | None = None


@dataclass(frozen=True)
class Plan:
    """Asks session ``session`` for a plan."""

    session: int
    request: SymbolicPlanRequest


@dataclass(frozen=True)
class Close:
    """Ends session ``session`` (its planner is dropped)."""

    session: int


@dataclass(frozen=True)
class Reply:
    """The answer to message ``seq``: for a :class:`Plan` its ``result``;
    ``bad_input``, the message of the :class:`tampkit.errors.InputError` the
    open's check or the plan raised; ``error``, an exception the planner
    should not have raised, with its ``traceback``."""

    seq: int
    result: SymbolicPlanResult | None = None
    bad_input: str | None = None
    error: str | None = None
    traceback: str = ""


def frame(message: Any) -> bytes:
    """``message`` as a frame."""
    body = pickle.dumps(message, protocol=pickle.HIGHEST_PROTOCOL)
    return _LENGTH.pack(len(body)) + body


def read(stream: IO[bytes]) -> Any | None:
    """The next message from a blocking ``stream``; ``None`` at its end."""
    head = stream.read(_LENGTH.size)
    if len(head) < _LENGTH.size:
        return None
    (length,) = _LENGTH.unpack(head)
    body = stream.read(length)
    if len(body) < length:
        return None
    return pickle.loads(body)


class FrameReader:
    """Reads messages from a pipe without blocking past a deadline."""

    def __init__(self, fd: int) -> None:
        self._fd = fd
        self._buffer = bytearray()

    def read(self, deadline: float) -> Any:
        """The next message; :class:`TimeoutError` if it is not complete by
        ``deadline`` (``time.monotonic``), :class:`EOFError` if the pipe closes first."""
        while True:
            if len(self._buffer) >= _LENGTH.size:
                (length,) = _LENGTH.unpack_from(self._buffer)
                end = _LENGTH.size + length
                if len(self._buffer) >= end:
                    body = bytes(self._buffer[_LENGTH.size : end])
                    del self._buffer[:end]
                    return pickle.loads(body)
            remaining = deadline - time.monotonic()
            if remaining <= 0 or not select.select([self._fd], [], [], remaining)[0]:
                raise TimeoutError
            chunk = os.read(self._fd, 1 << 16)
            if not chunk:
                raise EOFError
            self._buffer += chunk


def write(fd: int, data: bytes, deadline: float) -> None:
    """Write all of ``data`` to the pipe ``fd`` (non-blocking) by ``deadline``;
    :class:`TimeoutError` if the reader does not take it in time,
    :class:`BrokenPipeError` if it has gone."""
    view = memoryview(data)
    while view:
        remaining = deadline - time.monotonic()
        if remaining <= 0 or not select.select([], [fd], [], remaining)[1]:
            raise TimeoutError
        try:
            view = view[os.write(fd, view) :]
        except BlockingIOError:
            continue
