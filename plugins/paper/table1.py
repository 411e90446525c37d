"""``report=table1``: the forward mapping on the four states of the paper's Figure 4."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from omegaconf import DictConfig
from tampkit_plugins.paper.common import components, paper_scene, scene_poses, write_json

from tampkit.errors import InputError
from tampkit.mapping import atom_probabilities
from tampkit.model import Atom


def run(cfg: DictConfig, output_dir: Path) -> dict[str, Any]:
    """The Table 1 probabilities of each state; writes ``table1.json``."""
    scene = paper_scene(cfg.report.scene, 2)
    model, _ = components(cfg, scene)
    atoms = [Atom.parse(text) for text in cfg.report.atoms]
    states: dict[str, dict[str, float]] = {}
    for label, positions in cfg.report.states.items():
        poses = scene_poses(scene, positions, f"report.states.{label}")
        probabilities = atom_probabilities(model, scene, scene.initial.with_poses(poses))
        unknown = [str(atom) for atom in atoms if atom not in probabilities]
        if unknown:
            raise InputError(
                f"report.atoms: {', '.join(unknown)}: no predicate of the model over {scene.name}'s objects"
            )
        states[str(label)] = {str(atom): round(probabilities[atom], 4) for atom in atoms}
        held = ", ".join(f"{a} {p:.3f}" for a, p in states[str(label)].items())
        print(f"({label}) {cfg.report.descriptions.get(label, label)}: {held}")
    result = {"threshold": model.threshold, "states": states}
    write_json(output_dir / "table1.json", result)
    return result
