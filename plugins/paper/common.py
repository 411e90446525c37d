"""What every report needs: the paper's scene, the components, literals from text, JSON output."""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from tampkit import resources, sexpr
from tampkit.assembly import build_component
from tampkit.components import ComponentContext, ComponentKind, GeometryOptimiser, PredicateModel
from tampkit.errors import InputError
from tampkit.loading import scene_from_config
from tampkit.model import Atom, Literal, Pose, Scene, WorldObject
from tampkit.plugins import PluginHost

PAPER_CUP_NAMES = ("cup", "cup2", "cup3", "cup4")
"""The paper's names for the cups (its Tables 1 and 2 say ``cup`` for the first)."""


def paper_scene(scene_name: str, cups: int) -> Scene:
    """A bundled scene with its first ``cups`` cups renamed as in the paper."""
    path = resources.config_dir() / "scene" / f"{scene_name}.yaml"
    if not path.exists():
        raise InputError(f"report.scene={scene_name!r}: no such bundled scene")
    node: dict[str, Any] = OmegaConf.to_container(OmegaConf.load(path), resolve=True)  # type: ignore[assignment]
    cup_names = [n for n, o in node["objects"].items() if o["type"] == "cup"]
    if cups > len(cup_names):
        raise InputError(f"report: scene {scene_name!r} has {len(cup_names)} cups, {cups} needed")
    renamed = dict(zip(cup_names, PAPER_CUP_NAMES, strict=False))
    objects = {}
    for name, spec in node["objects"].items():
        if name in cup_names and renamed.get(name) not in PAPER_CUP_NAMES[:cups]:
            continue
        pose = {"orientation": [1.0, 0.0, 0.0, 0.0], **spec.get("pose", {})}
        objects[renamed.get(name, name)] = {"shape": "box", "movable": False, "properties": [], **spec, "pose": pose}
    return scene_from_config({**node, "objects": objects, "cups": None})


def scene_object(scene: Scene, name: str, key: str) -> WorldObject:
    """The object ``name`` that the report's ``key`` names; :class:`InputError` if the scene has none."""
    try:
        return scene.object(name)
    except KeyError:
        names = ", ".join(o.name for o in scene.objects)
        raise InputError(f"{key}={name!r}: {scene.name} has no such object (objects: {names})") from None


def scene_poses(scene: Scene, positions: Mapping[str, Any], key: str) -> dict[str, Pose]:
    """The poses of the objects that the report's ``key`` places (name to
    position); :class:`InputError` naming an unknown object or a bad position."""
    poses = {}
    for name, position in positions.items():
        scene_object(scene, str(name), f"{key}.{name}")
        try:
            poses[str(name)] = Pose(tuple(position))
        except (TypeError, ValueError) as error:
            raise InputError(f"{key}.{name}: {error}") from None
    return poses


def components(cfg: DictConfig, scene: Scene) -> tuple[PredicateModel, GeometryOptimiser]:
    """The predicate model and geometry optimiser the config names."""
    host = PluginHost.load()
    context = ComponentContext(params={}, scene=scene, robot=None, seed=int(cfg.seed))
    built = []
    for kind in (ComponentKind.PREDICATE_MODEL, ComponentKind.GEOMETRY_OPTIMISER):
        node = cfg[kind.value]
        params = OmegaConf.to_container(node.params, resolve=True)
        assert isinstance(params, dict)
        built.append(build_component(host.registry, kind, node.name, params, context))
    return built[0], built[1]  # type: ignore[return-value]


def parse_literals(text: str, where: str) -> tuple[Literal, ...]:
    """The literals of an atom, a negated atom or a conjunction of them, such as
    ``(and (above cup tray) (not (touching cup cup2)))``; :class:`InputError`
    saying where for anything else."""
    root = sexpr.parse(text, where)
    assert root.items is not None
    conjunction = bool(root.items) and not root.items[0].is_list and root.items[0].word == "and"
    literals = tuple(_literal(node, where) for node in (root.items[1:] if conjunction else (root,)))
    if not literals:
        raise InputError(f"{where}: no literals in {text!r}")
    return literals


def _literal(node: sexpr.Node, where: str) -> Literal:
    """``(predicate arg ...)`` or ``(not (predicate arg ...))``."""
    items = node.items or ()
    negated = len(items) == 2 and not items[0].is_list and items[0].word == "not"
    atom = items[1] if negated else node
    words = atom.items or ()
    if not atom.is_list or not words or any(w.is_list for w in words):
        raise InputError(f"{where}: expected an atom or (not atom) at {sexpr.at(atom.start)}")
    return Literal(Atom(words[0].word, tuple(w.word for w in words[1:])), not negated)


def write_json(path: Path, data: Mapping[str, Any]) -> Path:
    """Write ``data`` as indented JSON."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=2) + "\n")
    return path
