"""Top and side views of the scene at each placement of a plan (matplotlib)."""

from __future__ import annotations

import re
from collections.abc import Mapping
from pathlib import Path

import matplotlib.image
import numpy as np
import numpy.typing as npt
from matplotlib.artist import Artist
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.cm import ScalarMappable
from matplotlib.colors import Normalize
from matplotlib.figure import Figure
from matplotlib.patches import Polygon, Rectangle
from tampkit_plugins.report.heatmaps import Heatmap
from tampkit_plugins.report.job import RobotLines
from tampkit_plugins.report.shapes import colours, footprint

from tampkit.model import GeometricPlan, GeometricState, PrimitiveKind, Scene

DPI = 110
GRID = {"alpha": 0.3}
ROBOT_COLOUR = "#767a81"
ROBOT_STYLE = {"color": ROBOT_COLOUR, "lw": 1.0, "marker": "o", "markersize": 2.6, "markeredgewidth": 0, "zorder": 1.2}
"""The robot: thin grey lines with small joint markers, over the objects' fills and under the grid and labels."""
BLOCKED_COLOUR = "#9a9a9a"
"""A heatmap's cells where the placed object would cut into another object."""


class Canvas:
    """One figure with a top and a side view, drawn again for each state of a
    plan: the axes, ticks and labels are laid out and rendered once, and each
    picture renders only what changes (the objects, a heatmap, the titles) over
    that, in the order a whole draw would, so each PNG is the figure's own.
    ``bounds`` are the states whose objects the views must show; ``heatmaps``
    adds a colour bar for them."""

    def __init__(self, scene: Scene, bounds: list[GeometricState], heatmaps: bool = False) -> None:
        self.scene = scene
        self.figure = Figure(figsize=(11, 4.2), dpi=DPI)
        self._agg = FigureCanvasAgg(self.figure)
        self.top, self.side = self.figure.subplots(1, 2, gridspec_kw={"width_ratios": [1.25, 1]})
        self._shades = colours(scene.objects)
        surfaces = [o for o in scene.objects if o.type != "table"] or list(scene.objects)
        xs = [s[o.name].position[0] for s in bounds for o in surfaces]
        ys = [s[o.name].position[1] for s in bounds for o in surfaces]
        zs = [s[o.name].position[2] for s in bounds for o in surfaces]
        self.top.set(xlim=(min(xs) - 0.3, max(xs) + 0.3), ylim=(min(ys) - 0.3, max(ys) + 0.3))
        self.top.set(xlabel="x (m)", ylabel="y (m)", title="top view")
        self.side.set(xlim=(min(xs) - 0.3, max(xs) + 0.3), ylim=(min(zs) - 0.05, max(zs) + 0.25), xlabel="x (m)")
        self.side.set(ylabel="z (m)", title="side view (from -y)")
        for view in (self.top, self.side):
            view.set_aspect("equal")
            view.grid(**GRID)
        self._colour_bar = None
        if heatmaps:
            mappable = ScalarMappable(Normalize(0.0, 1.0), "viridis")
            # beside the top view, which the heatmap is drawn in
            self._colour_bar = self.figure.colorbar(mappable, cax=self.top.inset_axes((1.03, 0.0, 0.04, 1.0)))
        self.figure.subplots_adjust(left=0.06, right=0.98, bottom=0.12, top=0.86, wspace=0.45 if heatmaps else 0.25)
        self._background: object | None = None
        self._overlays: list[Artist] = []

    def _render_background(self) -> None:
        """Render the figure without objects once, and keep the pixels, and what a whole
        draw renders above the objects: the grid lines and frames of the views and the
        colour bar's label (which changes from picture to picture)."""
        fixed: list[Artist] = [spine for view in (self.top, self.side) for spine in view.spines.values()]
        if self._colour_bar is not None:
            fixed.append(self._colour_bar.ax.yaxis.label)
        for artist in fixed:
            artist.set_visible(False)
        for view in (self.top, self.side):
            view.grid(False)
        self._agg.draw()
        self._background = self._agg.copy_from_bbox(self.figure.bbox)
        for artist in fixed:
            artist.set_visible(True)
        grid_lines: list[Artist] = []
        for view in (self.top, self.side):
            view.grid(**GRID)
            for axis in (view.xaxis, view.yaxis):
                grid_lines += [tick.gridline for tick in axis.get_major_ticks(len(axis.get_majorticklocs()))]
        self._overlays = [*grid_lines, *fixed]

    def draw(
        self,
        state: GeometricState,
        title: str,
        path: Path,
        heatmap: Heatmap | None = None,
        robot: npt.NDArray[np.float64] | None = None,
    ) -> Path:
        """Write the picture of ``state`` as a PNG at ``path``; with ``heatmap``,
        the top view shows that probability map under outlines of the objects;
        with ``robot`` (one state's lines of :data:`~tampkit_plugins.report.job.RobotLines`),
        both views show the robot, clipped to them."""
        if self._background is None:
            self._render_background()
        *drawn, heading = self.place(state, title, heatmap, robot)
        self._agg.restore_region(self._background)
        renderer = self._agg.get_renderer()
        for artist in sorted([*drawn, *self._overlays], key=lambda a: a.get_zorder()):
            artist.draw(renderer)
        heading.draw(renderer)
        path.parent.mkdir(parents=True, exist_ok=True)
        matplotlib.image.imsave(path, self._agg.buffer_rgba(), dpi=DPI, pil_kwargs={"compress_level": 1})
        for artist in drawn:
            artist.remove()
        return path

    def place(
        self,
        state: GeometricState,
        title: str,
        heatmap: Heatmap | None = None,
        robot: npt.NDArray[np.float64] | None = None,
    ) -> list[Artist]:
        """Add the objects of ``state`` (over ``heatmap``) and the ``robot`` (see
        :meth:`draw`) to the views and set the figure's title; return what was
        added, the title last."""
        drawn: list[Artist] = []
        if robot is not None:
            drawn += self.top.plot(robot[:, 0], robot[:, 1], **ROBOT_STYLE)
            drawn += self.side.plot(robot[:, 0], robot[:, 2], **ROBOT_STYLE)
        if heatmap is not None:
            xs, ys, probabilities, label = heatmap
            shown = np.ma.masked_invalid(probabilities)
            cmap = matplotlib.colormaps["viridis"].with_extremes(bad=BLOCKED_COLOUR)
            drawn.append(self.top.pcolormesh(xs, ys, shown, shading="auto", vmin=0.0, vmax=1.0, cmap=cmap, zorder=0))
            if self._colour_bar is not None:
                named = f"Pr{label}" if label.startswith("(") else label
                self._colour_bar.set_label(f"{named}; grey: blocked" if shown.mask.any() else named)
        for obj in sorted(self.scene.objects, key=lambda o: state[o.name].position[2]):
            pose = state[obj.name]
            shade = self._shades[obj.name]
            outline = {"facecolor": "none", "edgecolor": "white", "lw": 0.8} if heatmap else {"facecolor": shade}
            if not (heatmap and obj.type == "table"):
                top = Polygon(footprint(obj, pose), closed=True, **{"edgecolor": "black", "lw": 0.6, **outline})
                drawn.append(self.top.add_patch(top))
            x, _, z = pose.position
            corner = (x - obj.size[0] / 2, z)
            side = Rectangle(corner, obj.size[0], obj.size[2], facecolor=shade, edgecolor="black", lw=0.6)
            drawn.append(self.side.add_patch(side))
            if obj.type == "cup":
                label = self.top.annotate(obj.name, pose.position[:2], ha="center", va="center", fontsize=7)
                label.set_color("white")
                drawn.append(label)
        return [*drawn, self.figure.suptitle(f"{self.scene.name}: {title}")]


def draw_state(scene: Scene, state: GeometricState, title: str, path: Path, heatmap: Heatmap | None = None) -> Path:
    """Top and side views of ``state`` as a PNG at ``path`` (see :meth:`Canvas.draw`)."""
    return Canvas(scene, [state], heatmaps=heatmap is not None).draw(state, title, path, heatmap)


def _slug(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "_", text.lower()).strip("_")


def draw_plan(
    scene: Scene,
    plan: GeometricPlan,
    directory: Path,
    heatmaps: Mapping[int, Heatmap] | None = None,
    robot: RobotLines | None = None,
) -> list[Path]:
    """Write the initial scene, the scene after each placement and the final
    scene as PNGs into ``directory``; return their paths. With ``heatmaps``
    (by step number, see :func:`~tampkit_plugins.report.heatmaps.plan_heatmaps`),
    each placement's picture shows where its literals hold; with ``robot``
    (see :func:`~tampkit_plugins.report.job.robot_lines`), each picture shows
    the robot as it stood then."""
    states = [plan.initial, *(step.state for step in plan.steps)]
    canvas = Canvas(scene, states, heatmaps=heatmaps is not None)
    robots = list(robot) if robot is not None else [None] * len(states)
    paths = [canvas.draw(plan.initial, "before the plan", directory / "00_initial.png", robot=robots[0])]
    for index, step in enumerate(plan.steps, start=1):
        if step.primitive.kind is not PrimitiveKind.MOVE:
            continue
        heatmap = heatmaps[index] if heatmaps is not None else None
        path = directory / f"{index:02d}_{_slug(str(step.action))}.png"
        paths.append(canvas.draw(step.state, f"after step {index}, {step.action}", path, heatmap, robots[index]))
    final = plan.steps[-1].state if plan.steps else plan.initial
    paths.append(canvas.draw(final, "at the end", directory / "final.png", robot=robots[-1]))
    return paths
