"""The third-party example plugin in docs/example-plugin registers and runs through the config."""

from __future__ import annotations

import sys
import tomllib
from pathlib import Path

import pytest
from omegaconf import OmegaConf

from tampkit import testing
from tampkit.assembly import build_component
from tampkit.components import ComponentContext, ComponentKind
from tampkit.mapping import classify
from tampkit.model import Atom
from tampkit.results import RunStatus

EXAMPLE = Path(__file__).parents[1] / "docs" / "example-plugin"


@pytest.fixture(scope="module")
def sampling_plugin():
    sys.path.insert(0, str(EXAMPLE))
    try:
        import tampkit_sampling

        yield tampkit_sampling
    finally:
        sys.path.remove(str(EXAMPLE))


def test_example_declares_its_entry_point_like_a_third_party_distribution():
    project = tomllib.loads((EXAMPLE / "pyproject.toml").read_text())["project"]
    assert project["entry-points"]["tampkit"] == {"sampling": "tampkit_sampling"}
    assert "tampkit" in project["dependencies"]


def test_example_optimiser_is_selected_by_config_and_places_the_cups(sampling_plugin, tmp_path):
    host = testing.plugin_host({"sampling": sampling_plugin})
    assert host.registry.get(ComponentKind.GEOMETRY_OPTIMISER, "sampling").plugin == "sampling"
    overrides = ["+robot=kuka", "+scene=tray_a", "scene.cups=2", "hydra.searchpath=[pkg://tampkit_sampling.conf]"]
    result = testing.run(
        [*overrides, "optimiser=sampling", "motion=none", "simulator=none", "output.pictures=false"],
        plugins={"sampling": sampling_plugin},
        output_dir=tmp_path,
    )
    assert result.status is RunStatus.SOLVED, result.summary()
    assert result.components["optimiser"] == "sampling"
    scene, final = testing.scene(overrides), result.geometric_plan.steps[-1].state
    params = OmegaConf.to_container(testing.compose(overrides).predicates.params, resolve=True)
    context = ComponentContext({}, scene, None, 0)
    model = build_component(host.registry, ComponentKind.PREDICATE_MODEL, "kde", params, context)
    seen = classify(model, scene, final)  # the real classifiers judge the sampled placements
    assert {Atom.parse("(above cup1 tray)"), Atom.parse("(above cup2 tray)")} <= seen.atoms
    assert not {Atom.parse("(touching cup1 table)"), Atom.parse("(touching cup2 table)")} & seen.atoms
