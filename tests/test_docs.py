"""The README's install and test commands are the ones CI runs."""

from __future__ import annotations

import re
from pathlib import Path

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
