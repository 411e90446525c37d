"""What the reporter draws for one run, and the drawing of it, wherever it runs."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from tampkit_plugins.report.heatmaps import Heatmap

from tampkit.model import GeometricPlan, Scene

PICTURES = "pictures"
ANIMATION = "animation"
DRAWING_MODULES = {
    PICTURES: ("tampkit_plugins.report.pictures",),
    ANIMATION: ("tampkit_plugins.report.animation", "plotly.io.json"),
}
"""The modules each output draws with (plotly imports its JSON writer on first use)."""


@dataclass(frozen=True)
class DrawJob:
    """The files of one run's plan to write into ``directory``: the pictures
    (under ``pictures/``, with ``heatmaps`` by step number if given) and the
    animation (``plan.html``), as ``outputs`` names them."""

    scene: Scene
    plan: GeometricPlan
    directory: Path
    outputs: tuple[str, ...]
    heatmaps: dict[int, Heatmap] | None = None


def draw(job: DrawJob) -> list[str]:
    """Write ``job``'s files; one line for each output that failed, naming it and why."""
    failures = []
    for output in job.outputs:
        try:
            _draw(job, output)
        except Exception as error:  # whatever goes wrong drawing, the run's result stands
            failures.append(f"could not write the {output}: {type(error).__name__}: {error}")
    return failures


def _draw(job: DrawJob, output: str) -> None:
    if output == PICTURES:
        from tampkit_plugins.report.pictures import draw_plan

        draw_plan(job.scene, job.plan, job.directory / "pictures", job.heatmaps)
    else:
        from tampkit_plugins.report.animation import animate_plan

        animate_plan(job.scene, job.plan, job.directory / "plan.html")
