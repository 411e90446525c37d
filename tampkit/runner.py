"""One run from a composed config: build everything, drive, write ``result.json``."""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import MissingMandatoryValue

from tampkit import resources
from tampkit.assembly import build_component
from tampkit.components import ComponentContext, ComponentKind
from tampkit.errors import InputError
from tampkit.loading import domain_from_config, robot_from_config, scene_from_config
from tampkit.model import BAD_INPUT, Failure, Stage
from tampkit.pipeline import Components, Driver, Limits
from tampkit.plugins import PluginHost, PluginLoadError
from tampkit.results import RunResult, RunStatus

RESULT_FILE = "result.json"


def choices(group: str) -> list[str]:
    """The bundled options of a config group (``robot``, ``scene``, ...)."""
    return sorted(p.stem for p in (resources.config_dir() / group).glob("*.yaml"))


def _required(settings: Mapping[str, Any], group: str) -> Mapping[str, Any]:
    node = settings.get(group)
    if node is None:
        raise InputError(f"no {group} selected: add +{group}=NAME (available: {', '.join(choices(group))})")
    return {str(k): v for k, v in node.items()}


def _plain(node: Any) -> Any:
    """``node`` as plain Python, interpolations resolved; a value left missing
    (``???``) is bad input naming its key."""
    if not isinstance(node, DictConfig):
        return node
    try:
        return OmegaConf.to_container(node, resolve=True, throw_on_missing=True)
    except MissingMandatoryValue as error:
        key = error.full_key or "a key"
        hint = " (docs/scenes.md lists a scene's keys)" if key.startswith("scene.") else ""
        raise InputError(f"{key}: missing{hint}") from None


def _limits_from_config(settings: Mapping[str, Any]) -> Limits:
    """The run's backtracking limits and budget; raises :class:`InputError`
    naming each key whose value cannot be used."""
    backtrack = settings["backtrack"]
    geometric, symbolic, seconds = backtrack["geometric"], backtrack["symbolic"], settings["budget"]["seconds"]
    problems = [
        f"backtrack.{key}={value}: must be 0 or more"
        for key, value in (("geometric", geometric), ("symbolic", symbolic))
        if value < 0
    ]
    if not seconds > 0:
        problems.append(f"budget.seconds={seconds:g}: must be more than 0")
    if problems:
        raise InputError("; ".join(problems))
    return Limits(geometric, symbolic, seconds)


def build_driver(cfg: DictConfig, host: PluginHost, output_dir: Path | None) -> Driver:
    """Everything a run needs, from the config; raises :class:`InputError`
    naming the culprit when something cannot be used."""
    settings = _plain(cfg)
    robot = robot_from_config(_required(settings, "robot"))
    scene = scene_from_config(_required(settings, "scene"))
    domain = domain_from_config(settings["domain"])
    limits = _limits_from_config(settings)
    seed = settings["seed"]
    if seed < 0:
        raise InputError(f"seed={seed}: must be 0 or more (numpy's generators take no negative seed)")
    context = ComponentContext(params={}, scene=scene, robot=robot, seed=seed, output_dir=output_dir)
    chosen = {kind: settings[kind.value] for kind in ComponentKind}
    built = {
        kind: build_component(host.registry, kind, node["name"], node["params"], context)
        for kind, node in chosen.items()
    }
    components = Components(
        planner=built[ComponentKind.SYMBOLIC_PLANNER],  # type: ignore[arg-type]
        predicates=built[ComponentKind.PREDICATE_MODEL],  # type: ignore[arg-type]
        optimiser=built[ComponentKind.GEOMETRY_OPTIMISER],  # type: ignore[arg-type]
        motion=built[ComponentKind.MOTION_PLANNER],  # type: ignore[arg-type]
        simulator=built[ComponentKind.SIMULATOR],  # type: ignore[arg-type]
        names={kind.value: node["name"] for kind, node in chosen.items()},
    )
    return Driver(
        scene=scene,
        robot=robot,
        domain=domain,
        components=components,
        observers=host,
        limits=limits,
        seed=seed,
        output_dir=output_dir,
        output=settings["output"],
    )


def setup_failure(cfg: DictConfig, failure: Failure) -> RunResult:
    """The result of a run that could not start, for ``failure``."""
    scene = cfg.get("scene")
    robot = cfg.get("robot")
    return RunResult(
        status=RunStatus.ERROR,
        scene=scene.get("name", "?") if scene is not None and not OmegaConf.is_missing(scene, "name") else "?",
        robot=robot.get("name") if robot is not None and not OmegaConf.is_missing(robot, "name") else None,
        seed=cfg.get("seed", 0),
        failures=(failure,),
    )


def write_result(result: RunResult, output_dir: Path) -> Path:
    """Write ``result.json`` into ``output_dir`` and return its path; the file
    appears whole or not at all (a job killed while writing leaves none)."""
    output_dir.mkdir(parents=True, exist_ok=True)
    path = output_dir / RESULT_FILE
    written = path.with_name(f".{RESULT_FILE}.{os.getpid()}")
    written.write_text(json.dumps(result.to_dict(), indent=2, default=_json_value) + "\n")
    os.replace(written, path)
    return path


def _json_value(value: object) -> object:
    """What JSON cannot hold itself, as it best can: an array or number type of
    a plugin's library (with ``tolist``, as numpy's) as lists and numbers, else its text."""
    to_list = getattr(value, "tolist", None)
    return to_list() if callable(to_list) else str(value)


def execute(cfg: DictConfig, output_dir: Path | None, host: PluginHost | None = None) -> RunResult:
    """Run the config's task and, with an ``output_dir``, write ``result.json``
    and tell the ``tampkit_on_run_end`` observers. Never raises for bad input
    or a component that fails to build: that becomes an ``error`` result whose
    failure names the culprit (or holds the traceback)."""
    try:
        host = host or PluginHost.load()
    except PluginLoadError as error:
        return _finish(setup_failure(cfg, Failure(Stage.SETUP, BAD_INPUT, str(error))), output_dir, None)
    try:
        host.on_setup(output_dir, _plain(cfg.output))
        driver = build_driver(cfg, host, output_dir)
    except (InputError, PluginLoadError) as error:
        return _finish(setup_failure(cfg, Failure(Stage.SETUP, BAD_INPUT, str(error))), output_dir, host)
    except Exception as error:  # a component's factory (a plugin's code) crashed
        return _finish(setup_failure(cfg, Failure.of_exception(Stage.SETUP, error)), output_dir, host)
    return _finish(driver.run(), output_dir, host)


def _finish(result: RunResult, output_dir: Path | None, host: PluginHost | None) -> RunResult:
    """Write ``result`` and tell the observers (when the plugins loaded)."""
    if output_dir is not None:
        write_result(result, output_dir)
    if host is not None:
        host.on_run_end(result, output_dir)
    return result
