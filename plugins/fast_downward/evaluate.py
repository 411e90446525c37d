"""A domain's actions and a goal as Python functions over sets of true atoms.

Every plan a planner returns is checked against the domain as
unified-planning read it, and the states it visits are recorded. Walking
unified-planning's expressions on every call (its plan validator or
``StateEvaluator``) costs 20 ms for a three-action plan and over 100 ms for
twelve, so each action's precondition and effects, and each goal, are
turned into functions once (per domain, per goal) and run on states given as
the frozenset of their true facts ``(predicate, *args)``.

The semantics are PDDL's, as in unified-planning's sequential simulator:
closed world, quantifiers range over the objects of a type and its subtypes,
conditional effects are evaluated in the state before the action, and an
atom both deleted and added by one action ends up true.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from itertools import product

from unified_planning.model import FNode, InstantaneousAction

Fact = tuple[str, ...]
"""A ground atom as ``(predicate, *args)``."""
State = frozenset[Fact]
Binding = Mapping[str, str]
"""Object names by parameter name (``x``) and by quantified variable (``?x``)."""
Step = tuple[str, tuple[str, ...]]
"""A ground action as its name and arguments."""


class Unsupported(Exception):
    """An expression or effect outside what the planners handle (STRIPS with ADL conditions)."""


class World:
    """The objects of one problem: each object's type, and the objects of each
    type (with those of its subtypes), as quantifiers range over them."""

    def __init__(self, objects: Mapping[str, str], ancestors: Mapping[str, frozenset[str]]) -> None:
        self.objects = dict(objects)
        self._ancestors = ancestors
        self._of_type: dict[str, tuple[str, ...]] = {}

    def is_a(self, obj: str, type_name: str) -> bool:
        """Whether ``obj`` is of type ``type_name`` or of one of its subtypes."""
        own = self.objects.get(obj)
        return own is not None and type_name in self._ancestors.get(own, ())

    def of_type(self, type_name: str) -> tuple[str, ...]:
        """The objects of ``type_name`` and its subtypes, by name."""
        found = self._of_type.get(type_name)
        if found is None:
            found = tuple(sorted(o for o in self.objects if self.is_a(o, type_name)))
            self._of_type[type_name] = found
        return found


Condition = Callable[[State, Binding, World], bool]
Term = Callable[[Binding], str]


def condition(node: FNode) -> Condition:
    """``node`` (a Boolean expression without numbers) as a function of the state."""
    if node.is_bool_constant():
        value = node.is_true()
        return lambda state, binding, world: value
    if node.is_fluent_exp():
        name = node.fluent().name
        terms = tuple(_term(a) for a in node.args)
        return lambda state, binding, world: (name, *(t(binding) for t in terms)) in state
    if node.is_and() or node.is_or():
        parts = tuple(condition(a) for a in node.args)
        combine = all if node.is_and() else any
        return lambda state, binding, world: combine(p(state, binding, world) for p in parts)
    if node.is_not():
        inner = condition(node.arg(0))
        return lambda state, binding, world: not inner(state, binding, world)
    if node.is_implies() or node.is_iff():
        left, right = condition(node.arg(0)), condition(node.arg(1))
        if node.is_implies():
            return lambda state, binding, world: not left(state, binding, world) or right(state, binding, world)
        return lambda state, binding, world: left(state, binding, world) == right(state, binding, world)
    if node.is_equals():
        first, second = _term(node.arg(0)), _term(node.arg(1))
        return lambda state, binding, world: first(binding) == second(binding)
    if node.is_exists() or node.is_forall():
        return _quantified(node)
    raise Unsupported(f"expression {node} ({node.node_type.name})")


def _quantified(node: FNode) -> Condition:
    keys = tuple(f"?{v.name}" for v in node.variables())
    types = tuple(v.type.name for v in node.variables())
    body = condition(node.arg(0))
    combine = any if node.is_exists() else all

    def evaluate(state: State, binding: Binding, world: World) -> bool:
        pools = [world.of_type(t) for t in types]
        return combine(
            body(state, {**binding, **dict(zip(keys, choice, strict=True))}, world) for choice in product(*pools)
        )

    return evaluate


def _term(node: FNode) -> Term:
    if node.is_object_exp():
        name = node.object().name
        return lambda binding: name
    if node.is_parameter_exp():
        key = node.parameter().name
    elif node.is_variable_exp():
        key = f"?{node.variable().name}"
    else:
        raise Unsupported(f"term {node} ({node.node_type.name})")
    return lambda binding: binding[key]


@dataclass(frozen=True)
class Effect:
    """One effect: for every choice of ``variables`` (forall), if ``when``
    holds, the atom becomes ``value``."""

    variables: tuple[tuple[str, str], ...]
    when: Condition | None
    predicate: str
    args: tuple[Term, ...]
    value: bool


@dataclass(frozen=True)
class Action:
    """An action schema: its typed parameters, precondition and effects."""

    name: str
    parameters: tuple[tuple[str, str], ...]
    precondition: Condition
    effects: tuple[Effect, ...]

    @classmethod
    def of(cls, action: InstantaneousAction) -> Action:
        """The schema of a unified-planning action; :class:`Unsupported` for numeric or non-constant effects."""
        effects = []
        for effect in action.effects:
            if not effect.is_assignment() or not effect.value.is_bool_constant():
                raise Unsupported(f"effect {effect} of action {action.name}")
            effects.append(
                Effect(
                    tuple((f"?{v.name}", v.type.name) for v in effect.forall),
                    condition(effect.condition) if effect.is_conditional() else None,
                    effect.fluent.fluent().name,
                    tuple(_term(a) for a in effect.fluent.args),
                    effect.value.is_true(),
                )
            )
        preconditions = tuple(condition(p) for p in action.preconditions)
        return cls(
            action.name,
            tuple((p.name, p.type.name) for p in action.parameters),
            lambda state, binding, world: all(p(state, binding, world) for p in preconditions),
            tuple(effects),
        )

    def apply(self, state: State, args: Sequence[str], world: World) -> State | str:
        """The state after this action with ``args``, or why it is not applicable."""
        if len(args) != len(self.parameters):
            return f"takes {len(self.parameters)} argument(s)"
        for obj, (_, type_name) in zip(args, self.parameters, strict=True):
            if not world.is_a(obj, type_name):
                return f"{obj!r} is not a {type_name}"
        binding = {name: obj for (name, _), obj in zip(self.parameters, args, strict=True)}
        if not self.precondition(state, binding, world):
            return "its precondition does not hold"
        added: set[Fact] = set()
        deleted: set[Fact] = set()
        for effect in self.effects:
            pools = [world.of_type(t) for _, t in effect.variables]
            for choice in product(*pools):
                inner = {**binding, **{key: obj for (key, _), obj in zip(effect.variables, choice, strict=True)}}
                if effect.when is None or effect.when(state, inner, world):
                    fact = (effect.predicate, *(t(inner) for t in effect.args))
                    (added if effect.value else deleted).add(fact)
        return (state - deleted) | added


def run(
    actions: Mapping[str, Action], initial: State, steps: Sequence[Step], goal: Condition, world: World
) -> tuple[list[State] | None, str]:
    """The states ``steps`` visit from ``initial`` (the initial state and one
    per step) if each step applies and the last state satisfies ``goal``;
    otherwise ``None`` and the reason."""
    states = [initial]
    for number, (name, args) in enumerate(steps, start=1):
        action = actions.get(name)
        after = f"no action {name!r} in the domain" if action is None else action.apply(states[-1], args, world)
        if isinstance(after, str):
            return None, f"step {number} ({' '.join((name, *args))}): {after}"
        states.append(after)
    if not goal(states[-1], {}, world):
        return None, "the goal does not hold at the end"
    return states, ""
