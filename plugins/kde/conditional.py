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

Each atom further keeps a neighbour list (as in molecular dynamics): the kept
points within a radius of where it was last rebuilt, the radius chosen so
that, while the query stays within a skin of one bandwidth, the points
outside weigh provably less than ``e^-MARGIN`` of the sum; the list is rebuilt
when the query leaves its skin.

The truncation is checked at every call: an atom whose kept points weigh less
than ``e^MARGIN`` times an upper bound of the left-out ones (their largest
constant part, their number, and the query's distance to the bounding box of
their varying values give it; falling short happens
for object sizes unlike any training example, or far from all of them) is
evaluated with the full classifier instead, so the result is the full
model's to within a relative ``e^-MARGIN``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from tampkit_plugins.kde.classifier import FLOOR, LogDensities, evaluation_from_densities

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
    """Kernel sums over R atoms laid out flat: segment ``2r`` holds atom r's positive
    points and ``2r + 1`` its negative ones."""

    constant: FloatArray
    targets: FloatArray
    starts: IntArray
    segment: IntArray
    row: IntArray

    @classmethod
    def of(cls, parts: list[_Part]) -> _Segments:
        """Segments from the parts of atoms 0, 1, ... (positives then negatives of each)."""
        lengths = np.array([len(constant) for constant, _ in parts], dtype=np.intp)
        starts = np.concatenate([[0], np.cumsum(lengths)[:-1]]).astype(np.intp)
        segment = np.repeat(np.arange(len(parts)), lengths)
        return cls(
            np.concatenate([c for c, _ in parts]).astype(np.float32),
            np.concatenate([t for _, t in parts]).astype(np.float32),
            starts,
            segment,
            segment // 2,
        )

    def log_sums(self, queries: FloatArray, scale: float, gradient: bool) -> tuple[FloatArray, FloatArray | None]:
        """Per segment, ``log sum_i exp(c_i - scale ||q - t_i||^2)`` and (if asked) its gradient in q."""
        # One contiguous 1-D pass per varying column: cheaper than (M, k) blocks.
        # Single precision: after the shift every term lies in [0, 1], and the kept exponents are
        # within CUTOFF of each other, so float32 loses nothing that matters and halves the traffic.
        single = queries.astype(np.float32)
        differences = [single[self.row, d] - self.targets[:, d] for d in range(queries.shape[1])]
        exponent = self.constant.copy()
        factor = np.float32(scale)
        for difference in differences:
            exponent -= factor * difference * difference
        shift = np.maximum.reduceat(exponent, self.starts)
        exponent -= shift[self.segment]
        terms = np.exp(np.maximum(exponent, FLOOR, out=exponent), out=exponent)
        count = len(self.starts)
        totals = np.bincount(self.segment, weights=terms, minlength=count)
        logs: FloatArray = shift.astype(np.float64) + np.log(totals)
        if not gradient:
            return logs, None
        # d log K / dq = -2 scale * sum_i w_i (q - t_i) / sum_i w_i
        weighted = np.stack(
            [np.bincount(self.segment, weights=terms * difference, minlength=count) for difference in differences],
            axis=1,
        )
        return logs, (-2.0 * scale / totals)[:, None] * weighted


class ConditionalEvaluator:
    """``Pr(C|G)`` for N atoms whose features differ from ``base`` only in ``varying``.

    ``positives`` and ``negatives`` are the training examples in the space the
    kernel sees (already scaled by the feature ``weights``); ``base`` are the
    atoms' unweighted feature rows (N, D); calls take the unweighted varying
    values (N, len(varying)) and return a :class:`PredicateEvaluation` whose
    gradients are with respect to those values.
    """

    def __init__(
        self,
        positives: FloatArray,
        negatives: FloatArray,
        weights: FloatArray,
        bandwidth: float,
        base: FloatArray,
        varying: slice,
    ) -> None:
        base = np.atleast_2d(np.asarray(base, dtype=np.float64))
        if base.ndim != 2 or base.shape[1] != positives.shape[1]:
            raise ValueError(f"expected {positives.shape[1]}-D feature rows, got shape {base.shape}")
        self._scale = 1.0 / bandwidth**2
        self._weights = weights[varying]
        columns = np.arange(positives.shape[1])
        fixed = np.setdiff1d(columns, columns[varying])
        keys, inverse = np.unique(np.round((base * weights)[:, fixed], 9), axis=0, return_inverse=True)
        self._key = np.ravel(inverse)
        # Per distinct constant part and class: every point, and the kept ones with the left-out ones' bound.
        self._all: list[list[_Part]] = []
        near: list[list[_Part]] = []
        bounds, lows, highs = [], [], []
        for key in keys:
            self._all.append([])
            near.append([])
            for examples in (positives, negatives):
                constant = -((examples[:, fixed] - key) ** 2).sum(axis=1) * self._scale
                values = examples[:, varying]
                # Sizes unlike any example's (no point within CUTOFF of an exact match) keep every point.
                keep = constant >= (constant.max() - CUTOFF if constant.max() > -CUTOFF else -np.inf)
                self._all[-1].append((constant, values))
                near[-1].append((constant[keep], values[keep]))
                if keep.all():
                    bounds.append(-np.inf)
                    lows.append(np.zeros(values.shape[1]))
                    highs.append(np.zeros(values.shape[1]))
                else:
                    bounds.append(float(constant[~keep].max() + np.log((~keep).sum())))
                    lows.append(values[~keep].min(axis=0))
                    highs.append(values[~keep].max(axis=0))
        self._near_parts = [part for k in self._key for part in near[k]]
        self._skin = bandwidth
        segments = len(self._near_parts)
        self._reference = np.full((segments, values.shape[1]), np.nan)
        self._active_parts: list[_Part] = list(self._near_parts)
        self._active_bounds = np.full(segments, -np.inf)
        self._active = _Segments.of(self._active_parts)
        # Per segment of the near layout: the left-out points' bound and bounding box.
        self._bounds = np.array(bounds).reshape(-1, 2)[self._key].ravel()
        self._low = np.array(lows).reshape(len(keys), 2, -1)[self._key].reshape(2 * len(base), -1)
        self._high = np.array(highs).reshape(len(keys), 2, -1)[self._key].reshape(2 * len(base), -1)
        self._log_counts = np.log([len(positives), len(negatives)])
        self._exact: dict[tuple[int, ...], _Segments] = {}

    @property
    def size(self) -> int:
        """How many kernel terms the last call evaluated (when no atom needed every point)."""
        return len(self._active.constant)

    def _neighbours(self, segment: int, query: FloatArray) -> None:
        """Set a segment's active points (its neighbour list) for queries within the skin of ``query``.

        With ``e`` the largest exponent at ``query`` and ``cut`` nats to spare, the points
        farther than ``sqrt((c_max - e + cut) / s) + skin`` stay out: anywhere within the skin
        each weighs less than ``e^(e - cut)``, which bounds their total.
        """
        constant, targets = self._near_parts[segment]
        squared = ((targets - query) ** 2).sum(axis=1)
        best = float((constant - self._scale * squared).max())
        cut = MARGIN + 10.0 + float(np.log(len(constant)))
        radius = np.sqrt((constant.max() - best + cut) / self._scale) + self._skin
        active = squared <= radius**2
        self._active_parts[segment] = (constant[active], targets[active])
        left = int((~active).sum())
        self._active_bounds[segment] = np.log(left) + best - cut if left else -np.inf
        self._reference[segment] = query

    def _listed_sums(
        self, queries: FloatArray, doubled: FloatArray, stale: IntArray, gradient: bool
    ) -> tuple[FloatArray, FloatArray | None]:
        """The kernel sums over the neighbour lists, after rebuilding the ``stale`` segments' lists."""
        for segment in stale:
            self._neighbours(int(segment), doubled[segment])
        if len(stale):
            self._active = _Segments.of(self._active_parts)
        return self._active.log_sums(queries, self._scale, gradient)

    def at(self, atom: int, values: FloatArray) -> FloatArray:
        """``log Pr`` of atom ``atom`` at many values (Q, k) of its varying columns, from the points
        kept for it (no neighbour list, no bound check: for ranking candidate poses)."""
        queries = (2.0 * self._scale * np.asarray(values, dtype=np.float64) * self._weights).astype(np.float32)
        logs = []
        for constant, targets in self._near_parts[2 * atom : 2 * atom + 2]:
            # c_i - s ||q - t_i||^2 less -s ||q||^2, a term both classes share and Eq. 4 cancels; in
            # single precision, as in _Segments.log_sums (errors of 1e-4 nats do not change a ranking)
            offset = (constant - self._scale * (targets**2).sum(axis=1)).astype(np.float32)
            exponent = np.repeat(offset[None], len(queries), axis=0)
            for d, column in enumerate(targets.T.astype(np.float32)):
                exponent += queries[:, d, None] * column
            shift = exponent.max(axis=1)
            exponent -= shift[:, None]
            np.maximum(exponent, FLOOR, out=exponent)
            logs.append(shift + np.log(np.exp(exponent, out=exponent).sum(axis=1, dtype=np.float64)))
        densities = LogDensities(logs[0] - self._log_counts[0], logs[1] - self._log_counts[1])
        return evaluation_from_densities(densities).log_p

    def __call__(self, values: FloatArray, *, gradient: bool = True) -> PredicateEvaluation:
        """Evaluate the atoms with their varying columns set to ``values`` (N, k)."""
        queries = np.asarray(values, dtype=np.float64) * self._weights
        doubled = queries.repeat(2, axis=0)
        moved = np.abs(doubled - self._reference).max(axis=1)
        logs, grads = self._listed_sums(queries, doubled, np.flatnonzero(~(moved <= self._skin)), gradient)
        # Far from its points a query's sum can fall within the skin: rebuild those lists here.
        short = np.flatnonzero(logs < self._active_bounds + MARGIN)
        if len(short):
            logs, grads = self._listed_sums(queries, doubled, short, gradient)
        outside = np.maximum(self._low - doubled, 0.0) + np.maximum(doubled - self._high, 0.0)
        bounds = self._bounds - (outside**2).sum(axis=1) * self._scale
        unsure = np.flatnonzero((logs < bounds + MARGIN).reshape(-1, 2).any(axis=1))
        if len(unsure):
            rows = tuple(int(r) for r in unsure)
            exact = self._exact.get(rows)
            if exact is None:
                exact = self._exact[rows] = _Segments.of([part for r in rows for part in self._all[self._key[r]]])
            exact_logs, exact_grads = exact.log_sums(queries[unsure], self._scale, gradient)
            segments = np.stack([2 * unsure, 2 * unsure + 1], axis=1).ravel()
            logs[segments] = exact_logs
            if grads is not None and exact_grads is not None:
                grads[segments] = exact_grads
        logs = logs.reshape(-1, 2) - self._log_counts
        if grads is None:
            return evaluation_from_densities(LogDensities(logs[:, 0], logs[:, 1]))
        grads = grads * self._weights
        return evaluation_from_densities(LogDensities(logs[:, 0], logs[:, 1], grads[0::2], grads[1::2]))
