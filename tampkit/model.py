"""The data model shared by the core and every plugin.

Conventions, fixed for the whole framework:

* Lengths are metres, angles radians, times seconds.
* The world frame has z pointing up; z = 0 is the floor.
* A :class:`Pose` places an object's frame, whose origin is the centre of the
  bottom face of the object's bounding box and whose z axis is the object's up
  axis (a cup's open end points along +z).
* Quaternions are unit quaternions in ``(w, x, y, z)`` order (SAPIEN's order;
  scipy's ``Rotation`` uses ``(x, y, z, w)``).
* A :class:`WorldObject`'s ``size`` is the full extent of its bounding box
  along its own x, y and z axes.
"""

from __future__ import annotations

import math
import re
import traceback
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field, fields, replace
from enum import StrEnum
from types import MappingProxyType
from typing import Any

_PDDL_NAME = re.compile(r"[a-z][a-z0-9_-]*")

Vector3 = tuple[float, float, float]
Quaternion = tuple[float, float, float, float]

IDENTITY_ROTATION: Quaternion = (1.0, 0.0, 0.0, 0.0)


def frozen_mapping(items: Mapping[str, Any]) -> Mapping[str, Any]:
    """A read-only copy of ``items``, for a frozen dataclass's mapping field."""
    return MappingProxyType(dict(items))


def reduce_with_dicts(instance: Any) -> tuple[Any, tuple[Any, ...]]:
    """How pickle rebuilds a frozen dataclass that holds read-only mappings
    (which pickle cannot store): its class called with its fields' values,
    the mappings as dicts."""
    values = (getattr(instance, item.name) for item in fields(instance))
    return type(instance), tuple(dict(value) if isinstance(value, MappingProxyType) else value for value in values)


@dataclass(frozen=True)
class Pose:
    """A rigid transform: a position and a unit quaternion ``(w, x, y, z)``."""

    position: Vector3
    orientation: Quaternion = IDENTITY_ROTATION

    def __post_init__(self) -> None:
        position = tuple(float(v) for v in self.position)
        orientation = tuple(float(v) for v in self.orientation)
        if len(position) != 3 or len(orientation) != 4:
            raise ValueError(f"a pose needs 3 position and 4 quaternion values, got {self}")
        if not all(math.isfinite(v) for v in position + orientation):
            raise ValueError(f"a pose must be finite, got {position} {orientation}")
        norm = math.sqrt(sum(v * v for v in orientation))
        if norm < 1e-9:
            raise ValueError("a pose's quaternion must not be zero")
        object.__setattr__(self, "position", position)
        object.__setattr__(self, "orientation", tuple(v / norm for v in orientation))

    def to_dict(self) -> dict[str, list[float]]:
        """The pose as JSON: ``position`` and ``orientation`` lists."""
        return {"position": list(self.position), "orientation": list(self.orientation)}


class Shape(StrEnum):
    """The geometric primitive an object is modelled with."""

    BOX = "box"
    CYLINDER = "cylinder"
    CUP = "cup"
    """An open, upright, slightly tapered cylinder that another cup can nest in."""


@dataclass(frozen=True)
class WorldObject:
    """One object of a scene.

    ``type`` is the symbolic type (``cup``, ``tray``, ``table``, ``obstacle``,
    ...); ``properties`` are unary static facts handed to the symbolic planner
    as atoms, such as ``stackable``.
    """

    name: str
    type: str
    size: Vector3
    shape: Shape = Shape.BOX
    movable: bool = False
    properties: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        for key in ("name", "type"):
            if not _PDDL_NAME.fullmatch(getattr(self, key)):
                raise ValueError(
                    f"{key} {getattr(self, key)!r}: must be a lower-case PDDL name"
                    " (letters, digits, '-' and '_', starting with a letter)"
                )
        size = tuple(float(v) for v in self.size)
        if len(size) != 3 or not all(math.isfinite(v) and v > 0 for v in size):
            raise ValueError(f"object {self.name!r}: size must be three positive lengths, got {self.size}")
        object.__setattr__(self, "size", size)
        try:
            shape = Shape(self.shape)
        except ValueError:
            raise ValueError(f"shape={self.shape!r}: choose one of {', '.join(s.value for s in Shape)}") from None
        object.__setattr__(self, "shape", shape)
        object.__setattr__(self, "properties", tuple(self.properties))


@dataclass(frozen=True)
class GeometricState:
    """The pose of every object at one moment."""

    poses: Mapping[str, Pose]

    def __post_init__(self) -> None:
        object.__setattr__(self, "poses", frozen_mapping(self.poses))

    __reduce__ = reduce_with_dicts

    def __getitem__(self, name: str) -> Pose:
        return self.poses[name]

    def __contains__(self, name: object) -> bool:
        return name in self.poses

    def with_poses(self, poses: Mapping[str, Pose]) -> GeometricState:
        """A copy in which the given objects have the given poses."""
        return GeometricState({**self.poses, **poses})

    def to_dict(self) -> dict[str, dict[str, list[float]]]:
        """Every object's pose as JSON, by name."""
        return {name: pose.to_dict() for name, pose in sorted(self.poses.items())}


@dataclass(frozen=True)
class Scene:
    """A task: its objects, their initial poses, static facts and the goal.

    ``goal`` is a PDDL goal expression, for instance
    ``(forall (?x - cup) (not (touching ?x table)))``.
    """

    name: str
    objects: tuple[WorldObject, ...]
    initial: GeometricState
    goal: str

    def __post_init__(self) -> None:
        names = [o.name for o in self.objects]
        duplicates = sorted({n for n in names if names.count(n) > 1})
        if duplicates:
            raise ValueError(f"scene {self.name!r}: duplicate object names {duplicates}")
        missing = sorted(set(names) - set(self.initial.poses))
        if missing:
            raise ValueError(f"scene {self.name!r}: objects without an initial pose: {missing}")

    def object(self, name: str) -> WorldObject:
        """The object called ``name``; raises ``KeyError`` if the scene has none."""
        for obj in self.objects:
            if obj.name == name:
                return obj
        raise KeyError(name)

    @property
    def movable(self) -> tuple[WorldObject, ...]:
        """The objects the robot may move, in the scene's order."""
        return tuple(o for o in self.objects if o.movable)


@dataclass(frozen=True, order=True)
class Atom:
    """A ground atom such as ``(above cup1 tray)``."""

    predicate: str
    args: tuple[str, ...] = ()

    def __str__(self) -> str:
        return "(" + " ".join((self.predicate, *self.args)) + ")"

    @classmethod
    def parse(cls, text: str) -> Atom:
        """Parse ``(above cup1 tray)`` or ``above cup1 tray``."""
        words = text.strip().removeprefix("(").removesuffix(")").split()
        if not words or any(c in word for word in words for c in "()"):
            raise ValueError(f"not an atom: {text!r}")
        return cls(words[0].lower(), tuple(w.lower() for w in words[1:]))


@dataclass(frozen=True, order=True)
class Literal:
    """An atom that must hold (``positive``) or must not hold."""

    atom: Atom
    positive: bool = True

    def __str__(self) -> str:
        return str(self.atom) if self.positive else f"(not {self.atom})"


@dataclass(frozen=True)
class SymbolicState:
    """The ground atoms true in a state; every other atom is false."""

    atoms: frozenset[Atom] = frozenset()

    def __contains__(self, atom: object) -> bool:
        return atom in self.atoms

    def __iter__(self) -> Iterator[Atom]:
        return iter(sorted(self.atoms))

    def __len__(self) -> int:
        return len(self.atoms)

    @classmethod
    def of(cls, atoms: Iterable[Atom | str]) -> SymbolicState:
        """The state of ``atoms``, each an :class:`Atom` or its text (``(above cup1 tray)``)."""
        return cls(frozenset(a if isinstance(a, Atom) else Atom.parse(a) for a in atoms))

    def restricted_to(self, predicates: Iterable[str]) -> SymbolicState:
        """The atoms of the given predicates only."""
        keep = set(predicates)
        return SymbolicState(frozenset(a for a in self.atoms if a.predicate in keep))

    def to_list(self) -> list[str]:
        """The atoms as sorted text, for JSON."""
        return [str(a) for a in self]


@dataclass(frozen=True)
class SymbolicAction:
    """A ground action of a plan, such as ``(move cup1 tray)``."""

    name: str
    args: tuple[str, ...] = ()

    def __str__(self) -> str:
        return "(" + " ".join((self.name, *self.args)) + ")"


@dataclass(frozen=True)
class SymbolicPlan:
    """A plan and the states it visits: ``states[0]`` is the initial state and
    ``states[i + 1]`` the state after ``actions[i]``."""

    actions: tuple[SymbolicAction, ...]
    states: tuple[SymbolicState, ...]

    def __post_init__(self) -> None:
        if len(self.states) != len(self.actions) + 1:
            raise ValueError(
                f"a plan of {len(self.actions)} actions visits {len(self.actions) + 1} states, got {len(self.states)}"
            )


class PrimitiveKind(StrEnum):
    """What a symbolic action asks of the robot."""

    GRASP = "grasp"
    """Move the hand to an object and close the gripper on it."""
    MOVE = "move"
    """Carry the held object to a new placement."""
    RELEASE = "release"
    """Open the gripper and retreat, leaving the object where it is."""
    NONE = "none"
    """No motion (a purely symbolic bookkeeping action)."""


@dataclass(frozen=True)
class Primitive:
    """How one action schema maps to the robot: its kind and which argument is the object."""

    kind: PrimitiveKind
    object_arg: int = 0


@dataclass(frozen=True)
class Grasp:
    """A grasp: the object's pose in the tool frame while it is held."""

    object: str
    object_in_tool: Pose


@dataclass(frozen=True)
class Trajectory:
    """A joint-space path: ``waypoints[i][j]`` is joint ``joint_names[j]`` at ``times[i]``."""

    joint_names: tuple[str, ...]
    waypoints: tuple[tuple[float, ...], ...]
    times: tuple[float, ...]

    def __post_init__(self) -> None:
        if len(self.waypoints) != len(self.times):
            raise ValueError("a trajectory needs one time per waypoint")
        if any(len(w) != len(self.joint_names) for w in self.waypoints):
            raise ValueError("every waypoint needs one value per joint")

    def to_dict(self) -> dict[str, Any]:
        """The trajectory as JSON: joint names, waypoints and times."""
        return {
            "joints": list(self.joint_names),
            "waypoints": [list(w) for w in self.waypoints],
            "times": list(self.times),
        }


@dataclass(frozen=True)
class GeometricStep:
    """One step of the geometric plan: the action, the primitive it maps to,
    the poses of every object after it, and (once motion is planned) the grasp
    and the arm's trajectory."""

    action: SymbolicAction
    primitive: Primitive
    state: GeometricState
    grasp: Grasp | None = None
    trajectory: Trajectory | None = None

    def to_dict(self) -> dict[str, Any]:
        """The step as JSON: its action, the poses after it, and its grasp and trajectory when planned."""
        return {
            "action": str(self.action),
            "primitive": self.primitive.kind.value,
            "poses": self.state.to_dict(),
            "grasp": None
            if self.grasp is None
            else {"object": self.grasp.object, "object_in_tool": self.grasp.object_in_tool.to_dict()},
            "trajectory": None if self.trajectory is None else self.trajectory.to_dict(),
        }


@dataclass(frozen=True)
class GeometricPlan:
    """The initial geometric state and one :class:`GeometricStep` per action."""

    initial: GeometricState
    steps: tuple[GeometricStep, ...]

    def with_steps(self, steps: Iterable[GeometricStep]) -> GeometricPlan:
        """The same plan with ``steps`` in place of its own (the motion planner's filled-in steps)."""
        return replace(self, steps=tuple(steps))


class Stage(StrEnum):
    """The stages of Algorithm 1, in the order they run, after ``setup``
    (reading the config and building the components)."""

    SETUP = "setup"
    CLASSIFY = "classify"
    SYMBOLIC = "symbolic"
    GEOMETRY = "geometry"
    MOTION = "motion"
    SIMULATION = "simulation"


BAD_INPUT = "bad_input"
"""The reason of a failure caused by the input (the config, the scene, a file
it names); the message names the culprit."""

EXCEPTION = "exception"
"""The reason of a failure where a component raised; the traceback is in the details."""


@dataclass(frozen=True)
class Failure:
    """Why a stage failed: ``reason`` is a short stable code (``no_path``,
    ``ik_unreachable``, ``no_geometry``, ...), ``message`` says it for a
    person, ``details`` carries JSON-serialisable facts (the step, the objects,
    the atoms involved). Steps are numbered from 1 in every stage: ``step`` k
    is the plan's k-th action (``GeometricPlan.steps[k - 1]``), which leads to
    state k."""

    stage: Stage
    reason: str
    message: str
    details: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "details", frozen_mapping(self.details))

    __reduce__ = reduce_with_dicts

    @property
    def bad_input(self) -> bool:
        """Whether the input caused it (rather than a component or the task)."""
        return self.reason == BAD_INPUT

    @classmethod
    def of_exception(cls, stage: Stage, error: BaseException) -> Failure:
        """The failure for a component that raised ``error`` during ``stage``."""
        trace = "".join(traceback.format_exception(error))
        return cls(stage, EXCEPTION, f"{type(error).__name__}: {error}", {"traceback": trace})

    def to_dict(self) -> dict[str, Any]:
        """The failure as JSON: stage, reason, message and details."""
        return {
            "stage": self.stage.value,
            "reason": self.reason,
            "message": self.message,
            "details": dict(self.details),
        }
