"""The per-call PDDL: a problem file for a written domain, and the plans the planners write back."""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from tampkit_plugins.fast_downward.domain import PROBLEM_NAME, DomainText
from tampkit_plugins.fast_downward.evaluate import Fact, Step


def problem_text(domain: DomainText, objects: Mapping[str, str], facts: Iterable[Fact], goal: Iterable[str]) -> str:
    """A problem for ``domain``: ``objects`` (name to type) besides the
    domain's constants, the true ``facts`` of the initial state, and the
    conjunction of the ``goal`` conditions (in PDDL). Objects and facts are
    sorted, so that the same problem gives the same file."""
    lines = [f"(define (problem {PROBLEM_NAME}-problem)", f" (:domain {PROBLEM_NAME}-domain)", " (:objects"]
    lines += [f"   {name} - {domain.types[t]}" for name, t in sorted(objects.items()) if name not in domain.constants]
    lines += [" )", " (:init"]
    lines += [f"   {fact_text(domain, f)}" for f in sorted(facts)]
    if domain.costs:
        lines.append("   (= (total-cost) 0)")
    lines += [" )", f" (:goal (and {' '.join(goal)}))"]
    if domain.costs:
        lines.append(" (:metric minimize (total-cost))")
    lines.append(")")
    return "\n".join(lines) + "\n"


def fact_text(domain: DomainText, fact: Fact) -> str:
    """``fact`` in PDDL."""
    return f"({' '.join((domain.fluents[fact[0]], *fact[1:]))})"


def read_plan(domain: DomainText, text: str) -> tuple[Step, ...]:
    """The steps of a plan file (``(move cup1 tray)`` per line, ``;`` comments),
    with the model's action names."""
    steps = []
    for line in text.splitlines():
        words = line.split(";", 1)[0].strip().removeprefix("(").removesuffix(")").split()
        if words:
            steps.append((domain.actions.get(words[0], words[0]), tuple(words[1:])))
    return tuple(steps)
