"""Suite-wide setup: the tests and the tampkit processes they start keep their
caches (parsed robot models) in one temporary directory, not the user's."""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import pytest

from tampkit.disk_cache import CACHE_VARIABLE


@pytest.fixture(scope="session", autouse=True)
def private_cache_dir(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """``TAMPKIT_CACHE_DIR`` for the whole session, subprocesses included."""
    directory = tmp_path_factory.mktemp("tampkit-cache")
    previous = os.environ.get(CACHE_VARIABLE)
    os.environ[CACHE_VARIABLE] = str(directory)
    yield directory
    if previous is None:
        del os.environ[CACHE_VARIABLE]
    else:
        os.environ[CACHE_VARIABLE] = previous
