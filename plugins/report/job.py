"""What the report worker draws for one run (the pictures), and how a failed output is told."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from tampkit_plugins.report.heatmaps import Heatmap

from tampkit.model import GeometricPlan, Scene


@dataclass(frozen=True)
class PicturesJob:
    """The pictures of one run's plan, to write into ``directory``, with
    ``heatmaps`` by step number if given."""

    scene: Scene
    plan: GeometricPlan
    directory: Path
    heatmaps: dict[int, Heatmap] | None = None


def failure(output: str, error: Exception) -> str:
    """The line that says why ``output`` was not written."""
    return f"could not write the {output}: {type(error).__name__}: {error}"
