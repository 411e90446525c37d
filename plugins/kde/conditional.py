"""Fast KDE evaluation for queries whose features vary in a few columns only.

During geometry optimisation a literal's object sizes and rotations stay
constant: only the translation (or, for a unary predicate, the position)
moves. The kernel exponent then splits into a constant part per training
point, ``-||c - c_i||^2 / h^2`` over the fixed columns, and a varying part
over the moving ones. A :class:`ConditionalEvaluator` computes the constant
part once, keeps per atom only the training points of matching object sizes
and pair type (those whose constant part lies within :data:`CUTOFF` nats of
the best of their class: farther points weigh less than ``e^-CUTOFF`` of the
nearest matching ones), and evaluates every atom of a predicate in one flat,
vectorised pass with segment reductions, with the gradient with respect to
the varying columns.

The kept points are laid out once per evaluator, so a call is a fixed set of
array operations however far the atoms move (per-atom neighbour lists, rebuilt
as queries move, cost more in Python than they save in kernel terms).

The truncation is checked at every call. The left-out points fall into
groups of one object-size pair (one constant part each); a group whose upper
bound (its constant part, its number of points, and the query's distance to
the bounding box of its varying values give it) comes within ``e^MARGIN`` of
the kept points' sum is added to that atom's sum (this happens far from every
matching example), so the result is the full model's to within a relative
``e^-MARGIN``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from tampkit_plugins.kde.classifier import FLOOR, LogDensities, evaluation_from_densities, log_sum_exp

from tampkit.components import PredicateEvaluation

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]

CUTOFF = 30.0
"""Training points whose constant kernel exponent is more than this many nats below
the best of their class (for the same atom) are left out of that atom's sums."""

MARGIN = 20.0
"""How many nats the kept points of a class must outweigh the bound of its left-out ones."""

_Part = tuple[FloatArray, FloatArray]
"""One class's points for one atom: their constant exponents (n,) and varying values (n, k)."""


@dataclass(frozen=True)
class _Segments:
    """Kernel sums over segments of points laid out flat (for the kept points, segment ``2r``
    holds atom r's positive points and ``2r + 1`` its negative ones).

    With ``s`` the kernel scale, each segment's targets are centred on their mean ``m``
    (``u_i = t_i - m``, and a query ``v = q - m``), and the exponent is expanded as
    ``c_i - s ||v - u_i||^2 = (c_i - s ||u_i||^2) + 2 s v.u_i - s ||v||^2``: per term only
    ``k`` multiply-adds (the first part is stored as ``offset``, ``2 s u_i`` as ``scaled``),
    and the last part, the same for the whole segment, is added to its log sum. Centring
    keeps the parts small enough for single precision.
    """

    offset: npt.NDArray[np.float32]
    scaled: npt.NDArray[np.float32]
    centred: npt.NDArray[np.float32]
    means: FloatArray
    scale: float
    starts: IntArray
    lengths: IntArray

    @classmethod
    def of(cls, parts: list[_Part], scale: float) -> _Segments:
        """Segments from their parts, in order."""
        lengths = np.array([len(constant) for constant, _ in parts], dtype=np.intp)
        starts = np.concatenate([[0], np.cumsum(lengths)[:-1]]).astype(np.intp)
        means = np.array([targets.mean(axis=0) for _, targets in parts])
        centred = np.concatenate([targets for _, targets in parts]) - np.repeat(means, lengths, axis=0)
        constant = np.concatenate([c for c, _ in parts])
        offset = constant - scale * (centred**2).sum(axis=1)
        return cls(
            offset.astype(np.float32),
            (2.0 * scale * centred).astype(np.float32),
            centred.astype(np.float32),
            means,
            scale,
            starts,
            lengths,
        )

    def log_sums(self, queries: FloatArray, gradient: bool) -> tuple[FloatArray, FloatArray | None]:
        """Per segment, ``log sum_i exp(c_i - s ||q - t_i||^2)`` at its query (one row of ``queries``
        per segment) and, if asked, its gradient in q."""
        # Single precision: after the shift every term lies in [0, 1], and the kept exponents are
        # within CUTOFF of each other, so float32 loses nothing that matters and halves the traffic.
        local = queries - self.means
        spread = np.repeat(local.astype(np.float32), self.lengths, axis=0)
        exponent = self.offset.copy()
        for d in range(local.shape[1]):
            exponent += spread[:, d] * self.scaled[:, d]
        shift = np.maximum.reduceat(exponent, self.starts)
        exponent -= np.repeat(shift, self.lengths)
        terms = np.exp(np.maximum(exponent, FLOOR, out=exponent), out=exponent)
        totals = np.add.reduceat(terms, self.starts, dtype=np.float64)
        logs: FloatArray = shift + np.log(totals) - self.scale * (local**2).sum(axis=1)
        if not gradient:
            return logs, None
        # d log K / dq = 2 s (sum_i w_i u_i / sum_i w_i - v)
        weighted = np.add.reduceat(terms[:, None] * self.centred, self.starts, axis=0, dtype=np.float64)
        return logs, 2.0 * self.scale * (weighted / totals[:, None] - local)


@dataclass(frozen=True)
class ExampleGroups:
    """One class's training examples (in the space the kernel sees) grouped by their constant
    columns (the object sizes and rotations, everything but the varying columns): the groups'
    constant values, each example's group, its varying values, and per group those values and
    their bounding box."""

    fixed: IntArray
    constants: FloatArray
    label: IntArray
    values: FloatArray
    grouped: tuple[FloatArray, ...]
    low: FloatArray
    high: FloatArray

    @classmethod
    def of(cls, examples: FloatArray, varying: slice) -> ExampleGroups:
        """The groups of ``examples`` (n, D) whose columns outside ``varying`` are constant."""
        constant = np.ones(examples.shape[1], dtype=bool)
        constant[varying] = False
        fixed = np.flatnonzero(constant)
        rounded = np.ascontiguousarray(np.round(examples[:, fixed], 9))
        rows = rounded.view(np.dtype((np.void, rounded.itemsize * len(fixed)))).ravel()
        _, first, label = np.unique(rows, return_index=True, return_inverse=True)
        label = np.ravel(label)
        values = examples[:, varying]
        grouped = tuple(values[label == g] for g in range(len(first)))
        low = np.array([members.min(axis=0) for members in grouped])
        high = np.array([members.max(axis=0) for members in grouped])
        return cls(fixed, rounded[first], label, values, grouped, low, high)

    def part(self, group: int, constant: float) -> _Part:
        """A group's points with their constant exponent."""
        return np.full(len(self.grouped[group]), constant), self.grouped[group]


class ConditionalEvaluator:
    """``Pr(C|G)`` for N atoms whose features differ from ``base`` only in ``varying``.

    ``classes`` are the positive and negative training examples in the space the
    kernel sees (already scaled by the feature ``weights``), grouped; ``base`` are the
    atoms' unweighted feature rows (N, D); calls take the unweighted varying
    values (N, len(varying)) and return a :class:`PredicateEvaluation` whose
    gradients are with respect to those values.
    """

    def __init__(
        self,
        classes: tuple[ExampleGroups, ExampleGroups],
        weights: FloatArray,
        bandwidth: float,
        base: FloatArray,
        varying: slice,
    ) -> None:
        base = np.atleast_2d(np.asarray(base, dtype=np.float64))
        fixed = classes[0].fixed
        if base.ndim != 2 or base.shape[1] != len(weights):
            raise ValueError(f"expected {len(weights)}-D feature rows, got shape {base.shape}")
        self._scale = 1.0 / bandwidth**2
        self._weights = weights[varying]
        keys, inverse = np.unique(np.round((base * weights)[:, fixed], 9), axis=0, return_inverse=True)
        self._key = np.ravel(inverse)
        # Per distinct constant part and class: the kept points, and the left-out groups.
        near: list[list[_Part]] = []
        left: list[list[list[tuple[float, int]]]] = []
        for key in keys:
            near.append([])
            left.append([])
            for groups in classes:
                constant = -((groups.constants - key) ** 2).sum(axis=1) * self._scale
                # Sizes unlike any example's (no group within CUTOFF of an exact match) keep every point.
                keep = constant >= (constant.max() - CUTOFF if constant.max() > -CUTOFF else -np.inf)
                kept = np.flatnonzero(keep[groups.label])
                near[-1].append((constant[groups.label[kept]], groups.values[kept]))
                left[-1].append([(float(constant[g]), int(g)) for g in np.flatnonzero(~keep)])
        self._near_parts = [part for k in self._key for part in near[k]]
        self._near = _Segments.of(self._near_parts, self._scale)
        # The left-out groups of every segment of the near layout, flat: which segment, the group's
        # constant part and points, and the bound and bounding box of its terms.
        entries = [
            (segment, constant, group, cls)
            for segment, (k, cls) in enumerate((k, cls) for k in self._key for cls in (0, 1))
            for constant, group in left[k][cls]
        ]
        self._left_segment = np.array([e[0] for e in entries], dtype=np.intp)
        self._left_parts = [classes[cls].part(group, constant) for _, constant, group, cls in entries]
        self._left_bound = np.array([constant[0] + np.log(len(constant)) for constant, _ in self._left_parts])
        k = len(self._weights)
        self._left_low = np.array([classes[cls].low[group] for _, _, group, cls in entries]).reshape(-1, k)
        self._left_high = np.array([classes[cls].high[group] for _, _, group, cls in entries]).reshape(-1, k)
        self._log_counts = np.log([len(groups.label) for groups in classes])
        self._extra: dict[tuple[int, ...], _Segments] = {}

    def at(self, atom: int, values: FloatArray) -> FloatArray:
        """``log Pr`` of atom ``atom`` at many values (Q, k) of its varying columns, from the points
        kept for it (no bound check: for ranking candidate poses)."""
        queries = (2.0 * self._scale * np.asarray(values, dtype=np.float64) * self._weights).astype(np.float32)
        logs = []
        for constant, targets in self._near_parts[2 * atom : 2 * atom + 2]:
            # c_i - s ||q - t_i||^2 less -s ||q||^2, a term both classes share and Eq. 4 cancels; in
            # single precision, as in _Segments.log_sums (errors of 1e-4 nats do not change a ranking)
            offset = (constant - self._scale * (targets**2).sum(axis=1)).astype(np.float32)
            exponent = np.repeat(offset[None], len(queries), axis=0)
            for d, column in enumerate(targets.T.astype(np.float32)):
                exponent += queries[:, d, None] * column
            logs.append(log_sum_exp(exponent, normalise=False))
        densities = LogDensities(logs[0] - self._log_counts[0], logs[1] - self._log_counts[1])
        return evaluation_from_densities(densities).log_p

    def __call__(self, values: FloatArray, *, gradient: bool = True) -> PredicateEvaluation:
        """Evaluate the atoms with their varying columns set to ``values`` (N, k)."""
        queries = np.asarray(values, dtype=np.float64) * self._weights
        doubled = queries.repeat(2, axis=0)
        logs, grads = self._near.log_sums(doubled, gradient)
        if len(self._left_segment):
            at = doubled[self._left_segment]
            outside = np.maximum(self._left_low - at, 0.0) + np.maximum(at - self._left_high, 0.0)
            bounds = self._left_bound - (outside**2).sum(axis=1) * self._scale
            needed = np.flatnonzero(bounds + MARGIN > logs[self._left_segment])
            if len(needed):
                logs, grads = self._add_groups(needed, at[needed], logs, grads)
        logs = logs.reshape(-1, 2) - self._log_counts
        if grads is None:
            return evaluation_from_densities(LogDensities(logs[:, 0], logs[:, 1]))
        grads = grads * self._weights
        return evaluation_from_densities(LogDensities(logs[:, 0], logs[:, 1], grads[0::2], grads[1::2]))

    def _add_groups(
        self, needed: IntArray, queries: FloatArray, logs: FloatArray, grads: FloatArray | None
    ) -> tuple[FloatArray, FloatArray | None]:
        """The segments' sums and gradients with the ``needed`` left-out groups added in."""
        rows = tuple(int(n) for n in needed)
        extra = self._extra.get(rows)
        if extra is None:
            extra = self._extra[rows] = _Segments.of([self._left_parts[n] for n in rows], self._scale)
        extra_logs, extra_grads = extra.log_sums(queries, grads is not None)
        segments = self._left_segment[needed]
        total = logs.copy()
        np.logaddexp.at(total, segments, extra_logs)
        if grads is None or extra_grads is None:
            return total, None
        # The gradient of a log sum is the sum-weighted mean of its parts' gradients.
        combined = grads * np.exp(logs - total)[:, None]
        np.add.at(combined, segments, np.exp(extra_logs - total[segments])[:, None] * extra_grads)
        return total, combined
