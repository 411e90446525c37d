"""Structured-config schemas for ``conf/``: a misspelt key or a wrong type is
rejected when Hydra composes the config, with the key's name.

The primary config ``conf/tampkit.yaml`` extends :class:`TampkitConfig`
(registered as ``tampkit_schema``). ``robot`` and ``scene`` are not in its
defaults list, so that ``tampkit +robot=kuka +scene=tray_d`` works; a run
without them is refused with the list of choices.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING


@dataclass
class PoseConfig:
    """A position in metres and a unit quaternion ``[w, x, y, z]``."""

    position: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    orientation: list[float] = field(default_factory=lambda: [1.0, 0.0, 0.0, 0.0])


@dataclass
class ObjectConfig:
    """One object of a scene (see :class:`tampkit.model.WorldObject`)."""

    type: str = MISSING
    size: list[float] = MISSING
    pose: PoseConfig = field(default_factory=PoseConfig)
    shape: str = "box"
    movable: bool = False
    properties: list[str] = field(default_factory=list)


@dataclass
class SceneConfig:
    """A scene: its objects by name, the PDDL goal, and optionally how many of
    its cups to use (the first ``cups`` objects of type ``cup``, in order)."""

    name: str = MISSING
    description: str = ""
    objects: dict[str, ObjectConfig] = field(default_factory=dict)
    goal: str = MISSING
    cups: int | None = None


@dataclass
class ArmConfig:
    """One arm of a robot (see :class:`tampkit.robot.ArmSpec`)."""

    joints: list[str] = MISSING
    tool_link: str = MISSING
    home: list[float] = MISSING
    gripper_joints: list[str] = field(default_factory=list)
    gripper_open: float = 0.0
    gripper_closed: float = 0.0


@dataclass
class RobotConfig:
    """A robot: the URDF (a path, or relative to the bundled ``robots/``),
    where its base stands, its arms, which arm to use (``auto``: choose
    per object), and where the joints no arm moves (a torso) stand."""

    name: str = MISSING
    urdf: str = MISSING
    base: PoseConfig = field(default_factory=PoseConfig)
    arms: dict[str, ArmConfig] = field(default_factory=dict)
    arm: str = "auto"
    posture: dict[str, float] = field(default_factory=dict)


@dataclass
class ComponentConfig:
    """Which registered component to use for a kind, and its parameters."""

    name: str = MISSING
    params: dict[str, Any] = field(default_factory=dict)


@dataclass
class PrimitiveConfig:
    """What an action schema asks of the robot: ``grasp``, ``move``,
    ``release`` or ``none``, and which argument is the object."""

    kind: str = MISSING
    object_arg: int = 0


@dataclass
class DomainConfig:
    """The symbolic domain: the PDDL file (a path, or relative to the bundled
    ``conf/``), facts true in every initial state (the robot's own, such as
    ``(handempty)``), and the robot primitive of each action schema."""

    pddl: str = MISSING
    facts: list[str] = field(default_factory=list)
    primitives: dict[str, PrimitiveConfig] = field(default_factory=dict)


@dataclass
class BacktrackConfig:
    """How often to backtrack: geometrically per symbolic plan, and symbolically in all."""

    geometric: int = 3
    symbolic: int = 4


@dataclass
class BudgetConfig:
    """The wall-clock budget of one run; past it the run ends as ``timeout``."""

    seconds: float = 600.0


@dataclass
class OutputConfig:
    """What the built-in reporter writes into each run's output directory."""

    pictures: bool = True
    """Top and side views of the scene before, after each placement, and at the end (PNG)."""
    animation: bool = True
    """A self-contained 3D animation of the plan (HTML, opens without network)."""
    heatmaps: bool = True
    """Under each placement's top view, the probability of that placement's literals over x-y,
    grey where the placed object would cut into another object."""


@dataclass
class TampkitConfig:
    """The whole configuration of a ``tampkit`` run."""

    robot: RobotConfig | None = None
    scene: SceneConfig | None = None
    domain: DomainConfig = field(default_factory=DomainConfig)
    planner: ComponentConfig = field(default_factory=ComponentConfig)
    predicates: ComponentConfig = field(default_factory=ComponentConfig)
    optimiser: ComponentConfig = field(default_factory=ComponentConfig)
    motion: ComponentConfig = field(default_factory=ComponentConfig)
    simulator: ComponentConfig = field(default_factory=ComponentConfig)
    backtrack: BacktrackConfig = field(default_factory=BacktrackConfig)
    budget: BudgetConfig = field(default_factory=BudgetConfig)
    output: OutputConfig = field(default_factory=OutputConfig)
    seed: int = 0


def register_schemas() -> None:
    """Put the schemas into Hydra's ConfigStore (idempotent)."""
    store = ConfigStore.instance()
    store.store(name="tampkit_schema", node=TampkitConfig)
