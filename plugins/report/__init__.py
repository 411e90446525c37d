"""The built-in reporter: pictures and a 3D animation of every run's plan.

After each run with an output directory it writes, as the ``output`` config
section asks (``output.pictures``, ``output.animation``):

* ``pictures/NN_<step>.png``: top and side views of the scene before the
  plan, after each placement, and at the end (with ``output.heatmaps``, each
  placement's top view shows where that placement's literals hold);
* ``plan.html``: a self-contained 3D animation of the plan (plotly, with its
  JavaScript inlined, so it opens in a browser without network).
"""

from __future__ import annotations

import importlib
import threading
from pathlib import Path
from typing import TYPE_CHECKING

from tampkit import hookimpl

if TYPE_CHECKING:
    from tampkit.components import PredicateModel
    from tampkit.model import Scene
    from tampkit.results import RunResult
    from tampkit.run_context import RunInfo


class Reporter:
    """Observer that remembers the scene at run start and draws the plan at run end."""

    def __init__(self) -> None:
        self._scene: Scene | None = None
        self._options: dict[str, object] = {}
        self._model: PredicateModel | None = None

    @hookimpl
    def tampkit_on_run_start(self, run: RunInfo) -> None:
        self._scene = run.scene
        self._options = dict(run.output)
        self._model = run.predicates
        wanted = [name for option, modules in DRAWING_MODULES if self._options.get(option, True) for name in modules]
        if run.output_dir is not None and wanted:
            threading.Thread(target=_import, args=(wanted,), name="tampkit-report-import", daemon=True).start()

    @hookimpl
    def tampkit_on_run_end(self, result: RunResult, output_dir: Path | None) -> None:
        if output_dir is None or self._scene is None or result.geometric_plan is None:
            return
        if self._options.get("pictures", True):
            from tampkit_plugins.report.pictures import draw_plan

            wanted = self._options.get("heatmaps", False) and self._model is not None and result.symbolic_plan
            heatmaps = (self._model, result.symbolic_plan) if wanted else None
            draw_plan(self._scene, result.geometric_plan, output_dir / "pictures", heatmaps)  # type: ignore[arg-type]
        if self._options.get("animation", True):
            from tampkit_plugins.report.animation import animate_plan

            animate_plan(self._scene, result.geometric_plan, output_dir / "plan.html")


DRAWING_MODULES = (
    ("pictures", ("tampkit_plugins.report.pictures",)),
    ("animation", ("tampkit_plugins.report.animation", "plotly.io.json")),
)
"""The modules each output option draws with (plotly imports its JSON writer on
first use); matplotlib's and plotly's imports take about half a second, so they
start at run start, in a thread that runs while the planners wait on their
worker processes and native code."""


def _import(modules: list[str]) -> None:
    for module in modules:
        importlib.import_module(module)


reporter = Reporter()
"""The plugin object the entry point names."""
