"""The built-in reporter: pictures and a 3D animation of every run's plan.

After each run with an output directory it writes, as the ``output`` config
section asks (``output.pictures``, ``output.animation``):

* ``pictures/NN_<step>.png``: top and side views of the scene before the
  plan, after each placement, and at the end (unless ``output.heatmaps`` is
  false, each placement's top view shows where that placement's literals hold
  and where the placed object would be blocked), with the
  robot as the physics check had it then, when it tracked one;
* ``plan.html``: a self-contained 3D animation of the plan (plotly, with its
  JavaScript inlined, so it opens in a browser without network): of the plan
  as the physics check executed it, the robot moving and carrying the
  objects over simulated time, when the run's simulation tracked a robot;
  otherwise of the planned scene after each step.

The pictures are drawn by the report worker
(:mod:`tampkit_plugins.report.client`), which imports matplotlib while the
run's components are built and it plans, and the animation here meanwhile;
the run's end waits for the files. What fails is one warning line on
standard error; the run's ``result.json`` is written before, whatever
happens here.
"""

from __future__ import annotations

import sys
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from tampkit_plugins.report.client import DrawingWorker, worker
from tampkit_plugins.report.job import PicturesJob, failure, robot_lines

from tampkit import hookimpl

if TYPE_CHECKING:
    from tampkit.components import PredicateModel
    from tampkit.model import Scene
    from tampkit.results import RunResult
    from tampkit.run_context import RunInfo


class Reporter:
    """Observer that starts the report worker when a run is set up, remembers
    the scene at run start, and draws the plan at run end."""

    def __init__(self) -> None:
        self._scene: Scene | None = None
        self._options: dict[str, object] = {}
        self._model: PredicateModel | None = None
        self._worker: DrawingWorker | None = None
        self._not_started = ""

    @hookimpl
    def tampkit_on_setup(self, output_dir: Path | None, output: Mapping[str, Any]) -> None:
        """Start the report worker (its imports overlap the set-up) when pictures are wanted."""
        self._worker, self._not_started = None, ""
        if output_dir is not None and output.get("pictures", True):
            try:
                self._worker = worker()
            except OSError as error:
                self._not_started = f"could not start the report worker ({error}); no pictures"

    @hookimpl
    def tampkit_on_run_start(self, run: RunInfo) -> None:
        """Remember the scene, the output options and the predicate model for the run's end."""
        self._scene = run.scene
        self._options = dict(run.output)
        self._model = run.predicates

    @hookimpl
    def tampkit_on_run_end(self, result: RunResult, output_dir: Path | None) -> None:
        """Write the pictures and the animation of the run's plan; any failure is one warning line."""
        if output_dir is None or self._scene is None or result.geometric_plan is None:
            return
        failures = [self._not_started] if self._not_started else []
        drawing = self._worker
        if drawing is not None:
            heatmaps = None
            if self._options.get("heatmaps", True) and self._model is not None and result.symbolic_plan:
                from tampkit_plugins.report.heatmaps import plan_heatmaps

                try:
                    heatmaps = plan_heatmaps(self._model, self._scene, result.geometric_plan, result.symbolic_plan)
                except Exception as error:  # whatever goes wrong here, the run's result stands
                    failures.append(failure("heatmaps", error))
            robot = None
            try:
                robot = robot_lines(result.simulation, len(result.geometric_plan.steps))
            except Exception as error:  # a malformed robot track: the pictures without the robot
                failures.append(failure("robot in the pictures", error))
            try:
                drawing.send(PicturesJob(self._scene, result.geometric_plan, output_dir / "pictures", heatmaps, robot))
            except Exception as error:  # a job that does not pickle: nothing was sent
                failures.append(failure("pictures", error))
                drawing = None
        if self._options.get("animation", True):
            try:
                from tampkit_plugins.report.animation import animate_plan

                animate_plan(self._scene, result.geometric_plan, output_dir / "plan.html", result.simulation)
            except Exception as error:  # whatever goes wrong drawing, the run's result stands
                failures.append(failure("animation", error))
        if drawing is not None:
            failures += drawing.answer()
        for line in failures:
            print(f"tampkit: warning: {line}", file=sys.stderr)


reporter = Reporter()
"""The plugin object the entry point names."""
