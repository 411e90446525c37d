"""A small on-disk cache of parsed inputs, shared by processes.

An entry is a pickle named by a digest of everything its value was made from
(:func:`content_key`), under :func:`cache_dir`. Entries are written whole or
not at all; one that cannot be read back whole, or holds something else, is
treated as missing, and a cache that cannot be written only costs the next
process the work again. Only the standard library is imported here.
"""

from __future__ import annotations

import hashlib
import os
import pickle
import tempfile
from collections.abc import Iterable
from pathlib import Path
from typing import TypeVar

CACHE_VARIABLE = "TAMPKIT_CACHE_DIR"
"""The environment variable that moves the cache."""

T = TypeVar("T")


def cache_dir() -> Path:
    """Where cached values are kept between processes: ``$TAMPKIT_CACHE_DIR``,
    else ``$XDG_CACHE_HOME/tampkit``, else ``~/.cache/tampkit``."""
    given = os.environ.get(CACHE_VARIABLE)
    if given:
        return Path(given).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "tampkit"


def content_key(salt: str, files: Iterable[Path]) -> str:
    """A digest of ``salt`` and of each file in ``files``, its resolved path and its bytes.

    Raises :class:`OSError` when a file cannot be read."""
    digest = hashlib.sha256(f"{salt}\0".encode())
    for path in files:
        digest.update(f"\0{path.resolve()}\0".encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def _entry(kind: str, key: str) -> Path:
    return cache_dir() / kind / f"{key}.pickle"


def read(kind: str, key: str, expected: type[T]) -> T | None:
    """The value stored as ``kind`` under ``key``; ``None`` when there is none, or
    the entry is unreadable, was stored under another key or is not an ``expected``."""
    try:
        with _entry(kind, key).open("rb") as handle:
            stored_key, value = pickle.load(handle)
    except Exception:  # a missing, truncated or foreign entry: any of a dozen error types
        return None
    if stored_key != key or not isinstance(value, expected):
        return None
    return value


def write(kind: str, key: str, value: object) -> None:
    """Store ``value`` as ``kind`` under ``key``, replacing any entry there."""
    _write_atomically(_entry(kind, key), pickle.dumps((key, value), protocol=pickle.HIGHEST_PROTOCOL))


def _write_atomically(path: Path, data: bytes) -> None:
    """Write ``path`` whole or not at all (readers in other processes never see
    half a file); an unwritable place is left as it is."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    except OSError:
        return
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(data)
        os.replace(temporary, path)
    except OSError:
        Path(temporary).unlink(missing_ok=True)
