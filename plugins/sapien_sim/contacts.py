"""Which bodies touch, and which of those contacts the plan did not ask for."""

from __future__ import annotations

from dataclasses import dataclass

import sapien.physx as physx
from tampkit_plugins.sapien_sim.world import World


@dataclass(frozen=True)
class Contact:
    """Two named bodies in contact and how deep they interpenetrate (metres, >= 0)."""

    first: str
    second: str
    depth: float


@dataclass(frozen=True)
class ContactRules:
    """What may touch during one phase of a step.

    ``held`` is the grasped object, watched like the robot; ``allowed`` are
    the pairs of names that may touch (order does not matter).
    """

    held: str | None
    allowed: frozenset[frozenset[str]]

    def permits(self, first: str, second: str) -> bool:
        """Whether the bodies ``first`` and ``second`` may touch."""
        return frozenset((first, second)) in self.allowed


class ContactWatch:
    """Finds contacts of the robot or the held object with anything not allowed.

    Contacts among the robot's own links and between the links fixed to the
    world (its mount) and the static scene are never reported.
    """

    def __init__(self, world: World, distance: float, static_names: frozenset[str]) -> None:
        self._world = world
        self._distance = distance
        self._static = static_names
        self._dynamic = frozenset(world.bodies.values())
        self._pairs: dict[tuple[physx.PhysxCollisionShape, ...], tuple[str, str, bool]] = {}
        self.robot_near_object = False
        """Whether, at the last look, a robot link was within contact offset of a
        movable object other than the one in the gripper (PhysX pairs them there)."""

    def touching(self, name: str) -> set[str]:
        """The names of every body (every robot link) in contact with the body ``name`` now."""
        body = self._world.component(name)
        found = set()
        for contact in self._world.scene.get_contacts():
            a, b = contact.bodies
            if (a is body or b is body) and min(p.separation for p in contact.points) < self._distance:
                found.add(self._name(contact, 1 if a is body else 0))
        return found

    def unplanned(self, rules: ContactRules, gripped: str | None) -> Contact | None:
        """The deepest contact that ``rules`` do not allow, if any; also notes
        whether the robot is near a movable object other than ``gripped``."""
        world = self._world
        robot, dynamic = world.robot_links, self._dynamic
        held = world.component(rules.held) if rules.held is not None else None
        in_hand = world.component(gripped) if gripped is not None else None
        worst: Contact | None = None
        near = False
        for contact in world.scene.get_contacts():
            a, b = contact.bodies
            if a in robot:
                if b in robot:
                    continue
                near = near or (b in dynamic and b is not in_hand)
            elif b in robot:
                near = near or (a in dynamic and a is not in_hand)
            elif held is None or (a is not held and b is not held):
                continue
            name_a, name_b, exempt = self._pair(contact)
            if exempt or rules.permits(name_a, name_b):
                continue
            separation = min(p.separation for p in contact.points)
            if separation < self._distance and (worst is None or -separation > worst.depth):
                worst = Contact(name_a, name_b, max(0.0, -float(separation)))
        self.robot_near_object = near
        return worst

    def _name(self, contact: physx.PhysxContact, side: int) -> str:
        """The name of one side of a contact: the body's, or on the robot the link's that owns the shape."""
        body = contact.bodies[side]
        if body in self._world.robot_links:
            return self._world.shape_names[contact.shapes[side]]
        return self._world.names[body]

    def _pair(self, contact: physx.PhysxContact) -> tuple[str, str, bool]:
        """The names of the two sides of a contact, and whether it is a link fixed to
        the world touching the static scene (remembered per pair of shapes)."""
        shapes = tuple(contact.shapes)
        known = self._pairs.get(shapes)
        if known is None:
            name_a, name_b = self._name(contact, 0), self._name(contact, 1)
            mounted, first, second = self._world.mounted, shapes[0], shapes[1]
            exempt = (first in mounted and name_b in self._static) or (second in mounted and name_a in self._static)
            known = self._pairs[shapes] = (name_a, name_b, exempt)
        return known
