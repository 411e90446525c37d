"""From a :class:`tampkit.components.SymbolicProblem` to what the planners need.

A :class:`Frame` is a problem's objects and goal checked against the domain,
with the goal as a unified-planning expression (it is translated there), as
a function of the state and in PDDL. A run asks for many plans with the same
objects and goal, so frames are kept. Every name is checked, and a bad one
raises :class:`tampkit.errors.InputError` naming it.
"""

from __future__ import annotations

import re
import warnings
from collections.abc import Iterable, Mapping
from functools import lru_cache

import unified_planning.model as upm
from tampkit_plugins.fast_downward.compile import PREFIX
from tampkit_plugins.fast_downward.domain import Domain, DomainText
from tampkit_plugins.fast_downward.evaluate import Condition, Fact, World, condition
from tampkit_plugins.fast_downward.goal import GoalTranslator
from unified_planning.environment import Environment
from unified_planning.io.pddl_writer import ConverterToPDDLString

from tampkit.errors import InputError
from tampkit.model import Atom

_NAME = re.compile(r"[a-z][a-z0-9_-]*")
FRAMES_KEPT = 32


class Frame:
    """A problem's objects and goal in the terms of ``domain``."""

    def __init__(self, domain: Domain, objects: Mapping[str, str], goal: str) -> None:
        self.domain = domain
        self.objects = _checked_objects(domain, objects)
        self.world = World({**domain.constants, **self.objects}, domain.ancestors)
        model = domain.model.clone()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            for name, type_name in self.objects.items():
                model.add_object(upm.Object(name, domain.types[type_name], model.environment))
        expression = GoalTranslator(model, "goal").translate(goal)
        self.goal = model.environment.simplifier.simplify(expression)
        self.reaches_goal: Condition = condition(self.goal)
        self._goal_texts: dict[int, str] = {}

    @property
    def contradictory(self) -> bool:
        """Whether the goal simplifies to false, such as ``(and (p) (not (p)))``."""
        return bool(self.goal.is_false())

    def fact(self, atom: Atom, where: str) -> Fact:
        """``atom`` as a fact; :class:`InputError` naming a wrong predicate, object or type."""
        signature = self.domain.fluents.get(atom.predicate)
        if signature is None:
            known = ", ".join(sorted(self.domain.fluents))
            raise InputError(
                f"{where} atom {atom}: predicate {atom.predicate!r} is not in the domain (it has: {known})"
            )
        if len(signature) != len(atom.args):
            raise InputError(f"{where} atom {atom}: {atom.predicate!r} takes {len(signature)} argument(s)")
        for name, type_name in zip(atom.args, signature, strict=True):
            own = self.world.objects.get(name)
            if own is None:
                raise InputError(f"{where} atom {atom}: unknown object {name!r}")
            if not self.world.is_a(name, type_name):
                raise InputError(f"{where} atom {atom}: {name!r} is a {own}, not a {type_name}")
        return (atom.predicate, *atom.args)

    def admits(self, atom: Atom) -> bool:
        """Whether the domain has ``atom`` (its predicate, with arguments of fitting types)."""
        try:
            self.fact(atom, "knowledge")
        except InputError:
            return False
        return True

    def facts(self, atoms: Iterable[Atom], where: str) -> frozenset[Fact]:
        """``atoms`` as facts, each checked."""
        return frozenset(self.fact(a, where) for a in atoms)

    def goal_text(self, text: DomainText) -> str:
        """The goal in PDDL, with the names of ``text``."""
        written = self._goal_texts.get(id(text))
        if written is None:
            written = "(and)" if self.goal.is_true() else _converter(text, self.goal.environment).convert(self.goal)
            self._goal_texts[id(text)] = written
        return written


def _checked_objects(domain: Domain, objects: Mapping[str, str]) -> dict[str, str]:
    """The objects by lower-case name with their types; :class:`InputError` for
    an undeclared type, a name PDDL does not allow or one taken by the domain."""
    checked: dict[str, str] = {}
    for name, type_name in sorted(objects.items()):
        lower, type_lower = name.lower(), type_name.lower()
        if type_lower not in domain.types:
            raise InputError(
                f"object {name!r} has type {type_name!r}, which domain {domain.path} does not declare "
                f"(types: {', '.join(sorted(domain.types))})"
            )
        if not _NAME.fullmatch(lower) or lower.startswith(PREFIX):
            raise InputError(
                f"object name {name!r}: a PDDL name is a letter and then letters, digits, '-' or '_', "
                f"and does not start with {PREFIX!r}"
            )
        if lower in domain.constants or lower in checked:
            raise InputError(f"object name {name!r} is used twice (the domain's constants: {sorted(domain.constants)})")
        checked[lower] = type_lower
    return checked


def _converter(text: DomainText, environment: Environment) -> ConverterToPDDLString:
    """unified-planning's expression writer with the PDDL names of ``text``."""

    def name(item: object) -> str:
        if isinstance(item, upm.Fluent):
            return text.fluents[item.name]
        if isinstance(item, upm.Variable):
            return f"?{item.name}"
        if isinstance(item, upm.Object):
            return item.name
        return text.types[item.name]  # type: ignore[attr-defined]

    return ConverterToPDDLString(environment, name)


@lru_cache(maxsize=FRAMES_KEPT)
def frame(domain: Domain, objects: tuple[tuple[str, str], ...], goal: str) -> Frame:
    """The frame for these objects and goal (kept for later calls)."""
    return Frame(domain, dict(objects), goal)
