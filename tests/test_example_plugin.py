"""The third-party example plugin in docs/example-plugin registers and runs through the config."""

from __future__ import annotations

import sys
import tomllib
from pathlib import Path

import fake_plugin
import pytest
from fake_plugin import FAKE_CONF, FAKE_OVERRIDES

from tampkit import testing
from tampkit.components import ComponentKind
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
    result = testing.run(
        [
            *(o for o in FAKE_OVERRIDES if not o.startswith("hydra.searchpath")),
            f"hydra.searchpath=[file://{FAKE_CONF},pkg://tampkit_sampling.conf]",
            "optimiser=sampling",
            "optimiser.params.samples=50",
        ],
        plugins={"fake": fake_plugin, "sampling": sampling_plugin},
        output_dir=tmp_path,
    )
    assert result.status is RunStatus.SOLVED, result.summary()
    assert result.components["optimiser"] == "sampling"
    final = result.geometric_plan.steps[-1].state
    tray = final["tray"].position
    for cup in ("cup1", "cup2"):
        assert abs(final[cup].position[0] - tray[0]) <= 0.2 and abs(final[cup].position[1] - tray[1]) <= 0.15
