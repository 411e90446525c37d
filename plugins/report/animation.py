"""A self-contained 3D animation of a plan: one frame per step (plotly).

The figure is written as plain data, in the form plotly's figure objects would
give it, with plotly's default template: building it from those objects
validated every trace three times over, most of the page's cost.
"""

from __future__ import annotations

import json
from importlib.resources import files
from pathlib import Path
from typing import Any

import numpy as np
import plotly.io as pio
from tampkit_plugins.report.shapes import colours, footprint

from tampkit.model import GeometricPlan, GeometricState, Scene, Shape, WorldObject

Trace = dict[str, Any]


def _prism(obj: WorldObject, state: GeometricState, shade: str) -> Trace:
    """The object as a closed prism over its footprint."""
    pose = state[obj.name]
    ring = footprint(obj, pose, segments=20)
    n = len(ring)
    z0 = pose.position[2]
    z1 = z0 + obj.size[2]
    xs = np.concatenate([ring[:, 0], ring[:, 0], [pose.position[0]] * 2])
    ys = np.concatenate([ring[:, 1], ring[:, 1], [pose.position[1]] * 2])
    zs = np.concatenate([[z0] * n, [z1] * n, [z0, z1]])
    i, j, k = [], [], []
    for a in range(n):
        b = (a + 1) % n
        i += [a, b, 2 * n, n + a]
        j += [b, n + b, b, n + b]
        k += [n + a, n + a, a, 2 * n + 1]
    if obj.shape is Shape.CUP:
        # an open cup: drop the lid triangles so the inside shows
        keep = [t for t in range(len(i)) if t % 4 != 3]
        i, j, k = [i[t] for t in keep], [j[t] for t in keep], [k[t] for t in keep]
    return {
        "type": "mesh3d",
        "x": xs,
        "y": ys,
        "z": zs,
        "i": i,
        "j": j,
        "k": k,
        "color": shade,
        "flatshading": True,
        "name": obj.name,
        "hovertext": obj.name,
    }


def _meshes(scene: Scene, state: GeometricState) -> list[Trace]:
    shades = colours(scene.objects)
    return [_prism(obj, state, shades[obj.name]) for obj in scene.objects]


def animate_plan(scene: Scene, plan: GeometricPlan, path: Path) -> Path:
    """Write ``path``: an HTML page with the scene after every step and a slider."""
    states = [("start", plan.initial)] + [(f"{i}: {s.action}", s.state) for i, s in enumerate(plan.steps, 1)]
    frames = [{"data": _meshes(scene, state), "name": label} for label, state in states]
    steps = [
        {
            "args": [[f["name"]], {"frame": {"duration": 0, "redraw": True}, "mode": "immediate"}],
            "label": f["name"],
            "method": "animate",
        }
        for f in frames
    ]
    play = {
        "args": [None, {"frame": {"duration": 700, "redraw": True}, "fromcurrent": True}],
        "label": "play",
        "method": "animate",
    }
    layout = {
        "title": {"text": f"{scene.name}: {len(plan.steps)} steps"},
        "scene": {
            "aspectmode": "data",
            **{f"{axis}axis": {"title": {"text": f"{axis} (m)"}} for axis in "xyz"},
        },
        "sliders": [{"steps": steps, "currentvalue": {"prefix": "after step "}}],
        "updatemenus": [{"type": "buttons", "buttons": [play], "x": 0.05, "y": 0.05}],
        "showlegend": False,
        "template": _default_template(),
    }
    figure = {"data": frames[0]["data"], "layout": layout, "frames": frames}
    path.parent.mkdir(parents=True, exist_ok=True)
    pio.write_html(figure, path, include_plotlyjs=True, full_html=True, validate=False)
    return path


def _default_template() -> dict[str, Any]:
    """Plotly's default look (``plotly``), as its figure objects embed it."""
    template: dict[str, Any] = json.loads(files("plotly").joinpath("package_data/templates/plotly.json").read_text())
    return template
