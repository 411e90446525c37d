"""Loading a robot's URDF into a physics-only SAPIEN scene.

SAPIEN's loader needs a render device for ``<visual>`` elements, so they are
stripped first; mesh paths are made absolute so the stripped copy can live
in a temporary directory. A URDF is parsed once per process (per file
version); every simulation builds a fresh articulation from the parsed
model, with the joints its plan does not move welded. PhysX spends its
articulation work per link, so every link held by a fixed (or welded) joint
is merged into the nearest ancestor that moves: its shapes join that link's,
and :class:`BuiltRobot` still finds it by name.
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
from sapien.wrapper.articulation_builder import ArticulationBuilder, JointRecord, LinkBuilder
from tampkit_plugins.sapien_sim.inertia import Inertial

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

    def build(self, scene: sapien.Scene, locked: Mapping[str, float], base: sapien.Pose) -> BuiltRobot:
        """A new articulation in ``scene``, its root fixed at ``base``, every joint
        named in ``locked`` welded at the given position (a coupling of a locked
        joint is dropped) and every link without a moving joint merged into its parent."""
        builder = ArticulationBuilder().set_scene(scene)
        merged = _MergedLinks(locked)
        for link in self._builder.link_builders:
            merged.add(link)
        builder.link_builders = merged.kept
        builder.mimic_joint_records = [
            m for m in self._builder.mimic_joint_records if m.joint not in locked and m.mimic not in locked
        ]
        articulation = builder.build(fix_root_link=True)
        articulation.set_root_pose(base)
        bodies = {body.name: body for body in articulation.links}
        frames = {name: (bodies[owner.name], offset) for name, (owner, offset) in merged.owners.items()}
        shapes = {}
        for owner in merged.kept:
            shapes.update(zip(bodies[owner.name].collision_shapes, merged.shape_links[owner.name], strict=True))
        return BuiltRobot(articulation, frames, shapes)


class _MergedLinks:
    """The link builders of an articulation in which every link held by a
    fixed joint (or one in ``locked``, welded there) is part of its parent,
    its shapes and mass with it. A link is kept apart only where the masses
    cannot be summed (one given by the URDF, the other left to PhysX)."""

    def __init__(self, locked: Mapping[str, float]) -> None:
        self._locked = locked
        self.kept: list[LinkBuilder] = []
        self.owners: dict[str, tuple[LinkBuilder, sapien.Pose]] = {}
        """Each URDF link's kept builder and its pose in that builder's frame."""
        self.shape_links: dict[str, list[str]] = {}
        """For each kept builder, the URDF link of each of its collision shapes, in order."""
        self._inertials: dict[str, Inertial | None] = {}

    def add(self, link: LinkBuilder) -> None:
        """Add ``link``, whose parent was added before it."""
        record = link.joint_record
        if record.name in self._locked:
            record = _welded(record, self._locked[record.name])
        if link.parent is not None and record.joint_type == "fixed" and self._merge(link, record):
            return
        kept = copy.copy(link)
        kept.index, kept.joint_record = len(self.kept), record
        kept.collision_records = list(link.collision_records)
        if link.parent is not None:
            kept.parent, offset = self.owners[link.parent.name]
            kept.joint_record = dataclasses.replace(record, pose_in_parent=offset * record.pose_in_parent)
        self.kept.append(kept)
        self.owners[link.name] = (kept, sapien.Pose())
        self.shape_links[link.name] = [link.name] * len(link.collision_records)
        self._inertials[link.name] = Inertial.of(link, sapien.Pose())

    def _merge(self, link: LinkBuilder, record: JointRecord) -> bool:
        """Merge ``link`` into its parent's kept builder; ``False`` where their masses cannot be summed."""
        owner, offset = self.owners[link.parent.name]
        in_owner = offset * record.pose_in_parent * record.pose_in_child.inv()
        mine, theirs = Inertial.of(link, in_owner), self._inertials[owner.name]
        if (mine is None) != (theirs is None):
            return False
        if mine is not None and theirs is not None:
            total = theirs + mine
            total.apply(owner)
            self._inertials[owner.name] = total
        owner.collision_records.extend(dataclasses.replace(r, pose=in_owner * r.pose) for r in link.collision_records)
        self.shape_links[owner.name].extend([link.name] * len(link.collision_records))
        self.owners[link.name] = (owner, in_owner)
        return True


@dataclass(frozen=True)
class BuiltRobot:
    """An articulation built from a :class:`RobotModel`, and where each URDF
    link ended up: on which articulation link, at which offset from it, and
    which collision shapes are its own."""

    articulation: physx.PhysxArticulation
    frames: Mapping[str, tuple[physx.PhysxArticulationLinkComponent, sapien.Pose]]
    shape_links: Mapping[physx.PhysxCollisionShape, str]

    def pose(self, link: str) -> sapien.Pose:
        """The world pose of the URDF link ``link``."""
        body, offset = self.frames[link]
        return body.entity_pose * offset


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
