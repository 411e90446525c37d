"""A robot's kinematic tree and collision shapes, read from its URDF with yourdfpy.

Everything the planner needs from the URDF is copied into plain numpy arrays
here, so that forward kinematics never touches yourdfpy again. The parsed
model is also kept on disk (see :mod:`tampkit.disk_cache`), keyed by the contents of
the URDF and of every mesh it names and by the versions of yourdfpy and
trimesh, so that later processes skip importing
yourdfpy and trimesh (about a second) and reading the meshes.
"""

from __future__ import annotations

import dataclasses
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from importlib.metadata import version
from pathlib import Path

import numpy as np
import numpy.typing as npt

from tampkit import disk_cache
from tampkit.errors import InputError
from tampkit.robot import RobotSpec

FloatArray = npt.NDArray[np.float64]

MOVABLE_JOINT_TYPES = ("revolute", "continuous", "prismatic")


@dataclass(frozen=True)
class CollisionShape:
    """One collision primitive of a link: ``kind`` is ``box`` (``dims`` = full
    extents), ``cylinder`` (radius, length along z), ``sphere`` (radius) or
    ``mesh`` (``vertices`` and ``faces``); ``origin`` places it in the link frame."""

    link: str
    kind: str
    dims: tuple[float, ...]
    origin: FloatArray
    vertices: FloatArray | None = None
    faces: npt.NDArray[np.int64] | None = None


@dataclass(frozen=True)
class JointInfo:
    """A URDF joint: the fixed ``origin`` from parent to joint frame, its type,
    unit ``axis``, limits, speed limit and mimic relation."""

    name: str
    type: str
    parent: str
    child: str
    origin: FloatArray
    axis: FloatArray
    lower: float
    upper: float
    velocity: float
    mimic: tuple[str, float, float] | None = None


@dataclass(frozen=True)
class RobotModel:
    """A robot's tree: ``links`` in topological order (root first), the joint
    that leads to each non-root link, and the collision shapes per link."""

    urdf: Path
    root: str
    links: tuple[str, ...]
    parent_joint: dict[str, JointInfo]
    shapes: dict[str, tuple[CollisionShape, ...]]

    @property
    def joints(self) -> dict[str, JointInfo]:
        """Every joint by name."""
        return {j.name: j for j in self.parent_joint.values()}

    def chain(self, link: str) -> list[JointInfo]:
        """The joints from the root to ``link``, root first."""
        joints = []
        while link != self.root:
            joint = self.parent_joint[link]
            joints.append(joint)
            link = joint.parent
        return joints[::-1]

    def rest_position(self, joint: str) -> float:
        """The value a joint keeps when it is not planned: 0 clipped to its limits."""
        info = self.joints[joint]
        if info.type not in MOVABLE_JOINT_TYPES:
            return 0.0
        return float(np.clip(0.0, info.lower, info.upper))


def _mesh_path(filename: str, urdf: Path) -> Path:
    name = filename.removeprefix("file://")
    if name.startswith("package://"):
        package_path = name.removeprefix("package://")
        tail = package_path.split("/", 1)[1] if "/" in package_path else package_path
        candidates = [urdf.parent / tail, urdf.parent.parent / package_path]
    else:
        candidates = [Path(name) if Path(name).is_absolute() else urdf.parent / name]
    for candidate in candidates:
        if candidate.is_file():
            return candidate
    raise InputError(f"{urdf}: the mesh {filename!r} does not exist (looked for {', '.join(map(str, candidates))})")


def _shape(link: str, collision: object, urdf: Path) -> CollisionShape:
    geometry = collision.geometry  # type: ignore[attr-defined]
    origin = np.array(collision.origin if collision.origin is not None else np.eye(4), dtype=float)  # type: ignore[attr-defined]
    if geometry.box is not None:
        return CollisionShape(link, "box", tuple(float(v) for v in geometry.box.size), origin)
    if geometry.cylinder is not None:
        return CollisionShape(
            link, "cylinder", (float(geometry.cylinder.radius), float(geometry.cylinder.length)), origin
        )
    if geometry.sphere is not None:
        return CollisionShape(link, "sphere", (float(geometry.sphere.radius),), origin)
    if geometry.mesh is not None:
        import trimesh

        path = _mesh_path(geometry.mesh.filename, urdf)
        try:
            mesh = trimesh.load(path, force="mesh")
        except Exception as error:
            raise InputError(f"{urdf}: link {link!r}: cannot read the mesh {path}: {error}") from error
        scale = np.ones(3) if geometry.mesh.scale is None else np.broadcast_to(geometry.mesh.scale, 3)
        vertices = np.asarray(mesh.vertices, dtype=float) * scale
        return CollisionShape(link, "mesh", (), origin, vertices, np.asarray(mesh.faces, dtype=np.int64))
    raise InputError(f"{urdf}: link {link!r} has a collision element without a geometry")


def _check_meshes(robot: object, urdf: Path) -> None:
    for link in robot.link_map.values():  # type: ignore[attr-defined]
        for element in (*link.visuals, *link.collisions):
            if element.geometry is not None and element.geometry.mesh is not None:
                try:
                    _mesh_path(element.geometry.mesh.filename, urdf)
                except InputError as error:
                    raise InputError(f"{error} (link {link.name!r})") from None


_CACHE_FORMAT = 1
"""Part of every cache key: raise it when the pickled layout changes in a way the
source digest of this module cannot see (a dependency's array type, say)."""

_CACHE_KIND = "robot-models"

_MODELS: dict[tuple[str, int, int], RobotModel] = {}


def load_robot_model(urdf: Path) -> RobotModel:
    """Read ``urdf``, once per process for each path, size and modification time of the
    file, and from the disk cache when neither it nor its meshes changed since a process
    last parsed them; raises :class:`InputError` naming the file and element when it
    does not parse, has no single root, or refers to a missing mesh."""
    if not urdf.is_file():
        raise InputError(f"{urdf}: the URDF does not exist")
    stat = urdf.stat()
    key = (str(urdf.resolve()), stat.st_mtime_ns, stat.st_size)
    if key not in _MODELS:
        _MODELS[key] = _cached_robot_model(urdf)
    return _MODELS[key]


def _content_key(urdf: Path) -> str | None:
    """A digest of everything the parsed model depends on: this module's source, the
    URDF and each mesh it names (path and bytes). ``None`` when the URDF is not XML or
    names a mesh that is not there: the parser then reports what is wrong."""
    try:
        root = ET.parse(urdf).getroot()
    except ET.ParseError:
        return None
    meshes = []
    for mesh in root.iter("mesh"):
        filename = mesh.get("filename")
        if filename is None:
            return None
        try:
            meshes.append(_mesh_path(filename, urdf))
        except InputError:
            return None
    parsers = " ".join(f"{name} {version(name)}" for name in ("yourdfpy", "trimesh"))  # without importing them
    return disk_cache.content_key(f"{_CACHE_KIND} {_CACHE_FORMAT} {parsers}", [Path(__file__), urdf, *meshes])


def _cached_robot_model(urdf: Path) -> RobotModel:
    """The model from the disk cache, else parsed and written there."""
    key = _content_key(urdf)
    if key is None:
        return _read_robot_model(urdf)
    model = disk_cache.read(_CACHE_KIND, key, RobotModel)
    if model is not None:
        return dataclasses.replace(model, urdf=urdf)
    model = _read_robot_model(urdf)
    disk_cache.write(_CACHE_KIND, key, model)
    return model


def _read_robot_model(urdf: Path) -> RobotModel:
    import yourdfpy
    from lxml import etree

    try:
        root = etree.parse(str(urdf)).getroot()
    except etree.XMLSyntaxError as error:
        raise InputError(f"{urdf}: not valid XML: {error}") from error
    if root.tag != "robot":
        raise InputError(f"{urdf}: the root element is <{root.tag}>, not <robot>")
    try:
        robot = yourdfpy.URDF.load(str(urdf), build_scene_graph=False, load_meshes=False)
    except Exception as error:
        raise InputError(f"{urdf}: not a valid URDF: {type(error).__name__}: {error}") from error
    _check_meshes(robot, urdf)
    parent_joint: dict[str, JointInfo] = {}
    for joint in robot.joint_map.values():
        if joint.child in parent_joint:
            raise InputError(f"{urdf}: link {joint.child!r} is the child of two joints")
        for end in (joint.parent, joint.child):
            if end not in robot.link_map:
                raise InputError(f"{urdf}: joint {joint.name!r} names the unknown link {end!r}")
        limit = joint.limit
        movable = joint.type in MOVABLE_JOINT_TYPES
        if joint.type in ("revolute", "prismatic") and limit is None:
            raise InputError(f"{urdf}: joint {joint.name!r} ({joint.type}) has no <limit>")
        axis = np.array(joint.axis if joint.axis is not None else (1.0, 0.0, 0.0), dtype=float)
        if movable and np.linalg.norm(axis) < 1e-9:
            raise InputError(f"{urdf}: joint {joint.name!r} has a zero axis")
        lower = float(limit.lower) if limit is not None and limit.lower is not None else -np.pi
        upper = float(limit.upper) if limit is not None and limit.upper is not None else np.pi
        if joint.type == "continuous":
            lower, upper = -np.pi, np.pi
        velocity = float(limit.velocity) if limit is not None and limit.velocity else 1.0
        if movable and not lower <= upper:
            raise InputError(f"{urdf}: joint {joint.name!r} has its lower limit {lower:g} above its upper {upper:g}")
        if not velocity > 0:
            raise InputError(f"{urdf}: joint {joint.name!r} has the velocity limit {velocity:g}; it must be positive")
        mimic = (
            None
            if joint.mimic is None
            else (joint.mimic.joint, joint.mimic.multiplier or 1.0, joint.mimic.offset or 0.0)
        )
        parent_joint[joint.child] = JointInfo(
            name=joint.name,
            type=joint.type,
            parent=joint.parent,
            child=joint.child,
            origin=np.array(joint.origin if joint.origin is not None else np.eye(4), dtype=float),
            axis=axis / max(np.linalg.norm(axis), 1e-12),
            lower=lower,
            upper=upper,
            velocity=velocity,
            mimic=mimic,
        )
    roots = [name for name in robot.link_map if name not in parent_joint]
    if len(roots) != 1:
        raise InputError(f"{urdf}: the links must form one tree, found roots {sorted(roots)}")
    children: dict[str, list[str]] = {}
    for joint in parent_joint.values():
        children.setdefault(joint.parent, []).append(joint.child)
    order, stack = [], [roots[0]]
    while stack:
        link = stack.pop()
        order.append(link)
        stack.extend(reversed(children.get(link, [])))
    if len(order) != len(robot.link_map):
        raise InputError(f"{urdf}: the joints contain a cycle")
    shapes = {
        name: tuple(_shape(name, collision, urdf) for collision in link.collisions)
        for name, link in robot.link_map.items()
    }
    model = RobotModel(urdf, roots[0], tuple(order), parent_joint, shapes)
    for joint in parent_joint.values():
        if joint.mimic is not None and joint.mimic[0] not in model.joints:
            raise InputError(f"{urdf}: joint {joint.name!r} mimics the unknown joint {joint.mimic[0]!r}")
    return model


def check_robot_spec(model: RobotModel, spec: RobotSpec, config_name: str) -> None:
    """Every joint and link the robot config names must exist in the URDF."""
    joints = model.joints
    for joint, value in spec.posture.items():
        where = f"{config_name}, posture"
        if joint not in joints or joints[joint].type not in MOVABLE_JOINT_TYPES:
            raise InputError(f"{where}: {joint!r} is not a movable joint of {model.urdf}")
        if not joints[joint].lower - 1e-9 <= value <= joints[joint].upper + 1e-9:
            raise InputError(
                f"{where}: {joint}={value:g} is outside its limits [{joints[joint].lower:g}, {joints[joint].upper:g}]"
            )
    for arm in spec.arms:
        where = f"{config_name}: robot {spec.name!r}, arm {arm.name!r}"
        for joint in (*arm.joints, *arm.gripper_joints):
            if joint not in joints:
                raise InputError(f"{where}: the joint {joint!r} is not in {model.urdf}")
            if joints[joint].type not in MOVABLE_JOINT_TYPES:
                raise InputError(f"{where}: the joint {joint!r} in {model.urdf} is {joints[joint].type}, not movable")
        if arm.tool_link not in model.links:
            raise InputError(f"{where}: the tool link {arm.tool_link!r} is not in {model.urdf}")
        chain = {j.name for j in model.chain(arm.tool_link)}
        off_chain = [j for j in arm.joints if j not in chain]
        if off_chain:
            raise InputError(f"{where}: the joints {off_chain} do not move the tool link {arm.tool_link!r}")
        moving_tool = [j for j in arm.gripper_joints if j in chain]
        if moving_tool:
            raise InputError(f"{where}: the gripper joints {moving_tool} move the tool link {arm.tool_link!r}")
        for joint, value in zip(arm.joints, arm.home, strict=True):
            info = joints[joint]
            if not info.lower - 1e-9 <= value <= info.upper + 1e-9:
                raise InputError(
                    f"{where}: home value {value:g} of joint {joint!r} is outside its limits "
                    f"[{info.lower:g}, {info.upper:g}] in {model.urdf}"
                )
