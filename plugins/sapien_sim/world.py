"""The PhysX scene of one simulation: the scene's objects as rigid bodies and
the robot as an articulation, without any render system."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import sapien
import sapien.physx as physx
from tampkit_plugins.sapien_sim.geometry import BoxPart, CylinderPart, Part, object_parts
from tampkit_plugins.sapien_sim.params import SapienParams
from tampkit_plugins.sapien_sim.urdf import BuiltRobot, robot_model

from tampkit.model import GeometricState, Pose, Scene, Shape
from tampkit.robot import RobotSpec

GROUND = "ground"
"""The name under which the floor appears in contacts."""
CONTACT_OFFSET = 0.005
"""Metres apart at which PhysX starts reporting contacts between shapes."""

# SAPIEN's cylinders lie along x; this turns them upright.
_X_TO_Z = sapien.Pose(q=[math.cos(math.pi / 4), 0.0, -math.sin(math.pi / 4), 0.0])

# Thin-walled plastic.
_CUP_DENSITY = 1000.0
_SOLID_DENSITY = 500.0


def to_sapien(pose: Pose) -> sapien.Pose:
    """A SAPIEN pose from a tampkit pose (both ``(w, x, y, z)``)."""
    return sapien.Pose(list(pose.position), list(pose.orientation))


def from_sapien(pose: sapien.Pose) -> Pose:
    """A tampkit pose from a SAPIEN pose."""
    return Pose(tuple(float(v) for v in pose.p), tuple(float(v) for v in pose.q))


@dataclass
class World:
    """A built physics scene: the SAPIEN scene, the dynamic bodies by object
    name, the robot (``None`` without one), the name of every body keyed by
    its physics component and, on the robot, of every collision shape by the
    shape (SAPIEN hands back the same Python objects in contacts, so identity
    lookups name them; a robot shape is named by the URDF link it belongs to)."""

    scene: sapien.Scene
    bodies: dict[str, physx.PhysxRigidDynamicComponent]
    robot: BuiltRobot | None
    names: dict[physx.PhysxRigidBaseComponent, str]
    robot_links: frozenset[physx.PhysxRigidBaseComponent]
    shape_names: dict[physx.PhysxCollisionShape, str]
    mounted: frozenset[physx.PhysxCollisionShape]
    """Robot shapes rigidly fixed to the world by the URDF (the root link and what its fixed joints hold)."""
    reach: dict[str, float]
    """For each dynamic body, how far its farthest point may be from its frame (the centre of its bottom)."""
    link_parents: Mapping[str, str]
    """The parent of each robot link in the URDF (the root link has none)."""

    def __post_init__(self) -> None:
        self._components = {name: component for component, name in self.names.items()}
        self._timestep = self.scene.timestep

    def step(self, timestep: float) -> None:
        """Advance the physics by ``timestep`` seconds."""
        if timestep != self._timestep:
            self.scene.set_timestep(timestep)
            self._timestep = timestep
        self.scene.step()

    def state(self, static: GeometricState) -> GeometricState:
        """The current poses of the dynamic bodies over the given poses of the others."""
        return static.with_poses({name: from_sapien(body.entity_pose) for name, body in self.bodies.items()})

    def component(self, name: str) -> physx.PhysxRigidBaseComponent:
        """The physics component of the body called ``name``."""
        return self._components[name]

    @property
    def robot_names(self) -> frozenset[str]:
        """The names of the robot's links that have collision shapes."""
        return frozenset(self.shape_names.values())


def _configure_physx(params: SapienParams) -> None:
    # SAPIEN reads these process-wide defaults when a system or body is created.
    physx.set_scene_config(gravity=[0.0, 0.0, -9.81], enable_pcm=True, enable_tgs=True)
    physx.set_body_config(
        solver_position_iterations=params.solver_position_iterations,
        solver_velocity_iterations=params.solver_velocity_iterations,
    )
    physx.set_shape_config(contact_offset=CONTACT_OFFSET, rest_offset=0.0)


def _add_parts(
    builder: sapien.ActorBuilder, parts: tuple[Part, ...], material: physx.PhysxMaterial, density: float
) -> None:
    for part in parts:
        if isinstance(part, BoxPart):
            builder.add_box_collision(
                pose=sapien.Pose(list(part.centre), list(part.orientation)),
                half_size=list(part.half_size),
                material=material,
                density=density,
            )
        elif isinstance(part, CylinderPart):
            builder.add_cylinder_collision(
                pose=sapien.Pose(list(part.centre)) * _X_TO_Z,
                radius=part.radius,
                half_length=part.half_height,
                material=material,
                density=density,
            )


def build_world(
    scene_spec: Scene,
    robot_spec: RobotSpec | None,
    params: SapienParams,
    locked: Mapping[str, float] | None = None,
) -> World:
    """Build the scene at its initial poses: fixed objects as static bodies,
    movable ones as dynamic bodies, the robot with its root fixed at its base
    pose, the joints named in ``locked`` welded at the given positions, every
    robot link's gravity compensated."""
    _configure_physx(params)
    scene = sapien.Scene([physx.PhysxCpuSystem()])
    scene.set_timestep(params.timestep)
    material = scene.create_physical_material(params.friction, params.friction, 0.0)
    ground = scene.add_ground(0.0, render=False, material=material)
    names: dict[physx.PhysxRigidBaseComponent, str] = {
        ground.find_component_by_type(physx.PhysxRigidStaticComponent): GROUND
    }
    bodies: dict[str, physx.PhysxRigidDynamicComponent] = {}
    reach: dict[str, float] = {}
    for obj in scene_spec.objects:
        parts = object_parts(obj, walls=params.cup_walls, wall=params.cup_wall, nest_offset=params.nest_offset)
        builder = scene.create_actor_builder()
        _add_parts(builder, parts, material, _CUP_DENSITY if obj.movable and obj.shape is Shape.CUP else _SOLID_DENSITY)
        builder.set_initial_pose(to_sapien(scene_spec.initial[obj.name]))
        entity = builder.build(name=obj.name) if obj.movable else builder.build_static(name=obj.name)
        component = entity.find_component_by_type(physx.PhysxRigidBaseComponent)
        names[component] = obj.name
        if obj.movable:
            bodies[obj.name] = component
            reach[obj.name] = math.hypot(obj.size[0] / 2, obj.size[1] / 2, obj.size[2])
    robot = None
    links: list[physx.PhysxArticulationLinkComponent] = []
    shape_names: dict[physx.PhysxCollisionShape, str] = {}
    mounted: set[physx.PhysxCollisionShape] = set()
    parents: Mapping[str, str] = {}
    if robot_spec is not None:
        model = robot_model(robot_spec.urdf)
        robot = model.build(scene, locked or {}, to_sapien(robot_spec.base))
        robot.articulation.set_solver_position_iterations(params.robot_solver_position_iterations)
        robot.articulation.set_solver_velocity_iterations(params.robot_solver_velocity_iterations)
        links = list(robot.articulation.links)
        for link in links:
            link.disable_gravity = True
            names[link] = f"{robot_spec.name}/{link.name}"
        for shape, link_name in robot.shape_links.items():
            shape_names[shape] = f"{robot_spec.name}/{link_name}"
            if link_name in model.mounted:
                mounted.add(shape)
        parents = robot.parents
    return World(scene, bodies, robot, names, frozenset(links), shape_names, frozenset(mounted), reach, parents)
