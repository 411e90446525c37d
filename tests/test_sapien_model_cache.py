"""The disk cache of SAPIEN's parse of a robot URDF: the articulation builder a warm
process rebuilds equals the one SAPIEN's URDF loader makes, in every record, without
importing that loader, and a bad entry is replaced."""

from __future__ import annotations

import dataclasses
import os
import pickle
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
import sapien
import sapien.physx as physx
from sapien.wrapper.articulation_builder import ArticulationBuilder, LinkBuilder
from tampkit_plugins.sapien_sim import urdf
from tampkit_plugins.sapien_sim.urdf import robot_model, stripped_urdf

from tampkit import disk_cache
from tampkit.errors import InputError
from tampkit.resources import robots_dir

ROBOTS = [robots_dir() / "kuka_kr5" / "kr5_sixx_r850.urdf", robots_dir() / "justin" / "justin.urdf"]


@pytest.fixture
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[Path]:
    """A fresh cache directory, and no models remembered in this process."""
    directory = tmp_path / "cache"
    monkeypatch.setenv(disk_cache.CACHE_VARIABLE, str(directory))
    urdf._parse_model.cache_clear()
    yield directory
    urdf._parse_model.cache_clear()


def _entries(cache: Path) -> list[Path]:
    return sorted((cache / "sapien-models").glob("*.pickle"))


def _plain(value: object) -> object:
    """``value`` as nested plain values that compare equal only where the originals'
    contents and types agree (a link builder stands for its index)."""
    if isinstance(value, sapien.Pose):
        return ("Pose", value.p.tolist(), value.q.tolist())
    if isinstance(value, np.ndarray):
        return ("ndarray", str(value.dtype), value.tolist())
    if isinstance(value, physx.PhysxMaterial):
        default = value is physx.get_default_material()
        return ("material", default, value.static_friction, value.dynamic_friction, value.restitution)
    if isinstance(value, LinkBuilder):
        return ("link", value.index)
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return (type(value).__name__, {f.name: _plain(getattr(value, f.name)) for f in dataclasses.fields(value)})
    if isinstance(value, list | tuple):
        return (type(value).__name__, [_plain(v) for v in value])
    if isinstance(value, dict):
        return ("dict", {k: _plain(v) for k, v in value.items()})
    return (type(value).__name__, value)


def _canonical(builder: ArticulationBuilder) -> object:
    """Every attribute of ``builder`` and of each of its link builders, as plain values."""
    return (
        {name: _plain(value) for name, value in vars(builder).items()},
        [{name: _plain(value) for name, value in vars(link).items()} for link in builder.link_builders],
    )


@pytest.mark.parametrize("path", ROBOTS, ids=lambda p: p.stem)
def test_the_rebuilt_builder_equals_the_loaders_in_every_record(path: Path) -> None:
    loaded = urdf._load_builder(path, stripped_urdf(path))
    stored = pickle.loads(pickle.dumps(urdf._BuilderDescription.of(loaded)))
    assert _canonical(stored.rebuild()) == _canonical(loaded)


def test_a_warm_process_rebuilds_the_model_without_sapiens_urdf_loader(cache: Path) -> None:
    cold = [urdf._BuilderDescription.of(robot_model(path)._builder) for path in ROBOTS]
    assert len(_entries(cache)) == len(ROBOTS)
    probe = (
        "import sys, pickle\nfrom pathlib import Path\n"
        "from tampkit_plugins.sapien_sim.urdf import _BuilderDescription, robot_model\n"
        f"models = [robot_model(Path(p)) for p in {[str(path) for path in ROBOTS]!r}]\n"
        "loaded = {'sapien.wrapper.urdf_loader', 'trimesh', 'networkx', 'lxml.etree'} & set(sys.modules)\n"
        "assert not loaded, sorted(loaded)\n"
        "sys.stdout.buffer.write(pickle.dumps([_BuilderDescription.of(m._builder) for m in models]))\n"
    )
    env = {**os.environ, disk_cache.CACHE_VARIABLE: str(cache)}
    warm = subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, timeout=120)
    assert warm.returncode == 0, warm.stderr.decode()
    assert pickle.loads(warm.stdout) == cold
    assert len(_entries(cache)) == len(ROBOTS)


def test_a_corrupt_entry_is_ignored_and_rewritten(cache: Path) -> None:
    path = ROBOTS[0]
    parsed = _canonical(robot_model(path)._builder)
    (entry,) = _entries(cache)
    for garbage in (b"", b"not a pickle", pickle.dumps(("another key", 1)), pickle.dumps(42)):
        entry.write_bytes(garbage)
        urdf._parse_model.cache_clear()
        assert _canonical(robot_model(path)._builder) == parsed
        assert entry.read_bytes() != garbage
    assert _entries(cache) == [entry]
    assert not list(entry.parent.glob(".*")), "no temporary file is left behind"


def test_a_urdf_sapien_cannot_build_is_bad_input_and_not_cached(cache: Path, tmp_path: Path) -> None:
    two_roots = tmp_path / "two_roots.urdf"
    two_roots.write_text("<robot name='x'><link name='a'/><link name='b'/></robot>")
    with pytest.raises(InputError, match=r"two_roots\.urdf: SAPIEN could not build"):
        robot_model(two_roots)
    assert not _entries(cache)
