"""Loading a robot's URDF into a physics-only SAPIEN scene.

SAPIEN's loader needs a render device for ``<visual>`` elements, so they are
stripped first; mesh paths are made absolute so the stripped copy can live
in a temporary directory. A URDF is parsed once per process (per file
version); every simulation builds a fresh articulation from the parsed
model, with the joints its plan does not move locked.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import math
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import sapien
import sapien.physx as physx
from sapien.wrapper.articulation_builder import ArticulationBuilder, JointRecord

from tampkit.errors import InputError

_REVOLUTE = ("revolute", "revolute_unwrapped", "continuous")


@dataclass(frozen=True)
class Mimic:
    """A joint coupled to another: its position is ``multiplier * leader + offset``."""

    joint: str
    leader: str
    multiplier: float
    offset: float


def mimic_joints(path: Path) -> tuple[Mimic, ...]:
    """The ``<mimic>`` couplings of the URDF at ``path`` (SAPIEN's loader ignores them).

    Raises :class:`InputError` naming the file and joint when one is malformed.
    """
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as error:
        raise InputError(f"robot URDF {path}: {error}") from error
    couplings = []
    for joint in root.iter("joint"):
        element = joint.find("mimic")
        if element is None:
            continue
        name, leader = joint.get("name", ""), element.get("joint")
        if not leader:
            raise InputError(f"robot URDF {path}: joint {name!r}: <mimic> names no joint")
        try:
            multiplier = float(element.get("multiplier", "1"))
            offset = float(element.get("offset", "0"))
        except ValueError as error:
            raise InputError(f"robot URDF {path}: joint {name!r}: bad <mimic> number: {error}") from error
        couplings.append(Mimic(name, leader, multiplier, offset))
    return tuple(couplings)


def stripped_urdf(path: Path) -> str:
    """The URDF at ``path`` without ``<visual>`` elements and with absolute mesh paths.

    Raises :class:`InputError` naming the file when it does not parse.
    """
    try:
        tree = ET.parse(path)
    except (OSError, ET.ParseError) as error:
        raise InputError(f"robot URDF {path}: {error}") from error
    root = tree.getroot()
    for link in root.iter("link"):
        for visual in link.findall("visual"):
            link.remove(visual)
    for mesh in root.iter("mesh"):
        filename = mesh.get("filename", "")
        if filename.startswith("package://"):
            raise InputError(f"robot URDF {path}: mesh {filename!r} uses package://; give a path relative to the URDF")
        mesh_path = Path(filename.removeprefix("file://"))
        if not mesh_path.is_absolute():
            mesh_path = path.parent / mesh_path
        if not mesh_path.exists():
            raise InputError(f"robot URDF {path}: mesh file {filename!r} not found")
        mesh.set("filename", str(mesh_path.resolve()))
    return ET.tostring(root, encoding="unicode")


@dataclass(frozen=True)
class RobotModel:
    """A robot's URDF as SAPIEN parsed it: its moving joints with their limits,
    its links, its ``<mimic>`` couplings, and the links the URDF fixes to the root."""

    path: Path
    limits: Mapping[str, tuple[float, float]]
    links: frozenset[str]
    mimics: tuple[Mimic, ...]
    mounted: frozenset[str]
    _builder: ArticulationBuilder

    def build(self, scene: sapien.Scene, locked: Mapping[str, float]) -> physx.PhysxArticulation:
        """A new articulation in ``scene``, its root fixed, every joint named in
        ``locked`` welded at the given position (a coupling of a locked joint is dropped)."""
        builder = ArticulationBuilder().set_scene(scene)
        for link in self._builder.link_builders:
            copied = copy.copy(link)
            if link.joint_record.name in locked:
                copied.joint_record = _welded(link.joint_record, locked[link.joint_record.name])
            builder.link_builders.append(copied)
        builder.mimic_joint_records = [
            m for m in self._builder.mimic_joint_records if m.joint not in locked and m.mimic not in locked
        ]
        return builder.build(fix_root_link=True)


def _welded(record: JointRecord, position: float) -> JointRecord:
    """A fixed joint that holds the child where ``record`` puts it at ``position``.

    SAPIEN's joint frames move along (prismatic) or about (revolute) their x axis."""
    if record.joint_type in _REVOLUTE:
        half = position / 2
        motion = sapien.Pose(q=[math.cos(half), math.sin(half), 0.0, 0.0])
    else:
        motion = sapien.Pose(p=[position, 0.0, 0.0])
    return dataclasses.replace(record, joint_type="fixed", limits=[], pose_in_parent=record.pose_in_parent * motion)


def robot_model(path: Path) -> RobotModel:
    """The parsed model of the URDF at ``path``, parsed again only when the file changes.

    Raises :class:`InputError` naming the file when it does not parse or holds no articulation.
    """
    try:
        stat = path.stat()
    except OSError as error:
        raise InputError(f"robot URDF {path}: {error}") from error
    return _parse_model(path.resolve(), stat.st_mtime_ns, stat.st_size)


@functools.lru_cache(maxsize=8)
def _parse_model(path: Path, mtime_ns: int, size: int) -> RobotModel:
    del mtime_ns, size  # only the cache key
    with tempfile.TemporaryDirectory(prefix="tampkit-urdf-") as folder:
        stripped = Path(folder) / path.name
        stripped.write_text(stripped_urdf(path))
        loader = sapien.Scene([physx.PhysxCpuSystem()]).create_urdf_loader()
        loader.fix_root_link = True
        try:
            builder = loader.load_file_as_articulation_builder(str(stripped))
        except Exception as error:
            raise InputError(f"robot URDF {path}: SAPIEN could not build an articulation from it: {error}") from error
    builder.scene = None
    records = {link.name: link.joint_record for link in builder.link_builders}
    limits = {
        r.name: (float(r.limits[0][0]), float(r.limits[0][1])) for r in records.values() if r.joint_type != "fixed"
    }
    mounted = {builder.link_builders[0].name}
    for link in builder.link_builders[1:]:
        if link.joint_record.joint_type == "fixed" and link.parent.name in mounted:
            mounted.add(link.name)
    return RobotModel(path, limits, frozenset(records), mimic_joints(path), frozenset(mounted), builder)
