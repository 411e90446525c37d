"""How long each physics step is: shortest while the robot knocks an object
it does not hold (is within contact offset of it while it moves fast), short
while the robot touches one or objects move by themselves, short enough
near an object that a hand moves only a few millimetres per step, and long
while only the robot (and what it holds) moves in free space.

Fingers knocking a cup need the shortest steps; fingers closing on a cup
and a falling, sliding or nesting cup need short ones; a fast hand must not
swing past a cup's rim in one step; a stiffly driven arm moving through
free space needs none of this, and it is where a plan spends most of its
time.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import sapien.physx as physx
from tampkit_plugins.sapien_sim.arm_control import FloatArray
from tampkit_plugins.sapien_sim.params import SapienParams
from tampkit_plugins.sapien_sim.world import World


class Pace:
    """Chooses the length of the next physics step."""

    def __init__(self, world: World, params: SapienParams, hands: Callable[[], list[FloatArray]]) -> None:
        self._bodies = [(name, body, world.reach[name]) for name, body in world.bodies.items()]
        self._hands = hands
        self._touching = params.timestep
        self._fine = max(params.object_timestep, params.timestep)
        self._coarse = max(params.robot_timestep, self._fine)
        self._rest_speed = params.rest_speed
        self._impact_speed = params.impact_speed
        self._near = params.near_distance
        self._travel = params.near_travel
        self._judged_at = -math.inf
        self._last_hands: list[list[float]] = []
        self._asleep: dict[physx.PhysxRigidDynamicComponent, list[float]] = {}
        self.quiet = False
        """Whether the centre of every object but the held one was at rest when last judged."""

    def step(self, time: float, held: str | None, near: bool) -> float:
        """The length of the step that starts at ``time`` while ``held`` is in the
        gripper; ``near`` tells whether the robot is within contact offset of another object."""
        elapsed, self._judged_at = time - self._judged_at, time
        bodies = [
            (body, reach, body.is_sleeping) for name, body, reach in self._bodies if name != held and not body.kinematic
        ]
        fastest = max((math.hypot(*body.linear_velocity) for body, _, asleep in bodies if not asleep), default=0.0)
        self.quiet = fastest < self._rest_speed
        if near and fastest >= self._impact_speed:
            return self._touching
        step = self._fine if near or not self.quiet else self._coarse
        return min(step, self._step_near_hands(bodies, elapsed))

    def _step_near_hands(
        self, bodies: list[tuple[physx.PhysxRigidDynamicComponent, float, bool]], elapsed: float
    ) -> float:
        """The longest step in which no hand that is near one of ``bodies`` (within
        ``near_distance`` of its reach, or going to be within two long steps at the
        speed it went in the last step) goes farther than ``near_travel``."""
        hands = [hand.tolist() for hand in self._hands()]
        last, self._last_hands = self._last_hands, hands
        moving = [
            (hand, travel)
            for hand, before in zip(hands, last or hands, strict=True)
            if (travel := math.dist(hand, before)) > 0.0
        ]
        if not moving:
            return self._coarse
        centres = [(self._centre(body, asleep), reach + self._near) for body, reach, asleep in bodies]
        step = self._coarse
        for hand, travel in moving:
            ahead = 2 * self._coarse * travel / elapsed
            if any(math.dist(hand, centre) < near + ahead for centre, near in centres):
                step = min(step, max(self._touching, self._travel * elapsed / travel))
        return step

    def _centre(self, body: physx.PhysxRigidDynamicComponent, asleep: bool) -> list[float]:
        """Where the frame of ``body`` is (remembered while it sleeps, when it cannot move)."""
        if not asleep:
            self._asleep.pop(body, None)
            return body.entity_pose.p.tolist()
        if body not in self._asleep:
            self._asleep[body] = body.entity_pose.p.tolist()
        return self._asleep[body]
