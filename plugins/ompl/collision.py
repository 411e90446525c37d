"""Collision checking of one arm against itself, the scene and the object in its hand.

Two phases: a numpy broad phase tests, for a whole batch of configurations
at once, each robot shape's bounding sphere against every obstacle's
oriented box and against the other shapes' spheres; python-fcl then decides
only the pairs the broad phase could not rule out, updating only the
transform of the shape it is about to test.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import fcl
import numpy as np
from tampkit_plugins.ompl.kinematics import ArmKinematics
from tampkit_plugins.ompl.robot_model import CollisionShape, FloatArray, RobotModel
from tampkit_plugins.ompl.transforms import pose_matrix

from tampkit.model import Pose, Scene, Shape, WorldObject


@dataclass(frozen=True)
class Obstacle:
    """A solid in the world: ``geometry`` is ``box`` (full extents) or
    ``cylinder`` (radius, height), centred at ``centre`` (a 4x4 world transform)."""

    name: str
    kind: str
    dims: tuple[float, ...]
    centre: FloatArray

    @property
    def half_extents(self) -> FloatArray:
        """Half the extents of the obstacle's oriented bounding box."""
        if self.kind == "box":
            return 0.5 * np.asarray(self.dims)
        return np.array([self.dims[0], self.dims[0], 0.5 * self.dims[1]])


def object_solid(obj: WorldObject, pose: Pose, shrink: float = 0.0) -> Obstacle:
    """The collision solid of a scene object at ``pose``: a cylinder for cups
    and cylinders, a box otherwise, shrunk by ``shrink`` on every side."""
    size = np.asarray(obj.size) - 2.0 * shrink
    centre = pose_matrix(pose) @ _translation((0.0, 0.0, 0.5 * obj.size[2]))
    if obj.shape in (Shape.CUP, Shape.CYLINDER):
        return Obstacle(obj.name, "cylinder", (0.5 * float(min(size[0], size[1])), float(size[2])), centre)
    return Obstacle(obj.name, "box", tuple(float(v) for v in size), centre)


def _translation(offset: Sequence[float]) -> FloatArray:
    matrix = np.eye(4)
    matrix[:3, 3] = offset
    return matrix


def _fcl_geometry(kind: str, dims: Sequence[float], shape: CollisionShape | None = None) -> fcl.CollisionGeometry:
    if kind == "box":
        return fcl.Box(*dims)
    if kind == "cylinder":
        return fcl.Cylinder(dims[0], dims[1])
    if kind == "sphere":
        return fcl.Sphere(dims[0])
    assert shape is not None and shape.vertices is not None and shape.faces is not None
    model = fcl.BVHModel()
    model.beginModel(len(shape.vertices), len(shape.faces))
    model.addSubModel(shape.vertices, shape.faces)
    model.endModel()
    return model


def _fcl_object(
    kind: str, dims: Sequence[float], transform: FloatArray, shape: CollisionShape | None = None
) -> fcl.CollisionObject:
    return fcl.CollisionObject(_fcl_geometry(kind, dims, shape), fcl.Transform(transform[:3, :3], transform[:3, 3]))


def _rigid_groups(model: RobotModel) -> dict[str, str]:
    """Each link's representative: links joined by fixed joints share one."""
    group: dict[str, str] = {model.root: model.root}
    for link in model.links[1:]:
        joint = model.parent_joint[link]
        group[link] = group[joint.parent] if joint.type == "fixed" else link
    return group


def adjacent_pairs(model: RobotModel) -> set[frozenset[str]]:
    """Link pairs never checked against each other: links of one rigid body,
    a body and the bodies its joints carry, and two bodies on one parent."""
    group = _rigid_groups(model)
    parent_group = {
        group[link]: group[model.parent_joint[link].parent] for link in model.links[1:] if group[link] == link
    }
    pairs: set[frozenset[str]] = set()
    for a in model.links:
        for b in model.links:
            ga, gb = group[a], group[b]
            if a == b:
                continue
            if (
                ga == gb
                or parent_group.get(ga) == gb
                or parent_group.get(gb) == ga
                or (ga in parent_group and parent_group.get(ga) == parent_group.get(gb))
            ):
                pairs.add(frozenset((a, b)))
    return pairs


@dataclass(frozen=True)
class HeldObject:
    """The object in the hand: its solid (in the tool frame) and the links it may touch."""

    name: str
    kind: str
    dims: tuple[float, ...]
    in_tool: FloatArray
    touching_links: frozenset[str]


class CollisionChecker:
    """Validity of arm configurations: joint limits, self-collision, the
    scene's ``obstacles`` and, if given, the ``held`` object (checked against
    the obstacles not named in ``held_ignores`` and the robot links it does
    not touch)."""

    def __init__(
        self,
        kinematics: ArmKinematics,
        obstacles: Iterable[Obstacle],
        *,
        held: HeldObject | None = None,
        held_ignores: Iterable[str] = (),
        ignored_self_pairs: Iterable[frozenset[str]] = (),
    ) -> None:
        self.kinematics = kinematics
        self.obstacles = tuple(obstacles)
        self._held = held
        self._held_ignores = tuple(held_ignores)
        self._ignored_self_pairs = tuple(ignored_self_pairs)
        model = kinematics.model
        moving = kinematics.moving_links
        self._shapes: list[tuple[str, int, FloatArray, float, fcl.CollisionObject]] = []
        for index, link in enumerate(moving):
            for shape in model.shapes.get(link, ()):
                obj = _fcl_object(shape.kind, shape.dims, np.eye(4), shape)
                self._shapes.append((link, index, shape.origin, shape.bounding_radius, obj))
        if held is not None:
            obj = _fcl_object(held.kind, held.dims, np.eye(4))
            radius = (
                float(np.hypot(held.dims[0], 0.5 * held.dims[1]))
                if held.kind == "cylinder"
                else 0.5 * float(np.linalg.norm(held.dims))
            )
            self._shapes.append((f"held:{held.name}", kinematics.tool_index, held.in_tool, radius, obj))
        self._shape_link = np.array([s[1] for s in self._shapes], dtype=int)
        self._shape_local = np.array([s[2] for s in self._shapes]).reshape(-1, 4, 4)
        self._radius = np.array([s[3] for s in self._shapes])
        self._obstacle_objects = [_fcl_object(o.kind, o.dims, o.centre) for o in self.obstacles]
        self._box_centre = np.array([o.centre[:3, 3] for o in self.obstacles]).reshape(-1, 3)
        self._box_rotation = np.array([o.centre[:3, :3] for o in self.obstacles]).reshape(-1, 3, 3)
        self._box_half = np.array([o.half_extents for o in self.obstacles]).reshape(-1, 3)
        ignored_obstacles = set(held_ignores)
        self._world_mask = np.ones((len(self._shapes), len(self.obstacles)), dtype=bool)
        if held is not None:
            for m, obstacle in enumerate(self.obstacles):
                if obstacle.name in ignored_obstacles:
                    self._world_mask[-1, m] = False
        self._build_self_pairs(model, held, set(ignored_self_pairs))

    def with_obstacles(self, obstacles: Iterable[Obstacle]) -> CollisionChecker:
        """The same arm, held object and exclusions among other obstacles."""
        return CollisionChecker(
            self.kinematics,
            obstacles,
            held=self._held,
            held_ignores=self._held_ignores,
            ignored_self_pairs=self._ignored_self_pairs,
        )

    def _build_self_pairs(self, model: RobotModel, held: HeldObject | None, ignored: set[frozenset[str]]) -> None:
        excluded = adjacent_pairs(model) | ignored
        names = [s[0] for s in self._shapes]
        pairs = []
        for i in range(len(names)):
            for j in range(i + 1, len(names)):
                a, b = names[i], names[j]
                if a == b or frozenset((a, b)) in excluded:
                    continue
                if held is not None and b == f"held:{held.name}" and a in held.touching_links:
                    continue
                pairs.append((i, j))
        self._moving_pairs = np.array(pairs, dtype=int).reshape(-1, 2)
        static = []
        for link, transform in self.kinematics.static_links.items():
            for shape in model.shapes.get(link, ()):
                world = transform @ shape.origin
                static.append((link, world, shape.bounding_radius, _fcl_object(shape.kind, shape.dims, world, shape)))
        self._static = static
        self._static_pairs = np.array(
            [
                (i, k)
                for i, name in enumerate(names)
                for k, (link, *_rest) in enumerate(static)
                if frozenset((name, link)) not in excluded
            ],
            dtype=int,
        ).reshape(-1, 2)
        self._static_centre = np.array([s[1][:3, 3] for s in static]).reshape(-1, 3)
        self._static_radius = np.array([s[2] for s in static])

    @property
    def shape_names(self) -> tuple[str, ...]:
        """The link (or ``held:<object>``) of each robot shape, in checking order."""
        return tuple(s[0] for s in self._shapes)

    def _shape_transforms(self, q: FloatArray) -> FloatArray:
        frames = self.kinematics.forward(q)
        return frames[:, self._shape_link] @ self._shape_local

    def _candidates(self, transforms: FloatArray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Broad-phase hits: (state, shape, obstacle), (state, pair) and (state, static pair) index arrays."""
        centres = transforms[:, :, :3, 3]
        radius = self._radius
        if len(self.obstacles):
            offset = centres[:, :, None, :] - self._box_centre[None, None]
            local = np.einsum("mji,nsmj->nsmi", self._box_rotation, offset)
            outside = np.maximum(np.abs(local) - self._box_half, 0.0)
            world_hits = (np.einsum("nsmi,nsmi->nsm", outside, outside) < radius[None, :, None] ** 2) & self._world_mask
        else:
            world_hits = np.zeros((centres.shape[0], centres.shape[1], 0), dtype=bool)
        a, b = self._moving_pairs[:, 0], self._moving_pairs[:, 1]
        gap = np.linalg.norm(centres[:, a] - centres[:, b], axis=2)
        self_hits = gap < radius[a] + radius[b]
        s, k = self._static_pairs[:, 0], self._static_pairs[:, 1]
        static_gap = np.linalg.norm(centres[:, s] - self._static_centre[k], axis=2)
        static_hits = static_gap < radius[s] + self._static_radius[k]
        return world_hits, self_hits, static_hits

    def _place(self, shape: int, transform: FloatArray) -> fcl.CollisionObject:
        obj = self._shapes[shape][4]
        obj.setRotation(transform[:3, :3])
        obj.setTranslation(transform[:3, 3])
        return obj

    def _collides(self, a: fcl.CollisionObject, b: fcl.CollisionObject) -> bool:
        return bool(fcl.collide(a, b, fcl.CollisionRequest(), fcl.CollisionResult()))

    def _state_collisions(
        self, transforms: FloatArray, world: np.ndarray, pairs: np.ndarray, static: np.ndarray, first_only: bool
    ) -> list[tuple[str, str]]:
        found = []
        for s, m in zip(*np.nonzero(world), strict=True):
            if self._collides(self._place(s, transforms[s]), self._obstacle_objects[m]):
                found.append((self._shapes[s][0], self.obstacles[m].name))
                if first_only:
                    return found
        for p in np.nonzero(pairs)[0]:
            i, j = self._moving_pairs[p]
            if self._collides(self._place(i, transforms[i]), self._place(j, transforms[j])):
                found.append((self._shapes[i][0], self._shapes[j][0]))
                if first_only:
                    return found
        for p in np.nonzero(static)[0]:
            i, k = self._static_pairs[p]
            if self._collides(self._place(i, transforms[i]), self._static[k][3]):
                found.append((self._shapes[i][0], self._static[k][0]))
                if first_only:
                    return found
        return found

    def valid(self, q: FloatArray) -> np.ndarray:
        """Whether each configuration of the batch (N, n) is within limits and collision-free."""
        q = np.atleast_2d(np.asarray(q, dtype=float))
        ok = self.kinematics.within_limits(q)
        transforms = self._shape_transforms(q)
        world, pairs, static = self._candidates(transforms)
        suspects = ok & (world.any(axis=(1, 2)) | pairs.any(axis=1) | static.any(axis=1))
        for n in np.nonzero(suspects)[0]:
            if self._state_collisions(transforms[n], world[n], pairs[n], static[n], first_only=True):
                ok[n] = False
        return ok

    def first_invalid(self, q: FloatArray) -> int:
        """The index of the first invalid configuration of the sequence, or -1."""
        invalid = np.nonzero(~self.valid(q))[0]
        return int(invalid[0]) if len(invalid) else -1

    def collisions(self, q: FloatArray) -> list[tuple[str, str]]:
        """Every colliding pair (robot shape, obstacle or link) of one configuration."""
        q = np.atleast_2d(np.asarray(q, dtype=float))
        transforms = self._shape_transforms(q)
        world, pairs, static = self._candidates(transforms)
        return self._state_collisions(transforms[0], world[0], pairs[0], static[0], first_only=False)

    def static_collisions(self) -> list[tuple[str, str]]:
        """Robot links that no arm joint moves (the base, say) which collide with an obstacle."""
        return [
            (link, obstacle.name)
            for link, _world, _radius, obj in self._static
            for obstacle, other in zip(self.obstacles, self._obstacle_objects, strict=True)
            if self._collides(obj, other)
        ]

    def motion_valid(self, start: FloatArray, end: FloatArray, resolution: float) -> bool:
        """Whether the straight joint-space segment is valid at every ``resolution`` (radians)."""
        return bool(np.all(self.valid(interpolate(start, end, resolution))))


def interpolate(start: FloatArray, end: FloatArray, resolution: float) -> FloatArray:
    """States along the straight segment from ``start`` to ``end``, at most ``resolution`` apart, both ends included."""
    start, end = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    steps = max(1, int(np.ceil(np.linalg.norm(end - start) / resolution)))
    t = np.linspace(0.0, 1.0, steps + 1)[:, None]
    return start + t * (end - start)


def scene_obstacles(scene: Scene, poses: dict[str, Pose], skip: Iterable[str] = ()) -> list[Obstacle]:
    """The solids of every scene object at ``poses`` except those in ``skip``."""
    skipped = set(skip)
    return [object_solid(obj, poses[obj.name]) for obj in scene.objects if obj.name not in skipped]
