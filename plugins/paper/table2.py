"""``report=table2``: the reverse mapping on the four compound goals of the paper's Table 2 (Figure 5)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from omegaconf import DictConfig
from tampkit_plugins.paper.common import components, paper_scene, parse_literals, write_json
from tampkit_plugins.report.pictures import draw_state

from tampkit.components import GeometryRequest, StageStatus
from tampkit.model import GeometricState


def run(cfg: DictConfig, output_dir: Path) -> dict[str, Any]:
    """Optimise each goal's geometry, draw it; writes ``table2.json`` and ``figure5_<label>.png``."""
    report = cfg.report
    states: dict[str, dict[str, Any]] = {}
    for label, goal in report.goals.items():
        literals = parse_literals(goal, f"report.goals.{label}")
        cups = sorted({a for lit in literals for a in lit.atom.args if a.startswith("cup")})
        scene = paper_scene(report.scene, len(cups))
        model, optimiser = components(cfg, scene)
        place = tuple(cups)
        fixed = GeometricState({n: p for n, p in scene.initial.poses.items() if n not in place})
        result = optimiser.solve(
            GeometryRequest(scene, model, place, fixed, literals, seed=int(cfg.seed) + ord(str(label)[0]))
        )
        entry: dict[str, Any] = {
            "goal": goal,
            "probability": round(result.probability, 4),
            "status": result.status.value,
        }
        if result.status is StageStatus.OK and result.poses is not None:
            state = scene.initial.with_poses(result.poses)
            entry["poses"] = {n: list(p.position) for n, p in result.poses.items()}
            entry["figure"] = draw_state(
                scene, state, f"({label}) {goal}  Pr = {result.probability:.3f}", output_dir / f"figure5_{label}.png"
            ).name
        elif result.failure is not None:
            entry["failure"] = result.failure.to_dict()
        states[str(label)] = entry
        print(f"({label}) Pr = {result.probability:.3f} ({result.status.value}): {goal}")
    out = {"states": states}
    write_json(output_dir / "table2.json", out)
    return out
