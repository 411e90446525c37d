"""The kde predicate model: the classifier's maths, the datasets, the forward mapping."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from omegaconf import OmegaConf
from tampkit_plugins.kde import build
from tampkit_plugins.kde.classifier import KdeClassifier
from tampkit_plugins.kde.dataset import DATA_DIR, load_dataset
from tampkit_plugins.kde.generate import generate
from tampkit_plugins.paper.common import paper_scene

from tampkit import resources
from tampkit.components import ComponentContext, PredicateModel
from tampkit.errors import InputError
from tampkit.mapping import classify
from tampkit.model import Atom, GeometricState, Pose, Scene


@pytest.fixture(scope="module")
def model() -> PredicateModel:
    params = OmegaConf.to_container(OmegaConf.load(resources.config_dir() / "predicates" / "kde.yaml").params)
    empty = Scene("empty", (), GeometricState({}), "(and)")
    return build(ComponentContext(params=params, scene=empty, robot=None, seed=0))  # type: ignore[arg-type]


def _classifier(seed: int = 0) -> KdeClassifier:
    rng = np.random.default_rng(seed)
    return KdeClassifier(rng.normal(0.0, 0.1, (40, 17)), rng.normal(0.05, 0.1, (160, 17)), 0.05)


def test_probability_is_the_kernel_ratio_of_eqs_4_to_6() -> None:
    rng = np.random.default_rng(1)
    pos, neg = rng.normal(0, 0.1, (30, 17)), rng.normal(0.05, 0.1, (70, 17))
    x = rng.normal(0, 0.1, 17)
    h = 0.08
    k_pos = np.exp(-((pos - x) ** 2).sum(1) / h**2).mean()
    k_neg = np.exp(-((neg - x) ** 2).sum(1) / h**2).mean()
    evaluation = KdeClassifier(pos, neg, h).evaluate(x[None])
    assert math.exp(evaluation.log_p[0]) == pytest.approx(k_pos / (k_pos + k_neg), rel=1e-5)
    assert math.exp(evaluation.log_not_p[0]) == pytest.approx(k_neg / (k_pos + k_neg), rel=1e-5)


def test_analytic_gradient_matches_finite_differences() -> None:
    classifier = _classifier()
    x = np.random.default_rng(2).normal(0, 0.1, 17)
    evaluation = classifier.evaluate(x[None], gradient=True)
    eps = 1e-6
    for column in range(17):
        step = np.zeros(17)
        step[column] = eps
        plus = classifier.evaluate((x + step)[None], gradient=True)
        minus = classifier.evaluate((x - step)[None], gradient=True)
        assert evaluation.grad_log_p[0, column] == pytest.approx(
            (plus.log_p[0] - minus.log_p[0]) / (2 * eps), rel=1e-4, abs=1e-6
        )
        assert evaluation.grad_log_not_p[0, column] == pytest.approx(
            (plus.log_not_p[0] - minus.log_not_p[0]) / (2 * eps), rel=1e-4, abs=1e-6
        )


@pytest.mark.parametrize("rows", [1, 2], ids=["single query", "batch"])
def test_far_from_every_example_the_result_is_defined(rows: int) -> None:
    evaluation = _classifier().evaluate(np.full((rows, 17), 1e3), gradient=True)
    for values in (evaluation.log_p, evaluation.log_not_p, evaluation.grad_log_p, evaluation.grad_log_not_p):
        assert np.all(np.isfinite(values))
    assert np.allclose(np.logaddexp(evaluation.log_p, evaluation.log_not_p), 0.0)


def test_batched_evaluation_equals_one_at_a_time() -> None:
    classifier = _classifier()
    queries = np.random.default_rng(3).normal(0, 0.1, (50, 17))
    batched = classifier.evaluate(queries)
    single = np.array([classifier.evaluate(q[None], gradient=True).log_p[0] for q in queries])
    assert np.allclose(np.exp(batched.log_p), np.exp(single), atol=1e-5)


def test_agrees_with_scikit_learn_kernel_density(model: PredicateModel) -> None:
    from sklearn.neighbors import KernelDensity

    learned = model.predicates["above"]  # type: ignore[attr-defined]
    data = learned.weighted_dataset
    width = learned.bandwidth / math.sqrt(2)
    queries = learned.dataset.features[::50] + np.r_[np.zeros(6), 0.01, 0.01, 0.0, np.zeros(8)]
    log_pos = KernelDensity(bandwidth=width).fit(data.positives).score_samples(queries)
    log_neg = KernelDensity(bandwidth=width).fit(data.negatives).score_samples(queries)
    expected = np.exp(log_pos - np.logaddexp(log_pos, log_neg))
    assert np.allclose(np.exp(model.evaluate("above", queries).log_p), expected, atol=1e-4)


def test_shipped_datasets_have_the_papers_sizes() -> None:
    above = load_dataset(DATA_DIR / "above.csv", 17)
    touching = load_dataset(DATA_DIR / "touching.csv", 17)
    assert (len(above.positives), len(above.negatives)) == (328, 1672)
    assert (len(touching.positives), len(touching.negatives)) == (384, 1872)


@pytest.mark.slow
def test_the_seed_reproduces_the_shipped_datasets() -> None:
    for name, dataset in generate(0).items():
        shipped = load_dataset(DATA_DIR / f"{name}.csv", 17)
        assert np.allclose(np.round(dataset.positives, 6), shipped.positives, atol=1e-9)
        assert np.allclose(np.round(dataset.negatives, 6), shipped.negatives, atol=1e-9)


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("nan", "line 2, column size_a_x: 'nan' is not finite"),
        ("inf", "line 2, column size_a_x: 'inf' is not finite"),
        ("short", "line 2: expected 18 columns, found 17"),
        ("word", "line 2, column size_a_x: 'wide' is not a number"),
        ("label", "line 3: the label must be 0 or 1, found '2'"),
        ("negatives only", "no positive examples"),
    ],
)
def test_bad_datasets_are_rejected_naming_file_and_line(tmp_path: Path, content: str, message: str) -> None:
    lines = (DATA_DIR / "touching.csv").read_text().splitlines()
    header, positive, negative = lines[0], lines[1], lines[-1]
    rows = {
        "nan": ["nan" + positive[positive.index(",") :], negative],
        "inf": ["inf" + positive[positive.index(",") :], negative],
        "short": [positive.rsplit(",", 1)[0], negative],
        "word": ["wide" + positive[positive.index(",") :], negative],
        "label": [positive, negative.rsplit(",", 1)[0] + ",2"],
        "negatives only": [negative, negative],
    }[content]
    path = tmp_path / "bad.csv"
    path.write_text("\n".join([header, *rows]) + "\n")
    with pytest.raises(InputError, match=f"{path}.*{message}" if "line" in message else message):
        load_dataset(path, 17)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda h: h.replace("size_a_x", "size_ax", 1), "'size_ax' in column 1, where 'size_a_x' belongs"),
        (lambda h: "\ufeff" + h, "in column 1, where 'size_a_x' belongs"),
        (lambda h: h.rsplit(",", 1)[0], "17 columns, without 'label' and those after it"),
        (lambda h: h + ",extra", "19 columns, 'extra' and those after it extra"),
    ],
    ids=["misspelt", "byte-order-mark", "short", "long"],
)
def test_a_bad_header_names_the_first_column_that_differs(tmp_path: Path, change: Any, message: str) -> None:
    lines = (DATA_DIR / "touching.csv").read_text().splitlines()
    path = tmp_path / "header.csv"
    path.write_text("\n".join([change(lines[0]), *lines[1:3]]) + "\n", encoding="utf-8")
    with pytest.raises(InputError, match="line 1") as error:
        load_dataset(path, 17)
    assert message in str(error.value)


def test_figure_4_states_are_classified_as_in_table_1(model: PredicateModel) -> None:
    scene = paper_scene("tray_a", 2)
    nested = scene.initial.with_poses({"cup": Pose((0.08, 0.0, 0.77)), "cup2": Pose((0.08, 0.0, 0.74))})
    state = classify(model, scene, nested)
    for atom in (
        "(above cup tray)",
        "(above cup2 tray)",
        "(touching cup2 tray)",
        "(touching cup cup2)",
        "(above cup cup2)",
    ):
        assert Atom.parse(atom) in state
    assert Atom.parse("(touching cup tray)") not in state
    assert Atom.parse("(touching cup table)") not in state
    apart = scene.initial.with_poses({"cup": Pose((-0.04, 0.03, 0.74)), "cup2": Pose((0.14, -0.04, 0.74))})
    state = classify(model, scene, apart)
    assert Atom.parse("(touching cup tray)") in state
    assert Atom.parse("(touching cup cup2)") not in state
    assert Atom.parse("(touching cup2 cup)") not in state


def test_the_conditional_evaluator_matches_the_full_model(model: PredicateModel) -> None:
    """Size-matched subsets with the exact fallback give the full model's probabilities and gradients,
    also for object sizes unlike any example's and far from every example."""
    rng = np.random.default_rng(4)
    for predicate in ("above", "touching"):
        dataset = model.predicates[predicate].dataset  # type: ignore[attr-defined]
        base = np.vstack([dataset.positives[:8], dataset.negatives[:24]])
        base[:4, 3:6] = (0.05, 0.12, 0.04)
        values = base[:, 6:9] + rng.normal(0.0, 0.03, (len(base), 3))
        values[-2:] += 2.0
        features = base.copy()
        features[:, 6:9] = values
        full = model.evaluate(predicate, features, gradient=True)
        fast = model.conditional(predicate, base, slice(6, 9))(values)  # type: ignore[attr-defined]
        assert np.allclose(np.exp(fast.log_p), np.exp(full.log_p), atol=1e-5)
        scale = np.abs(full.grad_log_p[:, 6:9]).max(axis=1, keepdims=True) + 1.0
        assert np.allclose(fast.grad_log_p / scale, full.grad_log_p[:, 6:9] / scale, atol=1e-4)


def test_the_conditional_evaluator_ranks_many_values_of_one_atom_as_the_full_model(model: PredicateModel) -> None:
    """``at`` (the optimiser's scoring of candidate starts) gives one atom's ``log Pr`` at many values."""
    rng = np.random.default_rng(5)
    for predicate in ("above", "touching"):
        dataset = model.predicates[predicate].dataset  # type: ignore[attr-defined]
        base = dataset.positives[:3]
        values = base[1, 6:9] + rng.normal(0.0, 0.02, (50, 3))
        features = np.repeat(base[1:2], len(values), axis=0)
        features[:, 6:9] = values
        full = model.evaluate(predicate, features, gradient=True)  # in double precision
        fast = model.conditional(predicate, base, slice(6, 9)).at(1, values)  # type: ignore[attr-defined]
        assert fast.shape == (len(values),)
        assert np.allclose(np.exp(fast), np.exp(full.log_p), atol=1e-4)
