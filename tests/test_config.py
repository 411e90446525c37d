"""Config composition: every group option composes against the schema; mistakes are named."""

from __future__ import annotations

import pytest
from hydra.errors import ConfigCompositionException
from omegaconf import OmegaConf
from omegaconf.errors import ConfigKeyError, ValidationError

from tampkit import testing
from tampkit.errors import InputError
from tampkit.loading import scene_from_config
from tampkit.model import Scene
from tampkit.resources import config_dir
from tampkit.runner import build_driver, choices

GROUPS = ("robot", "scene", "domain", "planner", "predicates", "optimiser", "motion", "simulator")


@pytest.mark.parametrize(("group", "option"), [(group, option) for group in GROUPS for option in choices(group)])
def test_every_option_of_every_group_composes_and_builds(group, option):
    prefix = "+" if group in ("robot", "scene") else ""
    base = [o for o in ("+robot=kuka", "+scene=tray_a") if not o.startswith(f"+{group}=")]
    cfg = testing.compose([*base, f"{prefix}{group}={option}"])
    node = cfg[group]
    assert node is not None
    driver = build_driver(cfg, testing.plugin_host(), None)  # every component built with its checked params
    if group in ("planner", "predicates", "optimiser", "motion", "simulator"):
        assert driver.components.names[group] == node.name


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


def tray_a(cups: int) -> Scene:
    node = OmegaConf.to_container(testing.compose(["+scene=tray_a", f"scene.cups={cups}"]).scene)
    assert isinstance(node, dict)
    return scene_from_config(node)


@pytest.mark.parametrize("cups", [0, -1, 5])
def test_scene_cups_outside_one_to_the_scenes_cups_is_refused_with_the_range(cups):
    with pytest.raises(InputError, match=f"^scene.cups={cups}: scene 'tray_a' has 4 cups; choose 1 to 4$"):
        tray_a(cups)


def test_scene_cups_keeps_the_first_cups():
    scene = tray_a(2)
    assert [o.name for o in scene.objects if o.type == "cup"] == ["cup1", "cup2"]


def test_an_unknown_shape_is_refused_with_the_shapes():
    node = OmegaConf.to_container(testing.compose(["+scene=tray_b", "scene.objects.block.shape=sphere"]).scene)
    assert isinstance(node, dict)
    with pytest.raises(InputError, match=r"^scene.objects.block: shape='sphere': choose one of box, cylinder, cup$"):
        scene_from_config(node)


def test_compose_sets_a_component_parameter_its_config_file_does_not_list_as_the_command_line_does():
    cfg = testing.compose(["+robot=kuka", "+scene=tray_a", "simulator.params.grasp=friction"])
    assert cfg.simulator.params.grasp == "friction"


@pytest.mark.parametrize(
    "overrides",
    [
        ["optimiser.name=mine", "optimiser.params.samples=5"],
        ["optimiser.params.samples=5", "optimiser.name=mine"],
    ],
    ids=["name-first", "params-first"],
)
def test_naming_another_component_drops_the_parameters_of_the_one_the_config_file_chose(overrides):
    cfg = testing.compose(["+robot=kuka", "+scene=tray_a", *overrides])
    assert cfg.optimiser.name == "mine" and OmegaConf.to_container(cfg.optimiser.params) == {"samples": 5}
    same = testing.compose(["+robot=kuka", "+scene=tray_a", "optimiser.name=bfgs", "optimiser.params.restarts=3"])
    assert same.optimiser.params.restarts == 3 and "evaluations" in same.optimiser.params  # bfgs keeps its own
