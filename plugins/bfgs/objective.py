"""``-log Pr(S|G)`` (Eq. 1) over the absolute positions of the placed objects,
with the backtracking masks (Eqs. 7-8) and the interpenetration penalty, and
its analytic gradient.

Every literal's 17-D vector is assembled from the absolute poses (the paper's
21-D search for three objects rather than the redundant 85-D one): only the
translation ``T = p_A - p_B`` depends on the variables, so the gradient of a
literal with respect to ``p_A`` is its gradient with respect to ``T`` and
with respect to ``p_B`` its negation. Placed objects keep their (upright)
orientation: cups are round, so turning one about its axis changes nothing.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from tampkit_plugins.bfgs.contact import ContactPairs

from tampkit.components import PredicateModel
from tampkit.features import TRANSLATION, pair_features, unary_features
from tampkit.model import Literal, Pose, WorldObject

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]

POSITION_UNIT = 0.01
"""The optimiser's variables are positions in centimetres: gradients of order one help BFGS's first steps."""


@dataclass(frozen=True)
class LiteralGroup:
    """The literals of one predicate: who their arguments are (indices into
    the scene's objects), which are positive, their constant feature columns,
    and the masks that apply to each (per predicate: Eq. 7's means over the
    translation and their standard deviations)."""

    predicate: str
    literals: tuple[Literal, ...]
    first: IntArray
    second: IntArray
    positive: npt.NDArray[np.bool_]
    base: FloatArray
    mask_means: tuple[FloatArray, ...]
    mask_sigmas: tuple[FloatArray, ...]


@dataclass(frozen=True)
class Evaluation:
    """The objective's parts at one point: ``log Pr(S|G)`` without masks,
    the masked log probability, the penetration penalty, and per literal its
    probability of holding (``1 - Pr`` for a negated one) and largest mask value."""

    log_probability: float
    masked_log_probability: float
    penetration: float
    literal_probabilities: dict[Literal, float]
    mask_values: dict[Literal, float]


class Objective:
    """The function BFGS minimises, for one geometry request."""

    def __init__(
        self,
        model: PredicateModel,
        objects: Sequence[WorldObject],
        poses: Sequence[Pose],
        placed: Sequence[int],
        groups: Sequence[LiteralGroup],
        contacts: ContactPairs,
        penetration_weight: float,
    ) -> None:
        self.model = model
        self.objects = tuple(objects)
        self.placed = np.asarray(placed, dtype=np.intp)
        self.groups = tuple(groups)
        self.contacts = contacts
        self.penetration_weight = penetration_weight
        self._positions = np.array([p.position for p in poses], dtype=np.float64)
        self._orientations = tuple(p.orientation for p in poses)

    def positions(self, variables: FloatArray) -> FloatArray:
        """Every object's position (n_objects, 3) with the placed ones set from ``variables``."""
        positions = self._positions.copy()
        positions[self.placed] = np.asarray(variables).reshape(-1, 3) * POSITION_UNIT
        return positions

    def variables(self, positions: Mapping[int, FloatArray]) -> FloatArray:
        """The variable vector placing each placed object at the given position."""
        return np.concatenate([np.asarray(positions[i]) / POSITION_UNIT for i in self.placed])

    def poses(self, variables: FloatArray) -> dict[str, Pose]:
        """The placed objects' poses at ``variables``."""
        positions = self.positions(variables)
        return {self.objects[i].name: Pose(tuple(positions[i]), self._orientations[i]) for i in self.placed}

    def _group_terms(
        self, group: LiteralGroup, positions: FloatArray, gradient: bool
    ) -> tuple[FloatArray, FloatArray, FloatArray | None, FloatArray]:
        """Per literal: log probability of holding, log (1 - largest mask),
        their summed gradient with respect to T (None if not asked), the mask values."""
        features = group.base.copy()
        if features.shape[1] > 10:
            features[:, TRANSLATION] = positions[group.first] - positions[group.second]
        else:
            features[:, 3:6] = positions[group.first]
        evaluation = self.model.evaluate(group.predicate, features, gradient=gradient)
        log_terms = np.where(group.positive, evaluation.log_p, evaluation.log_not_p)
        grad = None
        if gradient:
            assert evaluation.grad_log_p is not None and evaluation.grad_log_not_p is not None
            grad_full = np.where(group.positive[:, None], evaluation.grad_log_p, evaluation.grad_log_not_p)
            grad = grad_full[:, TRANSLATION] if features.shape[1] > 10 else grad_full[:, 3:6]
        translations = features[:, TRANSLATION] if features.shape[1] > 10 else features[:, 3:6]
        mask_values = np.zeros(len(features))
        log_mask = np.zeros(len(features))
        for row, (means, sigmas) in enumerate(zip(group.mask_means, group.mask_sigmas, strict=True)):
            if len(means) == 0:
                continue
            offsets = (translations[row] - means) / sigmas
            values = np.exp(-0.5 * (offsets**2).sum(axis=1))
            strongest = int(np.argmax(values))
            value = min(float(values[strongest]), 1.0 - 1e-12)
            mask_values[row] = value
            log_mask[row] = np.log1p(-value)
            if grad is not None:
                # d log(1 - K) / dT = K / (1 - K) * (T - mu) / sigma^2
                grad[row] += value / (1.0 - value) * offsets[strongest] / sigmas[strongest]
        return log_terms, log_mask, grad, mask_values

    def __call__(self, variables: FloatArray) -> tuple[float, FloatArray]:
        """The objective value and its gradient with respect to ``variables``."""
        positions = self.positions(variables)
        total = 0.0
        gradient = np.zeros_like(positions)
        for group in self.groups:
            log_terms, log_mask, grad, _ = self._group_terms(group, positions, gradient=True)
            assert grad is not None
            total -= float(log_terms.sum() + log_mask.sum())
            np.add.at(gradient, group.first, -grad)
            if group.base.shape[1] > 10:
                np.add.at(gradient, group.second, grad)
        penetration, penetration_grad = self.contacts.penalty(positions)
        total += self.penetration_weight * penetration
        gradient += self.penetration_weight * penetration_grad
        return total, gradient[self.placed].ravel() * POSITION_UNIT

    def evaluate(self, variables: FloatArray) -> Evaluation:
        """The parts of the objective at ``variables`` (see :class:`Evaluation`)."""
        positions = self.positions(variables)
        log_probability = masked = 0.0
        probabilities: dict[Literal, float] = {}
        masks: dict[Literal, float] = {}
        for group in self.groups:
            log_terms, log_mask, _, mask_values = self._group_terms(group, positions, gradient=False)
            log_probability += float(log_terms.sum())
            masked += float(log_terms.sum() + log_mask.sum())
            for literal, log_term, mask in zip(group.literals, log_terms, mask_values, strict=True):
                probabilities[literal] = float(np.exp(log_term))
                masks[literal] = float(mask)
        penetration, _ = self.contacts.penalty(positions)
        return Evaluation(log_probability, masked, penetration, probabilities, masks)


def constant_features(
    objects: Sequence[WorldObject], poses: Sequence[Pose], first: IntArray, second: IntArray | None
) -> FloatArray:
    """The feature rows of literals with the given arguments at ``poses`` (the
    translation or position columns are overwritten during the search)."""
    sizes = np.array([o.size for o in objects])
    positions = np.array([p.position for p in poses])
    rotations = np.array([p.orientation for p in poses])
    if second is None:
        return unary_features(sizes[first], positions[first], rotations[first])
    return pair_features(
        sizes[first], positions[first], rotations[first], sizes[second], positions[second], rotations[second]
    )
