"""The disk cache of parsed robot models: warm processes skip yourdfpy and trimesh,
any change to the URDF or a mesh it names is seen, and a bad entry is replaced."""

from __future__ import annotations

import os
import pickle
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from tampkit_plugins.ompl import robot_model
from tampkit_plugins.ompl.robot_model import RobotModel, load_robot_model

from tampkit.disk_cache import CACHE_VARIABLE, cache_dir
from tampkit.resources import robots_dir

KUKA = robots_dir() / "kuka_kr5" / "kr5_sixx_r850.urdf"
TRIANGLE = "v 0 0 0\nv {x} 0 0\nv 0 0.1 0\nf 1 2 3\n"


@pytest.fixture
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A fresh cache directory, and no models remembered in this process."""
    directory = tmp_path / "cache"
    monkeypatch.setenv(CACHE_VARIABLE, str(directory))
    monkeypatch.setattr(robot_model, "_MODELS", {})
    return directory


def _entries(cache: Path) -> list[Path]:
    return sorted((cache / "robot-models").glob("*.pickle"))


def _load_fresh(urdf: Path) -> RobotModel:
    """Load as a new process would: from the disk cache, not this process's memory."""
    robot_model._MODELS.clear()
    return load_robot_model(urdf)


def _same(a: RobotModel, b: RobotModel) -> bool:
    return pickle.dumps(a) == pickle.dumps(b)


def _meshy_urdf(directory: Path, x: float) -> Path:
    """A one-link URDF whose collision shape is a mesh file next to it."""
    (directory / "parts").mkdir(exist_ok=True)
    (directory / "parts" / "plate.obj").write_text(TRIANGLE.format(x=x))
    urdf = directory / "meshy.urdf"
    urdf.write_text(
        "<robot name='m'><link name='base'><collision><geometry><mesh filename='parts/plate.obj'/></geometry>"
        "</collision></link></robot>"
    )
    return urdf


def test_the_cache_lives_where_the_environment_says(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.delenv(CACHE_VARIABLE, raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache_dir() == tmp_path / "xdg" / "tampkit"
    monkeypatch.delenv("XDG_CACHE_HOME")
    assert cache_dir() == Path.home() / ".cache" / "tampkit"
    monkeypatch.setenv(CACHE_VARIABLE, str(tmp_path / "mine"))
    assert cache_dir() == tmp_path / "mine"


def test_a_warm_process_reads_the_same_model_without_yourdfpy_or_trimesh(cache: Path) -> None:
    parsed = load_robot_model(KUKA)
    assert len(_entries(cache)) == 1
    probe = (
        "import sys; from pathlib import Path; import pickle\n"
        "from tampkit_plugins.ompl.robot_model import load_robot_model\n"
        f"model = load_robot_model(Path({str(KUKA)!r}))\n"
        "assert not {'yourdfpy', 'trimesh', 'lxml.etree'} & set(sys.modules), sorted(sys.modules)\n"
        "sys.stdout.buffer.write(pickle.dumps(model))\n"
    )
    env = {**os.environ, CACHE_VARIABLE: str(cache)}
    warm = subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, timeout=120)
    assert warm.returncode == 0, warm.stderr.decode()
    assert _same(pickle.loads(warm.stdout), parsed)
    assert len(_entries(cache)) == 1


def test_a_changed_mesh_or_urdf_is_parsed_again(cache: Path, tmp_path: Path) -> None:
    urdf = _meshy_urdf(tmp_path, x=0.1)
    first = load_robot_model(urdf)
    assert _same(_load_fresh(urdf), first)
    _meshy_urdf(tmp_path, x=0.3)
    wider = _load_fresh(urdf)
    np.testing.assert_allclose(wider.shapes["base"][0].vertices[:, 0].max(), 0.3)
    urdf.write_text(urdf.read_text().replace("name='base'", "name='plate'"))
    assert list(_load_fresh(urdf).shapes) == ["plate"]
    assert len(_entries(cache)) == 3


def test_a_corrupt_entry_is_ignored_and_rewritten(cache: Path) -> None:
    parsed = load_robot_model(KUKA)
    (entry,) = _entries(cache)
    for garbage in (b"", b"not a pickle", pickle.dumps(("another key", parsed)), pickle.dumps(42)):
        entry.write_bytes(garbage)
        assert _same(_load_fresh(KUKA), parsed)
        assert entry.read_bytes() != garbage
    assert _entries(cache) == [entry]
    assert not list(entry.parent.glob(".*")), "no temporary file is left behind"


def test_an_unwritable_cache_only_costs_the_parse(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    blocker = tmp_path / "a file"
    blocker.write_text("in the way of the cache directory")
    monkeypatch.setenv(CACHE_VARIABLE, str(blocker))
    monkeypatch.setattr(robot_model, "_MODELS", {})
    assert _same(load_robot_model(KUKA), _load_fresh(KUKA))
    assert blocker.read_text() == "in the way of the cache directory"
