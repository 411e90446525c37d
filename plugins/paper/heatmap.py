"""``report=heatmap``: Figure 3 style maps of ``Pr(S|G)`` for a cup placed over an x-y grid."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig
from tampkit_plugins.paper.common import components, paper_scene, parse_literals, scene_object, scene_poses, write_json
from tampkit_plugins.report.pictures import draw_state

from tampkit.mapping import log_probability_at


def run(cfg: DictConfig, output_dir: Path) -> dict[str, Any]:
    """One PNG per configured conjunction; writes ``heatmap.json`` listing them."""
    report = cfg.report
    scene = paper_scene(report.scene, int(report.cups))
    model, _ = components(cfg, scene)
    state = scene.initial.with_poses(scene_poses(scene, report.poses, "report.poses"))
    moving = scene_object(scene, report.cup, "report.cup")
    support = scene_object(scene, report.over, "report.over")
    sx, sy, sz = support.size
    cx, cy, cz = state[support.name].position
    margin = float(report.margin)
    xs = np.linspace(cx - sx / 2 - margin, cx + sx / 2 + margin, int(report.resolution))
    ys = np.linspace(cy - sy / 2 - margin, cy + sy / 2 + margin, int(report.resolution))
    grid_x, grid_y = np.meshgrid(xs, ys)
    positions = np.column_stack([grid_x.ravel(), grid_y.ravel(), np.full(grid_x.size, cz + sz + float(report.height))])
    files = {}
    for label, conjunction in report.maps.items():
        literals = parse_literals(conjunction, f"report.maps.{label}")
        log_total = log_probability_at(model, scene, state, literals, moving.name, positions)
        probabilities = np.exp(log_total).reshape(grid_x.shape)
        path = draw_state(
            scene,
            state,
            f"({label}) {conjunction}, {moving.name} {report.height} m above the {support.name}",
            output_dir / f"heatmap_{label}.png",
            heatmap=(xs, ys, probabilities, f"({label})"),
        )
        files[str(label)] = {"goal": conjunction, "file": path.name, "max": float(probabilities.max())}
        print(f"({label}) {conjunction}: max {probabilities.max():.3f} -> {path}")
    result = {"height": float(report.height), "maps": files}
    write_json(output_dir / "heatmap.json", result)
    return result
