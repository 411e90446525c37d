"""How long each physics step is: short while objects move by themselves or a
hand is near one, long while only the robot (and what it holds) moves in
free space.

A falling, sliding or nesting cup, and fingers closing on one, need short
steps; a stiffly driven arm moving through free space does not, and it is
where a plan spends most of its time. Judging reads a velocity per awake
body and a pose per body and hand, so the pace is judged again only once
per long step.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import sapien.physx as physx
from tampkit_plugins.sapien_sim.params import SapienParams
from tampkit_plugins.sapien_sim.urdf import FloatArray
from tampkit_plugins.sapien_sim.world import World


class Pace:
    """Chooses the length of the next physics step."""

    def __init__(self, world: World, params: SapienParams, hands: Callable[[], list[FloatArray]]) -> None:
        self._bodies = [(name, body, world.reach[name]) for name, body in world.bodies.items()]
        self._hands = hands
        self._fine = params.timestep
        self._coarse = max(params.robot_timestep, params.timestep)
        self._rest_speed = params.rest_speed
        self._near = params.near_distance
        self._judged_at = -math.inf
        self._last_hands: list[FloatArray] = []
        self._close = False
        self.quiet = False
        """Whether every object but the held one was at rest when last judged."""

    def step(self, time: float, held: str | None, near: bool) -> float:
        """The length of the step that starts at ``time`` while ``held`` is in the
        gripper; ``near`` tells whether the robot is within contact offset of another object."""
        if time - self._judged_at >= self._coarse - 1e-9:
            self._judged_at = time
            bodies = [(body, reach) for name, body, reach in self._bodies if name != held and not body.kinematic]
            self.quiet = not any(self._moves(body, reach) for body, reach in bodies)
            self._close = self._near_hand(bodies)
        return self._coarse if self.quiet and not (near or self._close) else self._fine

    def _near_hand(self, bodies: list[tuple[physx.PhysxRigidDynamicComponent, float]]) -> bool:
        """Whether a hand is, or within the next two long steps may come, within
        ``near_distance`` of the reach of one of ``bodies`` (a hand is taken to go
        on as far as it went since the last judgement)."""
        hands = self._hands()
        last, self._last_hands = self._last_hands, hands
        reaches = [self._near + 2 * math.dist(now, before) for now, before in zip(hands, last or hands, strict=True)]
        for body, reach in bodies:
            centre = body.entity_pose.p
            for hand, hand_reach in zip(hands, reaches, strict=True):
                if math.dist(hand, centre) < reach + hand_reach:
                    return True
        return False

    def _moves(self, body: physx.PhysxRigidDynamicComponent, reach: float) -> bool:
        """Whether some point of ``body`` within ``reach`` of its frame moves faster than the rest speed."""
        if body.is_sleeping:
            return False
        speed = math.hypot(*body.linear_velocity) + math.hypot(*body.angular_velocity) * reach
        return speed >= self._rest_speed
