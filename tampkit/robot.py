"""The robot as the pipeline sees it: its URDF and which parts of it do what."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from tampkit.model import Pose, frozen_mapping, reduce_with_dicts


@dataclass(frozen=True)
class ArmSpec:
    """One arm: its joints in chain order, the tool frame, and its gripper.

    ``gripper_open`` and ``gripper_closed`` are the positions of every gripper
    joint when open and closed; ``home`` is one position per arm joint.
    """

    name: str
    joints: tuple[str, ...]
    tool_link: str
    gripper_joints: tuple[str, ...]
    gripper_open: float
    gripper_closed: float
    home: tuple[float, ...]

    def __post_init__(self) -> None:
        if len(self.home) != len(self.joints):
            raise ValueError(f"arm {self.name!r}: home has {len(self.home)} values for {len(self.joints)} joints")


@dataclass(frozen=True)
class RobotSpec:
    """A robot: its URDF file, where its base stands, and its arms.

    ``active_arm`` names the arm to use, or is ``"auto"`` to let the motion
    planner choose per object. ``posture`` holds the joints that no arm moves
    (a torso) where the motion planner and the simulator both keep them; a
    joint it leaves out stands at 0, clipped to its limits.
    """

    name: str
    urdf: Path
    base: Pose
    arms: tuple[ArmSpec, ...]
    active_arm: str = "auto"
    posture: Mapping[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        names = [a.name for a in self.arms]
        if not names:
            raise ValueError(f"robot {self.name!r} has no arm")
        if self.active_arm != "auto" and self.active_arm not in names:
            raise ValueError(f"robot {self.name!r}: active_arm {self.active_arm!r} is not one of {names}")
        moved = sorted(set(self.posture) & {j for a in self.arms for j in (*a.joints, *a.gripper_joints)})
        if moved:
            raise ValueError(f"robot {self.name!r}: posture names {moved}, which an arm moves")
        object.__setattr__(self, "posture", frozen_mapping({k: float(v) for k, v in self.posture.items()}))

    __reduce__ = reduce_with_dicts

    def arm(self, name: str) -> ArmSpec:
        """The arm called ``name``; raises ``KeyError`` if the robot has none."""
        for arm in self.arms:
            if arm.name == name:
                return arm
        raise KeyError(name)
