"""Discovering, loading and calling plugins.

Plugins come from the ``tampkit`` entry-point group, built-in ones included.
Environment variables control which load:

* ``TAMPKIT_PLUGINS=name,name``: load only these entry points;
* ``TAMPKIT_DISABLE_PLUGINS=name,name``: load all but these;
* ``TAMPKIT_PLUGIN_MODULES=package.module,...``: also load these importable
  modules as plugins, without packaging them (handy while writing one).

Core code never calls ``pm.hook`` itself: it goes through :class:`PluginHost`.
"""

from __future__ import annotations

import importlib
import logging
import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from importlib.metadata import entry_points
from pathlib import Path
from typing import Any

import pluggy

from tampkit import hookspecs
from tampkit.registry import ComponentRegistry, ComponentSpec
from tampkit.results import BacktrackEvent, RunResult, StageReport
from tampkit.run_context import RunInfo

_log = logging.getLogger(__name__)

OBSERVER_HOOKS = (
    "tampkit_on_setup",
    "tampkit_on_run_start",
    "tampkit_on_stage_end",
    "tampkit_on_backtrack",
    "tampkit_on_run_end",
)
"""The hooks that tell plugins what happens; one that raises does not stop the run."""

ENTRY_POINT_GROUP = "tampkit"
ONLY_VARIABLE = "TAMPKIT_PLUGINS"
DISABLE_VARIABLE = "TAMPKIT_DISABLE_PLUGINS"
NO_PLUGINS = "none"
"""``TAMPKIT_PLUGINS=none`` loads no entry-point plugin (only ``TAMPKIT_PLUGIN_MODULES``)."""
MODULES_VARIABLE = "TAMPKIT_PLUGIN_MODULES"


class PluginLoadError(RuntimeError):
    """A plugin could not be imported, declares a hook tampkit does not have,
    could not register its components, or built a component that lacks its
    kind's methods."""


@dataclass(frozen=True)
class PluginInfo:
    """A loaded plugin: its name, the distribution that ships it, and what it registered."""

    name: str
    distribution: str | None
    components: tuple[ComponentSpec, ...]


def _names_from(variable: str) -> set[str] | None:
    value = os.environ.get(variable, "").strip()
    return {n.strip() for n in value.split(",") if n.strip()} if value else None


def _register(manager: pluggy.PluginManager, plugin: object, name: str, origin: str) -> None:
    """Register ``plugin`` as ``name``; :class:`PluginLoadError` naming ``origin``
    if the plugin is loaded already or another one has the name."""
    if manager.is_registered(plugin):
        raise PluginLoadError(f"{origin}: plugin {name!r} is loaded already, as {manager.get_name(plugin)!r}")
    if manager.has_plugin(name):
        raise PluginLoadError(f"{origin}: another plugin is loaded as {name!r}")
    try:
        manager.register(plugin, name=name)
    except pluggy.PluginValidationError as error:  # a hook implemented with arguments its spec lacks
        raise PluginLoadError(f"{origin}: plugin {name!r}: {error}") from None


class PluginHost:
    """The loaded plugins: the component registry they filled and typed
    methods that call the observer hooks."""

    def __init__(self, manager: pluggy.PluginManager, distributions: dict[str, str | None]) -> None:
        self._manager = manager
        self._distributions = distributions
        self.registry = ComponentRegistry()
        for impl in manager.hook.tampkit_register_components.get_hookimpls():
            arguments = {"registry": self.registry.registering_for(impl.plugin_name)}
            try:
                impl.function(**{name: arguments[name] for name in impl.argnames})
            except Exception as error:  # a plugin's own code: whatever it raises names the plugin
                raise PluginLoadError(
                    f"plugin {impl.plugin_name!r} could not register its components: {error}; "
                    f"disable it with {DISABLE_VARIABLE}={impl.plugin_name}"
                ) from error

    @classmethod
    def load(cls, extra_plugins: Iterable[tuple[str, object]] = ()) -> PluginHost:
        """Load the entry-point plugins allowed by the environment, then ``extra_plugins``
        (``(name, module or object)`` pairs, used by :mod:`tampkit.testing`)."""
        manager = pluggy.PluginManager(hookspecs.PROJECT_NAME)
        manager.add_hookspecs(hookspecs)
        only, disabled = _names_from(ONLY_VARIABLE), _names_from(DISABLE_VARIABLE) or set()
        installed = entry_points(group=ENTRY_POINT_GROUP)
        for variable, names in ((ONLY_VARIABLE, only or set()), (DISABLE_VARIABLE, disabled)):
            unknown = sorted(names - set(installed.names) - {NO_PLUGINS})
            if unknown:
                raise PluginLoadError(
                    f"{variable} names {', '.join(unknown)}, which no installed plugin is "
                    f"(installed: {', '.join(sorted(installed.names))})"
                )
        distributions: dict[str, str | None] = {}
        for entry_point in installed:
            if (only is not None and entry_point.name not in only) or entry_point.name in disabled:
                continue
            if manager.has_plugin(entry_point.name):
                continue
            try:
                plugin = entry_point.load()
            except Exception as error:
                raise PluginLoadError(
                    f"plugin {entry_point.name!r} ({entry_point.value}) failed to import: {error}; "
                    f"disable it with {DISABLE_VARIABLE}={entry_point.name}"
                ) from error
            _register(manager, plugin, entry_point.name, f"entry point {entry_point.value}")
            distributions[entry_point.name] = entry_point.dist.name if entry_point.dist else None
        for module_name in sorted(_names_from(MODULES_VARIABLE) or ()):
            try:
                module = importlib.import_module(module_name)
            except Exception as error:
                raise PluginLoadError(
                    f"{MODULES_VARIABLE}: module {module_name!r} failed to import: {error}"
                ) from error
            _register(manager, module, module_name, MODULES_VARIABLE)
            distributions[module_name] = None
        for name, plugin in extra_plugins:
            _register(manager, plugin, name, "the caller's plugins")
            distributions[name] = None
        try:
            manager.check_pending()
        except pluggy.PluginValidationError as error:
            raise PluginLoadError(f"plugin {error.plugin!r}: {error}") from error
        for hook_name in OBSERVER_HOOKS:
            for implementation in getattr(manager.hook, hook_name).get_hookimpls():
                if implementation.hookwrapper or implementation.wrapper:
                    raise PluginLoadError(
                        f"plugin {implementation.plugin_name!r}: {hook_name} is an observer hook, called plainly;"
                        " it takes no wrapper"
                    )
        return cls(manager, distributions)

    def plugins(self) -> list[PluginInfo]:
        """Every loaded plugin with the components it registered."""
        specs = list(self.registry)
        return [
            PluginInfo(name, self._distributions.get(name), tuple(s for s in specs if s.plugin == name))
            for name, _ in sorted(self._manager.list_name_plugin())
        ]

    def on_setup(self, output_dir: Path | None, output: Mapping[str, Any]) -> None:
        """Call every plugin's ``tampkit_on_setup``."""
        self._notify("tampkit_on_setup", output_dir=output_dir, output=output)

    def on_run_start(self, run: RunInfo) -> None:
        """Call every plugin's ``tampkit_on_run_start``."""
        self._notify("tampkit_on_run_start", run=run)

    def on_stage_end(self, report: StageReport) -> None:
        """Call every plugin's ``tampkit_on_stage_end``."""
        self._notify("tampkit_on_stage_end", report=report)

    def on_backtrack(self, event: BacktrackEvent) -> None:
        """Call every plugin's ``tampkit_on_backtrack``."""
        self._notify("tampkit_on_backtrack", event=event)

    def on_run_end(self, result: RunResult, output_dir: Path | None) -> None:
        """Call every plugin's ``tampkit_on_run_end``."""
        self._notify("tampkit_on_run_end", result=result, output_dir=output_dir)

    def _notify(self, hook_name: str, **arguments: Any) -> None:
        """Call an observer hook's implementations in pluggy's order; one that
        raises is logged in one line naming its plugin, and the run goes on
        (observers must not change it)."""
        for implementation in reversed(getattr(self._manager.hook, hook_name).get_hookimpls()):
            try:
                implementation.function(**{name: arguments[name] for name in implementation.argnames})
            except Exception as error:
                _log.warning(
                    "plugin %r failed in %s: %s: %s", implementation.plugin_name, hook_name, type(error).__name__, error
                )
