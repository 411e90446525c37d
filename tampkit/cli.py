"""The ``tampkit`` command: ``tampkit +robot=kuka +scene=tray_d [key=value ...]``.

``tampkit --plugins`` lists the installed plugins and their components.
Hydra, OmegaConf and the runner are imported only once the command is known
to be a run (Hydra alone takes about 0.4 s to import).
"""

from __future__ import annotations

import atexit
import functools
import os
import signal
import sys
import threading
import time
import warnings
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn

from tampkit.components import ComponentKind
from tampkit.plugins import PluginHost, PluginLoadError
from tampkit.results import ExitCode, RunResult

if TYPE_CHECKING:
    from collections.abc import Callable
    from types import TracebackType

    from hydra._internal.hydra import Hydra
    from hydra.core.override_parser.types import Override
    from hydra.types import RunMode
    from omegaconf import DictConfig

    ApplyOverrides = Callable[[list[Override], DictConfig], None]
    RunAndReport = Callable[[Any], Any]

_exit_codes: list[ExitCode] = []


def exit_code(result: RunResult) -> ExitCode:
    """The process exit code for a run's result."""
    if result.reason is not None and result.reason.bad_input:
        return ExitCode.BAD_INPUT
    return ExitCode.for_status(result.status)


def _app(cfg: DictConfig) -> None:
    """One job: the task function :func:`main` hands to ``hydra.main``."""
    from hydra.core.hydra_config import HydraConfig
    from hydra.types import RunMode

    from tampkit.runner import RESULT_FILE, execute

    hydra_config = HydraConfig.get()
    output_dir = Path(hydra_config.runtime.output_dir)
    started = time.time()
    result = execute(cfg, output_dir)
    code = exit_code(result)
    if code is ExitCode.BAD_INPUT and result.reason is not None:
        print(f"tampkit: error: {result.reason.message}", file=sys.stderr)
    else:
        stream = sys.stdout if code is ExitCode.SOLVED else sys.stderr
        written = _outputs_line(output_dir, RESULT_FILE, started, Path(hydra_config.runtime.cwd))
        print(f"tampkit: {result.summary()}; {written}", file=stream)
    if hydra_config.mode is not RunMode.MULTIRUN:
        _exit_codes.append(code)


def _outputs_line(output_dir: Path, result_file: str, since: float, launched_in: Path) -> str:
    """Which of a run's files it wrote (modified at or after ``since``, so that files
    an earlier run left in the same directory are not named), and where:
    ``result.json, pictures/ and plan.html in outputs/DATE/TIME/`` (the directory
    relative to ``launched_in``, where the user started tampkit, when inside it).
    Pictures and animation can be switched off, and a run without a geometric plan
    has none, so only what was written is named."""

    def fresh(path: Path) -> bool:
        return path.is_file() and path.stat().st_mtime >= since

    pictures = output_dir / "pictures"
    written = {
        result_file: fresh(output_dir / result_file),
        "pictures/": pictures.is_dir() and any(fresh(picture) for picture in pictures.iterdir()),
        "plan.html": fresh(output_dir / "plan.html"),
    }
    names = [name for name, there in written.items() if there]
    listed = " and ".join(filter(None, [", ".join(names[:-1]), names[-1]])) if names else "no files"
    try:
        shown = output_dir.relative_to(launched_in)
    except ValueError:
        shown = output_dir
    return f"{listed} in {shown}{os.sep}"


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


def _checking_overrides(apply: ApplyOverrides) -> ApplyOverrides:
    """Hydra's ``_apply_overrides_to_config`` (``apply``), first refusing a
    setting inside a config group with no option selected (``scene.cups=1``
    without ``+scene=NAME``): the schema leaves such a group ``None``, on which
    OmegaConf fails with an assertion that Hydra prints as a traceback. It reads
    the composed config, so a group that a primary config (``--config-name``)
    selects in its defaults list counts as selected. A component parameter that
    its config file does not list (``simulator.params.grasp=attach`` where the
    file has ``params: {}``) is added rather than refused: the component checks
    every parameter's name and value against its own dataclass. Naming another
    component (``optimiser.name=mine``) drops the parameters of the one the
    config file chose: they are not the new one's."""
    from hydra.core.override_parser.types import OverrideType
    from hydra.errors import ConfigCompositionException

    components = {kind.value for kind in ComponentKind}

    @functools.wraps(apply)
    def apply_each(overrides: list[Override], cfg: DictConfig) -> None:
        for override in overrides:
            group, _, key = override.key_or_group.partition(".")
            chosen = cfg.get(group) if group in components else None
            changed = override.type is OverrideType.CHANGE and key == "name"
            if chosen is not None and changed and override.value() != chosen.get("name"):
                chosen.params = {}
        for override in overrides:
            group, inside, rest = override.key_or_group.partition(".")
            if inside and not override.is_delete() and group in cfg and cfg[group] is None:
                from tampkit.runner import choices

                raise ConfigCompositionException(
                    f"{override.input_line} sets a key of the {group}, but no {group} is selected:"
                    f" add +{group}=NAME (available: {', '.join(choices(group))})"
                )
            field, _, name = rest.partition(".")
            params = cfg[group].get("params") if group in components and cfg.get(group) is not None else None
            if override.type is OverrideType.CHANGE and field == "params" and name and _unlisted(params, name):
                override = replace(override, type=OverrideType.FORCE_ADD)
            apply([override], cfg)

    return apply_each


def _unlisted(params: Any, key: str) -> bool:
    """Whether the dotted ``key`` (``predicates.above.bandwidth``) is missing
    from a component's ``params``."""
    from omegaconf import DictConfig

    if not isinstance(params, DictConfig):
        return False
    node: Any = params
    for part in key.split("."):
        if not isinstance(node, DictConfig) or part not in node:
            return True
        node = node[part]
    return False


def apply_overrides_as_tampkit_does() -> None:
    """Make Hydra's composition apply every override through :func:`_checking_overrides`
    (the command line and :func:`tampkit.testing.compose` alike); installing it again
    replaces the earlier installation."""
    from hydra._internal.config_loader_impl import ConfigLoaderImpl

    apply = ConfigLoaderImpl._apply_overrides_to_config
    ConfigLoaderImpl._apply_overrides_to_config = staticmethod(  # type: ignore[method-assign, assignment]
        _checking_overrides(getattr(apply, "__wrapped__", apply))
    )


INTERRUPTED = "tampkit: interrupted"
"""What an interrupted command prints (one line, no traceback)."""
_CONFIG_OPTIONS = ("--config-dir", "-cd", "--config-name", "-cn", "--config-path", "-cp")
"""Hydra's options that take a value and choose where the config comes from."""


def _config_options_first(arguments: list[str]) -> list[str]:
    """The command line with Hydra's config options (``--config-dir DIR``, ...)
    and their values moved before everything else: Hydra's parser takes them
    only before all the overrides or after all of them, and refuses the
    overrides that follow one placed between two."""
    options: list[str] = []
    others: list[str] = []
    rest = iter(arguments)
    for argument in rest:
        if argument in _CONFIG_OPTIONS:
            value = next(rest, None)
            if value is None:  # left last, for Hydra's parser to say that it lacks its value
                return [*options, *others, argument]
            options += [argument, value]
        elif argument.startswith(tuple(f"{option}=" for option in _CONFIG_OPTIONS)):
            options.append(argument)
        else:
            others.append(argument)
    return [*options, *others]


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


def _reporting_config_errors_in_one_line(run_and_report: RunAndReport) -> RunAndReport:
    """Hydra's ``run_and_report``, first printing a config
    error (a bad override, a misspelt key, a YAML syntax error in a config
    file) as a ``tampkit: error:`` message (see :func:`tampkit.config_errors.problem`) and
    exiting with :attr:`ExitCode.BAD_INPUT`, instead of a traceback or Hydra's
    advice to set ``HYDRA_FULL_ERROR=1``, which still gives Hydra's full report."""
    import yaml  # type: ignore[import-untyped]
    from hydra.errors import CompactHydraException

    from tampkit.config_errors import UNAVAILABLE_SEARCH_PATH, problem

    @functools.wraps(run_and_report)
    def run(func: Callable[[], Any]) -> Any:
        def reporting_config_errors() -> Any:
            try:
                with warnings.catch_warnings():
                    # Hydra only warns of a search path (hydra.searchpath=[...]) that does not exist
                    warnings.filterwarnings("error", message=UNAVAILABLE_SEARCH_PATH.pattern, category=UserWarning)
                    return func()
            except (CompactHydraException, yaml.YAMLError, OSError, UserWarning) as error:
                if os.environ.get("HYDRA_FULL_ERROR") == "1":
                    raise
                print(f"tampkit: error: {problem(error)}", file=sys.stderr)
                sys.exit(ExitCode.BAD_INPUT)

        return run_and_report(reporting_config_errors)

    return run


def main() -> None:
    """Run the ``tampkit`` command that ``sys.argv`` gives and exit with its
    :class:`ExitCode`. Ctrl-C ends it with one line instead of a traceback,
    and by SIGINT, as a shell running it in a loop or script expects."""
    try:
        _command()
    except KeyboardInterrupt:
        sys.excepthook = _report_interrupt  # Python still ends the process by SIGINT, after its exit handlers
        raise


def console_main() -> None:
    """The ``tampkit`` console script: :func:`main`, in a process that ends as
    the interpreter would end it (it waits for the other threads, then runs
    the exit handlers, which stop the helper processes), but without its
    teardown of every module and object: with SAPIEN, OMPL and SciPy loaded
    that takes 0.15-0.3 s, longer than a one-cup run, and nothing tampkit
    writes needs it."""
    try:
        main()
    except SystemExit as stop:
        _end_process(0 if stop.code is None else stop.code if isinstance(stop.code, int) else 1)
    except KeyboardInterrupt:
        print(INTERRUPTED, file=sys.stderr)
        _end_process(None)
    _end_process(0)


def _report_interrupt(kind: type[BaseException], error: BaseException, traceback: TracebackType | None) -> None:
    """How an interrupted command reports it: one line."""
    print(INTERRUPTED, file=sys.stderr)


def _end_process(status: int | None) -> NoReturn:
    """Wait for the other threads, run the exit handlers, flush the standard
    streams and end the process at once (the first steps of the interpreter's
    own finalisation, in its order): with exit status ``status``, or by SIGINT
    where it is ``None``."""
    threading._shutdown()  # type: ignore[attr-defined]
    atexit._run_exitfuncs()
    sys.stdout.flush()
    sys.stderr.flush()
    if status is None:
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        os.kill(os.getpid(), signal.SIGINT)
    os._exit(128 + signal.SIGINT if status is None else status)


def _command() -> None:
    """Run the command line's command, and exit with its exit code."""
    if sys.argv[1:2] == ["--plugins"]:
        sys.exit(list_plugins())
    sys.argv[1:] = _settings_in_swept_groups(_config_options_first(sys.argv[1:]))
    import hydra
    from hydra._internal import utils as hydra_utils
    from hydra._internal.hydra import Hydra

    from tampkit.config import register_schemas

    register_schemas()
    Hydra.get_mode = _mode_from_overrides  # type: ignore[method-assign]
    apply_overrides_as_tampkit_does()
    report = hydra_utils.run_and_report
    hydra_utils.run_and_report = _reporting_config_errors_in_one_line(getattr(report, "__wrapped__", report))  # type: ignore[assignment]
    _exit_codes.clear()  # a process may run several commands (tests do)
    try:
        hydra.main(version_base=None, config_path="pkg://tampkit_conf", config_name="tampkit")(_app)()
    except SystemExit as stop:
        # Hydra exits with 1 after printing a config error (unknown option, bad override, ...).
        sys.exit(ExitCode.BAD_INPUT if stop.code == 1 else stop.code)
    from tampkit.sweep import failed_jobs

    sys.exit(_exit_codes[-1] if _exit_codes else ExitCode.ERROR if failed_jobs else ExitCode.SOLVED)
