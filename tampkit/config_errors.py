"""What is wrong, in one line, when the ``tampkit`` command cannot compose its
config or write its output (see :func:`problem`): the messages of Hydra,
OmegaConf and YAML name the culprit somewhere in several lines of their own
internals; these name it first, with what is allowed there."""

from __future__ import annotations

import re
from dataclasses import fields, is_dataclass
from typing import TypeVar

_Error = TypeVar("_Error", bound=BaseException)

UNAVAILABLE_SEARCH_PATH = re.compile(r"provider=.+?, path=(.*) is not available\.")
"""Hydra's warning of a ``hydra.searchpath`` entry that does not exist (the command makes it an error)."""


def problem(error: BaseException) -> str:
    """The one line for ``error``: Hydra's warning of a search path that does
    not exist, a file that cannot be written or read, or a config that cannot
    be composed."""
    from hydra.errors import CompactHydraException

    if isinstance(error, UserWarning):
        return UNAVAILABLE_SEARCH_PATH.sub(r"hydra.searchpath: \1 does not exist", str(error))
    if isinstance(error, OSError) and not isinstance(error, CompactHydraException):
        return _file_problem(error)  # Hydra's missing config is an OSError too
    assert isinstance(error, Exception)
    return _composition_problem(error)


def _chained(error: BaseException, kind: type[_Error]) -> _Error | None:
    """The first exception of type ``kind`` among ``error`` and its causes, or ``None``."""
    seen: BaseException | None = error
    while seen is not None and not isinstance(seen, kind):
        seen = seen.__cause__ or seen.__context__
    return seen


def _yaml_problem(error: Exception) -> str:
    """A YAML syntax error in one line: the file, the line and column, the problem."""
    mark, context_mark = getattr(error, "problem_mark", None), getattr(error, "context_mark", None)
    if mark is None:
        return " ".join(str(error).split())
    problem = f"{mark.name}, line {mark.line + 1}, column {mark.column + 1}: {error.problem}"  # type: ignore[attr-defined]
    context = getattr(error, "context", None)
    if context and context_mark is not None:
        problem += f" ({context} at line {context_mark.line + 1}, column {context_mark.column + 1})"
    elif context:
        problem += f" ({context})"
    return problem


def _composition_problem(error: Exception) -> str:
    """What is wrong with a config that Hydra cannot compose: a YAML syntax
    error in one line naming the file, line and column; a key the schema lacks
    in one line naming where it is and the keys allowed there; an unknown
    choice of a config group (``+robot=pr2``) in one line with the choices;
    anything else in Hydra's own words."""
    import yaml  # type: ignore[import-untyped]
    from hydra.errors import MissingConfigException, OverrideParseException
    from omegaconf.errors import ConfigAttributeError, ConfigKeyError, OmegaConfBaseException, ValidationError

    yaml_error = _chained(error, yaml.YAMLError)
    if yaml_error is not None:
        return _yaml_problem(yaml_error)
    if isinstance(error, OverrideParseException):
        hint = "quote a value with spaces or parentheses, as in \"scene.goal='(above cup1 tray)'\""
        problem = _first_line(error).removeprefix(f"Error parsing override '{error.override}'").strip(": ")
        return f"{error.override}: {problem + '; ' if problem else ''}{hint}"
    missing = _chained(error, MissingConfigException)
    if missing is not None and missing.options and missing.missing_cfg_file:
        group, _, name = missing.missing_cfg_file.rpartition("/")
        if "//" in group or name.endswith((".yaml", ".yml")):  # +scene=path/to/file.yaml
            group = group.partition("/")[0]
            stem = name.rpartition(".")[0] or name
            return (
                f"a {group} is chosen by name, not by file: put {name} into DIR/{group}/ and give"
                f" +{group}={stem} --config-dir DIR (see docs/scenes.md)"
            )
        return f"no {group} config {name!r} (available: {', '.join(missing.options)})"
    if missing is not None:
        return _first_line(missing)
    composing = re.match(r"In '([^']+)':", str(error))  # the config file being composed, where Hydra names it
    key_error = _chained(error, ConfigKeyError) or _chained(error, ConfigAttributeError)
    schema = getattr(key_error, "object_type", None)
    if key_error is not None and isinstance(schema, type) and is_dataclass(schema):
        where = f"in {composing.group(1)}" if composing else _first_line(error)
        parent = str(key_error.full_key).rpartition(".")[0] or "the config"
        allowed = ", ".join(f.name for f in fields(schema))
        return f"{where}: {parent} has no key {key_error.key!r} (allowed: {allowed})"
    wrong_type = _chained(error, ValidationError)
    if wrong_type is not None and composing and wrong_type.full_key:
        detail = "must be a list" if "is not a ListConfig" in str(wrong_type) else _first_line(wrong_type)
        return f"in {composing.group(1)}: {wrong_type.full_key}: {detail}"
    if isinstance(error.__cause__, OmegaConfBaseException):
        return f"{_first_line(error)}: {_first_line(error.__cause__)}"
    return str(error)


def _file_problem(error: OSError) -> str:
    """A file the command could not write or read (an output directory
    under a file, say), in one line naming it."""
    where = f": {error.filename}" if error.filename else ""
    return f"{error.strerror or error}{where}"


def _first_line(error: BaseException) -> str:
    """The first line of an error's message, without a closing full stop
    (OmegaConf's further lines name its internal types)."""
    return str(error).splitlines()[0].rstrip(".")
