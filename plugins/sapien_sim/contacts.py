"""Which bodies touch, and which of those contacts the plan did not ask for."""

from __future__ import annotations

from dataclasses import dataclass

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
        self._ids = {name: key for key, name in world.names.items()}

    def touching(self, name: str) -> set[str]:
        """The names of every body in contact with the body ``name`` now."""
        key = self._ids[name]
        found = set()
        for contact in self._world.scene.get_contacts():
            a, b = (body.entity.per_scene_id for body in contact.bodies)
            if key in (a, b) and min(p.separation for p in contact.points) < self._distance:
                found.add(self._world.names[b if a == key else a])
        return found

    def unplanned(self, rules: ContactRules) -> Contact | None:
        """The deepest contact that ``rules`` do not allow, if any."""
        world = self._world
        watched = world.robot_ids | ({self._ids[rules.held]} if rules.held is not None else set())
        worst: Contact | None = None
        for contact in world.scene.get_contacts():
            a, b = (body.entity.per_scene_id for body in contact.bodies)
            if a not in watched and b not in watched:
                continue
            if a in world.robot_ids and b in world.robot_ids:
                continue
            name_a, name_b = world.names[a], world.names[b]
            if rules.permits(name_a, name_b) or self._mounted_on_static(a, b, name_a, name_b):
                continue
            separation = min(p.separation for p in contact.points)
            if separation >= self._distance:
                continue
            if worst is None or -separation > worst.depth:
                worst = Contact(name_a, name_b, max(0.0, -float(separation)))
        return worst

    def _mounted_on_static(self, a: int, b: int, name_a: str, name_b: str) -> bool:
        mounted = self._world.mounted_ids
        return (a in mounted and name_b in self._static) or (b in mounted and name_a in self._static)
