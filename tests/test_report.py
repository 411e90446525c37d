"""The built-in reporter writes pictures and a self-contained animation of each run's plan."""

from __future__ import annotations

import fake_plugin
from fake_plugin import FAKE_OVERRIDES

from tampkit import testing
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


def test_output_options_turn_the_files_off(tmp_path):
    testing.run(
        [*FAKE_OVERRIDES, "output.pictures=false", "output.animation=false"],
        plugins={"fake": fake_plugin},
        output_dir=tmp_path,
    )
    assert (tmp_path / "result.json").exists()
    assert not (tmp_path / "pictures").exists() and not (tmp_path / "plan.html").exists()
