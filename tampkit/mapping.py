"""The mapping between geometric and symbolic states, on top of a predicate model.

Forward (Section 3 of the paper): every learned predicate, applied to every
tuple of distinct objects its signature admits, is evaluated in one batch per
predicate and thresholded. Backward: ``Pr(S|G) = prod Pr(C_i|G)`` (Eq. 1),
with ``1 - Pr`` for a negated literal, in log space.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable

import numpy as np
import numpy.typing as npt

from tampkit.components import PredicateModel
from tampkit.features import atom_features
from tampkit.model import Atom, GeometricState, Literal, Scene, SymbolicState


def candidate_atoms(model: PredicateModel, scene: Scene, involving: Iterable[str] | None = None) -> list[Atom]:
    """Every atom of a learned predicate over distinct objects of admitted types.

    With ``involving``, only the atoms with at least one of those objects.
    """
    objects = {o.name: o for o in scene.objects}
    wanted = None if involving is None else set(involving)
    atoms = []
    for signature in model.signatures.values():
        for args in itertools.permutations(objects, signature.arity):
            if wanted is not None and wanted.isdisjoint(args):
                continue
            if signature.admits(tuple(objects[a].type for a in args)):
                atoms.append(Atom(signature.name, args))
    return atoms


def _log_probabilities(
    model: PredicateModel, scene: Scene, state: GeometricState, atoms: list[Atom]
) -> dict[Atom, tuple[float, float]]:
    objects = {o.name: o for o in scene.objects}
    by_predicate: dict[str, list[Atom]] = {}
    for atom in atoms:
        by_predicate.setdefault(atom.predicate, []).append(atom)
    result: dict[Atom, tuple[float, float]] = {}
    for predicate, group in by_predicate.items():
        features = np.concatenate([atom_features(objects, state, a.args) for a in group])
        evaluation = model.evaluate(predicate, features)
        for atom, log_p, log_not_p in zip(group, evaluation.log_p, evaluation.log_not_p, strict=True):
            result[atom] = (float(log_p), float(log_not_p))
    return result


def atom_probabilities(model: PredicateModel, scene: Scene, state: GeometricState) -> dict[Atom, float]:
    """``Pr(C|G)`` of every candidate atom in ``state``."""
    logs = _log_probabilities(model, scene, state, candidate_atoms(model, scene))
    return {atom: float(np.exp(log_p)) for atom, (log_p, _) in logs.items()}


def classify(model: PredicateModel, scene: Scene, state: GeometricState) -> SymbolicState:
    """The forward mapping: the learned atoms whose probability reaches the model's threshold."""
    probabilities = atom_probabilities(model, scene, state)
    return SymbolicState(frozenset(a for a, p in probabilities.items() if p >= model.threshold))


def literals_for(model: PredicateModel, scene: Scene, state: SymbolicState, involving: Iterable[str]) -> list[Literal]:
    """The closed-world literals of ``state`` over the learned predicates that
    involve the given objects: positive where the atom is in the state,
    negative where it is not."""
    return [Literal(a, a in state) for a in candidate_atoms(model, scene, involving)]


def log_probability(model: PredicateModel, scene: Scene, state: GeometricState, literals: Iterable[Literal]) -> float:
    """``log Pr(S|G)`` for the conjunction of ``literals`` in ``state`` (Eq. 1)."""
    literal_list = list(literals)
    logs = _log_probabilities(model, scene, state, [lit.atom for lit in literal_list])
    return float(sum(logs[lit.atom][0] if lit.positive else logs[lit.atom][1] for lit in literal_list))


def log_probability_at(
    model: PredicateModel,
    scene: Scene,
    state: GeometricState,
    literals: Iterable[Literal],
    moving: str,
    positions: npt.NDArray[np.float64],
    floor: float = -np.inf,
) -> npt.NDArray[np.float64]:
    """``log Pr(S|G)`` of ``literals`` with object ``moving`` at each of the
    (N, 3) ``positions`` (keeping its orientation) and every other object as
    in ``state``: one batched evaluation per literal, for heatmaps.

    Positive literals come first (they hold in the smallest regions); a
    position whose log probability has fallen below ``floor`` is not evaluated
    further, and keeps that value, an upper bound below ``floor``."""
    objects = {o.name: o for o in scene.objects}
    points = np.atleast_2d(np.asarray(positions, dtype=np.float64))
    total = np.zeros(len(points))
    live = np.arange(len(points))
    for literal in sorted(literals, key=lambda lit: not lit.positive):
        if not len(live):
            break
        args = literal.atom.args
        moved = {moving: points[live]} if moving in args else {}
        features = atom_features(objects, state, args, moved)
        if len(features) != len(live):
            features = np.repeat(features, len(live), axis=0)
        evaluation = model.evaluate(literal.atom.predicate, features)
        total[live] += evaluation.log_p if literal.positive else evaluation.log_not_p
        live = live[total[live] >= floor]
    return total
