"""Collision checking of one arm against itself, the scene and the object in its hand.

Three phases, each for a whole batch of configurations at once: numpy tests
each moving shape's bounding sphere against the fixed bodies (the obstacles
and the links the arm does not move: their spheres, then their oriented boxes)
and against the other moving shapes' spheres; where more than a few pairs are
left, a separating-axis test of oriented boxes (enclosing cylinders, spheres
and meshes) rules out most of them; python-fcl then decides the pairs left,
updating only the transform of the shape it is about to test. The robot's
shapes and the pairs to check are built once per :class:`ArmKinematics` and
shared by every checker of that arm.
"""

from __future__ import annotations

import weakref
from collections.abc import Iterable, Sequence
from collections.abc import Set as AbstractSet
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


def self_collision_pairs(names: Sequence[str], excluded: AbstractSet[frozenset[str]]) -> list[tuple[int, int]]:
    """The index pairs of robot shapes to check against each other: shapes of
    different links, where the two links are not an ``excluded`` pair."""
    return [
        (i, j)
        for i in range(len(names))
        for j in range(i + 1, len(names))
        if names[i] != names[j] and frozenset((names[i], names[j])) not in excluded
    ]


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


def _bounds(kind: str, dims: Sequence[float], shape: CollisionShape | None = None) -> tuple[FloatArray, FloatArray]:
    """The centre (in the shape's frame) and half extents of a box enclosing the shape."""
    if kind == "box":
        return np.zeros(3), 0.5 * np.asarray(dims, dtype=float)
    if kind == "cylinder":
        return np.zeros(3), np.array([dims[0], dims[0], 0.5 * dims[1]])
    if kind == "sphere":
        return np.zeros(3), np.full(3, float(dims[0]))
    assert shape is not None and shape.vertices is not None
    low, high = shape.vertices.min(axis=0), shape.vertices.max(axis=0)
    return 0.5 * (low + high), 0.5 * (high - low)


def _boxes_overlap(
    rotation_a: FloatArray,
    centre_a: FloatArray,
    half_a: FloatArray,
    rotation_b: FloatArray,
    centre_b: FloatArray,
    half_b: FloatArray,
) -> np.ndarray:
    """Whether each pair (K) of oriented boxes may overlap: no separating axis among the
    6 face normals of the two boxes (rotations (K, 3, 3), centres and half extents (K, 3)).
    The 9 edge-edge axes, which would make the test exact, rarely separate what the faces
    do not, and cost more than the python-fcl checks they would save."""
    r = np.swapaxes(rotation_a, 1, 2) @ rotation_b
    t = np.einsum("kji,kj->ki", rotation_a, centre_b - centre_a)
    absolute = np.abs(r) + 1e-9
    apart = np.any(np.abs(t) > half_a + np.einsum("kij,kj->ki", absolute, half_b), axis=1)
    apart |= np.any(np.abs(np.einsum("ki,kij->kj", t, r)) > np.einsum("ki,kij->kj", half_a, absolute) + half_b, axis=1)
    return ~apart


@dataclass
class _Solids:
    """Collision shapes with enclosing spheres and boxes: the link frame each moves with
    (an index into the moving links), the shape's frame in it, and the box's centre in
    the shape's frame."""

    names: list[str]
    links: np.ndarray
    local: FloatArray  # (S, 4, 4)
    box_centre: FloatArray  # (S, 3)
    half: FloatArray  # (S, 3)
    radius: FloatArray  # (S,)
    objects: list[fcl.CollisionObject]

    def plus(self, other: _Solids) -> _Solids:
        """These solids followed by ``other``'s."""
        return _Solids(
            names=self.names + other.names,
            links=np.concatenate([self.links, other.links]),
            local=np.concatenate([self.local, other.local]),
            box_centre=np.concatenate([self.box_centre, other.box_centre]),
            half=np.concatenate([self.half, other.half]),
            radius=np.concatenate([self.radius, other.radius]),
            objects=self.objects + other.objects,
        )

    @staticmethod
    def of(entries: list[tuple[str, int, FloatArray, str, tuple[float, ...], CollisionShape | None]]) -> _Solids:
        """Solids from (name, link index, transform, kind, dims, mesh shape or None) entries."""
        bounds = [_bounds(kind, dims, shape) for _n, _l, _t, kind, dims, shape in entries]
        centre = np.array([c for c, _h in bounds]).reshape(-1, 3)
        half = np.array([h for _c, h in bounds]).reshape(-1, 3)
        return _Solids(
            names=[e[0] for e in entries],
            links=np.array([e[1] for e in entries], dtype=int),
            local=np.array([e[2] for e in entries]).reshape(-1, 4, 4),
            box_centre=centre,
            half=half,
            radius=np.linalg.norm(half, axis=1),
            objects=[_fcl_object(kind, dims, transform, shape) for _n, _l, transform, kind, dims, shape in entries],
        )


class _ArmSolids:
    """The shapes of one arm's kinematics that a checker needs, whatever the scene: the
    moving shapes, the static ones (world frames) and the pairs of them to check."""

    def __init__(self, kinematics: ArmKinematics) -> None:
        model = kinematics.model
        self.moving = _Solids.of(
            [
                (link, index, shape.origin, shape.kind, shape.dims, shape)
                for index, link in enumerate(kinematics.moving_links)
                for shape in model.shapes.get(link, ())
            ]
        )
        self.static = _Solids.of(
            [
                (link, -1, transform @ shape.origin, shape.kind, shape.dims, shape)
                for link, transform in kinematics.static_links.items()
                for shape in model.shapes.get(link, ())
            ]
        )
        world = self.static.local
        self.static_centre = np.einsum("kij,kj->ki", world[:, :3, :3], self.static.box_centre) + world[:, :3, 3]
        excluded = adjacent_pairs(model)
        names = self.moving.names
        self.pairs = self_collision_pairs(names, excluded)
        self.static_pairs = [
            (i, k)
            for i, name in enumerate(names)
            for k, link in enumerate(self.static.names)
            if frozenset((name, link)) not in excluded
        ]


_ARM_SOLIDS: weakref.WeakKeyDictionary[ArmKinematics, _ArmSolids] = weakref.WeakKeyDictionary()


def _arm_solids(kinematics: ArmKinematics) -> _ArmSolids:
    if kinematics not in _ARM_SOLIDS:
        _ARM_SOLIDS[kinematics] = _ArmSolids(kinematics)
    return _ARM_SOLIDS[kinematics]


class CollisionChecker:
    """Validity of arm configurations: joint limits, self-collision, the
    scene's ``obstacles`` and, if given, the ``held`` object (checked against
    the robot links it does not touch and the obstacles not named in
    ``held_ignores``: those of ``held_obstacles`` where given, which then
    replace ``obstacles`` for the held object alone, as solids grown by
    different margins do)."""

    def __init__(
        self,
        kinematics: ArmKinematics,
        obstacles: Iterable[Obstacle],
        *,
        held: HeldObject | None = None,
        held_ignores: Iterable[str] = (),
        held_obstacles: Iterable[Obstacle] | None = None,
    ) -> None:
        self.kinematics = kinematics
        self.obstacles = tuple(obstacles)
        self.held_obstacles = None if held_obstacles is None else tuple(held_obstacles)
        self._held = held
        self._held_ignores = tuple(held_ignores)
        arm = _arm_solids(kinematics)
        self._static = arm.static
        shapes, pairs, static_pairs = arm.moving, list(arm.pairs), list(arm.static_pairs)
        if held is not None:
            shapes = shapes.plus(
                _Solids.of([(f"held:{held.name}", kinematics.tool_index, held.in_tool, held.kind, held.dims, None)])
            )
            last = len(shapes.names) - 1
            pairs += [(i, last) for i, name in enumerate(shapes.names[:-1]) if name not in held.touching_links]
            static_pairs += [(last, k) for k in range(len(self._static.names))]
        self._shapes = shapes
        self._off_centre = bool(np.any(shapes.box_centre))  # only meshes' boxes are off their origin
        self._radius_squared = shapes.radius**2
        pairs_array = np.array(pairs, dtype=int).reshape(-1, 2)
        self._pair_first, self._pair_second = pairs_array[:, 0], pairs_array[:, 1]
        self._pair_reach_squared = (shapes.radius[self._pair_first] + shapes.radius[self._pair_second]) ** 2
        self._obstacle_objects = [_fcl_object(o.kind, o.dims, o.centre) for o in self.obstacles]
        self._set_fixed_bodies(arm.static_centre, static_pairs)

    def _set_fixed_bodies(self, static_centre: FloatArray, static_pairs: list[tuple[int, int]]) -> None:
        """The fixed bodies, the obstacles (the held object's own after them, if any) and then
        the robot's static shapes, with the squared sphere distance below which each moving
        shape is tested against each (never for the pairs that are not checked)."""
        own = self.held_obstacles or ()
        obstacles, static = self.obstacles + own, self._static
        self._fixed_objects = self._obstacle_objects + [_fcl_object(o.kind, o.dims, o.centre) for o in own]
        self._fixed_objects += static.objects
        self._fixed_names = [o.name for o in obstacles] + static.names
        centres = np.array([o.centre[:3, 3] for o in obstacles]).reshape(-1, 3)
        self._fixed_centre = np.concatenate([centres, static_centre])
        self._fixed_rotation = np.concatenate(
            [np.array([o.centre[:3, :3] for o in obstacles]).reshape(-1, 3, 3), static.local[:, :3, :3]]
        )
        self._fixed_half = np.concatenate([np.array([o.half_extents for o in obstacles]).reshape(-1, 3), static.half])
        self._fixed_squared = np.sum(self._fixed_centre**2, axis=1)
        count, shared = len(obstacles), len(self.obstacles)
        checked = np.zeros((len(self._shapes.names), count + len(static.names)), dtype=bool)
        checked[:, :shared] = True
        if self._held is not None:
            ignored = set(self._held_ignores)
            held_checks = obstacles[shared:] if self.held_obstacles is not None else obstacles
            checked[-1, :count] = False
            checked[-1, count - len(held_checks) : count] = [o.name not in ignored for o in held_checks]
        for i, k in static_pairs:
            checked[i, count + k] = True
        reach = self._shapes.radius[:, None] + np.linalg.norm(self._fixed_half, axis=1)
        self._fixed_reach = np.where(checked, reach * reach, -np.inf)

    @property
    def held_ignores(self) -> tuple[str, ...]:
        """The obstacles the held object is not checked against."""
        return self._held_ignores

    @property
    def holds(self) -> bool:
        """Whether the checker has a held object."""
        return self._held is not None

    def with_obstacles(
        self, obstacles: Iterable[Obstacle], held_obstacles: Iterable[Obstacle] | None = None
    ) -> CollisionChecker:
        """The same arm, held object and exclusions among other obstacles (and other
        ``held_obstacles``: see the class)."""
        return CollisionChecker(
            self.kinematics,
            obstacles,
            held=self._held,
            held_ignores=self._held_ignores,
            held_obstacles=held_obstacles,
        )

    def _shape_transforms(self, q: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Each shape's world transform (N, S, 4, 4) and its box's centre (N, S, 3)."""
        frames = self.kinematics.forward(q)
        transforms = frames[:, self._shapes.links] @ self._shapes.local
        centres = transforms[:, :, :3, 3]
        if self._off_centre:
            centres = np.einsum("nsij,sj->nsi", transforms[:, :, :3, :3], self._shapes.box_centre) + centres
        return transforms, centres

    def _suspects(
        self, transforms: FloatArray, centres: FloatArray, candidates: np.ndarray
    ) -> tuple[tuple[np.ndarray, ...], tuple[np.ndarray, ...]]:
        """The pairs that the spheres and the boxes cannot rule out among the ``candidates``
        states (the boxes are not tested when :data:`FEW_SUSPECTS` pairs or fewer are
        left): (state, shape, fixed body) and (state, shape, shape) indices."""
        shapes = self._shapes
        near = centres if len(candidates) == len(centres) else centres[candidates]
        # Spheres against the fixed boxes' spheres, then against the boxes themselves.
        squared = np.sum(near * near, axis=2)[..., None] - 2.0 * near @ self._fixed_centre.T + self._fixed_squared
        fixed_state, fixed_shape, fixed = np.nonzero(squared < self._fixed_reach)
        offset = near[fixed_state, fixed_shape] - self._fixed_centre[fixed]
        local = np.einsum("kji,kj->ki", self._fixed_rotation[fixed], offset)
        outside = np.maximum(np.abs(local) - self._fixed_half[fixed], 0.0)
        inside = np.sum(outside * outside, axis=1) < self._radius_squared[fixed_shape]
        fixed_state, fixed_shape, fixed = fixed_state[inside], fixed_shape[inside], fixed[inside]
        first, second = self._pair_first, self._pair_second
        gap = np.sum((near[:, first] - near[:, second]) ** 2, axis=2)
        pair_state, pair = np.nonzero(gap < self._pair_reach_squared)
        fixed_state, pair_state = candidates[fixed_state], candidates[pair_state]
        first, second = first[pair], second[pair]
        if len(fixed) + len(pair) <= FEW_SUSPECTS:
            return (fixed_state, fixed_shape, fixed), (pair_state, first, second)
        state, shape = np.concatenate([fixed_state, pair_state]), np.concatenate([fixed_shape, first])
        rotations = transforms[:, :, :3, :3]
        overlap = _boxes_overlap(
            rotations[state, shape],
            centres[state, shape],
            shapes.half[shape],
            np.concatenate([self._fixed_rotation[fixed], rotations[pair_state, second]]),
            np.concatenate([self._fixed_centre[fixed], centres[pair_state, second]]),
            np.concatenate([self._fixed_half[fixed], shapes.half[second]]),
        )
        on_fixed, on_pair = overlap[: len(fixed)], overlap[len(fixed) :]
        return (
            (fixed_state[on_fixed], fixed_shape[on_fixed], fixed[on_fixed]),
            (pair_state[on_pair], first[on_pair], second[on_pair]),
        )

    def _placed(self, shape: int, transform: FloatArray) -> fcl.CollisionObject:
        obj = self._shapes.objects[shape]
        obj.setRotation(transform[:3, :3])
        obj.setTranslation(transform[:3, 3])
        return obj

    def _contacts(
        self,
        transforms: FloatArray,
        suspects: tuple[tuple[np.ndarray, ...], tuple[np.ndarray, ...]],
        ok: np.ndarray | None,
    ) -> list[tuple[int, str, str]]:
        """The suspects that python-fcl finds in contact, as (state, shape, other); with ``ok``,
        only the first per state, clearing its entry."""
        found = []
        names = self._shapes.names
        on_fixed, on_pair = suspects
        for is_pair, (states, shapes, others) in ((False, on_fixed), (True, on_pair)):
            for n, i, j in zip(states.tolist(), shapes.tolist(), others.tolist(), strict=True):
                if ok is not None and not ok[n]:
                    continue
                other = self._placed(j, transforms[n, j]) if is_pair else self._fixed_objects[j]
                if fcl.collide(self._placed(i, transforms[n, i]), other, _REQUEST, fcl.CollisionResult()):
                    found.append((n, names[i], names[j] if is_pair else self._fixed_names[j]))
                    if ok is not None:
                        ok[n] = False
        return found

    def valid(self, q: FloatArray) -> np.ndarray:
        """Whether each configuration of the batch (N, n) is within limits and collision-free."""
        q = np.atleast_2d(np.asarray(q, dtype=float))
        ok = self.kinematics.within_limits(q)
        transforms, centres = self._shape_transforms(q)
        self._contacts(transforms, self._suspects(transforms, centres, np.nonzero(ok)[0]), ok)
        return ok

    def collisions(self, q: FloatArray) -> list[tuple[str, str]]:
        """Every colliding pair (robot shape, obstacle or link) of one configuration."""
        transforms, centres = self._shape_transforms(np.atleast_2d(np.asarray(q, dtype=float)))
        return [
            (a, b)
            for _n, a, b in self._contacts(
                transforms, self._suspects(transforms, centres, np.zeros(1, dtype=int)), None
            )
        ]

    def static_collisions(self) -> list[tuple[str, str]]:
        """Robot links that no arm joint moves (the base, say) which collide with an obstacle."""
        return [
            (link, obstacle.name)
            for link, obj in zip(self._static.names, self._static.objects, strict=True)
            for obstacle, other in zip(self.obstacles, self._obstacle_objects, strict=True)
            if fcl.collide(obj, other, _REQUEST, fcl.CollisionResult())
        ]

    def motion_valid(self, start: FloatArray, end: FloatArray, resolution: float) -> bool:
        """Whether the straight joint-space segment is valid at every ``resolution`` (radians).
        A long segment is checked at every :data:`COARSE_STRIDE`-th state first: a blocked
        segment is usually blocked over several states, and then the rest are not needed."""
        states = interpolate(start, end, resolution)
        if len(states) > 2 * COARSE_STRIDE:
            if not self.valid(states[::COARSE_STRIDE]).all():
                return False
            states = np.delete(states, np.s_[::COARSE_STRIDE], axis=0)
        return bool(self.valid(states).all())


_REQUEST = fcl.CollisionRequest()

FEW_SUSPECTS = 4
"""Up to how many pairs left by the spheres go to python-fcl without the boxes' test (which costs more)."""

COARSE_STRIDE = 6
"""Every how many states of a long segment the first, coarse check takes."""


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
