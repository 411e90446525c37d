"""Vectorised forward kinematics and the Jacobian of one arm, from the URDF's joint chain.

The arm's joints are the variables; every other joint keeps a fixed value
(its rest position, or the gripper's opening), so links that no arm joint
moves get one transform, computed once.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from tampkit_plugins.ompl.robot_model import MOVABLE_JOINT_TYPES, FloatArray, JointInfo, RobotModel


def _skew(axis: FloatArray) -> FloatArray:
    x, y, z = axis
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def joint_motion(joint: JointInfo, value: float) -> FloatArray:
    """The 4x4 transform from a joint's parent link to its child at ``value``."""
    motion = np.eye(4)
    if joint.type in ("revolute", "continuous"):
        k = _skew(joint.axis)
        motion[:3, :3] = np.eye(3) + np.sin(value) * k + (1.0 - np.cos(value)) * (k @ k)
    elif joint.type == "prismatic":
        motion[:3, 3] = joint.axis * value
    return joint.origin @ motion


@dataclass(frozen=True)
class _MovingLink:
    parent: int  # index among the moving links, or -1: a static parent
    static_parent: FloatArray  # the parent's world transform when ``parent`` is -1
    origin: FloatArray
    variable: int  # index into q, or -1 for a constant local transform
    scale: float  # mimic multiplier
    offset: float
    kind: str  # "revolute" or "prismatic"
    k: FloatArray  # skew matrix of the axis
    k2: FloatArray
    axis: FloatArray
    constant: FloatArray  # the local transform when ``variable`` is -1


class ArmKinematics:
    """Forward kinematics of one arm of a robot standing at ``base`` (4x4).

    ``joints`` are the arm's joints in chain order; ``values`` fix the other
    joints (missing ones keep their rest position). :meth:`forward` maps a
    batch of configurations (N, n) to the world transforms (N, M, 4, 4) of
    the links listed in :attr:`moving_links`; :attr:`static_links` have fixed
    world transforms.
    """

    def __init__(
        self,
        model: RobotModel,
        joints: Sequence[str],
        tool_link: str,
        base: FloatArray,
        values: Mapping[str, float] | None = None,
    ) -> None:
        self.model = model
        self.joints = tuple(joints)
        self.tool_link = tool_link
        self.base = np.asarray(base, dtype=float)
        info = model.joints
        self.lower = np.array([info[j].lower for j in self.joints])
        self.upper = np.array([info[j].upper for j in self.joints])
        self.velocity = np.array([info[j].velocity for j in self.joints])
        self._fixed = {j: model.rest_position(j) for j in info}
        self._fixed.update(values or {})
        self._build()

    def with_values(self, values: Mapping[str, float]) -> ArmKinematics:
        """The same arm with some fixed joints (the fingers, say) at other values."""
        return ArmKinematics(self.model, self.joints, self.tool_link, self.base, {**self._fixed, **values})

    def _value_of(self, joint: JointInfo) -> tuple[int, float, float]:
        """(variable index or -1, multiplier, offset or fixed value)."""
        if joint.name in self.joints:
            return self.joints.index(joint.name), 1.0, 0.0
        if joint.mimic is not None and joint.mimic[0] in self.joints:
            return self.joints.index(joint.mimic[0]), joint.mimic[1], joint.mimic[2]
        if joint.mimic is not None:
            source = self._fixed[joint.mimic[0]]
            return -1, 1.0, joint.mimic[1] * source + joint.mimic[2]
        return -1, 1.0, self._fixed.get(joint.name, 0.0)

    def _build(self) -> None:
        model = self.model
        world: dict[str, FloatArray] = {model.root: self.base}
        moving: dict[str, int] = {}
        self._links: list[_MovingLink] = []
        names: list[str] = []
        for link in model.links[1:]:
            joint = model.parent_joint[link]
            variable, scale, offset = self._value_of(joint)
            is_variable = variable >= 0 and joint.type in MOVABLE_JOINT_TYPES
            if not is_variable and joint.parent in world:
                world[link] = world[joint.parent] @ joint_motion(joint, offset)
                continue
            k = _skew(joint.axis)
            self._links.append(
                _MovingLink(
                    parent=moving.get(joint.parent, -1),
                    static_parent=world.get(joint.parent, np.eye(4)),
                    origin=joint.origin,
                    variable=variable if is_variable else -1,
                    scale=scale,
                    offset=offset,
                    kind="prismatic" if joint.type == "prismatic" else "revolute",
                    k=k,
                    k2=k @ k,
                    axis=joint.axis,
                    constant=joint_motion(joint, offset),
                )
            )
            moving[link] = len(names)
            names.append(link)
        self.moving_links: tuple[str, ...] = tuple(names)
        self.static_links: dict[str, FloatArray] = world
        self._index = moving
        self.tool_index = moving[self.tool_link]
        self._joint_links = [moving[model.joints[j].child] for j in self.joints]
        self._joint_axes = np.array([model.joints[j].axis for j in self.joints])
        self._prismatic = np.array([model.joints[j].type == "prismatic" for j in self.joints])

    def forward(self, q: FloatArray) -> FloatArray:
        """World transforms (N, M, 4, 4) of :attr:`moving_links` for configurations (N, n)."""
        q = np.atleast_2d(np.asarray(q, dtype=float))
        n = q.shape[0]
        out = np.empty((n, len(self._links), 4, 4))
        for i, link in enumerate(self._links):
            if link.variable < 0:
                local = link.constant
            else:
                value = q[:, link.variable] * link.scale + link.offset
                local = np.broadcast_to(np.eye(4), (n, 4, 4)).copy()
                if link.kind == "revolute":
                    s, c = np.sin(value)[:, None, None], np.cos(value)[:, None, None]
                    local[:, :3, :3] += s * link.k + (1.0 - c) * link.k2
                else:
                    local[:, :3, 3] = value[:, None] * link.axis
                local = link.origin @ local
            parent = link.static_parent if link.parent < 0 else out[:, link.parent]
            out[:, i] = parent @ local
        return out

    def link_transform(self, frames: FloatArray, link: str) -> FloatArray:
        """One link's world transforms (N, 4, 4) from :meth:`forward`'s output (or its fixed one)."""
        if link in self._index:
            return frames[:, self._index[link]]
        return np.broadcast_to(self.static_links[link], (frames.shape[0], 4, 4))

    def tool(self, q: FloatArray) -> FloatArray:
        """The tool frame's world transforms (N, 4, 4)."""
        return self.forward(q)[:, self.tool_index]

    def jacobian(self, frames: FloatArray) -> FloatArray:
        """The tool's geometric Jacobian (N, 6, n), linear rows first, from :meth:`forward`'s output."""
        joint_frames = frames[:, self._joint_links]
        axes = np.einsum("nkij,kj->nki", joint_frames[:, :, :3, :3], self._joint_axes)
        lever = frames[:, self.tool_index, None, :3, 3] - joint_frames[:, :, :3, 3]
        linear = np.stack(
            [
                axes[..., 1] * lever[..., 2] - axes[..., 2] * lever[..., 1],
                axes[..., 2] * lever[..., 0] - axes[..., 0] * lever[..., 2],
                axes[..., 0] * lever[..., 1] - axes[..., 1] * lever[..., 0],
            ],
            axis=-1,
        )
        linear = np.where(self._prismatic[None, :, None], axes, linear)
        angular = np.where(self._prismatic[None, :, None], 0.0, axes)
        return np.concatenate([linear, angular], axis=2).transpose(0, 2, 1)

    def clip(self, q: FloatArray) -> FloatArray:
        """``q`` clipped to the joint limits."""
        return np.clip(q, self.lower, self.upper)

    def within_limits(self, q: FloatArray) -> np.ndarray:
        """Whether each configuration (N, n) respects the joint limits."""
        q = np.atleast_2d(q)
        return np.all((q >= self.lower - 1e-9) & (q <= self.upper + 1e-9), axis=1)
