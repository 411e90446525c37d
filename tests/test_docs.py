"""The docs say what is true: the README's install and test commands are the
ones CI runs, every hook is documented, and the scene example runs."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[1]


def code_blocks_under(heading: str) -> list[str]:
    readme = (ROOT / "README.md").read_text()
    section = readme.split(f"## {heading}\n", 1)[1].split("\n## ", 1)[0]
    return [line for block in re.findall(r"```bash\n(.*?)```", section, re.S) for line in block.splitlines()]


def test_ci_runs_the_readme_install_and_test_commands_exactly():
    ci = [line for line in (ROOT / ".ci" / "run").read_text().splitlines() if line and not line.startswith("#")]
    commands = code_blocks_under("Install") + code_blocks_under("Develop and test")
    assert commands
    assert [c for c in ci if c in commands] == commands


def test_every_hook_is_documented_in_the_readme():
    from tampkit import hookspecs

    readme = (ROOT / "README.md").read_text()
    hooks = [name for name in dir(hookspecs) if name.startswith("tampkit_")]
    assert hooks
    for name in hooks:
        assert name in readme, name
        assert getattr(hookspecs, name).__doc__, name


@pytest.mark.parametrize("robot", ["kuka", "justin"])
def test_the_scene_example_in_the_docs_solves_from_a_directory_outside_the_repository(tmp_path, robot):
    docs = (ROOT / "docs" / "scenes.md").read_text()
    (example,) = [block for block in re.findall(r"```yaml\n(.*?)```", docs, re.S) if "\nname: my_tray\n" in block]
    assert "Save it as `myconf/scene/my_tray.yaml`" in docs
    scenes = tmp_path / "myconf" / "scene"
    scenes.mkdir(parents=True)
    (scenes / "my_tray.yaml").write_text(example)
    command = [f"+robot={robot}", "+scene=my_tray", f"hydra.searchpath=[file://{tmp_path / 'myconf'}]"]
    outputs = ["output.pictures=false", "output.animation=false", "hydra.run.dir=run"]
    run = subprocess.run(
        [sys.executable, "-c", "from tampkit.cli import console_main; console_main()", *command, *outputs],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=180,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    assert f"tampkit: my_tray with {robot}: solved with 6 actions" in run.stdout
    result = json.loads((tmp_path / "run" / "result.json").read_text())
    assert result["status"] == "solved"
    assert result["plan"]["actions"][:3] == ["(grasp cup1)", "(move cup1 tray)", "(release cup1)"]
