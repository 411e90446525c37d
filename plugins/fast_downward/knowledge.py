"""What a plan asks of the geometry, and what the geometry's failures teach.

Plan regression asks the optimiser for poses of the objects a plan moves; its
last and largest request is every moved object's final placement, given by
the learned atoms that involve it in the final state. A plan's
:class:`Pattern` is that request: the set of moved objects and those atoms.
Two plans that only order the same placements differently have the same
pattern, so a new plan must end outside the pattern of every plan already
returned.

A geometry failure (``details``: the failed ``state`` and the ``objects``
placed there) is turned into knowledge, in this order:

* if movable obstacles that the failed plan did not move could be in the way
  (the paper's Section 6 open problem), the surfaces the failed objects were
  to rest on are marked ``(blocks obstacle surface)`` in the initial state, so
  the next plan clears them first;
* otherwise the failed placement itself, the learned atoms of the placed
  objects in that state, may not all hold at the end of a plan, whichever
  other objects are moved (so "four cups on the tray" is ruled out however
  the cups got there).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from tampkit.model import Atom, Failure, Stage, SymbolicPlan, SymbolicState

BLOCKS = "blocks"
MOVABLE = "movable"


@dataclass(frozen=True)
class Pattern:
    """A final situation a plan must avoid: all of ``positive`` true and,
    unless ``moved`` is ``None``, exactly ``moved`` moved."""

    positive: frozenset[Atom]
    moved: frozenset[str] | None = None

    def matches(self, final: SymbolicState, moved: frozenset[str]) -> bool:
        """Whether a plan ending in ``final`` after moving ``moved`` falls in the pattern."""
        return self.positive <= final.atoms and (self.moved is None or self.moved == moved)


@dataclass(frozen=True)
class Placements:
    """Which action schemas place an object, and which argument it is."""

    object_arg: Mapping[str, int]

    @classmethod
    def from_primitives(cls, primitives: Mapping[str, Any]) -> Placements:
        """From a domain's primitives map (``{schema: {kind, object_arg}}``)."""
        return cls(
            {
                name.lower(): int(spec.get("object_arg", 0))
                for name, spec in primitives.items()
                if spec.get("kind") == "move"
            }
        )

    def placed(self, plan: SymbolicPlan) -> list[tuple[str, int]]:
        """Each placement of ``plan``: the object and the index of its action."""
        return [
            (action.args[self.object_arg[action.name]], index)
            for index, action in enumerate(plan.actions)
            if action.name in self.object_arg
        ]

    def moved(self, plan: SymbolicPlan) -> frozenset[str]:
        """The objects ``plan`` moves."""
        return frozenset(obj for obj, _ in self.placed(plan))

    def batches(self, plan: SymbolicPlan) -> dict[int, frozenset[str]]:
        """The objects regression optimises together in each state, as
        :func:`tampkit.regression.regress` does: walking back from the final
        state, the placements in force that have no pose yet."""
        placed = self.placed(plan)
        posed: set[tuple[str, int]] = set()
        batches = {}
        for index in range(len(plan.states) - 1, 0, -1):
            current: dict[str, tuple[str, int]] = {}
            for obj, step in placed:
                if step + 1 <= index:
                    current[obj] = (obj, step)
            batch = {p for p in current.values() if p not in posed}
            if batch:
                batches[index] = frozenset(obj for obj, _ in batch)
                posed |= batch
        return batches


def involving(atoms: Iterable[Atom], objects: Iterable[str], predicates: Iterable[str]) -> frozenset[Atom]:
    """The atoms of ``predicates`` with at least one of ``objects`` as an argument."""
    wanted, names = set(objects), set(predicates)
    return frozenset(a for a in atoms if a.predicate in names and wanted.intersection(a.args))


def plan_pattern(plan: SymbolicPlan, placements: Placements, learned: Sequence[str]) -> Pattern:
    """What ``plan`` asks of the geometry, as a pattern later plans must avoid."""
    moved = placements.moved(plan)
    return Pattern(involving(plan.states[-1].atoms, moved, learned), moved=moved)


@dataclass(frozen=True)
class Knowledge:
    """Symbolic knowledge for the next plan: patterns to avoid at the end, and
    atoms to add to the initial state."""

    patterns: tuple[Pattern, ...] = ()
    initial: frozenset[Atom] = frozenset()


def learn(
    previous: Sequence[SymbolicPlan],
    feedback: Sequence[Failure],
    initial: SymbolicState,
    placements: Placements,
    learned: Sequence[str],
    admits: Callable[[Atom], bool],
) -> Knowledge:
    """The knowledge from the plans already returned and the failures reported
    for them; ``admits`` says whether the domain has an atom (its predicate,
    with arguments of fitting types)."""
    patterns = [plan_pattern(plan, placements, learned) for plan in previous]
    blocked: set[Atom] = set()
    movable = {a.args[0] for a in initial.atoms if a.predicate == MOVABLE and len(a.args) == 1}
    for failure in feedback:
        found = _failed_placement(failure, previous, placements)
        if found is None:
            continue
        plan, state, objects = found
        suspects = sorted(movable - placements.moved(plan))
        surfaces = _supports(plan.states[state], objects, movable)
        new_blocks = {a for a in (Atom(BLOCKS, (o, s)) for o in suspects for s in surfaces) if admits(a)} - blocked
        if new_blocks:
            blocked |= new_blocks
            continue
        patterns.append(Pattern(involving(plan.states[state].atoms, objects, learned)))
    return Knowledge(tuple(patterns), frozenset(blocked))


def _failed_placement(
    failure: Failure, previous: Sequence[SymbolicPlan], placements: Placements
) -> tuple[SymbolicPlan, int, frozenset[str]] | None:
    """The latest plan whose regression places exactly the failure's objects in
    the failure's state, with that state and those objects."""
    if failure.stage is not Stage.GEOMETRY:
        return None
    state, objects = failure.details.get("state"), failure.details.get("objects")
    if not isinstance(state, int) or not isinstance(objects, list | tuple):
        return None
    wanted = frozenset(str(o) for o in objects)
    for plan in reversed(previous):
        if placements.batches(plan).get(state) == wanted:
            return plan, state, wanted
    return None


def _supports(state: SymbolicState, objects: frozenset[str], movable: set[str]) -> set[str]:
    """What the placed objects rest on: the objects they touch that were not placed with them."""
    return {
        a.args[1]
        for a in state.atoms
        if a.predicate == "touching" and a.args[0] in objects and a.args[1] not in objects | movable
    }
