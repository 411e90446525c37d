"""Where the bundled configs and robots live, in a checkout or an installed wheel."""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

CONFIG_PACKAGE = "tampkit_conf"
ROBOTS_PACKAGE = "tampkit_robots"


def config_dir() -> Path:
    """The bundled ``conf/`` directory."""
    return Path(str(files(CONFIG_PACKAGE)))


def robots_dir() -> Path:
    """The bundled ``robots/`` directory."""
    return Path(str(files(ROBOTS_PACKAGE)))


def resolve(path: str, bundle: Path) -> Path:
    """``path`` as given if it exists (absolute, or relative to the working
    directory), else relative to ``bundle``. Raises ``FileNotFoundError``
    naming both places when neither has it."""
    given = Path(path).expanduser()
    if given.is_file():
        return given.resolve()
    bundled = bundle / path
    if bundled.is_file():
        return bundled
    raise FileNotFoundError(f"{path!r} is neither a file here nor in {bundle}")
