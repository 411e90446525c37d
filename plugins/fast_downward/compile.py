"""Compiling "end outside these patterns" into a classical planning problem.

Fast Downward has no way to forbid plans, so the domain gets a check phase:
after the domain's actions comes ``tampkit_finish`` (no domain action may
follow it), and then each pattern needs a witness that the final state is
outside it: one of its atoms is false, or an object's moved status differs
from the pattern's.

The witness actions are lifted, one per predicate and one per root type of
placed objects and moved status, with the pattern as a
parameter; what each pattern lists is a static fact of the problem, such as
``(tampkit_if_absent_above tampkit_p0 cup1 tray)``. So the domain does not
depend on the patterns and is written once, the translator grounds only the
witnesses those facts allow, and the goal asks for ``(tampkit_differs p)``
for every pattern ``p``. (A negated conjunction in the goal instead would
make the translator multiply out disjunctions.)
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import unified_planning.model as upm
from tampkit_plugins.fast_downward.evaluate import Fact
from tampkit_plugins.fast_downward.knowledge import Pattern, Placements
from unified_planning.model import Problem

PREFIX = "tampkit_"
"""Names of the bookkeeping types, fluents, actions and objects; not allowed in a domain."""
PATTERN = f"{PREFIX}pattern"
DONE = f"{PREFIX}done"
DIFFERS = f"{PREFIX}differs"


def _root(type_: Any) -> Any:
    while type_.father is not None:
        type_ = type_.father
    return type_


def constrained(domain: Problem, placements: Placements) -> Problem:
    """A copy of ``domain`` with the check phase; its actions keep their
    costs, the bookkeeping actions cost nothing."""
    result = domain.clone()
    env = result.environment
    em = env.expression_manager
    costs = _action_costs(domain)
    pattern = env.type_manager.UserType(PATTERN)
    done = upm.Fluent(DONE, environment=env)
    differs = upm.Fluent(DIFFERS, environment=env, p=pattern)
    result.add_fluent(done, default_initial_value=False)
    result.add_fluent(differs, default_initial_value=False)
    moved = _moved_fluents(result, placements)
    for action in result.actions:
        action.add_precondition(em.Not(done()))
        if action.name in placements.object_arg:
            param = action.parameters[placements.object_arg[action.name]]
            action.add_effect(moved[_root(param.type)](param), True)
    finish = upm.InstantaneousAction(f"{PREFIX}finish", _env=env)
    finish.add_precondition(em.Not(done()))
    finish.add_effect(done(), True)
    result.add_action(finish)

    def witness(name: str, types: Sequence[Any], holds: Callable[[list[upm.Parameter]], upm.FNode]) -> None:
        """``tampkit_witness_<name> ?p ?a1..``: in the check phase, pattern ``?p``
        is witnessed if it lists ``(tampkit_if_<name> ?p ?a1..)`` and ``holds``."""
        signature = {"p": pattern, **{f"a{i}": t for i, t in enumerate(types, start=1)}}
        listed = upm.Fluent(f"{PREFIX}if_{name}", environment=env, **signature)
        result.add_fluent(listed, default_initial_value=False)
        action = upm.InstantaneousAction(f"{PREFIX}witness_{name}", _env=env, **signature)
        p, *args = action.parameters
        action.add_precondition(done())
        action.add_precondition(listed(p, *args))
        action.add_precondition(holds(args))
        action.add_effect(differs(p), True)
        result.add_action(action)

    for fluent in domain.fluents:
        types = [p.type for p in fluent.signature]
        witness(f"absent_{fluent.name}", types, lambda args, f=fluent: em.Not(f(*args)))
    for root, flag in moved.items():
        witness(f"unmoved_{root.name}", [root], lambda args, f=flag: em.Not(f(*args)))
        witness(f"moved_{root.name}", [root], lambda args, f=flag: f(*args))
    if costs is not None:
        _set_action_costs(result, costs)
    return result


@dataclass(frozen=True)
class CheckPhase:
    """What a problem adds for its patterns: an object per pattern, the facts
    that list what each pattern holds, and the goal atoms."""

    objects: Mapping[str, str]
    facts: tuple[Fact, ...]
    goal: tuple[Fact, ...]


def check_phase(patterns: Sequence[Pattern], placeable: Mapping[str, str]) -> CheckPhase:
    """The check phase for ``patterns``; ``placeable`` maps each object a
    placing action can move to its root type."""
    objects: dict[str, str] = {}
    facts: list[Fact] = []
    for index, pattern in enumerate(patterns):
        name = f"{PREFIX}p{index}"
        objects[name] = PATTERN
        facts += [(f"{PREFIX}if_absent_{a.predicate}", name, *a.args) for a in sorted(pattern.positive)]
        if pattern.moved is not None:
            for obj, root in sorted(placeable.items()):
                status = "unmoved" if obj in pattern.moved else "moved"
                facts.append((f"{PREFIX}if_{status}_{root}", name, obj))
    goal = ((DONE,), *((DIFFERS, name) for name in objects))
    return CheckPhase(objects, tuple(facts), goal)


def _action_costs(problem: Problem) -> dict[str, Any] | None:
    """The cost of each action of ``problem`` by name, if it minimises action costs."""
    metrics = [m for m in problem.quality_metrics if isinstance(m, upm.MinimizeActionCosts)]
    if not metrics:
        return None
    return {action.name: metrics[0].get_action_cost(action) for action in problem.actions}


def _set_action_costs(problem: Problem, costs: dict[str, Any]) -> None:
    """Minimise ``costs`` (by action name) over ``problem``'s actions; the
    bookkeeping actions cost nothing. The metric must be rebuilt: it is keyed by
    action, and an action with a precondition added is a different action."""
    zero = problem.environment.expression_manager.Int(0)
    problem.clear_quality_metrics()
    metric = upm.MinimizeActionCosts(
        {action: costs.get(action.name, zero) for action in problem.actions}, environment=problem.environment
    )
    problem.add_quality_metric(metric)


def _moved_fluents(problem: Problem, placements: Placements) -> dict[Any, upm.Fluent]:
    """One ``tampkit_moved_<root type>`` fluent per root type of a placed object."""
    fluents = {}
    for name, index in placements.object_arg.items():
        if not problem.has_action(name):
            continue
        root = _root(problem.action(name).parameters[index].type)
        if root not in fluents:
            fluent = upm.Fluent(f"{PREFIX}moved_{root.name}", x=root, environment=problem.environment)
            problem.add_fluent(fluent, default_initial_value=False)
            fluents[root] = fluent
    return fluents
