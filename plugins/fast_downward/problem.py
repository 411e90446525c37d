"""From a :class:`tampkit.components.SymbolicProblem` to a unified-planning problem.

The domain file is parsed once per file version; each request clones it and
adds the objects, the initial atoms and the goal. Every name is checked, and a
bad one raises :class:`tampkit.errors.InputError` naming it.
"""

from __future__ import annotations

import re
import warnings
from collections.abc import Mapping
from functools import cache
from pathlib import Path

import unified_planning.model as upm
from pyparsing.exceptions import ParseBaseException
from tampkit_plugins.fast_downward.goal import GoalTranslator
from unified_planning.environment import Environment, get_environment
from unified_planning.exceptions import UPException
from unified_planning.io import PDDLReader
from unified_planning.model import MinimizeActionCosts, Problem

from tampkit.components import SymbolicProblem
from tampkit.errors import InputError
from tampkit.model import Atom

_LINE = re.compile(r"line:? (\d+)")


@cache
def environment() -> Environment:
    """unified-planning's global environment (its PDDL reader creates some
    variables there whatever environment it is given), set up for tampkit: no
    credits banner, and object names may repeat type names (a scene's ``tray``
    object is of type ``tray``)."""
    env = get_environment()
    env.credits_stream = None
    env.error_used_name = False
    return env


class DomainCache:
    """Parsed PDDL domains by file, re-read when the file changes."""

    def __init__(self) -> None:
        self._domains: dict[Path, tuple[float, Problem]] = {}

    def domain(self, path: Path) -> Problem:
        """The domain of ``path`` as a problem without objects; :class:`InputError`
        with the file and line when it cannot be read or parsed."""
        try:
            stamp = path.stat().st_mtime
        except OSError as error:
            raise InputError(f"domain file {path}: {error.strerror}") from None
        cached = self._domains.get(path)
        if cached is None or cached[0] != stamp:
            cached = (stamp, _parse_domain(path))
            self._domains[path] = cached
        return cached[1]


def _parse_domain(path: Path) -> Problem:
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            return PDDLReader(environment()).parse_problem(str(path))
    except ParseBaseException as error:
        raise InputError(f"{path}:{error.lineno}: malformed PDDL domain: {error.msg} (column {error.col})") from None
    except (SyntaxError, UPException, KeyError, ValueError) as error:
        message = str(error) or type(error).__name__
        line = _LINE.search(message)
        where = f"{path}:{line.group(1)}" if line else str(path)
        raise InputError(f"{where}: PDDL domain not usable: {message}") from None


def build_problem(domain: Problem, problem: SymbolicProblem, costs: Mapping[str, int]) -> Problem:
    """``domain`` with the objects, initial atoms and goal of ``problem``, and
    the action ``costs`` (1 for the actions not named) to minimise."""
    result = domain.clone()
    result.name = "tampkit"
    if costs:
        unknown = sorted(set(costs) - {a.name for a in result.actions})
        if unknown:
            raise InputError(f"planner.params.action_costs: no action {unknown} in domain {problem.domain}")
        em = result.environment.expression_manager
        metric = MinimizeActionCosts(
            {result.action(name): em.Int(cost) for name, cost in costs.items()}, default=em.Int(1)
        )
        result.add_quality_metric(metric)
    types = {t.name: t for t in result.user_types}  # type: ignore[attr-defined]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        for name, type_name in sorted(problem.objects.items()):
            type_ = types.get(type_name.lower())
            if type_ is None:
                raise InputError(
                    f"object {name!r} has type {type_name!r}, which domain {problem.domain} does not declare "
                    f"(types: {', '.join(sorted(types))})"
                )
            result.add_object(upm.Object(name.lower(), type_, result.environment))
    for atom in sorted(problem.initial.atoms):
        result.set_initial_value(ground_atom(result, atom, "initial state"), True)
    result.add_goal(GoalTranslator(result, "goal").translate(problem.goal))
    return result


def ground_atom(problem: Problem, atom: Atom, where: str) -> upm.FNode:
    """The fluent expression of ``atom``; :class:`InputError` naming a wrong predicate, object or type."""
    if not problem.has_fluent(atom.predicate):
        known = ", ".join(sorted(f.name for f in problem.fluents))
        raise InputError(f"{where} atom {atom}: predicate {atom.predicate!r} is not in the domain (it has: {known})")
    fluent = problem.fluent(atom.predicate)
    if fluent.arity != len(atom.args):
        raise InputError(f"{where} atom {atom}: {atom.predicate!r} takes {fluent.arity} argument(s)")
    objects = []
    for name, param in zip(atom.args, fluent.signature, strict=True):
        if not problem.has_object(name):
            raise InputError(f"{where} atom {atom}: unknown object {name!r}")
        obj = problem.object(name)
        if not obj.type.is_subtype(param.type):  # type: ignore[attr-defined]
            raise InputError(f"{where} atom {atom}: {name!r} is a {obj.type}, not a {param.type}")
        objects.append(obj)
    return fluent(*objects)  # type: ignore[no-any-return]
