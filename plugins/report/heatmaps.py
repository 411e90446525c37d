"""Where each placement's literals hold: probability maps for the pictures (numpy only).

They are computed in the process that holds the predicate model, and drawn
(:mod:`tampkit_plugins.report.pictures`) wherever matplotlib is.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from tampkit.components import PredicateModel
from tampkit.mapping import literals_for, log_probability_at
from tampkit.model import GeometricPlan, GeometricState, PrimitiveKind, Scene, SymbolicPlan, SymbolicState

Heatmap = tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64], str]
"""x values, y values, probabilities (len(y), len(x)) and what they are the probability of."""


def placement_heatmap(
    model: PredicateModel,
    scene: Scene,
    state: GeometricState,
    symbolic: SymbolicState,
    moved: str,
    resolution: int = 60,
) -> Heatmap:
    """``Pr`` of the literals that placing ``moved`` had to satisfy in ``symbolic``,
    for ``moved`` at its height anywhere over the region of the non-table objects."""
    literals = literals_for(model, scene, symbolic, [moved])
    region = [o for o in scene.objects if o.type != "table" and o.name != moved] or list(scene.objects)
    xs_all = [state[o.name].position[0] + s * o.size[0] / 2 for o in region for s in (-1, 1)]
    ys_all = [state[o.name].position[1] + s * o.size[1] / 2 for o in region for s in (-1, 1)]
    xs = np.linspace(min(xs_all) - 0.05, max(xs_all) + 0.05, resolution)
    ys = np.linspace(min(ys_all) - 0.05, max(ys_all) + 0.05, resolution)
    grid_x, grid_y = np.meshgrid(xs, ys)
    height = np.full(grid_x.size, state[moved].position[2])
    positions = np.column_stack([grid_x.ravel(), grid_y.ravel(), height])
    probabilities = np.exp(log_probability_at(model, scene, state, literals, moved, positions)).reshape(grid_x.shape)
    return xs, ys, probabilities, f"Pr of {moved}'s {len(literals)} literals"


def plan_heatmaps(
    model: PredicateModel, scene: Scene, plan: GeometricPlan, symbolic: SymbolicPlan
) -> dict[int, Heatmap]:
    """The heatmap of each placement of ``plan``, by step number (from 1)."""
    heatmaps = {}
    for index, step in enumerate(plan.steps, start=1):
        if step.primitive.kind is PrimitiveKind.MOVE:
            moved = step.action.args[step.primitive.object_arg]
            heatmaps[index] = placement_heatmap(model, scene, step.state, symbolic.states[index], moved)
    return heatmaps
