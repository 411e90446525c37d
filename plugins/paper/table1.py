"""``report=table1``: the forward mapping on the four states of the paper's Figure 4."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from omegaconf import DictConfig
from tampkit_plugins.paper.common import components, paper_scene, write_json

from tampkit.errors import InputError
from tampkit.mapping import atom_probabilities
from tampkit.model import Atom, Pose


def run(cfg: DictConfig, output_dir: Path) -> dict[str, Any]:
    """The Table 1 probabilities of each state; writes ``table1.json``."""
    scene = paper_scene(cfg.report.scene, 2)
    model, _ = components(cfg, scene)
    atoms = [Atom.parse(text) for text in cfg.report.atoms]
    states: dict[str, dict[str, float]] = {}
    for label, positions in cfg.report.states.items():
        try:
            poses = {name: Pose(tuple(position)) for name, position in positions.items()}
        except (TypeError, ValueError) as error:
            raise InputError(f"report.states.{label}: {error}") from None
        probabilities = atom_probabilities(model, scene, scene.initial.with_poses(poses))
        states[str(label)] = {str(atom): round(probabilities[atom], 4) for atom in atoms}
        held = ", ".join(f"{a} {p:.3f}" for a, p in states[str(label)].items())
        print(f"({label}) {cfg.report.descriptions[label]}: {held}")
    result = {"threshold": model.threshold, "states": states}
    write_json(output_dir / "table1.json", result)
    return result
