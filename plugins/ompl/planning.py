"""Joint-space path planning with an OMPL geometric planner and the batched collision checker.

A free straight segment from start to goal, or straight segments through via
points the caller suggests where they make no long detour, is taken as it is;
otherwise OMPL plans, checking edges
through a :class:`ompl.base.MotionValidator` subclass that interpolates the
whole edge at the configured resolution and checks all its states in one
vectorised call. The path is then shortened here
(:func:`shortcut`) rather than by OMPL's simplifier, whose time-bounded
passes cost many times the solve and depend on the machine's speed.
"""

from __future__ import annotations

import enum
import itertools
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, replace

import numpy as np
from tampkit_plugins.ompl.collision import CollisionChecker, interpolate
from tampkit_plugins.ompl.robot_model import FloatArray

from tampkit.errors import InputError

GEOMETRIC_PLANNERS = (
    "RRTConnect",
    "RRT",
    "RRTstar",
    "InformedRRTstar",
    "SORRTstar",
    "AORRTC",
    "PRM",
    "PRMstar",
    "BITstar",
    "FMT",
    "BFMT",
    "KPIECE1",
    "BKPIECE1",
    "LBKPIECE1",
)


def check_planner_name(name: str) -> None:
    """Raise :class:`InputError` unless ``name`` is an OMPL geometric planner this plugin drives."""
    if name not in GEOMETRIC_PLANNERS:
        raise InputError(f"motion.params.planner={name!r}: choose one of {', '.join(GEOMETRIC_PLANNERS)}")


class PathSource(enum.Enum):
    """Where a :class:`PathResult`'s path came from."""

    DIRECT = "direct"
    """The free straight segment from start to goal."""
    VIA = "via"
    """Straight segments through via points the caller suggested."""
    PLANNED = "planned"
    """OMPL's exact solution, shortened."""
    NOT_FOUND = "not_found"
    """No path: OMPL found no exact solution in its time (``planner_status`` says why)."""


@dataclass(frozen=True)
class PathResult:
    """A collision-free joint-space path (K, n), or ``None``, with where it came from
    and, where OMPL planned, OMPL's own status (for example "Timeout")."""

    path: FloatArray | None
    source: PathSource
    seconds: float
    planner_status: str = ""


def _values(state: object, dof: int) -> FloatArray:
    return np.array([state[i] for i in range(dof)])  # type: ignore[index]


class JointSpacePlanner:
    """Plans between two configurations of an arm within its joint limits (those of
    the collision checker's kinematics: one planner serves every arm)."""

    def __init__(self, planner: str, planner_range: float, rng: np.random.Generator, shortcuts: int) -> None:
        check_planner_name(planner)
        self.planner = planner
        self.planner_range = planner_range
        self.rng = rng
        self.shortcuts = shortcuts

    def plan(
        self,
        checker: CollisionChecker,
        start: FloatArray,
        goal: FloatArray,
        *,
        time_limit: float,
        simplify_time: float,
        resolution: float,
        vias: Callable[[], Iterable[list[FloatArray]]] = tuple,
        speed: FloatArray | float = 1.0,
        detour: float = np.inf,
    ) -> PathResult:
        """A path from ``start`` to ``goal``; both must be valid. A free straight
        segment is returned as it is, without calling OMPL, and so are the segments
        through the first free sequence of configurations that ``vias()`` suggests if
        they take at most ``detour`` times as long as the straight segment would
        (:func:`duration` at the joints' ``speed``). Otherwise OMPL plans, its path is
        shortened for at most ``simplify_time`` seconds, and the quicker of it and the
        quickest free via path is returned."""
        started = time.perf_counter()
        if checker.motion_valid(start, goal, resolution):
            return PathResult(np.array([start, goal]), PathSource.DIRECT, time.perf_counter() - started)
        longest = detour * duration(np.array([start, goal]), speed)
        best_via: FloatArray | None = None
        best_via_time = np.inf
        for waypoints in vias():
            path = np.array([start, *waypoints, goal])
            if all(checker.motion_valid(a, b, resolution) for a, b in itertools.pairwise(path)):
                taken = duration(path, speed)
                if taken <= longest:
                    return PathResult(path, PathSource.VIA, time.perf_counter() - started)
                if taken < best_via_time:
                    best_via, best_via_time = path, taken
        planned = self._planned(checker, start, goal, time_limit, simplify_time, resolution)
        if best_via is not None and (planned.path is None or best_via_time <= duration(planned.path, speed)):
            return PathResult(best_via, PathSource.VIA, time.perf_counter() - started)
        return replace(planned, seconds=time.perf_counter() - started)

    def _planned(
        self,
        checker: CollisionChecker,
        start: FloatArray,
        goal: FloatArray,
        time_limit: float,
        simplify_time: float,
        resolution: float,
    ) -> PathResult:
        """OMPL's path from ``start`` to ``goal``, shortened (or ``None`` with OMPL's status)."""
        from ompl import base as ob
        from ompl import geometric as og

        started = time.perf_counter()
        dof = len(start)
        space = ob.RealVectorStateSpace(dof)
        bounds = ob.RealVectorBounds(dof)
        lower, upper = checker.kinematics.lower, checker.kinematics.upper
        for i in range(dof):
            bounds.setLow(i, float(lower[i]))
            bounds.setHigh(i, float(upper[i]))
        space.setBounds(bounds)
        setup = og.SimpleSetup(space)
        setup.setStateValidityChecker(lambda state: bool(checker.valid(_values(state, dof))[0]))
        info = setup.getSpaceInformation()

        class EdgeValidator(ob.MotionValidator):  # type: ignore[misc]
            """Checks a whole edge in one batch."""

            def checkMotion(self, a: object, b: object) -> bool:
                return bool(checker.motion_valid(_values(a, dof), _values(b, dof), resolution))

        validator = EdgeValidator(info)
        info.setMotionValidator(validator)
        start_state, goal_state = space.allocState(), space.allocState()
        for i in range(dof):
            start_state[i], goal_state[i] = float(start[i]), float(goal[i])
        setup.setStartAndGoalStates(start_state, goal_state)
        planner = getattr(og, self.planner)(info)
        if self.planner_range > 0 and hasattr(planner, "setRange"):
            planner.setRange(self.planner_range)
        setup.setPlanner(planner)
        status = setup.solve(time_limit)
        if not setup.haveExactSolutionPath():
            return PathResult(None, PathSource.NOT_FOUND, time.perf_counter() - started, status.asString())
        solution = setup.getSolutionPath()
        path = np.array([_values(solution.getState(i), dof) for i in range(solution.getStateCount())])
        path[0], path[-1] = start, goal
        del validator
        if simplify_time > 0:
            path = shortcut(checker, path, resolution, self.rng, self.shortcuts, time.perf_counter() + simplify_time)
        return PathResult(path, PathSource.PLANNED, time.perf_counter() - started, status.asString())


def duration(path: FloatArray, speed: FloatArray | float) -> float:
    """How long ``path`` (K, n) takes with each joint at most at its ``speed`` on every segment."""
    return float(np.sum(np.max(np.abs(np.diff(path, axis=0)) / speed, axis=1)))


def _drop_vertices(checker: CollisionChecker, path: FloatArray, resolution: float) -> FloatArray:
    """``path`` keeping, from each kept vertex, only the furthest vertex that a free straight
    segment reaches (all the segments from one vertex checked in one batch)."""
    kept, i = [0], 0
    while i < len(path) - 1:
        ends = np.arange(i + 2, len(path))
        segments = [interpolate(path[i], path[j], resolution) for j in ends]
        if segments:
            valid = checker.valid(np.vstack(segments))
            bounds = np.cumsum([0] + [len(segment) for segment in segments])
            free = [bool(valid[a:b].all()) for a, b in itertools.pairwise(bounds)]
            reachable = ends[free]
            i = int(reachable[-1]) if len(reachable) else i + 1
        else:
            i += 1
        kept.append(i)
    return path[kept]


def _point_at(path: FloatArray, cumulative: FloatArray, length: float) -> tuple[int, FloatArray]:
    """The segment (index of its first vertex) and the point ``length`` along ``path``."""
    segment = int(np.clip(np.searchsorted(cumulative, length, side="right") - 1, 0, len(path) - 2))
    span = cumulative[segment + 1] - cumulative[segment]
    fraction = 0.0 if span <= 0 else (length - cumulative[segment]) / span
    return segment, path[segment] + fraction * (path[segment + 1] - path[segment])


def shortcut(
    checker: CollisionChecker,
    path: FloatArray,
    resolution: float,
    rng: np.random.Generator,
    attempts: int,
    until: float,
) -> FloatArray:
    """``path`` shortened: vertices dropped where a free straight segment passes them, then up
    to ``attempts`` straight shortcuts between two random points of the path, each kept where
    it is free; no new attempt after the ``time.perf_counter()`` value ``until``."""
    path = _drop_vertices(checker, path, resolution)
    for _ in range(attempts):
        if len(path) < 3 or time.perf_counter() > until:
            break
        cumulative = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
        first, second = np.sort(rng.uniform(0.0, cumulative[-1], size=2))
        (i, a), (j, b) = _point_at(path, cumulative, first), _point_at(path, cumulative, second)
        if i != j and checker.motion_valid(a, b, resolution):
            path = np.vstack([path[: i + 1], a, b, path[j + 1 :]])
    return path


def densify(path: FloatArray, resolution: float) -> FloatArray:
    """The path with its segments interpolated at ``resolution`` (for checking, not output):
    the states :func:`interpolate` gives for each segment, in one batch."""
    steps = np.diff(path, axis=0)
    counts = np.maximum(1, np.ceil(np.linalg.norm(steps, axis=1) / resolution)).astype(int)
    segment = np.repeat(np.arange(len(steps)), counts)
    firsts = np.repeat(np.cumsum(counts) - counts, counts)
    fraction = (np.arange(len(segment)) - firsts) / counts[segment]
    return np.vstack([path[segment] + fraction[:, None] * steps[segment], path[-1:]])
