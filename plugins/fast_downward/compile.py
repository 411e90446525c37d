"""Compiling "end outside these patterns" into a classical planning problem.

Fast Downward has no way to forbid plans, so the problem is extended: after
the domain's actions comes a check phase (``tampkit_finish`` starts it, and no
domain action may follow), in which each pattern needs a witness that the
final state is outside it, one cheap action per atom of the pattern (the atom
is false, a negated atom is true, an object's moved status differs). The goal
asks for every witness. Each pattern costs a handful of ground actions, where
a negated conjunction in the goal would make the translator multiply out
disjunctions.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import unified_planning.model as upm
from tampkit_plugins.fast_downward.knowledge import Pattern, Placements
from tampkit_plugins.fast_downward.problem import ground_atom
from unified_planning.model import Problem
from unified_planning.plans import ActionInstance

PREFIX = "tampkit_"
"""Names of the bookkeeping fluents and actions; not allowed in a domain."""


def _root(type_: Any) -> Any:
    while type_.father is not None:
        type_ = type_.father
    return type_


def constrain(problem: Problem, patterns: Sequence[Pattern], placements: Placements) -> Problem:
    """A copy of ``problem`` whose plans end outside every pattern."""
    result = problem.clone()
    em = result.environment.expression_manager
    costs = _action_costs(problem)
    done = upm.Fluent(f"{PREFIX}done", environment=result.environment)
    result.add_fluent(done, default_initial_value=False)
    moved = _moved_fluents(result, placements) if any(p.moved is not None for p in patterns) else {}
    for action in result.actions:
        action.add_precondition(em.Not(done()))
        if moved and action.name in placements.object_arg:
            param = action.parameters[placements.object_arg[action.name]]
            action.add_effect(moved[_root(param.type)](param), True)
    finish = upm.InstantaneousAction(f"{PREFIX}finish", _env=result.environment)
    finish.add_precondition(em.Not(done()))
    finish.add_effect(done(), True)
    result.add_action(finish)
    placeable = _placeable(result, placements) if moved else []
    for index, pattern in enumerate(patterns):
        differs = upm.Fluent(f"{PREFIX}differs_{index}", environment=result.environment)
        result.add_fluent(differs, default_initial_value=False)
        witnesses = [em.Not(ground_atom(result, atom, "pattern")) for atom in sorted(pattern.positive)]
        witnesses += [ground_atom(result, atom, "pattern") for atom in sorted(pattern.negative)]
        if pattern.moved is not None:
            for obj in placeable:
                flag = moved[_root(obj.type)](obj)
                witnesses.append(em.Not(flag) if obj.name in pattern.moved else flag)
        for number, witness in enumerate(witnesses):
            action = upm.InstantaneousAction(f"{PREFIX}witness_{index}_{number}", _env=result.environment)
            action.add_precondition(done())
            action.add_precondition(witness)
            action.add_effect(differs(), True)
            result.add_action(action)
        result.add_goal(differs())
    result.add_goal(done())
    if costs is not None:
        _set_action_costs(result, costs)
    return result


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


def _placeable(problem: Problem, placements: Placements) -> list[upm.Object]:
    """The objects some placing action can move."""
    types = [
        problem.action(name).parameters[index].type
        for name, index in placements.object_arg.items()
        if problem.has_action(name)
    ]
    return [o for o in problem.all_objects if any(o.type.is_subtype(t) for t in types)]  # type: ignore[attr-defined]


def domain_actions(problem: Problem, plan_actions: Sequence[ActionInstance]) -> list[ActionInstance]:
    """The plan's domain actions as actions of ``problem`` (the unconstrained
    problem), without the check phase."""
    return [
        ActionInstance(
            problem.action(a.action.name), tuple(problem.object(p.object().name) for p in a.actual_parameters)
        )
        for a in plan_actions
        if not a.action.name.startswith(PREFIX)
    ]
