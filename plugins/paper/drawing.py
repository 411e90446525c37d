"""Pictures of scenes with matplotlib: a plan view and a side view."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.axes import Axes
from matplotlib.patches import Circle, Rectangle

from tampkit.model import GeometricState, Scene, Shape

COLOURS = {"table": "#d9c9a3", "tray": "#8c6d46", "saucer": "#b0b0b0", "cup": "#3b6fb6", "obstacle": "#b65c3b"}


def _draw_objects(plan: Axes, side: Axes, scene: Scene, state: GeometricState) -> None:
    order = sorted(scene.objects, key=lambda o: state[o.name].position[2])
    for obj in order:
        x, y, z = state[obj.name].position
        sx, sy, sz = obj.size
        colour = COLOURS.get(obj.type, "#777777")
        if obj.type != "table":
            if obj.shape in (Shape.CUP, Shape.CYLINDER):
                plan.add_patch(Circle((x, y), sx / 2, facecolor=colour, edgecolor="black", alpha=0.8))
            else:
                plan.add_patch(Rectangle((x - sx / 2, y - sy / 2), sx, sy, facecolor=colour, edgecolor="black"))
            plan.annotate(obj.name, (x, y), ha="center", va="center", fontsize=7, color="white")
        side.add_patch(Rectangle((x - sx / 2, z), sx, sz, facecolor=colour, edgecolor="black", alpha=0.8))


def draw_state(scene: Scene, state: GeometricState, title: str, path: Path) -> Path:
    """A plan view (around the non-table objects) and a side view of ``state``, saved as PNG."""
    figure, (plan, side) = plt.subplots(1, 2, figsize=(9, 4))
    _draw_objects(plan, side, scene, state)
    xs = [state[o.name].position[0] for o in scene.objects if o.type != "table"]
    ys = [state[o.name].position[1] for o in scene.objects if o.type != "table"]
    zs = [state[o.name].position[2] + o.size[2] for o in scene.objects]
    plan.set_xlim(min(xs) - 0.25, max(xs) + 0.25)
    plan.set_ylim(min(ys) - 0.25, max(ys) + 0.25)
    side.set_xlim(min(xs) - 0.25, max(xs) + 0.25)
    side.set_ylim(0.6, max(zs) + 0.1)
    for axes, label in ((plan, "y (m)"), (side, "z (m)")):
        axes.set_aspect("equal")
        axes.set_xlabel("x (m)")
        axes.set_ylabel(label)
    plan.set_title("plan view")
    side.set_title("side view")
    figure.suptitle(title, fontsize=8)
    figure.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return path


def draw_heatmap(
    scene: Scene,
    state: GeometricState,
    grid: tuple[object, object, object],
    title: str,
    path: Path,
    marks: Mapping[str, tuple[float, float]] | None = None,
) -> Path:
    """A probability map over an x-y grid with the scene's footprints drawn on top, saved as PNG."""
    xs, ys, probabilities = grid
    figure, axes = plt.subplots(figsize=(6, 5))
    image = axes.pcolormesh(xs, ys, probabilities, shading="auto", vmin=0.0, vmax=1.0, cmap="viridis")
    figure.colorbar(image, ax=axes, label="probability")
    for obj in scene.objects:
        if obj.type == "table":
            continue
        x, y, _ = state[obj.name].position
        sx, sy, _ = obj.size
        if obj.shape in (Shape.CUP, Shape.CYLINDER):
            axes.add_patch(Circle((x, y), sx / 2, fill=False, edgecolor="white"))
        else:
            axes.add_patch(Rectangle((x - sx / 2, y - sy / 2), sx, sy, fill=False, edgecolor="white"))
    for name, (x, y) in (marks or {}).items():
        axes.annotate(name, (x, y), color="white", fontsize=7, ha="center")
    axes.set_aspect("equal")
    axes.set_xlabel("x (m)")
    axes.set_ylabel("y (m)")
    axes.set_title(title, fontsize=8)
    figure.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return path
