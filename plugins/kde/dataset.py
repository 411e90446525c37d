"""Labelled datasets of feature vectors: one CSV file per predicate.

The first line names the columns: the feature columns (17 for a pair
predicate, 10 for a unary one, see :mod:`tampkit.features`) and a last
``label`` column, 1 where the predicate holds and 0 where it does not.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from tampkit.errors import InputError
from tampkit.features import PAIR_SIZE, UNARY_SIZE

FloatArray = npt.NDArray[np.float64]

PAIR_COLUMNS = (
    *(f"size_a_{axis}" for axis in "xyz"),
    *(f"size_b_{axis}" for axis in "xyz"),
    *(f"t_{axis}" for axis in "xyz"),
    *(f"rot_a_{part}" for part in "wxyz"),
    *(f"rot_b_{part}" for part in "wxyz"),
)
UNARY_COLUMNS = (
    *(f"size_{axis}" for axis in "xyz"),
    *(f"position_{axis}" for axis in "xyz"),
    *(f"rot_{part}" for part in "wxyz"),
)
LABEL = "label"


def feature_columns(dimension: int) -> tuple[str, ...]:
    """The feature column names of a dataset of ``dimension``-D vectors."""
    if dimension == PAIR_SIZE:
        return PAIR_COLUMNS
    if dimension == UNARY_SIZE:
        return UNARY_COLUMNS
    raise ValueError(f"features are {PAIR_SIZE}-D or {UNARY_SIZE}-D, not {dimension}-D")


@dataclass(frozen=True)
class LabelledDataset:
    """The positive and negative examples of one predicate, as (n, D) arrays."""

    positives: FloatArray
    negatives: FloatArray

    @property
    def features(self) -> FloatArray:
        """All examples, positives first."""
        return np.vstack([self.positives, self.negatives])

    @property
    def labels(self) -> npt.NDArray[np.bool_]:
        """True for the positives, in the order of :attr:`features`."""
        return np.concatenate([np.ones(len(self.positives), bool), np.zeros(len(self.negatives), bool)])


def load_dataset(path: Path, dimension: int) -> LabelledDataset:
    """Read and check a dataset file.

    Raises :class:`InputError` naming the file and line for a missing file, a
    wrong header or column count, a value that is not a finite number, a label
    other than 0 or 1, or a dataset without positive or negative examples.
    """
    expected = (*feature_columns(dimension), LABEL)
    try:
        with path.open(newline="") as stream:
            rows = list(csv.reader(stream))
    except OSError as error:
        raise InputError(f"dataset {path}: {error.strerror or error}") from error
    if not rows or [c.strip() for c in rows[0]] != list(expected):
        found = len(rows[0]) if rows else 0
        raise InputError(
            f"dataset {path}: line 1: expected the header {','.join(expected)} ({len(expected)} columns), "
            f"found {found} columns"
        )
    values = np.empty((len(rows) - 1, len(expected)))
    for index, row in enumerate(rows[1:]):
        line = index + 2
        if len(row) != len(expected):
            raise InputError(f"dataset {path}: line {line}: expected {len(expected)} columns, found {len(row)}")
        for column, text in enumerate(row):
            try:
                value = float(text)
            except ValueError:
                raise InputError(
                    f"dataset {path}: line {line}, column {expected[column]}: {text!r} is not a number"
                ) from None
            if not math.isfinite(value):
                raise InputError(f"dataset {path}: line {line}, column {expected[column]}: {text!r} is not finite")
            values[index, column] = value
        if values[index, -1] not in (0.0, 1.0):
            raise InputError(f"dataset {path}: line {line}: the label must be 0 or 1, found {row[-1]!r}")
    positive = values[:, -1] == 1.0
    if not positive.any():
        raise InputError(f"dataset {path}: no positive examples (no line with label 1)")
    if positive.all():
        raise InputError(f"dataset {path}: no negative examples (no line with label 0)")
    features = values[:, :-1]
    return LabelledDataset(features[positive], features[~positive])


def save_dataset(path: Path, dataset: LabelledDataset) -> None:
    """Write a dataset (positives first), six decimals per value (micrometres)."""
    dimension = dataset.positives.shape[1]
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as stream:
        writer = csv.writer(stream, lineterminator="\n")
        writer.writerow((*feature_columns(dimension), LABEL))
        for rows, label in ((dataset.positives, 1), (dataset.negatives, 0)):
            for row in rows:
                writer.writerow([f"{round(float(v), 6) + 0.0:.6f}" for v in row] + [label])
