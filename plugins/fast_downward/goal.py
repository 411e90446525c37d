"""PDDL goal expressions (from a scene config) to unified-planning expressions.

Quantified variables stay lifted when their type fits every place they are
used; otherwise (an untyped ``(forall (?x) (not (holds ?x)))`` over a domain
whose ``holds`` takes cups) the quantifier is expanded over the objects of its
type, where an atom over an object its predicate does not admit is false, as
in PDDL's closed world. A type name used as a unary predicate, ``(cup ?x)``,
is true of the objects of that type.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import unified_planning.model as upm
from unified_planning.model import FNode, Problem

from tampkit.errors import InputError
from tampkit.sexpr import Node, at, parse


class GoalError(InputError):
    """A goal expression that cannot be used."""


Binding = upm.Variable | upm.Object


class GoalTranslator:
    """Turns goal s-expressions into expressions over one problem's fluents and objects."""

    def __init__(self, problem: Problem, where: str) -> None:
        self.problem = problem
        self.where = where
        self.em = problem.environment.expression_manager
        self._fluents = {f.name: f for f in problem.fluents}
        self._types = {t.name: t for t in problem.user_types}  # type: ignore[attr-defined]
        self._objects = {o.name: o for o in problem.all_objects}

    def translate(self, text: str) -> FNode:
        """The expression of goal ``text``."""
        return self._expr(parse(text, self.where), {})

    def _fail(self, node: Node, message: str) -> GoalError:
        return GoalError(f"{self.where}: {message} at {at(node.start)}")

    def _expr(self, node: Node, env: dict[str, Binding]) -> FNode:
        if not node.is_list or not node.items:
            raise self._fail(node, f"expected a parenthesised condition, got {node.start.text!r}")
        head, *args = node.items
        if head.is_list:
            raise self._fail(head, "a condition starts with a connective or a predicate name")
        word = head.word
        if word in ("and", "or"):
            parts = [self._expr(a, env) for a in args]
            return self.em.And(*parts) if word == "and" else self.em.Or(*parts)
        if word == "not":
            self._arity(node, args, 1)
            return self.em.Not(self._expr(args[0], env))
        if word == "imply":
            self._arity(node, args, 2)
            return self.em.Implies(self._expr(args[0], env), self._expr(args[1], env))
        if word in ("forall", "exists"):
            self._arity(node, args, 2)
            return self._quantified(word, args[0], args[1], env)
        if word == "=":
            self._arity(node, args, 2)
            left, right = (self._term(a, env) for a in args)
            if isinstance(left, upm.Object) and isinstance(right, upm.Object):
                return self.em.Bool(left == right)
            return self.em.Equals(left, right)
        return self._atom(head, args, env)

    def _arity(self, node: Node, args: list[Node], wanted: int) -> None:
        if len(args) != wanted:
            raise self._fail(node, f"{node.items[0].word!r} takes {wanted} argument(s), got {len(args)}")  # type: ignore[index]

    def _term(self, node: Node, env: dict[str, Binding]) -> Binding:
        if node.is_list:
            raise self._fail(node, "expected an object or a variable, got a parenthesised expression")
        name = node.word
        if name.startswith("?"):
            if name not in env:
                raise self._fail(node, f"variable {name!r} is not bound by a forall or exists")
            return env[name]
        if name not in self._objects:
            raise self._fail(node, f"unknown object {name!r} (objects: {', '.join(sorted(self._objects))})")
        return self._objects[name]

    def _atom(self, head: Node, args: list[Node], env: dict[str, Binding]) -> FNode:
        name = head.word
        terms = [self._term(a, env) for a in args]
        if name in self._types and name not in self._fluents:
            if len(terms) != 1:
                raise self._fail(head, f"type {name!r} used as a predicate takes 1 argument, got {len(terms)}")
            return self.em.Bool(_is_subtype(terms[0].type, self._types[name]))
        fluent = self._fluents.get(name)
        if fluent is None:
            known = ", ".join(sorted(self._fluents))
            raise self._fail(head, f"unknown predicate {name!r} (the domain has: {known})")
        if len(terms) != fluent.arity:
            raise self._fail(head, f"predicate {name!r} takes {fluent.arity} argument(s), got {len(terms)}")
        for arg, term, param in zip(args, terms, fluent.signature, strict=True):
            if isinstance(term, upm.Object) and not _is_subtype(term.type, param.type):
                if not arg.word.startswith("?"):  # an object named in the goal: a mistake
                    wanted, given = (getattr(t, "name", t) for t in (param.type, term.type))
                    raise self._fail(arg, f"{name!r} takes a {wanted} here, but {arg.word!r} is a {given}")
                return self.em.FALSE()  # a quantified variable's object of another type: false, as if absent
        return fluent(*terms)  # type: ignore[no-any-return]

    def _quantified(self, word: str, declaration: Node, body: Node, env: dict[str, Binding]) -> FNode:
        variables = self._declared(declaration)
        lifted: list[upm.Variable] = []
        grounded: list[tuple[str, list[upm.Object]]] = []
        for name, type_ in variables:
            required = list(self._uses(body, name))
            if type_ is not None and all(_is_subtype(type_, r) for r in required):
                lifted.append(upm.Variable(name[1:], type_, self.problem.environment))
            else:
                pool = self.problem.all_objects if type_ is None else list(self.problem.objects(type_))
                grounded.append((name, list(pool)))
        inner = {**env, **{f"?{v.name}": v for v in lifted}}
        combine = self.em.And if word == "forall" else self.em.Or
        parts = [self._expr(body, {**inner, **dict(choice)}) for choice in _assignments(grounded)]
        expression = combine(*parts)
        if not lifted:
            return expression  # type: ignore[no-any-return]
        quantifier = self.em.Forall if word == "forall" else self.em.Exists
        return quantifier(expression, *lifted)  # type: ignore[no-any-return]

    def _declared(self, declaration: Node) -> list[tuple[str, Any]]:
        """``(?x ?y - cup ?z)`` as ``[(?x, cup), (?y, cup), (?z, None)]``; ``None`` is untyped."""
        if not declaration.is_list:
            raise self._fail(declaration, "expected a parenthesised variable list")
        declared: list[tuple[str, Any]] = []
        pending: list[str] = []
        items = list(declaration.items or ())
        while items:
            item = items.pop(0)
            if item.is_list:
                raise self._fail(item, "expected a variable")
            if item.word == "-":
                if not items or items[0].is_list or not pending:
                    raise self._fail(item, "'-' must follow variables and precede a type name")
                type_name = items.pop(0).word
                type_ = None if type_name == "object" else self._types.get(type_name)
                if type_name != "object" and type_ is None:
                    raise self._fail(item, f"unknown type {type_name!r} (types: {', '.join(sorted(self._types))})")
                declared += [(v, type_) for v in pending]
                pending = []
            elif item.word.startswith("?"):
                pending.append(item.word)
            else:
                raise self._fail(item, f"expected a variable such as ?x, got {item.start.text!r}")
        declared += [(v, None) for v in pending]
        if not declared:
            raise self._fail(declaration, "a quantifier needs at least one variable")
        return declared

    def _uses(self, node: Node, variable: str) -> Iterator[Any]:
        """The types the places where ``variable`` occurs in ``node`` require."""
        if not node.is_list or not node.items:
            return
        head, *args = node.items
        if head.is_list or head.word in ("and", "or", "not", "imply", "forall", "exists"):
            for arg in args:
                yield from self._uses(arg, variable)
            return
        if head.word == "=":
            return
        fluent = self._fluents.get(head.word)
        if fluent is None:
            if head.word in self._types and any(not a.is_list and a.word == variable for a in args):
                yield self._types[head.word]
            return
        for arg, param in zip(args, fluent.signature, strict=False):
            if not arg.is_list and arg.word == variable:
                yield param.type


def _is_subtype(type_: Any, wanted: Any) -> bool:
    return wanted is not None and type_ is not None and bool(type_.is_subtype(wanted))


def _assignments(grounded: list[tuple[str, list[upm.Object]]]) -> Iterator[list[tuple[str, upm.Object]]]:
    if not grounded:
        yield []
        return
    (name, pool), *rest = grounded
    for obj in pool:
        for tail in _assignments(rest):
            yield [(name, obj), *tail]
