"""What the report worker draws for one run (the pictures), and how a failed output is told."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt
from tampkit_plugins.report.heatmaps import Heatmap
from tampkit_plugins.report.shapes import chains

from tampkit.components import SimulationResult, StageStatus
from tampkit.model import GeometricPlan, Scene

RobotLines = npt.NDArray[np.float64]
"""The robot in each picture of a plan: ``lines[i]`` is the robot in the state
after step ``i`` (0: the initial state), as the (x, y, z) points of lines
through its link chains, one after another with a row of NaN after each;
shape (steps + 1, points, 3)."""


@dataclass(frozen=True)
class PicturesJob:
    """The pictures of one run's plan, to write into ``directory``, with
    ``heatmaps`` by step number and the ``robot`` if given."""

    scene: Scene
    plan: GeometricPlan
    directory: Path
    heatmaps: dict[int, Heatmap] | None = None
    robot: RobotLines | None = None


def robot_lines(simulation: SimulationResult | None, steps: int) -> RobotLines | None:
    """The robot of ``simulation`` (the physics check of a plan of ``steps``
    steps) in each picture (see :data:`RobotLines`): at its first sample in the
    initial state, and after each step at the sample nearest the step's end
    (the next step's start; the last sample after the last step of a check
    that succeeded). A state the check did not reach (it failed before) has
    only NaN rows, which draw nothing. ``None`` without a robot track."""
    track = simulation.robot_track if simulation is not None else None
    if simulation is None or track is None or not track.times or not track.parents:
        return None
    times = np.asarray(track.times)
    starts = simulation.step_starts
    reached = steps if simulation.status is StageStatus.OK else len(starts) - 1
    ends = np.array([times[0], *(starts[i] if i < len(starts) else times[-1] for i in range(1, reached + 1))])
    samples = np.abs(times[None, :] - ends[:, None]).argmin(axis=1)
    at = np.full((steps + 1, *np.shape(track.positions)[1:]), np.nan)
    at[: len(samples)] = np.asarray(track.positions, dtype=np.float64)[samples]
    gap = np.full((steps + 1, 1, 3), np.nan)
    return np.concatenate([part for chain in chains(track.parents) for part in (at[:, chain], gap)], axis=1)


def failure(output: str, error: Exception) -> str:
    """The line that says why ``output`` was not written."""
    return f"could not write the {output}: {type(error).__name__}: {error}"
