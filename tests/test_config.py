"""Config composition: every group option composes against the schema; mistakes are named."""

from __future__ import annotations

import pytest
from hydra.errors import ConfigCompositionException
from omegaconf.errors import ConfigKeyError, ValidationError

from tampkit import testing
from tampkit.resources import config_dir
from tampkit.runner import choices

GROUPS = ("robot", "scene", "domain", "planner", "predicates", "optimiser", "motion", "simulator")


@pytest.mark.parametrize(("group", "option"), [(group, option) for group in GROUPS for option in choices(group)])
def test_every_option_of_every_group_composes(group, option):
    prefix = "+" if group in ("robot", "scene") else ""
    base = [o for o in ("+robot=kuka", "+scene=tray_a") if not o.startswith(f"+{group}=")]
    cfg = testing.compose([*base, f"{prefix}{group}={option}"])
    node = cfg[group]
    assert node is not None
    if group in ("planner", "predicates", "optimiser", "motion", "simulator"):
        assert isinstance(node.name, str) and node.name


def test_robot_and_scene_are_not_in_the_defaults_so_plus_works():
    cfg = testing.compose(["+robot=justin", "+scene=saucer"])
    assert (cfg.robot.name, cfg.scene.name) == ("justin", "saucer")
    assert testing.compose([]).robot is None


def test_groups_exist_on_disk():
    for group in GROUPS:
        assert (config_dir() / group).is_dir(), group
        assert choices(group), group


def test_misspelt_key_is_rejected_with_its_name():
    with pytest.raises(ConfigCompositionException) as caught:
        testing.compose(["+robot=kuka", "backtrack.geometrc=2"])
    assert "geometrc" in str(caught.value.__cause__ or caught.value)


def test_wrong_type_is_rejected_with_the_key():
    with pytest.raises((ConfigCompositionException, ValidationError)) as caught:
        testing.compose(["seed=seven"])
    assert "seed" in str(caught.value.__cause__ or caught.value)


def test_misspelt_key_in_a_user_scene_file_is_rejected(tmp_path):
    (tmp_path / "scene").mkdir()
    (tmp_path / "scene" / "mine.yaml").write_text(
        "name: mine\ngoal: (foo)\nobjects:\n  cup1: {type: cup, size: [0.08, 0.08, 0.1], colour: red}\n"
    )
    with pytest.raises((ConfigCompositionException, ConfigKeyError)) as caught:
        testing.compose([f"hydra.searchpath=[file://{tmp_path}]", "+scene=mine"])
    assert "colour" in str(caught.value.__cause__ or caught.value)


def test_backtracking_limits_and_seed_are_plain_keys():
    cfg = testing.compose(["backtrack.geometric=6", "backtrack.symbolic=1", "seed=7", "budget.seconds=30"])
    assert (cfg.backtrack.geometric, cfg.backtrack.symbolic, cfg.seed, cfg.budget.seconds) == (6, 1, 7, 30.0)
