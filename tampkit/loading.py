"""Turning composed config nodes into the data model, with errors that name the key."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from omegaconf import MISSING

from tampkit import resources
from tampkit.errors import InputError
from tampkit.model import (
    Atom,
    GeometricState,
    Pose,
    Primitive,
    PrimitiveKind,
    Scene,
    SymbolicState,
    WorldObject,
)
from tampkit.robot import ArmSpec, RobotSpec


@dataclass(frozen=True)
class DomainSpec:
    """The symbolic domain of a run: the PDDL file, the facts every initial
    state holds, and the robot primitive of each action schema."""

    pddl: Path
    facts: SymbolicState
    primitives: Mapping[str, Primitive]

    def primitive(self, action: str) -> Primitive:
        """The primitive of an action schema; unknown schemas ask for no motion."""
        return self.primitives.get(action.lower(), Primitive(PrimitiveKind.NONE))


def _pose(node: Mapping[str, Any], where: str) -> Pose:
    try:
        return Pose(tuple(node["position"]), tuple(node["orientation"]))
    except (ValueError, TypeError) as error:
        raise InputError(f"{where}: {error}") from error


def _atom(text: str, where: str) -> Atom:
    try:
        return Atom.parse(text)
    except ValueError as error:
        raise InputError(f"{where}: {error}") from error


def _check_cups(wanted: int, scene: str, available: int) -> None:
    """Refuse a ``scene.cups`` outside 1 to the scene's number of cups, stating the range."""
    if available == 0:
        raise InputError(f"scene.cups={wanted}: scene {scene!r} has no cups")
    if not 1 <= wanted <= available:
        cups = "1 cup; choose 1" if available == 1 else f"{available} cups; choose 1 to {available}"
        raise InputError(f"scene.cups={wanted}: scene {scene!r} has {cups}")


def scene_from_config(node: Mapping[str, Any]) -> Scene:
    """A :class:`Scene` from a ``scene`` config node (keeping the first
    ``cups`` cups when ``cups`` is set)."""
    for key in ("name", "goal"):
        if node.get(key) in (None, "", MISSING):
            raise InputError(f"scene.{key}: missing: a scene names itself and its goal (see docs/scenes.md)")
    name = node["name"]
    objects_node = node["objects"]
    cups_wanted = node.get("cups")
    cup_names = [n for n, o in objects_node.items() if o["type"] == "cup"]
    if cups_wanted is not None:
        _check_cups(cups_wanted, name, len(cup_names))
    dropped = set(cup_names[cups_wanted:]) if cups_wanted is not None else set()
    objects, poses = [], {}
    for object_name, spec in objects_node.items():
        if object_name in dropped:
            continue
        where = f"scene.objects.{object_name}"
        try:
            objects.append(
                WorldObject(
                    name=object_name,
                    type=spec["type"],
                    size=tuple(spec["size"]),
                    shape=spec["shape"],
                    movable=spec["movable"],
                    properties=tuple(spec["properties"]),
                )
            )
        except ValueError as error:
            raise InputError(f"{where}: {error}") from error
        poses[object_name] = _pose(spec["pose"], f"{where}.pose")
    try:
        return Scene(name=name, objects=tuple(objects), initial=GeometricState(poses), goal=node["goal"])
    except ValueError as error:  # its message names the scene
        raise InputError(str(error)) from error


def robot_from_config(node: Mapping[str, Any]) -> RobotSpec:
    """A :class:`RobotSpec` from a ``robot`` config node; the URDF must exist."""
    name = node["name"]
    try:
        urdf = resources.resolve(node["urdf"], resources.robots_dir())
    except FileNotFoundError as error:
        raise InputError(f"robot.urdf of robot {name!r}: {error}") from error
    try:
        arms = tuple(
            ArmSpec(
                name=arm_name,
                joints=tuple(arm["joints"]),
                tool_link=arm["tool_link"],
                gripper_joints=tuple(arm["gripper_joints"]),
                gripper_open=arm["gripper_open"],
                gripper_closed=arm["gripper_closed"],
                home=tuple(arm["home"]),
            )
            for arm_name, arm in node["arms"].items()
        )
        base = _pose(node["base"], "robot.base")
    except ValueError as error:
        raise InputError(f"robot {name!r}: {error}") from error
    try:
        return RobotSpec(name, urdf, base, arms, node["arm"], node["posture"])
    except ValueError as error:  # its message names the robot
        raise InputError(str(error)) from error


def domain_from_config(node: Mapping[str, Any]) -> DomainSpec:
    """A :class:`DomainSpec` from the ``domain`` config node."""
    try:
        pddl = resources.resolve(node["pddl"], resources.config_dir())
    except FileNotFoundError as error:
        raise InputError(f"domain.pddl: {error}") from error
    primitives = {}
    for action, spec in node["primitives"].items():
        index = spec["object_arg"]
        if not isinstance(index, int) or isinstance(index, bool) or index < 0:
            raise InputError(
                f"domain.primitives.{action}.object_arg={index!r}: must be 0 or more"
                " (which of the action's arguments is the object it handles)"
            )
        try:
            primitives[action.lower()] = Primitive(PrimitiveKind(spec["kind"]), index)
        except ValueError:
            choices = ", ".join(k.value for k in PrimitiveKind)
            raise InputError(f"domain.primitives.{action}.kind={spec['kind']!r}: choose one of {choices}") from None
    facts = SymbolicState(frozenset(_atom(f, "domain.facts") for f in node["facts"]))
    return DomainSpec(pddl, facts, primitives)
