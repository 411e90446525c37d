"""Plugin discovery, the environment switches, hook validation and the registry."""

from __future__ import annotations

from importlib.metadata import entry_points

import fake_plugin
import pytest

from tampkit import hookimpl, testing
from tampkit.components import ComponentKind
from tampkit.model import Stage
from tampkit.plugins import PluginHost, PluginLoadError
from tampkit.registry import ComponentRegistry, UnknownComponentError
from tampkit.results import RunStatus

BUILT_IN = {ep.name for ep in entry_points(group="tampkit")}


def test_built_in_plugins_load_through_entry_points_like_any_other():
    assert {"fast_downward", "symk", "kde", "bfgs", "ompl", "sapien", "progress", "report"} <= BUILT_IN
    host = PluginHost.load()
    loaded = {p.name: p for p in host.plugins()}
    assert set(loaded) >= BUILT_IN
    for name in BUILT_IN:
        assert loaded[name].distribution == "tampkit"


def test_only_variable_selects_plugins(monkeypatch):
    monkeypatch.setenv("TAMPKIT_PLUGINS", "none")
    assert PluginHost.load().plugins() == []
    monkeypatch.setenv("TAMPKIT_PLUGINS", "kde")
    assert [p.name for p in PluginHost.load().plugins()] == ["kde"]


@pytest.mark.parametrize("variable", ["TAMPKIT_PLUGINS", "TAMPKIT_DISABLE_PLUGINS"])
def test_a_plugin_variable_naming_no_installed_plugin_is_a_load_error_with_the_installed_ones(monkeypatch, variable):
    monkeypatch.setenv(variable, "kde,bfgz")
    with pytest.raises(
        PluginLoadError, match=rf"{variable} names bfgz, which no installed plugin is \(installed: .*bfgs"
    ):
        PluginHost.load()


def test_disable_variable_blocks_plugins(monkeypatch):
    blocked = sorted(BUILT_IN)[0]
    monkeypatch.setenv("TAMPKIT_DISABLE_PLUGINS", blocked)
    assert blocked not in {p.name for p in PluginHost.load().plugins()}


def test_modules_variable_loads_an_unpackaged_module(monkeypatch):
    monkeypatch.setenv("TAMPKIT_PLUGINS", "none")
    monkeypatch.setenv("TAMPKIT_PLUGIN_MODULES", "fake_plugin")
    host = PluginHost.load()
    assert host.registry.names(ComponentKind.SYMBOLIC_PLANNER) == ["fake"]
    assert host.registry.get(ComponentKind.SIMULATOR, "fake").plugin == "fake_plugin"


def test_modules_variable_names_a_module_that_does_not_import(monkeypatch):
    monkeypatch.setenv("TAMPKIT_PLUGIN_MODULES", "no_such_module_here")
    with pytest.raises(PluginLoadError, match="no_such_module_here"):
        PluginHost.load()


def test_a_module_variable_naming_a_loaded_plugin_is_a_load_error_naming_both(monkeypatch):
    monkeypatch.setenv("TAMPKIT_PLUGIN_MODULES", "tampkit_plugins.kde")
    with pytest.raises(PluginLoadError, match=r"'tampkit_plugins\.kde' is loaded already, as 'kde'"):
        PluginHost.load()


def test_a_plugin_name_given_twice_is_a_load_error():
    with pytest.raises(PluginLoadError, match="another plugin is loaded as 'kde'"):
        PluginHost.load(extra_plugins=[("kde", fake_plugin)])


def test_a_hook_taking_an_argument_its_spec_lacks_is_a_load_error_naming_the_plugin():
    class Wrong:
        @hookimpl
        def tampkit_on_backtrack(self, backtrack):  # the spec's argument is "event"
            pass

    with pytest.raises(PluginLoadError, match=r"plugin 'wrong'.*backtrack"):
        PluginHost.load(extra_plugins=[("wrong", Wrong())])


def test_a_registration_hook_may_take_no_registry():
    called = []

    class Quiet:
        @hookimpl
        def tampkit_register_components(self) -> None:
            called.append(True)

    PluginHost.load(extra_plugins=[("quiet", Quiet())])
    assert called == [True]


def test_misspelt_hook_fails_loudly():
    class Misspelt:
        @hookimpl
        def tampkit_register_component(self, registry):  # missing the final "s"
            pass

    with pytest.raises(PluginLoadError, match="tampkit_register_component"):
        PluginHost.load(extra_plugins=[("misspelt", Misspelt())])


def test_registry_names_the_plugin_of_each_component_and_refuses_duplicates():
    host = PluginHost.load(extra_plugins=[("fake", fake_plugin)])
    info = {p.name: p for p in host.plugins()}["fake"]
    assert {(s.kind, s.name) for s in info.components} >= {(ComponentKind.GEOMETRY_OPTIMISER, "fake")}
    registry = ComponentRegistry().registering_for("other")
    registry.add(ComponentKind.SIMULATOR, "x", object)
    with pytest.raises(ValueError, match="registered twice"):
        registry.add(ComponentKind.SIMULATOR, "x", object)


class _SecondBfgs:
    """A plugin that registers a name a built-in plugin has."""

    @hookimpl
    def tampkit_register_components(self, registry):
        registry.add(ComponentKind.GEOMETRY_OPTIMISER, "bfgs", object)


def test_a_plugin_registering_a_taken_name_is_a_load_error_naming_both_plugins():
    taken = r"'second'.*registered twice \(bfgs and second\).*DISABLE_PLUGINS=second"
    with pytest.raises(PluginLoadError, match=taken):
        PluginHost.load(extra_plugins=[("second", _SecondBfgs())])


def test_a_component_without_its_kinds_methods_is_a_load_error():
    class Hollow:
        @hookimpl
        def tampkit_register_components(self, registry):
            registry.add(ComponentKind.GEOMETRY_OPTIMISER, "hollow", lambda context: object())

    overrides = ["+robot=kuka", "+scene=tray_a", "optimiser.name=hollow"]
    result = testing.run(overrides, plugins={"hollow": Hollow()})
    assert result.status is RunStatus.ERROR and result.reason.stage is Stage.SETUP
    expected = "optimiser 'hollow' from plugin 'hollow' built a object, which lacks the methods of GeometryOptimiser"
    assert expected in result.reason.message


def test_unknown_component_lists_the_available_ones():
    host = PluginHost.load(extra_plugins=[("fake", fake_plugin)])
    with pytest.raises(UnknownComponentError, match=r"available: .*fake"):
        host.registry.get(ComponentKind.MOTION_PLANNER, "warp-drive")
