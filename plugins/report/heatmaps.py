"""Where each placement's literals hold: probability maps for the pictures (numpy only).

They are computed in the process that holds the predicate model, and drawn
(:mod:`tampkit_plugins.report.pictures`) wherever matplotlib is. A map covers
the placed object's places at its height where it would not cut into another
object (the geometry optimiser's own overlap test,
:class:`~tampkit_plugins.bfgs.contact.ContactPairs`); elsewhere it is NaN,
drawn as blocked, and the predicate model is not asked there.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
from tampkit_plugins.bfgs.contact import ContactPairs, nesting_pairs

from tampkit.components import PredicateModel
from tampkit.mapping import literals_for, log_probability_at
from tampkit.model import GeometricPlan, GeometricState, PrimitiveKind, Scene, SymbolicPlan, SymbolicState

Heatmap = tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64], str]
"""x values, y values, probabilities (len(y), len(x), NaN where the object would be blocked)
and what they are the probability of."""

SHOWN_FROM = 1e-3
"""Below this probability a cell shows as zero, and its literals are not evaluated further."""

BLOCKING_DEPTH = 1e-3
"""How deep (metres) the placed object may cut into another before the place counts as blocked:
resting contact is not, and a millimetre is below what a map's cell shows."""


def placement_heatmap(
    model: PredicateModel,
    scene: Scene,
    state: GeometricState,
    symbolic: SymbolicState,
    moved: str,
    resolution: int = 48,
) -> Heatmap:
    """``Pr`` of the literals that placing ``moved`` had to satisfy in ``symbolic``,
    for ``moved`` at its height anywhere over the region of the non-table objects
    where it would not cut into another object (NaN where it would)."""
    literals = literals_for(model, scene, symbolic, [moved])
    region = [o for o in scene.objects if o.type != "table" and o.name != moved] or list(scene.objects)
    xs_all = [state[o.name].position[0] + s * o.size[0] / 2 for o in region for s in (-1, 1)]
    ys_all = [state[o.name].position[1] + s * o.size[1] / 2 for o in region for s in (-1, 1)]
    xs = np.linspace(min(xs_all) - 0.05, max(xs_all) + 0.05, resolution)
    ys = np.linspace(min(ys_all) - 0.05, max(ys_all) + 0.05, resolution)
    grid_x, grid_y = np.meshgrid(xs, ys)
    height = np.full(grid_x.size, state[moved].position[2])
    positions = np.column_stack([grid_x.ravel(), grid_y.ravel(), height])
    free = ~blocked(scene, state, symbolic, moved, positions)
    probabilities = np.full(len(positions), np.nan)
    probabilities[free] = np.exp(
        log_probability_at(model, scene, state, literals, moved, positions[free], floor=np.log(SHOWN_FROM))
    )
    return xs, ys, probabilities.reshape(grid_x.shape), f"Pr of {moved}'s {len(literals)} literals"


def blocked(
    scene: Scene, state: GeometricState, symbolic: SymbolicState, moved: str, positions: npt.NDArray[np.float64]
) -> npt.NDArray[np.bool_]:
    """For each of the (N, 3) ``positions`` of ``moved``: whether it would cut into another
    object as ``state`` has them (into the cup ``symbolic`` nests it in, it may)."""
    objects = scene.objects
    index = {o.name: i for i, o in enumerate(objects)}
    pairs = ContactPairs.build(objects, [index[moved]], nesting_pairs(objects, symbolic.atoms))
    scenes = np.repeat(np.array([state[o.name].position for o in objects])[None], len(positions), axis=0)
    scenes[:, index[moved]] = positions
    hits: npt.NDArray[np.bool_] = (pairs.overlaps(scenes)[:, ~pairs.nested] > BLOCKING_DEPTH).any(axis=1)
    return hits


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
