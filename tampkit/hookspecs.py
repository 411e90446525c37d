"""The hook specifications of tampkit.

A plugin is a module or object with functions marked ``@tampkit.hookimpl``
whose names are those below. Built-in plugins and third-party ones are
loaded alike, from the ``tampkit`` entry-point group::

    [project.entry-points.tampkit]
    my_optimiser = "my_package.plugin"

Two sorts of hook:

* **Registration** (:func:`tampkit_register_components`): a plugin adds
  named factories for any of the five component kinds to the registry; the
  config then picks one of each kind by name.
* **Observers** (the ``tampkit_on_*`` hooks): every plugin implementing one is
  called, in turn, as the run progresses. Observers must not change the run;
  their return values are ignored, and one that raises is logged as a
  warning naming its plugin while the run goes on (so they take no
  ``wrapper``/``hookwrapper``). Use them for logging, progress displays and
  reports.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pluggy

if TYPE_CHECKING:
    from tampkit.registry import ComponentRegistry
    from tampkit.results import BacktrackEvent, RunResult, StageReport
    from tampkit.run_context import RunInfo

PROJECT_NAME = "tampkit"

hookspec = pluggy.HookspecMarker(PROJECT_NAME)
hookimpl = pluggy.HookimplMarker(PROJECT_NAME)


# --- Registration ---------------------------------------------------------------


@hookspec
def tampkit_register_components(registry: ComponentRegistry) -> None:
    """Register component factories.

    Called once per plugin when the plugin manager is set up, before any run.
    Call ``registry.add(kind, name, factory, params=Schema, description=...)``
    for each component the plugin provides, where ``kind`` is a
    :class:`tampkit.components.ComponentKind`, ``factory`` takes a
    :class:`tampkit.components.ComponentContext` and returns an object
    satisfying the kind's protocol, and ``Schema`` is a dataclass of the
    component's parameters (the config's keys beside ``name``). Import heavy
    libraries inside the factory, not at module level. Returns nothing.
    """


# --- Observers --------------------------------------------------------------------


@hookspec
def tampkit_on_setup(output_dir: Path | None, output: Mapping[str, Any]) -> None:
    """Called once before a run's components are built (which imports their
    libraries and can take a second), with the directory the run writes into
    (``None`` when it writes no files) and its ``output`` config section.
    Observers start slow preparations here, such as a reporter's drawing
    process, so that they overlap the set-up. Returns nothing."""


@hookspec
def tampkit_on_run_start(run: RunInfo) -> None:
    """Called once when a run starts, after every component is built and
    before the initial state is classified. ``run`` describes the scene, the
    robot, the chosen components, the seed and the output directory.
    Returns nothing."""


@hookspec
def tampkit_on_stage_end(report: StageReport) -> None:
    """Called after every call of a stage (classification, symbolic
    planning, geometry, motion, simulation), successful or not, with how it
    ended and how long it took. Returns nothing."""


@hookspec
def tampkit_on_backtrack(event: BacktrackEvent) -> None:
    """Called each time the driver backtracks, geometrically (new poses for
    the same symbolic plan) or symbolically (a new plan), with the failure
    that forced it. Returns nothing."""


@hookspec
def tampkit_on_run_end(result: RunResult, output_dir: Path | None) -> None:
    """Called once when a run ends, solved or not, after ``result.json`` is
    written into ``output_dir`` (``None`` when the run writes no files).
    Reporters write their pictures and files here. Returns nothing."""
