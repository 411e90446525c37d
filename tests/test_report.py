"""The built-in reporter writes pictures and a self-contained animation of each run's plan."""

from __future__ import annotations

import fake_plugin
import numpy as np
import pytest
from fake_plugin import FAKE_OVERRIDES
from omegaconf import OmegaConf
from PIL import Image
from tampkit_plugins.report.heatmaps import placement_heatmap
from tampkit_plugins.report.pictures import DPI, Canvas

from tampkit import testing
from tampkit.loading import scene_from_config
from tampkit.results import RunStatus


def test_pictures_per_placement_and_an_offline_animation(tmp_path):
    result = testing.run(FAKE_OVERRIDES, plugins={"fake": fake_plugin}, output_dir=tmp_path)
    assert result.status is RunStatus.SOLVED
    pictures = sorted(p.name for p in (tmp_path / "pictures").glob("*.png"))
    assert pictures == ["00_initial.png", "02_move_cup1_tray.png", "05_move_cup2_tray.png", "final.png"]
    assert all((tmp_path / "pictures" / p).stat().st_size > 10_000 for p in pictures)
    page = (tmp_path / "plan.html").read_text()
    assert '<script src="http' not in page and len(page) > 1_000_000  # the library is inlined
    assert page.count("(move cup") >= 2  # one frame per step, labelled with its action


def test_heatmaps_show_where_each_placement_holds(tmp_path):
    overrides = [*FAKE_OVERRIDES, "output.heatmaps=true", "output.animation=false"]
    result = testing.run(overrides, plugins={"fake": fake_plugin}, output_dir=tmp_path)
    assert (tmp_path / "pictures" / "02_move_cup1_tray.png").stat().st_size > 10_000
    scene = scene_from_config(OmegaConf.to_container(testing.compose(overrides).scene))
    state = result.geometric_plan.steps[1].state
    model = fake_plugin.FakePredicates(None)
    xs, ys, probabilities, _ = placement_heatmap(model, scene, state, result.symbolic_plan.states[2], "cup1")
    tray = state["tray"].position
    assert probabilities[np.abs(ys - tray[1]).argmin(), np.abs(xs - tray[0]).argmin()] > 0.5
    assert probabilities[0, 0] < 0.5  # off the tray


def test_output_options_turn_the_files_off(tmp_path):
    testing.run(
        [*FAKE_OVERRIDES, "output.pictures=false", "output.animation=false"],
        plugins={"fake": fake_plugin},
        output_dir=tmp_path,
    )
    assert (tmp_path / "result.json").exists()
    assert not (tmp_path / "pictures").exists() and not (tmp_path / "plan.html").exists()


@pytest.mark.parametrize("heatmaps", [False, True])
def test_each_picture_is_the_whole_figure_drawn(tmp_path, heatmaps):
    overrides = [*FAKE_OVERRIDES, "output.pictures=false", "output.animation=false"]
    result = testing.run(overrides, plugins={"fake": fake_plugin})
    scene = scene_from_config(OmegaConf.to_container(testing.compose(overrides).scene))
    states = [result.geometric_plan.initial, *(step.state for step in result.geometric_plan.steps)]
    model = fake_plugin.FakePredicates(None)
    canvas = Canvas(scene, states, heatmaps=heatmaps)
    for index in (0, 2, len(states) - 1):
        state = states[index]
        heatmap = (
            placement_heatmap(model, scene, state, result.symbolic_plan.states[index], "cup1") if heatmaps else None
        )
        canvas.draw(state, f"state {index}", tmp_path / f"{index}.png", heatmap)
        whole = Canvas(scene, states, heatmaps=heatmaps)
        whole.place(state, f"state {index}", heatmap)
        whole.figure.savefig(tmp_path / f"{index}_whole.png", dpi=DPI)
        pixels, expected = (np.asarray(Image.open(tmp_path / name)) for name in (f"{index}.png", f"{index}_whole.png"))
        np.testing.assert_array_equal(pixels, expected)
