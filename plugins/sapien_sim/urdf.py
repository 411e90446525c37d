"""Loading a robot's URDF into a physics-only SAPIEN scene.

SAPIEN's loader needs a render device for ``<visual>`` elements, so they are
stripped first; mesh paths are made absolute so the stripped copy can live
in a temporary directory. A URDF is parsed once per process (per file
version), and SAPIEN's parse is kept on disk (see :mod:`tampkit.disk_cache`)
so that later processes rebuild it without importing SAPIEN's URDF loader;
every simulation builds a fresh articulation from the parsed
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

import numpy as np
import sapien
import sapien.physx as physx
from sapien.wrapper.actor_builder import CollisionShapeRecord
from sapien.wrapper.articulation_builder import ArticulationBuilder, JointRecord, LinkBuilder, MimicJointRecord
from tampkit_plugins.sapien_sim.inertia import Inertial

from tampkit import disk_cache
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
        parents = {link.name: link.parent.name for link in self._builder.link_builders if link.parent is not None}
        return BuiltRobot(articulation, frames, shapes, parents)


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
    which collision shapes are its own; ``parents`` gives each URDF link's
    parent link in the URDF (the root has none)."""

    articulation: physx.PhysxArticulation
    frames: Mapping[str, tuple[physx.PhysxArticulationLinkComponent, sapien.Pose]]
    shape_links: Mapping[physx.PhysxCollisionShape, str]
    parents: Mapping[str, str]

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


_CACHE_KIND = "sapien-models"

_CACHE_FORMAT = 1
"""Part of every cache key: raise it when :class:`_BuilderDescription` changes in a
way the source digest of this module cannot see."""

_PlainPose = tuple[tuple[float, ...], tuple[float, ...]]


def _plain(pose: sapien.Pose) -> _PlainPose:
    return tuple(float(x) for x in pose.p), tuple(float(x) for x in pose.q)


def _pose(plain: _PlainPose) -> sapien.Pose:
    return sapien.Pose(p=list(plain[0]), q=list(plain[1]))


@dataclass(frozen=True)
class _ShapeDescription:
    """A collision record as SAPIEN's URDF loader set it: ``scale`` holds a box's half
    sizes or a mesh's scale, ``length`` a capsule's or cylinder's half length, and
    ``material`` is ``None`` for SAPIEN's default material."""

    type: str
    pose: _PlainPose
    scale: tuple[float, ...]
    radius: float
    length: float
    filename: str
    material: tuple[float, float, float] | None
    density: float
    patch_radius: float
    min_patch_radius: float
    is_trigger: bool
    decomposition: str
    decomposition_params: Mapping[str, object] | None

    @staticmethod
    def of(record: CollisionShapeRecord) -> _ShapeDescription:
        """The description of ``record``."""
        material = record.material
        return _ShapeDescription(
            record.type,
            _plain(record.pose),
            tuple(float(x) for x in record.scale),
            record.radius,
            record.length,
            record.filename,
            None
            if material is physx.get_default_material()
            else (material.static_friction, material.dynamic_friction, material.restitution),
            record.density,
            record.patch_radius,
            record.min_patch_radius,
            record.is_trigger,
            record.decomposition,
            record.decomposition_params,
        )

    def add_to(self, link: LinkBuilder) -> None:
        """Add this shape to ``link`` as the loader did."""
        common = {
            "pose": _pose(self.pose),
            "material": None if self.material is None else physx.PhysxMaterial(*self.material),
            "density": self.density,
            "patch_radius": self.patch_radius,
            "min_patch_radius": self.min_patch_radius,
            "is_trigger": self.is_trigger,
        }
        if self.type == "box":
            link.add_box_collision(half_size=np.array(self.scale), **common)
        elif self.type == "sphere":
            link.add_sphere_collision(radius=self.radius, **common)
        elif self.type == "capsule":
            link.add_capsule_collision(radius=self.radius, half_length=self.length, **common)
        elif self.type == "cylinder":
            link.add_cylinder_collision(radius=self.radius, half_length=self.length, **common)
        elif self.type == "convex_mesh":
            link.add_convex_collision_from_file(self.filename, scale=np.array(self.scale), **common)
        elif self.type == "multiple_convex_meshes":
            link.add_multiple_convex_collisions_from_file(
                self.filename,
                scale=np.array(self.scale),
                decomposition=self.decomposition,
                decomposition_params=self.decomposition_params,
                **common,
            )
        else:
            raise ValueError(f"SAPIEN's URDF loader makes no {self.type!r} collision shape")


@dataclass(frozen=True)
class _LinkDescription:
    """A link builder as SAPIEN's URDF loader set it: its joint record, mass
    properties (``None`` for PhysX to compute), collision groups and shapes."""

    name: str
    parent: int | None
    joint_name: str
    joint_type: str
    limits: tuple[tuple[float, float], ...]
    pose_in_parent: _PlainPose
    pose_in_child: _PlainPose
    friction: float
    damping: float
    inertial: tuple[float, _PlainPose, tuple[float, ...]] | None
    collision_groups: tuple[int, ...]
    shapes: tuple[_ShapeDescription, ...]

    @staticmethod
    def of(link: LinkBuilder) -> _LinkDescription:
        """The description of ``link``."""
        joint = link.joint_record
        return _LinkDescription(
            link.name,
            None if link.parent is None else link.parent.index,
            joint.name,
            joint.joint_type,
            tuple((lower, upper) for lower, upper in joint.limits),
            _plain(joint.pose_in_parent),
            _plain(joint.pose_in_child),
            joint.friction,
            joint.damping,
            None
            if link._auto_inertial
            else (link._mass, _plain(link._cmass_local_pose), tuple(float(x) for x in link._inertia)),
            tuple(link.collision_groups),
            tuple(_ShapeDescription.of(record) for record in link.collision_records),
        )

    def add_to(self, builder: ArticulationBuilder) -> None:
        """Add this link to ``builder``, after its parent."""
        link = builder.create_link_builder(None if self.parent is None else builder.link_builders[self.parent])
        link.set_name(self.name)
        link.set_joint_name(self.joint_name)
        if self.inertial is not None:
            mass, pose, inertia = self.inertial
            link.set_mass_and_inertia(mass, _pose(pose), np.array(inertia))
        for shape in self.shapes:
            shape.add_to(link)
        link.set_joint_properties(
            self.joint_type,
            [list(pair) for pair in self.limits],
            _pose(self.pose_in_parent),
            _pose(self.pose_in_child),
            self.friction,
            self.damping,
        )
        link.collision_groups = list(self.collision_groups)


@dataclass(frozen=True)
class _BuilderDescription:
    """The articulation builder SAPIEN's URDF loader made, in plain picklable
    values, so that a later process can rebuild it without that loader (whose URDF
    parser imports trimesh, networkx and lxml: about half a second)."""

    links: tuple[_LinkDescription, ...]
    mimics: tuple[tuple[str, str, float, float], ...]

    @staticmethod
    def of(builder: ArticulationBuilder) -> _BuilderDescription:
        """The description of ``builder``."""
        return _BuilderDescription(
            tuple(_LinkDescription.of(link) for link in builder.link_builders),
            tuple((m.joint, m.mimic, m.multiplier, m.offset) for m in builder.mimic_joint_records),
        )

    def rebuild(self) -> ArticulationBuilder:
        """An articulation builder equal to the described one, without a scene."""
        builder = ArticulationBuilder()
        builder.scene = None
        for link in self.links:
            link.add_to(builder)
        builder.mimic_joint_records = [MimicJointRecord(*m) for m in self.mimics]
        return builder


@functools.lru_cache(maxsize=8)
def _parse_model(path: Path, mtime_ns: int, size: int) -> RobotModel:
    del mtime_ns, size  # only the cache key
    text = stripped_urdf(path)
    meshes = [Path(mesh.get("filename", "")) for mesh in ET.fromstring(text).iter("mesh")]
    key = disk_cache.content_key(
        f"{_CACHE_KIND} {_CACHE_FORMAT} sapien {sapien.__version__}", [Path(__file__), path, *meshes]
    )
    description = disk_cache.read(_CACHE_KIND, key, _BuilderDescription)
    if description is None:
        builder = _load_builder(path, text)
        disk_cache.write(_CACHE_KIND, key, _BuilderDescription.of(builder))
    else:
        builder = description.rebuild()
    records = {link.name: link.joint_record for link in builder.link_builders}
    limits = {
        r.name: (float(r.limits[0][0]), float(r.limits[0][1])) for r in records.values() if r.joint_type != "fixed"
    }
    mounted = {builder.link_builders[0].name}
    for link in builder.link_builders[1:]:
        if link.joint_record.joint_type == "fixed" and link.parent.name in mounted:
            mounted.add(link.name)
    return RobotModel(path, limits, frozenset(records), mimic_joints(path), frozenset(mounted), builder)


def _load_builder(path: Path, stripped: str) -> ArticulationBuilder:
    """The articulation builder SAPIEN's URDF loader makes of ``stripped``, the
    stripped text of the URDF at ``path``, without a scene."""
    with tempfile.TemporaryDirectory(prefix="tampkit-urdf-") as folder:
        copy_path = Path(folder) / path.name
        copy_path.write_text(stripped)
        loader = sapien.Scene([physx.PhysxCpuSystem()]).create_urdf_loader()
        loader.fix_root_link = True
        try:
            builder = loader.load_file_as_articulation_builder(str(copy_path))
        except Exception as error:
            raise InputError(f"robot URDF {path}: SAPIEN could not build an articulation from it: {error}") from error
    builder.scene = None
    return builder
