"""Labelled datasets of feature vectors: one CSV file per predicate.

The first line names the columns: the feature columns (17 for a pair
predicate, 10 for a unary one, see :mod:`tampkit.features`) and a last
``label`` column, 1 where the predicate holds and 0 where it does not.
"""

from __future__ import annotations

import csv
import functools
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from tampkit.errors import InputError
from tampkit.features import PAIR_SIZE, UNARY_SIZE

DATA_DIR = Path(__file__).parent / "data"
"""Where the bundled datasets are (``python -m tampkit_plugins.kde.generate`` writes them)."""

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
    """Read and check a dataset file; the arrays are read-only, and shared by
    every run of the process until the file changes.

    Raises :class:`InputError` naming the file and line for a missing file, a
    wrong header or column count, a value that is not a finite number, a label
    other than 0 or 1, or a dataset without positive or negative examples.
    """
    try:
        stat = path.stat()
    except OSError as error:
        raise InputError(f"dataset {path}: {error.strerror or error}") from error
    return _load(path.resolve(), stat.st_mtime_ns, stat.st_size, dimension)


@functools.lru_cache(maxsize=16)
def _load(path: Path, mtime_ns: int, size: int, dimension: int) -> LabelledDataset:
    expected = (*feature_columns(dimension), LABEL)
    try:
        with path.open(newline="") as stream:
            header = next(csv.reader(stream), [])
            try:
                values = np.loadtxt(stream, delimiter=",", ndmin=2)
            except ValueError:
                values = None
    except OSError as error:
        raise InputError(f"dataset {path}: {error.strerror or error}") from error
    found = [c.strip() for c in header]
    if found != list(expected):
        raise InputError(
            f"dataset {path}: line 1: expected the header {','.join(expected)} ({len(expected)} columns), "
            f"found {_header_difference(found, expected)}"
        )
    if values is not None and values.size == 0:
        values = np.empty((0, len(expected)))
    if values is None or values.shape[1] != len(expected) or not _well_formed(values):
        _diagnose(path, expected)
    assert values is not None
    positive = values[:, -1] == 1.0
    if not positive.any():
        raise InputError(f"dataset {path}: no positive examples (no line with label 1)")
    if positive.all():
        raise InputError(f"dataset {path}: no negative examples (no line with label 0)")
    features = values[:, :-1]
    dataset = LabelledDataset(features[positive], features[~positive])
    for array in (dataset.positives, dataset.negatives):
        array.setflags(write=False)
    return dataset


def _header_difference(found: list[str], expected: tuple[str, ...]) -> str:
    """Where a header first differs from the expected one, for a message."""
    for column, (seen, wanted) in enumerate(zip(found, expected, strict=False), start=1):
        if seen != wanted:
            return f"{seen!r} in column {column}, where {wanted!r} belongs"
    if len(found) < len(expected):
        return f"{len(found)} columns, without {expected[len(found)]!r} and those after it"
    return f"{len(found)} columns, {found[len(expected)]!r} and those after it extra"


def _well_formed(values: FloatArray) -> bool:
    return bool(np.isfinite(values).all() and np.isin(values[:, -1], (0.0, 1.0)).all())


def _diagnose(path: Path, expected: tuple[str, ...]) -> None:
    """Raise :class:`InputError` for the first bad line of a dataset that numpy could not read as it should be."""
    with path.open(newline="") as stream:
        rows = list(csv.reader(stream))
    for line, row in enumerate(rows[1:], start=2):
        if len(row) != len(expected):
            raise InputError(f"dataset {path}: line {line}: expected {len(expected)} columns, found {len(row)}")
        for column, text in zip(expected, row, strict=True):
            try:
                value = float(text)
            except ValueError:
                raise InputError(f"dataset {path}: line {line}, column {column}: {text!r} is not a number") from None
            if not math.isfinite(value):
                raise InputError(f"dataset {path}: line {line}, column {column}: {text!r} is not finite")
        if float(row[-1]) not in (0.0, 1.0):
            raise InputError(f"dataset {path}: line {line}: the label must be 0 or 1, found {row[-1]!r}")
    raise InputError(f"dataset {path}: not a table of {len(expected)} numeric columns")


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
