"""The ``tampkit`` command: ``tampkit +robot=kuka +scene=tray_d [key=value ...]``.

``tampkit --plugins`` lists the installed plugins and their components.
Hydra, OmegaConf and the runner are imported only once the command is known
to be a run (Hydra alone takes about 0.4 s to import).
"""

from __future__ import annotations

import functools
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from tampkit.model import Stage
from tampkit.plugins import PluginHost, PluginLoadError
from tampkit.results import ExitCode, RunResult

if TYPE_CHECKING:
    from collections.abc import Callable

    from hydra._internal.hydra import Hydra
    from hydra.core.override_parser.types import Override
    from hydra.types import RunMode
    from omegaconf import DictConfig

    ApplyOverrides = Callable[[list[Override], DictConfig], None]

_exit_codes: list[ExitCode] = []


def exit_code(result: RunResult) -> ExitCode:
    """The process exit code for a run's result."""
    if result.reason is not None and result.reason.stage is Stage.SETUP:
        return ExitCode.BAD_INPUT
    return ExitCode.for_status(result.status)


def _app(cfg: DictConfig) -> None:
    """One job: the task function :func:`main` hands to ``hydra.main``."""
    from hydra.core.hydra_config import HydraConfig
    from hydra.types import RunMode

    from tampkit.runner import RESULT_FILE, execute

    hydra_config = HydraConfig.get()
    output_dir = Path(hydra_config.runtime.output_dir)
    result = execute(cfg, output_dir)
    code = exit_code(result)
    if code is ExitCode.BAD_INPUT and result.reason is not None:
        print(f"tampkit: error: {result.reason.message}", file=sys.stderr)
    else:
        stream = sys.stdout if code is ExitCode.SOLVED else sys.stderr
        print(f"tampkit: {result.summary()}; result in {output_dir / RESULT_FILE}", file=stream)
    if hydra_config.mode is not RunMode.MULTIRUN:
        _exit_codes.append(code)


def list_plugins() -> int:
    """Print every loaded plugin and the components it registers."""
    try:
        host = PluginHost.load()
    except PluginLoadError as error:
        print(f"tampkit: error: {error}", file=sys.stderr)
        return ExitCode.BAD_INPUT
    for plugin in host.plugins():
        origin = f" ({plugin.distribution})" if plugin.distribution else ""
        print(f"{plugin.name}{origin}")
        for spec in plugin.components:
            print(f"    {spec.kind.value}={spec.name}: {spec.description}")
        if not plugin.components:
            print("    (observer hooks only)")
    return ExitCode.SOLVED


def _mode_from_overrides(self: Hydra, config_name: str | None, overrides: list[str]) -> RunMode | None:
    """Hydra's ``get_mode`` for tampkit: :func:`_mode_on_command_line` (Hydra then
    takes ``-m`` to mean MULTIRUN). Hydra's own composes the whole config just
    to read ``hydra.mode``, which tampkit's configs never set: a second
    composition of every run, a quarter of a second."""
    return _mode_on_command_line(overrides)


def _mode_on_command_line(overrides: list[str]) -> RunMode | None:
    """``hydra.mode`` as the command line sets it, else ``None``."""
    from hydra.types import RunMode

    for override in reversed(overrides):
        key, _, value = override.partition("=")
        if key.lstrip("+~") == "hydra.mode" and value in RunMode.__members__:
            return RunMode[value]
    return None


def _refusing_settings_in_unchosen_groups(apply: ApplyOverrides) -> ApplyOverrides:
    """Hydra's ``_apply_overrides_to_config`` (``apply``), first refusing a
    setting inside a config group with no option selected (``scene.cups=1``
    without ``+scene=NAME``): the schema leaves such a group ``None``, on which
    OmegaConf fails with an assertion that Hydra prints as a traceback. It reads
    the composed config, so a group that a primary config (``--config-name``)
    selects in its defaults list counts as selected."""
    from hydra.errors import ConfigCompositionException

    @functools.wraps(apply)
    def apply_each(overrides: list[Override], cfg: DictConfig) -> None:
        for override in overrides:
            group, inside, _ = override.key_or_group.partition(".")
            if inside and not override.is_delete() and group in cfg and cfg[group] is None:
                from tampkit.runner import choices

                raise ConfigCompositionException(
                    f"{override.input_line} sets a key of the {group}, but no {group} is selected:"
                    f" add +{group}=NAME (available: {', '.join(choices(group))})"
                )
            apply([override], cfg)

    return apply_each


def _settings_in_swept_groups(arguments: list[str]) -> list[str]:
    """The command line with every setting inside a swept config group turned
    into a one-value sweep (``+scene=tray_a,tray_b scene.cups=4`` gets
    ``scene.cups=choice(4)``). Before it expands the sweeps, Hydra composes the
    config once with the overrides that are not sweeps, and without the swept
    group such a setting has nowhere to go; as a sweep it is applied per job."""
    from hydra.types import RunMode

    if not {"-m", "--multirun"} & set(arguments) and _mode_on_command_line(arguments) is not RunMode.MULTIRUN:
        return arguments
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.errors import HydraException

    parser = OverridesParser.create()
    parsed: dict[str, Override] = {}
    for argument in arguments:
        if "=" in argument and not argument.startswith("-"):
            try:
                parsed[argument] = parser.parse_override(argument)
            except HydraException:
                continue  # Hydra reports it, naming the override
    swept = {o.key_or_group for o in parsed.values() if o.is_sweep_override() and "." not in o.key_or_group}

    def rewritten(argument: str) -> str:
        override = parsed.get(argument)
        if override is None or override.is_sweep_override() or override.is_delete():
            return argument
        group, inside, _ = override.key_or_group.partition(".")
        if not inside or group not in swept:
            return argument
        key, _, value = argument.partition("=")
        return f"{key}=choice({value})"

    return [rewritten(argument) for argument in arguments]


def main() -> None:
    """Console entry point."""
    if sys.argv[1:2] == ["--plugins"]:
        sys.exit(list_plugins())
    sys.argv[1:] = _settings_in_swept_groups(sys.argv[1:])
    import hydra
    from hydra._internal.config_loader_impl import ConfigLoaderImpl
    from hydra._internal.hydra import Hydra

    from tampkit.config import register_schemas

    register_schemas()
    Hydra.get_mode = _mode_from_overrides  # type: ignore[method-assign]
    apply = ConfigLoaderImpl._apply_overrides_to_config
    ConfigLoaderImpl._apply_overrides_to_config = staticmethod(  # type: ignore[method-assign, assignment]
        _refusing_settings_in_unchosen_groups(getattr(apply, "__wrapped__", apply))
    )
    try:
        hydra.main(version_base=None, config_path="pkg://tampkit_conf", config_name="tampkit")(_app)()
    except SystemExit as stop:
        # Hydra exits with 1 after printing a config error (unknown option, bad override, ...).
        sys.exit(ExitCode.BAD_INPUT if stop.code == 1 else stop.code)
    sys.exit(_exit_codes[-1] if _exit_codes else ExitCode.SOLVED)
