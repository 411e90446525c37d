"""Vectorised forward kinematics and the Jacobian of one arm, from the URDF's joint chain.

The arm's joints are the variables; every other joint keeps a fixed value
(its rest position, or the gripper's opening), so links that no arm joint
moves get one transform, computed once.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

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
        """Split the tree into links with fixed world transforms (:attr:`static_links`) and
        moving ones; a moving link's local transform is constant or driven by one joint of q
        (possibly through a mimic multiplier and offset)."""
        model = self.model
        world: dict[str, FloatArray] = {model.root: self.base}
        moving: dict[str, int] = {}
        self._parents: list[int] = []  # index among the moving links, or -1: a static parent
        self._static_parents: list[FloatArray] = []
        self._slots: list[int] = []  # index among the driven links, or -1: a constant local transform
        self._constants: list[FloatArray] = []
        driven: list[tuple[int, float, float, JointInfo]] = []
        for link in model.links[1:]:
            joint = model.parent_joint[link]
            variable, scale, offset = self._value_of(joint)
            is_variable = variable >= 0 and joint.type in MOVABLE_JOINT_TYPES
            if not is_variable and joint.parent in world:
                world[link] = world[joint.parent] @ joint_motion(joint, offset)
                continue
            self._parents.append(moving.get(joint.parent, -1))
            self._static_parents.append(world.get(joint.parent, np.eye(4)))
            self._slots.append(len(driven) if is_variable else -1)
            self._constants.append(joint_motion(joint, offset))
            if is_variable:
                driven.append((variable, scale, offset, joint))
            moving[link] = len(moving)
        self.moving_links: tuple[str, ...] = tuple(moving)
        self.static_links: dict[str, FloatArray] = world
        self._index = moving
        self.tool_index = moving[self.tool_link]
        chain = {moving[j.child] for j in model.chain(self.tool_link) if j.child in moving}
        self._tool_chain = sorted(chain)
        self._driven_variable = np.array([d[0] for d in driven], dtype=int)
        self._driven_scale = np.array([d[1] for d in driven])
        self._driven_offset = np.array([d[2] for d in driven])
        rotations = np.array([d[3].origin[:3, :3] for d in driven]).reshape(-1, 3, 3)
        skews = np.array([_skew(d[3].axis) for d in driven]).reshape(-1, 3, 3)
        revolute = np.array([d[3].type != "prismatic" for d in driven], dtype=bool)[:, None, None]
        self._driven_rotation = rotations
        # The local rotation is rotation (I + sin(v) K + (1 - cos(v)) K^2) for a revolute joint.
        self._driven_sin = np.where(revolute, rotations @ skews, 0.0)
        self._driven_cos = np.where(revolute, rotations @ skews @ skews, 0.0)
        self._driven_translation = np.array([d[3].origin[:3, 3] for d in driven]).reshape(-1, 3)
        slides = np.einsum("kij,kj->ki", rotations, np.array([d[3].axis for d in driven]).reshape(-1, 3))
        self._driven_slide = np.where(revolute[:, :, 0], 0.0, slides)
        self._joint_links = [moving[model.joints[j].child] for j in self.joints]
        self._joint_axes = np.array([model.joints[j].axis for j in self.joints])
        self._prismatic = np.array([model.joints[j].type == "prismatic" for j in self.joints])

    def _frames(self, q: FloatArray, links: Sequence[int]) -> FloatArray:
        """World transforms (N, M, 4, 4) of the moving ``links`` (indices, parents first;
        the other entries are left undefined)."""
        q = np.atleast_2d(np.asarray(q, dtype=float))
        n = q.shape[0]
        values = q[:, self._driven_variable] * self._driven_scale + self._driven_offset
        sine, cosine = np.sin(values)[..., None, None], 1.0 - np.cos(values)[..., None, None]
        local = np.empty((n, len(self._driven_variable), 4, 4))
        local[..., :3, :3] = self._driven_rotation + sine * self._driven_sin + cosine * self._driven_cos
        local[..., :3, 3] = self._driven_translation + values[..., None] * self._driven_slide
        local[..., 3, :] = (0.0, 0.0, 0.0, 1.0)
        out = np.empty((n, len(self._parents), 4, 4))
        for i in links:
            parent, slot = self._parents[i], self._slots[i]
            np.matmul(
                self._static_parents[i] if parent < 0 else out[:, parent],
                self._constants[i] if slot < 0 else local[:, slot],
                out=out[:, i],
            )
        return out

    def forward(self, q: FloatArray) -> FloatArray:
        """World transforms (N, M, 4, 4) of :attr:`moving_links` for configurations (N, n)."""
        return self._frames(q, range(len(self._parents)))

    def link_transform(self, frames: FloatArray, link: str) -> FloatArray:
        """One link's world transforms (N, 4, 4) from :meth:`forward`'s output (or its fixed one)."""
        if link in self._index:
            return frames[:, self._index[link]]
        return np.broadcast_to(self.static_links[link], (frames.shape[0], 4, 4))

    def tool(self, q: FloatArray) -> FloatArray:
        """The tool frame's world transforms (N, 4, 4)."""
        return self._frames(q, self._tool_chain)[:, self.tool_index]

    @property
    def prismatic(self) -> np.ndarray:
        """Which of :attr:`joints` are prismatic."""
        return self._prismatic

    def joint_axes(self, frames: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Each joint's origin (N, n, 3) and unit axis (N, n, 3) in the world, from :meth:`forward`'s output."""
        joint_frames = frames[:, self._joint_links]
        return joint_frames[:, :, :3, 3], np.einsum("nkij,kj->nki", joint_frames[:, :, :3, :3], self._joint_axes)

    def jacobian(self, frames: FloatArray) -> FloatArray:
        """The tool's geometric Jacobian (N, 6, n), linear rows first, from :meth:`forward`'s output."""
        points, axes = self.joint_axes(frames)
        lever = frames[:, self.tool_index, None, :3, 3] - points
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
