"""A built wheel carries the core, the built-in plugins, conf/ and robots/."""

from __future__ import annotations

import json
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[1]


def run(args: list[str], **kwargs) -> subprocess.CompletedProcess[str]:
    return subprocess.run(args, capture_output=True, text=True, timeout=600, check=False, **kwargs)


@pytest.mark.slow
def test_wheel_installed_into_a_fresh_venv_works_from_any_directory(tmp_path):
    built = run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp_path / "dist"), str(ROOT)])
    assert built.returncode == 0, built.stderr
    (wheel,) = (tmp_path / "dist").glob("tampkit-*.whl")

    venv = tmp_path / "venv"
    assert run([sys.executable, "-m", "venv", str(venv)]).returncode == 0
    python = venv / "bin" / "python"
    installed = run([str(python), "-m", "pip", "install", "-q", "--no-deps", "--no-index", str(wheel)])
    assert installed.returncode == 0, installed.stderr
    # The dependencies come from the test's own environment, behind the wheel's files.
    site = run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"]).stdout.strip()
    (Path(site) / "deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")

    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    where = run(
        [str(python), "-c", "import tampkit, tampkit_conf, tampkit_robots; print(tampkit.__file__)"], cwd=elsewhere
    )
    assert where.stdout.startswith(str(venv)), where.stdout + where.stderr

    robots = run([str(python), "-c", "from tampkit.resources import robots_dir; print(robots_dir())"], cwd=elsewhere)
    assert robots.stdout.startswith(str(venv))
    urdfs = {p.name for p in Path(robots.stdout.strip()).rglob("*.urdf")}
    assert {"kr5_sixx_r850.urdf", "justin.urdf"} <= urdfs

    listing = run([str(venv / "bin" / "tampkit"), "--plugins"], cwd=elsewhere)
    assert listing.returncode == 0, listing.stderr
    assert "progress (tampkit)" in listing.stdout

    # the whole pipeline of built-in plugins, on the wheel's datasets, domain, scenes and robot
    scene = ["+robot=kuka", "+scene=tray_a", "scene.cups=1", "output.pictures=false", "output.animation=false"]
    solved = run([str(venv / "bin" / "tampkit"), *scene, f"hydra.run.dir={elsewhere / 'out'}"], cwd=elsewhere)
    assert solved.returncode == 0, solved.stderr
    result = json.loads((elsewhere / "out" / "result.json").read_text())
    assert result["status"] == "solved" and result["components"]["simulator"] == "sapien"


def test_every_plugin_package_is_in_the_wheel():
    import tomllib

    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    on_disk = {
        "tampkit_plugins." + ".".join(p.parent.relative_to(ROOT / "plugins").parts)
        for p in (ROOT / "plugins").rglob("__init__.py")
        if p.parent != ROOT / "plugins"
    }
    assert on_disk <= listed, sorted(on_disk - listed)
