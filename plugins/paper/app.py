"""The ``tampkit-paper`` command: ``tampkit-paper report=NAME hydra.run.dir=DIR``."""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig
from tampkit_plugins.paper import crossval, heatmap, table1, table2

from tampkit.errors import InputError
from tampkit.plugins import PluginLoadError
from tampkit.results import ExitCode

REPORTS: dict[str, Callable[[DictConfig, Path], dict[str, Any]]] = {
    "crossval": crossval.run,
    "table1": table1.run,
    "heatmap": heatmap.run,
    "table2": table2.run,
}

_exit_codes: list[int] = []


@hydra.main(version_base=None, config_path="pkg://tampkit_conf", config_name="paper")
def _app(cfg: DictConfig) -> None:
    output_dir = Path(HydraConfig.get().runtime.output_dir)
    name = cfg.report.name
    report = REPORTS.get(name)
    try:
        if report is None:
            raise InputError(f"report={name}: choose one of {', '.join(REPORTS)}")
        report(cfg, output_dir)
    except (InputError, PluginLoadError) as error:
        print(f"tampkit-paper: error: {error}", file=sys.stderr)
        _exit_codes.append(ExitCode.BAD_INPUT)
        return
    print(f"tampkit-paper: report {name} written to {output_dir}")
    _exit_codes.append(ExitCode.SOLVED)


def main() -> None:
    """Console entry point."""
    try:
        _app()
    except SystemExit as stop:
        sys.exit(ExitCode.BAD_INPUT if stop.code == 1 else stop.code)
    sys.exit(max(_exit_codes) if _exit_codes else ExitCode.SOLVED)
