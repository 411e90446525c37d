"""``-log Pr(S|G)`` (Eq. 1) over the absolute positions of the placed objects,
with the backtracking masks (Eqs. 7-8) and the interpenetration penalty, and
its analytic gradient.

A mask scales each literal's probability by ``1 - max_j K_j(G)`` rather than
subtracting ``max_j K_j(G)`` from it as Eq. 8 writes: both leave a literal
untouched far from every mask and drive it to zero at a mask's centre, but
the difference can be negative, where its logarithm (the objective works in
log space, to keep products of many small probabilities finite) is undefined
and BFGS would have no gradient to follow out.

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
from typing import Protocol, runtime_checkable

import numpy as np
import numpy.typing as npt
from tampkit_plugins.bfgs.contact import ContactPairs

from tampkit.components import PredicateEvaluation, PredicateModel
from tampkit.features import PAIR_SIZE, TRANSLATION, UNARY_POSITION, pair_features, unary_features
from tampkit.model import Literal, Pose, WorldObject

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]

POSITION_UNIT = np.array([0.01, 0.01, 0.001])
"""The optimiser's variables are positions in centimetres across and millimetres in height: contact
(``touching``) is sharp in height, and similar curvatures along every variable keep BFGS well conditioned."""


@dataclass(frozen=True)
class LiteralGroup:
    """The literals of one predicate: who their arguments are (indices into
    the scene's objects), which are positive, their constant feature columns,
    and the masks that apply to them (per predicate: Eq. 7's means over the
    translation and their standard deviations, one row per mask with the
    index of the literal it applies to)."""

    predicate: str
    literals: tuple[Literal, ...]
    first: IntArray
    second: IntArray
    positive: npt.NDArray[np.bool_]
    base: FloatArray
    mask_rows: IntArray
    mask_means: FloatArray
    mask_sigmas: FloatArray

    @property
    def varying(self) -> slice:
        """The feature columns the search moves: T for a pair predicate, the position for a unary one."""
        return TRANSLATION if self.base.shape[1] == PAIR_SIZE else UNARY_POSITION


@dataclass(frozen=True)
class Evaluation:
    """The objective's parts at one point: ``log Pr(S|G)`` without masks,
    the masked log probability, and per literal its probability of holding
    (``1 - Pr`` for a negated one) and largest mask value."""

    log_probability: float
    masked_log_probability: float
    literal_probabilities: dict[Literal, float]
    mask_values: dict[Literal, float]


class ConditionalEvaluation(Protocol):
    """Evaluates fixed atoms at new values of their varying feature columns."""

    def __call__(self, values: FloatArray, *, gradient: bool = True) -> PredicateEvaluation:
        """``Pr`` at ``values`` (N, k), and if asked the gradients with respect to those values."""
        ...

    def at(self, atom: int, values: FloatArray) -> FloatArray:
        """``log Pr`` of one atom at many values (Q, k) of its varying columns."""
        ...


@runtime_checkable
class ConditionalSource(Protocol):
    """A predicate model with a fast path for atoms whose features vary in a few columns only
    (the kde model's ``conditional``); other models are evaluated through ``evaluate``."""

    def conditional(self, predicate: str, base: FloatArray, varying: slice) -> ConditionalEvaluation:
        """An evaluator of ``predicate`` for the rows ``base`` (N, D) varying in ``varying``."""
        ...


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
        source = model if isinstance(model, ConditionalSource) else None
        self._fast = tuple(
            None if source is None else source.conditional(g.predicate, g.base, g.varying) for g in self.groups
        )

    def positions(self, variables: FloatArray) -> FloatArray:
        """Every object's position (n_objects, 3) with the placed ones set from ``variables``."""
        positions = self._positions.copy()
        positions[self.placed] = np.asarray(variables).reshape(-1, 3) * POSITION_UNIT
        return positions

    def positions_of(self, positions: Mapping[int, FloatArray]) -> FloatArray:
        """Every object's position (n_objects, 3), those in ``positions`` (by index) set from it."""
        every = self._positions.copy()
        for i, position in positions.items():
            every[i] = position
        return every

    def variables(self, positions: Mapping[int, FloatArray]) -> FloatArray:
        """The variable vector placing each placed object at the given position."""
        return np.concatenate([np.asarray(positions[i]) / POSITION_UNIT for i in self.placed])

    def poses(self, variables: FloatArray) -> dict[str, Pose]:
        """The placed objects' poses at ``variables``."""
        positions = self.positions(variables)
        return {self.objects[i].name: Pose(tuple(positions[i]), self._orientations[i]) for i in self.placed}

    def _varying(self, group: LiteralGroup, positions: FloatArray) -> FloatArray:
        """The literals' varying feature columns at ``positions``: T for pairs, the position for unary ones."""
        if group.base.shape[1] == PAIR_SIZE:
            varying: FloatArray = positions[group.first] - positions[group.second]
            return varying
        unary: FloatArray = positions[group.first]
        return unary

    def _masks(self, group: LiteralGroup, varying: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Per literal: its largest mask value (Eq. 7), log (1 - that value) (the mask's
        term, in place of Eq. 8's subtraction) and its gradient with respect to the varying columns."""
        rows = len(varying)
        values, log_mask, grad = np.zeros(rows), np.zeros(rows), np.zeros((rows, 3))
        if len(group.mask_rows) == 0:
            return values, log_mask, grad
        offsets = (varying[group.mask_rows] - group.mask_means) / group.mask_sigmas
        strengths = np.minimum(np.exp(-0.5 * (offsets**2).sum(axis=1)), 1.0 - 1e-12)
        # The strongest mask of each row: sort by (row, strength) and take each row's last entry.
        order = np.lexsort((strengths, group.mask_rows))
        last = order[np.append(group.mask_rows[order][1:] != group.mask_rows[order][:-1], True)]
        target = group.mask_rows[last]
        values[target] = strengths[last]
        log_mask[target] = np.log1p(-strengths[last])
        # d log(1 - K) / dT = K / (1 - K) * (T - mu) / sigma^2
        factor = strengths[last] / (1.0 - strengths[last])
        grad[target] = factor[:, None] * offsets[last] / group.mask_sigmas[last]
        return values, log_mask, grad

    def _terms(self, index: int, varying: FloatArray, gradient: bool) -> tuple[FloatArray, FloatArray | None]:
        """Group ``index``'s log terms (``log Pr``, or ``log (1 - Pr)`` for a negated literal) at
        ``varying`` and, if asked, their gradients with respect to those columns."""
        group, fast = self.groups[index], self._fast[index]
        if fast is not None:
            evaluation = fast(varying, gradient=gradient)
            grad_p, grad_not_p = evaluation.grad_log_p, evaluation.grad_log_not_p
        else:
            features = group.base.copy()
            features[:, group.varying] = varying
            evaluation = self.model.evaluate(group.predicate, features, gradient=gradient)
            grad_p, grad_not_p = evaluation.grad_log_p, evaluation.grad_log_not_p
            if grad_p is not None and grad_not_p is not None:
                grad_p, grad_not_p = grad_p[:, group.varying], grad_not_p[:, group.varying]
        log_terms = np.where(group.positive, evaluation.log_p, evaluation.log_not_p)
        if grad_p is None or grad_not_p is None:
            return log_terms, None
        return log_terms, np.where(group.positive[:, None], grad_p, grad_not_p)

    def literal_log_p(self, index: int, row: int, varying: FloatArray) -> FloatArray:
        """``log Pr`` of literal ``row`` of group ``index`` at many values (Q, 3) of its varying
        columns, for ranking candidates (the kde model's kept points only)."""
        group, fast = self.groups[index], self._fast[index]
        if fast is not None:
            return fast.at(row, varying)
        features = np.repeat(group.base[row : row + 1], len(varying), axis=0)
        features[:, group.varying] = varying
        log_p: FloatArray = self.model.evaluate(group.predicate, features).log_p
        return log_p

    def __call__(self, variables: FloatArray) -> tuple[float, FloatArray]:
        """The objective value and its gradient with respect to ``variables``."""
        positions = self.positions(variables)
        total = 0.0
        gradient = np.zeros_like(positions)
        for index, group in enumerate(self.groups):
            varying = self._varying(group, positions)
            log_terms, grad = self._terms(index, varying, gradient=True)
            assert grad is not None
            _, log_mask, mask_grad = self._masks(group, varying)
            grad = grad + mask_grad
            total -= float(log_terms.sum() + log_mask.sum())
            np.add.at(gradient, group.first, -grad)
            if group.base.shape[1] == PAIR_SIZE:
                np.add.at(gradient, group.second, grad)
        penetration, penetration_grad = self.contacts.penalty(positions)
        total += self.penetration_weight * penetration
        gradient += self.penetration_weight * penetration_grad
        return total, (gradient[self.placed] * POSITION_UNIT).ravel()

    def evaluate(self, variables: FloatArray) -> Evaluation:
        """The parts of the objective at ``variables`` (see :class:`Evaluation`)."""
        positions = self.positions(variables)
        log_probability = masked = 0.0
        probabilities: dict[Literal, float] = {}
        masks: dict[Literal, float] = {}
        for index, group in enumerate(self.groups):
            varying = self._varying(group, positions)
            log_terms, _ = self._terms(index, varying, gradient=False)
            mask_values, log_mask, _ = self._masks(group, varying)
            log_probability += float(log_terms.sum())
            masked += float(log_terms.sum() + log_mask.sum())
            for literal, log_term, mask in zip(group.literals, log_terms, mask_values, strict=True):
                probabilities[literal] = float(np.exp(log_term))
                masks[literal] = float(mask)
        return Evaluation(log_probability, masked, probabilities, masks)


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
