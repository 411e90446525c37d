"""S-expressions, as PDDL and the goals of scenes write them: read into
:class:`Node` trees whose tokens say where they stand, for messages that point
at the culprit. Text after ``;`` on a line is a comment."""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass

from tampkit.errors import InputError

_TOKEN = re.compile(r"\(|\)|[^\s()]+")


@dataclass(frozen=True)
class Token:
    """One token of the text and where it starts (1-based line and column)."""

    text: str
    line: int
    column: int


@dataclass(frozen=True)
class Node:
    """A parsed s-expression: a token, or a list of nodes opened at ``start``."""

    start: Token
    items: tuple[Node, ...] | None = None

    @property
    def is_list(self) -> bool:
        """Whether this is a parenthesised list rather than a token."""
        return self.items is not None

    @property
    def word(self) -> str:
        """The token's text in lower case (PDDL is case-insensitive)."""
        return self.start.text.lower()


def _tokens(text: str) -> Iterator[Token]:
    for number, line in enumerate(text.splitlines(), start=1):
        code = line.split(";", 1)[0]
        for match in _TOKEN.finditer(code):
            yield Token(match.group(), number, match.start() + 1)


def parse(text: str, where: str) -> Node:
    """The single s-expression of ``text``; :class:`InputError`, saying where, if
    its parentheses do not balance or anything stands outside it."""
    stack: list[tuple[Token, list[Node]]] = []
    result: Node | None = None
    for token in _tokens(text):
        if result is not None:
            raise InputError(f"{where}: unexpected {token.text!r} after the expression at {at(token)}")
        if token.text == "(":
            stack.append((token, []))
        elif token.text == ")":
            if not stack:
                raise InputError(f"{where}: unbalanced ')' at {at(token)}")
            start, items = stack.pop()
            node = Node(start, tuple(items))
            if stack:
                stack[-1][1].append(node)
            else:
                result = node
        elif stack:
            stack[-1][1].append(Node(token))
        else:
            raise InputError(f"{where}: expected a parenthesised expression, got {token.text!r} at {at(token)}")
    if stack:
        raise InputError(f"{where}: '(' at {at(stack[-1][0])} is never closed")
    if result is None:
        raise InputError(f"{where}: the expression is empty")
    return result


def at(token: Token) -> str:
    """Where ``token`` stands, for a message."""
    return f"line {token.line}, column {token.column}"
