"""Checking a plan with unified-planning's validator and reading the states it visits."""

from __future__ import annotations

from collections.abc import Iterable

from unified_planning.engines.plan_validator import SequentialPlanValidator
from unified_planning.engines.results import ValidationResultStatus
from unified_planning.model import FNode, Problem
from unified_planning.model.state import UPState
from unified_planning.plans import ActionInstance, SequentialPlan

from tampkit.model import Atom, SymbolicAction, SymbolicPlan, SymbolicState


def _atom(fluent: FNode) -> Atom:
    return Atom(fluent.fluent().name, tuple(arg.object().name for arg in fluent.args))


def _true_atoms(state: UPState) -> frozenset[Atom]:
    """Every atom true in ``state``. A UPState stores only the values that differ
    from the fluents' defaults (false, for PDDL), chained to its parent state;
    condensing it leaves exactly the true atoms in ``_values`` (unified-planning 1.3)."""
    state._condense_state()
    return frozenset(_atom(fluent) for fluent, value in state._values.items() if value.bool_constant_value())


def validated(problem: Problem, actions: Iterable[ActionInstance]) -> tuple[SymbolicPlan | None, str]:
    """The plan of ``actions`` with the states it visits (the initial state and one
    per action) if unified-planning's validator accepts it for ``problem``;
    otherwise ``None`` and the validator's reason."""
    plan = SequentialPlan(list(actions), problem.environment)
    result = SequentialPlanValidator(environment=problem.environment).validate(problem, plan)
    if result.status is not ValidationResultStatus.VALID:
        reason = "; ".join(m.message for m in result.log_messages or ()) or str(result.reason)
        return None, reason
    assert result.trace is not None
    states = tuple(SymbolicState(_true_atoms(state)) for state in result.trace)
    symbolic_actions = tuple(
        SymbolicAction(a.action.name, tuple(p.object().name for p in a.actual_parameters)) for a in plan.actions
    )
    return SymbolicPlan(symbolic_actions, states), ""
