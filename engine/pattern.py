"""Atom patterns for ``manip query``: a term with variables, matched against an answer set.

A pattern is written like an ASP atom: ``affords(O,roll_when_tapped)``, ``geom_ring(O,P,I,_,_)``,
``drop(experiment,scene(O,upright,S,R),L,D)``. Names starting with a capital letter or ``_``
are variables (``_`` alone matches anything); others are constants or function names.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import clingo

from .errors import KBError

_TOKEN = re.compile(r'\s*(?:(?P<number>-?\d+)|(?P<name>[A-Za-z_][A-Za-z0-9_]*)|(?P<string>"(?:[^"\\]|\\.)*")|(?P<punct>[(),]))')


@dataclass(frozen=True)
class Var:
    """A pattern variable."""

    name: str


@dataclass(frozen=True)
class Pattern:
    """A parsed pattern: a name and argument patterns (or a leaf: a number, a string, a Var)."""

    name: str
    args: tuple


def parse_pattern(text: str):
    """Parse a pattern; a syntax error names the column."""
    tokens = _tokenize(text)
    position = 0

    def fail(message: str, at: int | None = None):
        index = position if at is None else at
        column = tokens[index][1] + 1 if index < len(tokens) else len(text) + 1
        return KBError(f"query pattern:1:{column}: {message}")

    def term():
        nonlocal position
        if position >= len(tokens):
            raise fail("unexpected end of pattern")
        (kind, value), _ = tokens[position]
        position += 1
        if kind == "number":
            return int(value)
        if kind == "string":
            return value[1:-1].replace('\\"', '"')
        if kind == "punct" and value == "(":
            items = arguments()
            return Pattern("", tuple(items))
        if kind != "name":
            raise fail(f"unexpected {value!r}", at=position - 1)
        if value[0].isupper() or value[0] == "_":
            return Var(value)
        if position < len(tokens) and tokens[position][0] == ("punct", "("):
            position += 1
            return Pattern(value, tuple(arguments()))
        return Pattern(value, ())

    def arguments():
        nonlocal position
        items = [term()]
        while position < len(tokens) and tokens[position][0] == ("punct", ","):
            position += 1
            if position < len(tokens) and tokens[position][0] == ("punct", ")"):
                break  # a one-element tuple "(a,)"
            items.append(term())
        if position >= len(tokens) or tokens[position][0] != ("punct", ")"):
            raise fail("expected ')'")
        position += 1
        return items

    result = term()
    if position != len(tokens):
        raise fail(f"unexpected {tokens[position][0][1]!r} after the pattern")
    if not isinstance(result, Pattern) or not result.name:
        raise KBError("query pattern:1:1: a pattern must be an atom such as affords(O,A)")
    return result


def _tokenize(text: str) -> list:
    tokens, index = [], 0
    while index < len(text):
        if text[index].isspace():
            index += 1
            continue
        match = _TOKEN.match(text, index)
        if not match or match.end() == index:
            raise KBError(f"query pattern:1:{index + 1}: unexpected character {text[index]!r}")
        kind = match.lastgroup
        tokens.append(((kind, match.group(kind)), match.start(kind)))
        index = match.end()
    return tokens


def match(pattern, symbol: clingo.Symbol, bindings: dict) -> bool:
    """Match a pattern against a symbol, extending ``bindings``; False if they differ."""
    if isinstance(pattern, Var):
        if pattern.name == "_":
            return True
        if pattern.name in bindings:
            return bindings[pattern.name] == symbol
        bindings[pattern.name] = symbol
        return True
    if isinstance(pattern, int):
        return symbol.type == clingo.SymbolType.Number and symbol.number == pattern
    if isinstance(pattern, str):
        return symbol.type == clingo.SymbolType.String and symbol.string == pattern
    if symbol.type != clingo.SymbolType.Function or symbol.name != pattern.name:
        return False
    if len(symbol.arguments) != len(pattern.args):
        return False
    return all(match(p, s, bindings) for p, s in zip(pattern.args, symbol.arguments))


def find(pattern: Pattern, atoms: list[clingo.Symbol]) -> list[tuple[clingo.Symbol, dict]]:
    """Every atom matching the pattern, with the variables' values, sorted."""
    found = []
    for atom in atoms:
        bindings: dict = {}
        if match(pattern, atom, bindings):
            found.append((atom, bindings))
    return sorted(found, key=lambda item: str(item[0]))
