"""Helpers for testing tampkit plugins (and tampkit itself).

Register a plugin for one test without packaging it, compose the real config
with overrides, and run the real pipeline::

    from tampkit import testing

    def test_my_optimiser(tmp_path):
        result = testing.run(
            ["+robot=kuka", "+scene=tray_a", "optimiser.name=mine"],
            plugins={"mine": my_plugin_module},
            output_dir=tmp_path,
        )
        assert result.status is RunStatus.SOLVED
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from hydra import compose as hydra_compose
from hydra import initialize_config_module
from omegaconf import DictConfig, OmegaConf

from tampkit.cli import apply_overrides_as_tampkit_does
from tampkit.config import register_schemas
from tampkit.loading import DomainSpec, domain_from_config, scene_from_config
from tampkit.model import Scene
from tampkit.plugins import PluginHost
from tampkit.resources import CONFIG_PACKAGE
from tampkit.results import RunResult
from tampkit.runner import execute


def plugin_host(plugins: Mapping[str, object] | None = None) -> PluginHost:
    """The installed plugins plus ``plugins`` (name to module or object)."""
    return PluginHost.load(extra_plugins=tuple((plugins or {}).items()))


def compose(overrides: Sequence[str] = ()) -> DictConfig:
    """The ``tampkit`` config composed with command-line style overrides, applied as
    the command line applies them."""
    register_schemas()
    apply_overrides_as_tampkit_does()
    with initialize_config_module(config_module=CONFIG_PACKAGE, version_base=None):
        return hydra_compose(config_name="tampkit", overrides=list(overrides))


def domain(name: str = "cups") -> DomainSpec:
    """A bundled symbolic domain (``conf/domain/NAME.yaml``) as the pipeline loads it."""
    node = compose([f"domain={name}"]).domain
    return domain_from_config(OmegaConf.to_container(node, resolve=True))  # type: ignore[arg-type]


def scene(overrides: Sequence[str] = ()) -> Scene:
    """The scene of the config composed with ``overrides`` (``+scene=tray_f``,
    ``scene.cups=4``, ...), as the pipeline loads it."""
    node = compose(overrides).scene
    return scene_from_config(OmegaConf.to_container(node, resolve=True))  # type: ignore[arg-type]


def run(
    overrides: Sequence[str] = (),
    *,
    plugins: Mapping[str, object] | None = None,
    output_dir: Path | None = None,
) -> RunResult:
    """Compose the config and run it through the real pipeline with the
    installed plugins plus ``plugins``; writes ``result.json`` into
    ``output_dir`` when given."""
    return execute(compose(overrides), output_dir, host=plugin_host(plugins))
