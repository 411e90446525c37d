"""A self-contained 3D animation of a plan (plotly).

With the physics check's tracks of the robot and the objects, the frames
follow simulated time (one every :data:`FRAME_SECONDS`, at most
:data:`MAX_FRAMES`): the objects at their simulated poses and the robot as
lines through its links, each frame labelled with its time and the step
running. Without them (no robot, no simulation), one frame per step shows
the planned poses after it.

The figure is written as plain data, in the form plotly's figure objects would
give it, with plotly's default template: building it from those objects
validated every trace three times over, most of the page's cost.
"""

from __future__ import annotations

import bisect
import json
from collections.abc import Sequence
from importlib.resources import files
from pathlib import Path
from typing import Any

import numpy as np
import plotly.io as pio
from tampkit_plugins.report.shapes import chains, colours, footprint

from tampkit.components import RobotTrack, SimulationResult
from tampkit.model import GeometricPlan, GeometricState, Scene, Shape, WorldObject

Trace = dict[str, Any]

FRAME_SECONDS = 0.2
"""Simulated seconds between the frames of a simulated plan (more when it would need over :data:`MAX_FRAMES`)."""
MAX_FRAMES = 300
"""The most frames a simulated plan gets, which keeps the page a few MB."""
ROBOT_COLOUR = "#33363b"
_DECIMALS = 4
_CROWDED = 20
"""A slider of more frames than this has no tick labels, only the current frame's name over it."""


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
        "x": xs.round(_DECIMALS),
        "y": ys.round(_DECIMALS),
        "z": zs.round(_DECIMALS),
        "i": i,
        "j": j,
        "k": k,
        "color": shade,
        "flatshading": True,
        "name": obj.name,
        "hovertext": obj.name,
    }


def _meshes(scene: Scene, state: GeometricState, objects: Sequence[WorldObject] | None = None) -> list[Trace]:
    shades = colours(scene.objects)
    return [_prism(obj, state, shades[obj.name]) for obj in (scene.objects if objects is None else objects)]


def frame_times(end: float) -> list[float]:
    """The simulated times of the frames of a simulation that ends at ``end``:
    every :data:`FRAME_SECONDS` (or farther apart, for at most
    :data:`MAX_FRAMES`) from 0, and ``end``."""
    interval = max(FRAME_SECONDS, end / (MAX_FRAMES - 1))
    count = int(np.ceil(end / interval - 1e-9))
    return [k * interval for k in range(count)] + [end]


def _robot(track: RobotTrack, link_chains: list[list[int]], sample: int) -> list[Trace]:
    """The robot at ``sample`` as one line (with a marker per link) per chain."""
    traces = []
    for chain in link_chains:
        points = track.positions[sample, chain].round(_DECIMALS)
        traces.append(
            {
                "type": "scatter3d",
                "mode": "lines+markers",
                "x": points[:, 0],
                "y": points[:, 1],
                "z": points[:, 2],
                "line": {"color": ROBOT_COLOUR, "width": 7},
                "marker": {"color": ROBOT_COLOUR, "size": 3},
                "name": f"robot to {track.links[chain[-1]]}",
                "hovertext": [track.links[link] for link in chain],
            }
        )
    return traces


def _step_frames(scene: Scene, plan: GeometricPlan) -> tuple[list[Trace], list[dict[str, Any]]]:
    """The whole scene as planned, and one frame per step."""
    states = [("start", plan.initial)] + [(f"{i}: {s.action}", s.state) for i, s in enumerate(plan.steps, 1)]
    frames = [{"data": _meshes(scene, state), "name": label} for label, state in states]
    return frames[0]["data"], frames


def _simulated_frames(
    scene: Scene, plan: GeometricPlan, simulation: SimulationResult, track: RobotTrack, times: list[float]
) -> tuple[list[Trace], list[dict[str, Any]]]:
    """The whole scene at the start, and a frame for the robot's last sample
    at or before each of ``times`` (once each) that redraws what moves: the
    robot, and the movable objects at their tracked poses then. A frame's
    name is the sample's time and the step running."""
    fixed = [obj for obj in scene.objects if not obj.movable]
    moving = [obj for obj in scene.objects if obj.movable]
    link_chains = chains(track.parents)
    redrawn = list(range(len(fixed), len(scene.objects) + len(link_chains)))
    samples = sorted({max(bisect.bisect_right(track.times, time) - 1, 0) for time in times})
    frames = []
    for sample in samples:
        time = track.times[sample]
        poses = {}
        for obj in moving:
            if obj.name in simulation.tracks:
                tracked = simulation.tracks[obj.name]
                poses[obj.name] = tracked.poses[max(bisect.bisect_right(tracked.times, time) - 1, 0)]
        step = bisect.bisect_right(simulation.step_starts, time)
        running = f"step {step}: {plan.steps[step - 1].action}" if step else "start"
        frames.append(
            {
                "data": [*_meshes(scene, plan.initial.with_poses(poses), moving), *_robot(track, link_chains, sample)],
                "traces": redrawn,
                "name": f"{time:.2f} s, {'end' if sample == len(track.times) - 1 else running}",
            }
        )
    return [*_meshes(scene, plan.initial, fixed), *frames[0]["data"]], frames


def _ranges(traces: list[Trace]) -> dict[str, list[float]]:
    """Each axis's range over every point of ``traces``, with a margin."""
    ranges = {}
    for axis in "xyz":
        values = np.concatenate([np.asarray(trace[axis], dtype=np.float64) for trace in traces])
        low, high = float(values.min()), float(values.max())
        margin = 0.05 * max(high - low, 0.1)
        ranges[axis] = [round(low - margin, 3), round(high + margin, 3)]
    return ranges


def animate_plan(scene: Scene, plan: GeometricPlan, path: Path, simulation: SimulationResult | None = None) -> Path:
    """Write ``path``: an HTML page that animates the plan, with a slider and
    a play button. With ``simulation`` (the physics check of ``plan``) and
    its robot track, the frames follow simulated time; otherwise there is
    one frame per step (see the module's description)."""
    track = simulation.robot_track if simulation is not None else None
    if simulation is not None and track is not None and track.times:
        times = frame_times(track.times[-1])
        data, frames = _simulated_frames(scene, plan, simulation, track, times)
        duration = round(1000 * times[1]) if len(times) > 1 else 0  # in simulated time
        title, prefix = f"{scene.name}: {len(plan.steps)} steps, simulated for {track.times[-1]:.1f} s", ""
    else:
        data, frames = _step_frames(scene, plan)
        duration, title, prefix = 700, f"{scene.name}: {len(plan.steps)} steps", "after step "
    steps = [
        {
            "args": [[f["name"]], {"frame": {"duration": 0, "redraw": True}, "mode": "immediate"}],
            "label": f["name"],
            "method": "animate",
        }
        for f in frames
    ]
    play = {
        "args": [None, {"frame": {"duration": duration, "redraw": True}, "fromcurrent": True}],
        "label": "play",
        "method": "animate",
    }
    pause = {
        "args": [[None], {"frame": {"duration": 0, "redraw": False}, "mode": "immediate"}],
        "label": "pause",
        "method": "animate",
    }
    ranges = _ranges([*data, *(trace for frame in frames for trace in frame["data"])])
    spans = {axis: high - low for axis, (low, high) in ranges.items()}
    layout = {
        "title": {"text": title},
        "scene": {
            "aspectmode": "manual",
            "aspectratio": {axis: span / max(spans.values()) for axis, span in spans.items()},
            **{f"{axis}axis": {"title": {"text": f"{axis} (m)"}, "range": ranges[axis]} for axis in "xyz"},
        },
        "sliders": [_slider(steps, prefix)],
        "updatemenus": [{"type": "buttons", "buttons": [play, pause], "x": 0.05, "y": 0.05}],
        "showlegend": False,
        "template": _default_template(),
    }
    figure = {"data": data, "layout": layout, "frames": frames}
    path.parent.mkdir(parents=True, exist_ok=True)
    pio.write_html(figure, path, include_plotlyjs=True, full_html=True, validate=False)
    return path


def _slider(steps: list[dict[str, Any]], prefix: str) -> dict[str, Any]:
    """The frame slider; with many frames, only the current one's name shows."""
    if len(steps) <= _CROWDED:
        return {"steps": steps, "currentvalue": {"prefix": prefix}}
    return {
        "steps": steps,
        "currentvalue": {"prefix": prefix, "font": {"color": "#2a3f5f"}},
        "font": {"color": "rgba(0,0,0,0)"},
        "ticklen": 0,
    }


def _default_template() -> dict[str, Any]:
    """Plotly's default look (``plotly``), as its figure objects embed it."""
    template: dict[str, Any] = json.loads(files("plotly").joinpath("package_data/templates/plotly.json").read_text())
    return template
