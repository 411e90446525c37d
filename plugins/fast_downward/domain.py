"""A PDDL domain as the planners use it, read once per file version.

unified-planning parses and checks the file (its ``PDDLReader``). From its
model come the tables the per-call work needs: the types and their
ancestors, each predicate's argument types, and the actions as functions
over sets of atoms (:mod:`tampkit_plugins.fast_downward.evaluate`). The
domain in PDDL as the planners read it is written by unified-planning's
``PDDLWriter`` once per action-cost table, and once more with the check
phase of :mod:`tampkit_plugins.fast_downward.compile` the first time a
backtracking call needs it: the per-call problem file holds only objects,
facts and the goal.
"""

from __future__ import annotations

import re
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

import unified_planning.environment as up_environment
from pyparsing.exceptions import ParseBaseException
from tampkit_plugins.fast_downward.compile import PREFIX, constrained
from tampkit_plugins.fast_downward.evaluate import Action, Unsupported
from tampkit_plugins.fast_downward.knowledge import Placements
from unified_planning.environment import Environment
from unified_planning.exceptions import UPException
from unified_planning.io import PDDLReader, PDDLWriter
from unified_planning.model import ExpressionManager, FreeVarsOracle, MinimizeActionCosts, Problem, walkers
from unified_planning.model.type_manager import TypeManager

from tampkit.errors import InputError

_LINE = re.compile(r"line:? (\d+)")
PROBLEM_NAME = "tampkit"
"""The name of every written problem; its domain is ``tampkit-domain``."""


class _Environment(Environment):
    """unified-planning's environment with its engine factory made when first
    used: ``Environment()`` imports ``unified_planning.engines``, which costs
    over a second (ConfigSpace imports scipy.stats), and the planners use no
    engine. The fields are those of ``Environment.__init__`` (unified-planning
    1.3; a test compares them)."""

    def __init__(self) -> None:
        self._type_manager = TypeManager()
        self._tc = walkers.TypeChecker(self)
        self._expression_manager = ExpressionManager(self)
        self._free_vars_oracle = FreeVarsOracle()
        self._simplifier = walkers.Simplifier(self)
        self._substituter = walkers.Substituter(self)
        self._free_vars_extractor = walkers.FreeVarsExtractor()
        self._names_extractor = walkers.NamesExtractor()
        self._credits_stream = None
        self._error_used_name = True

    @property
    def factory(self) -> Any:
        """The engine factory, made now if it was not yet."""
        if "_factory" not in self.__dict__:
            from unified_planning.engines import Factory

            self._factory = Factory(self)
        return self._factory


@cache
def environment() -> Environment:
    """unified-planning's global environment (its PDDL reader creates some
    variables there whatever environment it is given), set up for tampkit:
    without engines unless something asks for them, no credits banner, and
    object names may repeat type names (a scene's ``tray`` object is of type
    ``tray``)."""
    if up_environment.GLOBAL_ENVIRONMENT is None:
        up_environment.GLOBAL_ENVIRONMENT = _Environment()
    env = up_environment.get_environment()
    env.credits_stream = None
    env.error_used_name = False
    return env


@dataclass(frozen=True)
class DomainText:
    """A domain written in PDDL, with the PDDL name of each item of the model
    (the writer renames what PDDL does not allow, such as a keyword)."""

    text: str
    fluents: Mapping[str, str]
    types: Mapping[str, str]
    actions: Mapping[str, str]
    """The model's action name for each PDDL action name."""
    constants: frozenset[str]
    """The objects the domain declares (they are not the problem's to declare)."""
    costs: bool
    """Whether plans minimise ``total-cost``."""


class Domain:
    """A parsed PDDL domain: its unified-planning model (a problem without
    objects beyond the domain's constants) and the tables derived from it."""

    def __init__(self, path: Path, model: Problem) -> None:
        self.path = path
        self.model = model
        self.types = {t.name: t for t in model.user_types}
        self.ancestors: dict[str, frozenset[str]] = {name: _ancestors(t) for name, t in self.types.items()}
        self.fluents: dict[str, tuple[str, ...]] = {
            f.name: tuple(p.type.name for p in f.signature) for f in model.fluents
        }
        self.constants: dict[str, str] = {o.name: o.type.name for o in model.all_objects}
        self._texts: dict[tuple[object, ...], DomainText] = {}
        try:
            self.actions = {a.name: Action.of(a) for a in model.actions}
        except Unsupported as error:
            raise InputError(f"{path}: PDDL domain not usable: tampkit's planners do not support {error}") from None
        names = [*self.types, *self.fluents, *self.actions]
        reserved = sorted(n for n in names if n.startswith(PREFIX))
        if reserved:
            raise InputError(f"{path}: names starting with {PREFIX!r} are tampkit's own: {reserved}")

    def root(self, type_name: str) -> str:
        """The topmost supertype of ``type_name``."""
        type_ = self.types[type_name]
        while type_.father is not None:
            type_ = type_.father
        return type_.name

    def text(self, costs: Mapping[str, int], placements: Placements | None = None) -> DomainText:
        """The domain in PDDL with action ``costs`` to minimise (1 for the
        actions not named, no costs at all if empty), and with the check
        phase for ``placements`` if given; :class:`InputError` for a cost of
        an action the domain lacks."""
        key = (
            tuple(sorted(costs.items())),
            None if placements is None else tuple(sorted(placements.object_arg.items())),
        )
        text = self._texts.get(key)
        if text is None:
            model = self.with_costs(costs)
            text = _written(constrained(model, placements) if placements is not None else model)
            self._texts[key] = text
        return text

    def with_costs(self, costs: Mapping[str, int]) -> Problem:
        """A copy of the model that minimises ``costs`` (1 for the actions not
        named); :class:`InputError` for an action the domain lacks."""
        model = self.model.clone()
        model.name = PROBLEM_NAME
        if costs:
            unknown = sorted(set(costs) - set(self.actions))
            if unknown:
                raise InputError(f"planner.params.action_costs: no action {unknown} in domain {self.path}")
            em = model.environment.expression_manager
            metric = MinimizeActionCosts(
                {model.action(name): em.Int(cost) for name, cost in costs.items()}, default=em.Int(1)
            )
            model.add_quality_metric(metric)
        return model


def _ancestors(type_: object) -> frozenset[str]:
    names = []
    current = type_
    while current is not None:
        names.append(current.name)
        current = current.father
    return frozenset(names)


def _written(model: Problem) -> DomainText:
    """``model``'s domain part in PDDL, as unified-planning writes it."""
    writer = PDDLWriter(model, needs_requirements=True, rewrite_bool_assignments=False)
    text = writer.get_domain()
    written = writer.domain_objects or {}
    return DomainText(
        text,
        {f.name: writer.get_pddl_name(f) for f in model.fluents},
        {t.name: writer.get_pddl_name(t) for t in model.user_types},
        {writer.get_pddl_name(a): a.name for a in model.actions},
        frozenset(writer.get_pddl_name(o) for objects in written.values() for o in objects),
        bool(model.quality_metrics),
    )


class DomainCache:
    """Parsed PDDL domains by file, re-read when the file's content changes
    (a copy that keeps the modification time, as ``cp -p`` makes, included)."""

    def __init__(self) -> None:
        self._domains: dict[Path, tuple[bytes, Domain]] = {}

    def domain(self, path: Path) -> Domain:
        """The domain of ``path``; :class:`InputError` with the file and line
        when it cannot be read, parsed or used."""
        try:
            stamp = path.read_bytes()  # a few kilobytes: reading is cheaper than parsing by far
        except OSError as error:
            raise InputError(f"domain file {path}: {error.strerror}") from None
        cached = self._domains.get(path)
        if cached is None or cached[0] != stamp:
            cached = (stamp, Domain(path, _parse(path)))
            self._domains[path] = cached
        return cached[1]


@cache
def domains() -> DomainCache:
    """The domains this process has read (shared by its planners)."""
    return DomainCache()


def _parse(path: Path) -> Problem:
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
