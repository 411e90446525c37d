"""The built-in reporter: pictures and a 3D animation of every run's plan.

After each run with an output directory it writes, as the ``output`` config
section asks (``output.pictures``, ``output.animation``):

* ``pictures/NN_<step>.png``: top and side views of the scene before the
  plan, after each placement, and at the end (with ``output.heatmaps``, each
  placement's top view shows where that placement's literals hold);
* ``plan.html``: a self-contained 3D animation of the plan (plotly, with its
  JavaScript inlined, so it opens in a browser without network).

They are drawn by the report worker (:mod:`tampkit_plugins.report.client`),
which imports matplotlib and plotly while the run plans; the run's end waits
for the files. What fails there is one warning line on standard error; the
run's ``result.json`` is written before, whatever happens here.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING

from tampkit_plugins.report.client import DrawingWorker, worker
from tampkit_plugins.report.job import ANIMATION, PICTURES, DrawJob

from tampkit import hookimpl

if TYPE_CHECKING:
    from tampkit.components import PredicateModel
    from tampkit.model import Scene
    from tampkit.results import RunResult
    from tampkit.run_context import RunInfo


class Reporter:
    """Observer that starts the report worker and remembers the scene at run
    start, and has the worker draw the plan at run end."""

    def __init__(self) -> None:
        self._scene: Scene | None = None
        self._options: dict[str, object] = {}
        self._model: PredicateModel | None = None
        self._outputs: tuple[str, ...] = ()
        self._worker: DrawingWorker | None = None
        self._not_started = ""

    @hookimpl
    def tampkit_on_run_start(self, run: RunInfo) -> None:
        self._scene = run.scene
        self._options = dict(run.output)
        self._model = run.predicates
        self._outputs = tuple(o for o in (PICTURES, ANIMATION) if self._options.get(o, True))
        self._worker, self._not_started = None, ""
        if run.output_dir is not None and self._outputs:
            try:
                self._worker = worker(list(self._outputs))
            except OSError as error:
                self._not_started = f"could not start the report worker ({error}); no {' or '.join(self._outputs)}"

    @hookimpl
    def tampkit_on_run_end(self, result: RunResult, output_dir: Path | None) -> None:
        if output_dir is None or self._scene is None or result.geometric_plan is None or not self._outputs:
            return
        failures = [self._not_started] if self._not_started else []
        heatmaps = None
        if PICTURES in self._outputs and self._options.get("heatmaps", False) and self._model and result.symbolic_plan:
            from tampkit_plugins.report.heatmaps import plan_heatmaps

            try:
                heatmaps = plan_heatmaps(self._model, self._scene, result.geometric_plan, result.symbolic_plan)
            except Exception as error:  # whatever goes wrong here, the run's result stands
                failures.append(f"could not compute the heatmaps: {type(error).__name__}: {error}")
        if self._worker is not None:
            job = DrawJob(self._scene, result.geometric_plan, output_dir, self._outputs, heatmaps)
            failures += self._worker.draw(job)
        for failure in failures:
            print(f"tampkit: warning: {failure}", file=sys.stderr)


reporter = Reporter()
"""The plugin object the entry point names."""
