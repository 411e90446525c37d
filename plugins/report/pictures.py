"""Top and side views of the scene at each placement of a plan (matplotlib)."""

from __future__ import annotations

import re
from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
from matplotlib.patches import Polygon, Rectangle
from tampkit_plugins.report.shapes import colour, footprint

from tampkit.model import GeometricPlan, GeometricState, PrimitiveKind, Scene


def _draw(scene: Scene, state: GeometricState, title: str, path: Path) -> None:
    figure, (top, side) = plt.subplots(1, 2, figsize=(11, 4.2), gridspec_kw={"width_ratios": [1.25, 1]})
    cups = 0
    drawn = sorted(scene.objects, key=lambda o: state[o.name].position[2])
    for obj in drawn:
        pose = state[obj.name]
        shade = colour(obj, cups)
        cups += obj.type == "cup"
        top.add_patch(Polygon(footprint(obj, pose), closed=True, facecolor=shade, edgecolor="black", lw=0.6))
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


def _slug(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "_", text.lower()).strip("_")


def draw_plan(scene: Scene, plan: GeometricPlan, directory: Path) -> list[Path]:
    """Write the initial scene, the scene after each placement and the final
    scene as PNGs into ``directory``; return their paths."""
    matplotlib.use("Agg")
    pictures = [(directory / "00_initial.png", plan.initial, "before the plan")]
    for index, step in enumerate(plan.steps, start=1):
        if step.primitive.kind is PrimitiveKind.MOVE:
            name = f"{index:02d}_{_slug(str(step.action))}.png"
            pictures.append((directory / name, step.state, f"after step {index}, {step.action}"))
    final = plan.steps[-1].state if plan.steps else plan.initial
    pictures.append((directory / "final.png", final, "at the end"))
    for path, state, title in pictures:
        _draw(scene, state, title, path)
    return [path for path, _, _ in pictures]
