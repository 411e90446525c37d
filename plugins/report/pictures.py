"""Top and side views of the scene at each placement of a plan (matplotlib)."""

from __future__ import annotations

import re
from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import numpy.typing as npt
from matplotlib.patches import Polygon, Rectangle
from tampkit_plugins.report.shapes import colour, footprint

from tampkit.model import GeometricPlan, GeometricState, PrimitiveKind, Scene

Heatmap = tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64], str]
"""x values, y values, probabilities (len(y), len(x)) and what they are the probability of."""


def draw_state(scene: Scene, state: GeometricState, title: str, path: Path, heatmap: Heatmap | None = None) -> Path:
    """Top and side views of ``state`` as a PNG at ``path``; with ``heatmap``,
    the top view shows that probability map under outlines of the objects."""
    matplotlib.use("Agg")
    figure, (top, side) = plt.subplots(1, 2, figsize=(11, 4.2), gridspec_kw={"width_ratios": [1.25, 1]})
    if heatmap is not None:
        xs, ys, probabilities, label = heatmap
        image = top.pcolormesh(xs, ys, probabilities, shading="auto", vmin=0.0, vmax=1.0, cmap="viridis", zorder=0)
        figure.colorbar(image, ax=top, label=f"Pr{label}" if label.startswith("(") else label, shrink=0.8)
    cups = 0
    drawn = sorted(scene.objects, key=lambda o: state[o.name].position[2])
    for obj in drawn:
        pose = state[obj.name]
        shade = colour(obj, cups)
        cups += obj.type == "cup"
        outline = {"facecolor": "none", "edgecolor": "white", "lw": 0.8} if heatmap else {"facecolor": shade}
        if not (heatmap and obj.type == "table"):
            top.add_patch(Polygon(footprint(obj, pose), closed=True, **{"edgecolor": "black", "lw": 0.6, **outline}))
        x, _, z = pose.position
        side.add_patch(
            Rectangle((x - obj.size[0] / 2, z), obj.size[0], obj.size[2], facecolor=shade, edgecolor="black", lw=0.6)
        )
        if obj.type == "cup":
            top.annotate(obj.name, pose.position[:2], ha="center", va="center", fontsize=7, color="white")
    surfaces = [o for o in scene.objects if o.type != "table"] or list(scene.objects)
    xs = [state[o.name].position[0] for o in surfaces]
    ys = [state[o.name].position[1] for o in surfaces]
    zs = [state[o.name].position[2] for o in surfaces]
    top.set(xlim=(min(xs) - 0.3, max(xs) + 0.3), ylim=(min(ys) - 0.3, max(ys) + 0.3), xlabel="x (m)", ylabel="y (m)")
    top.set_title("top view")
    side.set(xlim=(min(xs) - 0.3, max(xs) + 0.3), ylim=(min(zs) - 0.05, max(zs) + 0.25), xlabel="x (m)")
    side.set(ylabel="z (m)", title="side view (from -y)")
    for axes in (top, side):
        axes.set_aspect("equal")
        axes.grid(alpha=0.3)
    figure.suptitle(f"{scene.name}: {title}")
    figure.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path


def _slug(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "_", text.lower()).strip("_")


def draw_plan(scene: Scene, plan: GeometricPlan, directory: Path) -> list[Path]:
    """Write the initial scene, the scene after each placement and the final
    scene as PNGs into ``directory``; return their paths."""
    pictures = [(directory / "00_initial.png", plan.initial, "before the plan")]
    for index, step in enumerate(plan.steps, start=1):
        if step.primitive.kind is PrimitiveKind.MOVE:
            name = f"{index:02d}_{_slug(str(step.action))}.png"
            pictures.append((directory / name, step.state, f"after step {index}, {step.action}"))
    final = plan.steps[-1].state if plan.steps else plan.initial
    pictures.append((directory / "final.png", final, "at the end"))
    for path, state, title in pictures:
        draw_state(scene, state, title, path)
    return [path for path, _, _ in pictures]
