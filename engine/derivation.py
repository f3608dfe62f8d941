"""Why does an atom hold? A derivation tree over the non-ground program.

The knowledge base is stratified, so its answer set is the least model of the program with
negation read as failure. An atom of that model holds either because it is an input fact
(added by the engine through the backend: ``desc_``, ``geom_``, ``obs_``, ``param``,
``scope``) or because some rule has an instance whose body holds in the model. This module
finds such an instance for an atom, directly on the clingo AST statements (as produced by
:func:`engine.solver.parse_programs`), and explains its positive body atoms the same way::

    statements = parse_programs(kb.rule_files)
    tree = explain_atom(atom, statements, set(answer.atoms), label_index(kb.labels))
    print("\\n".join(to_text(tree)))

How an instance is found, one step per function below:

* the rule head is unified with the atom (:func:`_unify`); head arguments computed by
  arithmetic (``cavity_volume(B, (W*D/1000)/10*(H/10)/10)``) cannot be unified before the
  body binds their variables, so they are postponed and checked once they can be evaluated;
* the body is instantiated by backtracking (:meth:`_Explainer._search`): positive atoms are
  matched against the model, comparisons, negative literals and aggregates are evaluated as
  soon as their variables are bound, and ``X = term`` (or any ``=`` with one ground side)
  binds the other side;
* terms are evaluated with clingo 5's integer semantics (:func:`_values`): 32-bit two's
  complement wrap-around, ``/`` truncates toward zero, ``\\`` has the sign of the dividend
  and ``**`` with a negative exponent is 0 (undefined for base 0); an undefined operation
  (division by zero, arithmetic on a non-number) makes the instance fail, as in grounding;
* a pool in a body literal stands for alternative rules, as clingo expands it.

The first instance found is used, trying rules in file order. The positive body atoms of
that instance become the children of the node, explained recursively; atoms already on the
path being explained are avoided where another instance exists, and otherwise shown as
``"cycle"`` nodes; ``max_depth`` bounds the tree. The model must be the whole answer set
(``model.symbols(atoms=True)``), not only its shown atoms.
"""

from __future__ import annotations

import itertools
import operator
from collections import defaultdict
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Callable, Iterable, Iterator

import clingo
from clingo.ast import AggregateFunction, ASTType, BinaryOperator, ComparisonOperator, Sign, UnaryOperator

from .quantities import Quantity, literal, sum_of


@dataclass(frozen=True)
class Derivation:
    """One node of a derivation tree: an atom and why it holds."""

    atom: clingo.Symbol
    kind: str  # "fact", "rule", "cycle" (being explained above) or "depth" (cut off by max_depth)
    location: str | None  # "file:line" of the rule used (None unless kind == "rule")
    label: str | None  # the rule's label (e.g. "rule(28)") when the labels index has one
    children: tuple["Derivation", ...]  # one per positive body atom, in body order
    conditions: tuple[str, ...]  # the rest of the body, instantiated, in body order
    #: what each argument of the atom measures (None: not a measure, or not known); filled
    #: only when explain_atom is given the input facts' quantities
    quantities: tuple[Quantity | None, ...] = ()
    #: for each condition that is a negated atom, that atom (variables left as ``_``), else None:
    #: what :func:`explain_absence` can say why is missing
    absent: tuple[str | None, ...] = ()


# --- public API ------------------------------------------------------------------------------


def explain_atom(
    atom: clingo.Symbol,
    statements: list,
    atoms: set[clingo.Symbol] | frozenset,
    labels: dict | None = None,
    max_depth: int = 12,
    quantities: Callable[[clingo.Symbol], tuple] | None = None,
) -> Derivation:
    """Explain why ``atom`` holds in the answer set ``atoms`` of the program ``statements``.

    ``labels`` maps ``(path, line)`` of a rule's first line to its label (see
    :func:`label_index`). ``quantities`` (e.g. :meth:`engine.presentation.Presentation.argument_quantities`)
    gives what each argument of an input fact measures; the measures then flow through the
    rules (a variable takes the quantity of the argument it was matched to, arithmetic
    combines them: engine/quantities.py), so conditions show ``14 in < 22 in+1000 [14 in < 23 in]``
    and each node knows its atom's quantities. Raises :class:`ValueError` if ``atom`` is
    not in ``atoms``.
    """
    return Explainer(statements, atoms, labels, max_depth, quantities).why(atom)


class Explainer:
    """:func:`explain_atom` for several atoms of one answer set: the subtrees built for one
    are kept for the next (the rejections of a scene share most of theirs), while each
    explanation has the whole search budget to itself."""

    def __init__(self, statements: list, atoms, labels: dict | None = None, max_depth: int = 12,
                 quantities: Callable[[clingo.Symbol], tuple] | None = None):
        self.model = index_model(atoms)
        self._explainer = _Explainer(_program(statements), self.model, _normalised_labels(labels or {}), max_depth, quantities)

    def why(self, atom: clingo.Symbol) -> Derivation:
        """The derivation of ``atom``; :class:`ValueError` if it does not hold."""
        if atom not in self.model.atoms:
            raise ValueError(f"{atom} does not hold in this answer set: there is nothing to explain")
        self._explainer.reset_budget()
        return self._explainer.explain(atom, 0, frozenset())[0]


def index_model(atoms) -> "_Model":
    """An answer set's atoms indexed for explanations; :func:`explain_atom`, :func:`explain_absence`
    and :func:`matching_atoms` take it in place of the atoms, so several questions about one
    answer set index it once."""
    return atoms if isinstance(atoms, _Model) else _Model(atoms)


def label_index(labels) -> dict[tuple[str, int], str]:
    """The ``(path, line) -> label`` index that :func:`explain_atom` takes, from the result of
    :func:`engine.kb.read_labels` (a dict of :class:`~engine.kb.Label`) or any iterable of
    labels."""
    values = labels.values() if isinstance(labels, dict) else labels
    index = {}
    for label in values:
        for line in getattr(label, "rule_lines", ()) or (label.line,):
            index.setdefault((str(label.path), line), label.label)
    return index


def unsupported_rules(statements: list) -> list[str]:
    """``file:line: what`` for every rule part that :func:`explain_atom` cannot evaluate.

    Atoms derived by such rules are shown as facts when no other rule explains them.
    """
    program = _program(statements)
    notes = []
    for index, statement in enumerate(program.statements):
        if statement.ast_type != ASTType.Rule:
            continue
        location = _location(statement)
        problem = _unsupported_head(statement.head)
        if problem:
            notes.append(f"{location}: {problem}")
            continue
        for rule in program.compiled(index):
            notes.extend(f"{location}: {reason}" for reason in rule.unsupported)
    return list(dict.fromkeys(notes))


def to_text(d: Derivation, indent: str = "") -> list[str]:
    """The tree as indented lines: ``atom   [label file:line]`` for a rule, ``atom   (fact)``
    for an input fact, each rule's conditions below it prefixed ``if``, then its children."""
    if d.kind == "rule":
        where = " ".join(part for part in (d.label, _display_location(d.location)) if part)
        lines = [f"{indent}{d.atom}   [{where}]"]
    else:
        lines = [f"{indent}{d.atom}   ({_KIND_WORDS[d.kind]})"]
    lines.extend(f"{indent}  if {condition}" for condition in d.conditions)
    for child in d.children:
        lines.extend(to_text(child, indent + "  "))
    return lines


def to_dict(d: Derivation) -> dict:
    """The tree as plain JSON-ready data."""
    return {
        "atom": str(d.atom),
        "kind": d.kind,
        "location": d.location,
        "label": d.label,
        "conditions": list(d.conditions),
        "children": [to_dict(child) for child in d.children],
    }


def to_dot(d: Derivation, graph_name: str = "derivation") -> str:
    """The tree as a Graphviz digraph: one node per atom (an atom met twice is one node), an
    edge from each atom to the atoms its rule's body uses; rule nodes show the rule's label
    and location, facts are boxes, cycle and depth cut-offs are dashed."""
    ids: dict[clingo.Symbol, str] = {}
    nodes: dict[str, Derivation] = {}
    edges: list[tuple[str, str]] = []

    def visit(node: Derivation) -> str:
        known = node.atom in ids
        node_id = ids.setdefault(node.atom, f"n{len(ids)}")
        if not known or (nodes[node_id].kind in ("cycle", "depth") and node.kind in ("rule", "fact")):
            nodes[node_id] = node
        for child in node.children:
            edge = (node_id, visit(child))
            if edge not in edges:
                edges.append(edge)
        return node_id

    visit(d)
    lines = [f"digraph {_dot_id(graph_name)} {{", "  node [fontname=\"Helvetica\"];"]
    for node_id, node in nodes.items():
        text = str(node.atom)
        if node.kind == "rule":
            text += "\n" + " ".join(part for part in (node.label, _display_location(node.location)) if part)
            text += "".join(f"\nif {condition}" for condition in node.conditions)
        else:
            text += f"\n({_KIND_WORDS[node.kind]})"
        attributes = {"fact": ", shape=box", "rule": "", "cycle": ", style=dashed", "depth": ", style=dashed"}[node.kind]
        lines.append(f"  {node_id} [label={_dot_string(text)}{attributes}];")
    lines.extend(f"  {parent} -> {child};" for parent, child in edges)
    lines.append("}")
    return "\n".join(lines) + "\n"


_KIND_WORDS = {"fact": "fact", "cycle": "cycle: being explained above", "depth": "not expanded: depth limit"}


# --- terms: a plain-Python copy of the AST, so that matching does not call into clingo ---------


class _Term:
    """A term of a rule; ``vars`` holds the names of its variables (``_`` included)."""

    __slots__ = ("vars", "arithmetic")


class _Var(_Term):
    __slots__ = ("name",)

    def __init__(self, name: str):
        self.name, self.vars, self.arithmetic = name, frozenset((name,)), False


class _Const(_Term):
    __slots__ = ("symbol",)

    def __init__(self, symbol: clingo.Symbol):
        self.symbol, self.vars, self.arithmetic = symbol, frozenset(), False


class _Fun(_Term):
    """A function term or a tuple (name ``""``); ``positive`` is False for ``-f(X)``."""

    __slots__ = ("name", "args", "positive")

    def __init__(self, name: str, args: tuple, positive: bool = True):
        self.name, self.args, self.positive = name, args, positive
        self.vars = frozenset().union(*(arg.vars for arg in args))
        self.arithmetic = any(arg.arithmetic for arg in args)


class _Pool(_Term):
    __slots__ = ("alternatives",)

    def __init__(self, alternatives: tuple):
        self.alternatives = alternatives
        self.vars = frozenset().union(*(alt.vars for alt in alternatives))
        self.arithmetic = any(alt.arithmetic for alt in alternatives)


class _Interval(_Term):
    __slots__ = ("low", "high")

    def __init__(self, low: _Term, high: _Term):
        self.low, self.high, self.vars, self.arithmetic = low, high, low.vars | high.vars, True


class _Unary(_Term):
    __slots__ = ("op", "arg")

    def __init__(self, op: UnaryOperator, arg: _Term):
        self.op, self.arg, self.vars, self.arithmetic = op, arg, arg.vars, True


class _Binary(_Term):
    __slots__ = ("op", "left", "right")

    def __init__(self, op: BinaryOperator, left: _Term, right: _Term):
        self.op, self.left, self.right = op, left, right
        self.vars, self.arithmetic = left.vars | right.vars, True


class _Opaque(_Term):
    """A term this module cannot evaluate (an external ``@function`` call)."""

    __slots__ = ("text",)

    def __init__(self, text: str, vars_: frozenset):
        self.text, self.vars, self.arithmetic = text, vars_, True


def _term(node) -> _Term:
    """Copy an AST term."""
    kind = node.ast_type
    if kind == ASTType.Variable:
        return _Var(node.name)
    if kind == ASTType.SymbolicTerm:
        return _Const(node.symbol)
    if kind == ASTType.Function:
        args = tuple(_term(arg) for arg in node.arguments)
        if node.external:
            return _Opaque(str(node), frozenset().union(*(arg.vars for arg in args)))
        return _Fun(node.name, args)
    if kind == ASTType.Pool:
        return _Pool(tuple(_term(arg) for arg in node.arguments))
    if kind == ASTType.Interval:
        return _Interval(_term(node.left), _term(node.right))
    if kind == ASTType.UnaryOperation:
        arg = _term(node.argument)
        if node.operator_type == UnaryOperator.Minus and isinstance(arg, _Fun) and arg.name:
            return _Fun(arg.name, arg.args, not arg.positive)  # classical negation -f(X)
        return _folded(_Unary(node.operator_type, arg))
    if kind == ASTType.BinaryOperation:
        return _folded(_Binary(node.operator_type, _term(node.left), _term(node.right)))
    return _Opaque(str(node), frozenset())


def _folded(term: _Term) -> _Term:
    """Arithmetic without variables, such as ``-1``, as the constant it is."""
    if term.vars:
        return term
    try:
        values = _values(term, {})
    except _Unsupported:
        return term
    return _Const(values[0]) if len(values) == 1 else term


def _expand_pools(term: _Term) -> list[_Term]:
    """The pool-free alternatives of a term: ``p(X, (a; b))`` -> ``p(X, a)``, ``p(X, b)``."""
    if isinstance(term, _Pool):
        return [expanded for alt in term.alternatives for expanded in _expand_pools(alt)]
    if isinstance(term, _Fun):
        return [_Fun(term.name, args, term.positive) for args in itertools.product(*map(_expand_pools, term.args))]
    if isinstance(term, _Interval):
        return [_Interval(lo, hi) for lo in _expand_pools(term.low) for hi in _expand_pools(term.high)]
    if isinstance(term, _Unary):
        return [_Unary(term.op, arg) for arg in _expand_pools(term.arg)]
    if isinstance(term, _Binary):
        return [_Binary(term.op, l, r) for l in _expand_pools(term.left) for r in _expand_pools(term.right)]
    return [term]


# --- evaluating terms -------------------------------------------------------------------------


class _Unbound(Exception):
    """A term was evaluated before all its variables were bound."""


class _Unsupported(Exception):
    """A term or literal that this module cannot evaluate."""


def _is_ground(term: _Term, bindings: dict) -> bool:
    return all(name in bindings for name in term.vars)


def _wrap(number: int) -> int:
    """clingo 5 computes with 32-bit integers that wrap around."""
    return (number + 2**31) % 2**32 - 2**31


def _divide(a: int, b: int) -> int:
    """Integer division rounding toward zero, as C and clingo 5 do."""
    quotient = abs(a) // abs(b)
    return quotient if (a >= 0) == (b > 0) else -quotient


def _arithmetic(op: BinaryOperator, a: int, b: int) -> int | None:
    """``a op b`` as clingo 5 computes it, or None where it is undefined."""
    if op == BinaryOperator.Plus:
        result = a + b
    elif op == BinaryOperator.Minus:
        result = a - b
    elif op == BinaryOperator.Multiplication:
        result = a * b
    elif op in (BinaryOperator.Division, BinaryOperator.Modulo):
        if b == 0:
            return None
        result = _divide(a, b) if op == BinaryOperator.Division else a - b * _divide(a, b)
    elif op == BinaryOperator.Power:
        if b < 0:
            return None if a == 0 else 0
        result = pow(a, b, 2**32)
    elif op == BinaryOperator.And:
        result = a & b
    elif op == BinaryOperator.Or:
        result = a | b
    elif op == BinaryOperator.XOr:
        result = a ^ b
    else:
        return None
    return _wrap(result)


def _unary(op: UnaryOperator, value: clingo.Symbol) -> clingo.Symbol | None:
    """``-v``, ``~v`` or ``|v|``, or None where undefined; ``-`` of a function is classical
    negation."""
    if value.type == clingo.SymbolType.Number:
        n = value.number
        result = {UnaryOperator.Minus: -n, UnaryOperator.Negation: ~n, UnaryOperator.Absolute: abs(n)}.get(op)
        return None if result is None else clingo.Number(_wrap(result))
    if op == UnaryOperator.Minus and value.type == clingo.SymbolType.Function and value.name:
        return clingo.Function(value.name, value.arguments, not value.positive)
    return None


def _values(term: _Term, bindings: dict) -> list[clingo.Symbol]:
    """Every value of a term under the bindings: one, several (pools and intervals) or none
    (an undefined operation). Raises :class:`_Unbound` for an unbound variable."""
    if isinstance(term, _Var):
        if term.name not in bindings:
            raise _Unbound(term.name)
        return [bindings[term.name]]
    if isinstance(term, _Const):
        return [term.symbol]
    if isinstance(term, _Fun):
        return [clingo.Function(term.name, list(args), term.positive)
                for args in itertools.product(*(_values(arg, bindings) for arg in term.args))]
    if isinstance(term, _Pool):
        return [value for alt in term.alternatives for value in _values(alt, bindings)]
    if isinstance(term, _Interval):
        return [clingo.Number(n) for lo in _numbers(term.low, bindings) for hi in _numbers(term.high, bindings)
                for n in range(lo, hi + 1)]
    if isinstance(term, _Unary):
        return [result for value in _values(term.arg, bindings) if (result := _unary(term.op, value)) is not None]
    if isinstance(term, _Binary):
        return [clingo.Number(result) for a in _numbers(term.left, bindings) for b in _numbers(term.right, bindings)
                if (result := _arithmetic(term.op, a, b)) is not None]
    raise _Unsupported(term.text)


def _numbers(term: _Term, bindings: dict) -> list[int]:
    return [value.number for value in _values(term, bindings) if value.type == clingo.SymbolType.Number]


def _unify(term: _Term, symbol: clingo.Symbol, bindings: dict) -> Iterator[tuple[dict, tuple]]:
    """Match a term against a ground symbol: yield ``(bindings, postponed)`` for every way the
    term can equal the symbol. ``postponed`` lists ``(term, symbol)`` pairs whose terms are
    arithmetic over still unbound variables: they must be checked once the body bound them."""
    if isinstance(term, _Var):
        if term.name == "_":
            yield bindings, ()
        elif term.name not in bindings:
            yield {**bindings, term.name: symbol}, ()
        elif bindings[term.name] == symbol:
            yield bindings, ()
    elif isinstance(term, _Const):
        if term.symbol == symbol:
            yield bindings, ()
    elif isinstance(term, _Fun):
        key = _key(symbol)
        if key is not None and key == (term.name, len(term.args), term.positive):
            yield from _unify_all(term.args, _arguments(symbol), 0, bindings, ())
    elif isinstance(term, _Pool):
        for alternative in term.alternatives:
            yield from _unify(alternative, symbol, bindings)
    elif _is_ground(term, bindings):
        if symbol in _values(term, bindings):
            yield bindings, ()
    else:
        yield bindings, ((term, symbol),)


def _unify_all(terms: tuple, symbols: tuple, index: int, bindings: dict, postponed: tuple):
    if index == len(terms):
        yield bindings, postponed
        return
    for next_bindings, more in _unify(terms[index], symbols[index], bindings):
        yield from _unify_all(terms, symbols, index + 1, next_bindings, postponed + more)


def _is_pattern(term: _Term, bindings: dict) -> bool:
    """Can the term be unified without evaluating arithmetic over unbound variables?"""
    if isinstance(term, (_Var, _Const)):
        return True
    if isinstance(term, _Fun):
        return all(_is_pattern(arg, bindings) for arg in term.args)
    if isinstance(term, _Pool):
        return all(_is_pattern(alt, bindings) for alt in term.alternatives)
    return _is_ground(term, bindings)


# --- rendering terms and conditions -----------------------------------------------------------

_BINARY_TEXT = {BinaryOperator.XOr: "^", BinaryOperator.Or: "?", BinaryOperator.And: "&", BinaryOperator.Plus: "+",
                BinaryOperator.Minus: "-", BinaryOperator.Multiplication: "*", BinaryOperator.Division: "/",
                BinaryOperator.Modulo: "\\", BinaryOperator.Power: "**"}
#: Binding strength of clingo's operators (its grammar: ^ < ? < & < + - < * / \ < **).
_PRECEDENCE = {BinaryOperator.XOr: 1, BinaryOperator.Or: 2, BinaryOperator.And: 3, BinaryOperator.Plus: 4,
               BinaryOperator.Minus: 4, BinaryOperator.Multiplication: 5, BinaryOperator.Division: 5,
               BinaryOperator.Modulo: 5, BinaryOperator.Power: 6}
_COMPARISON_TEXT = {ComparisonOperator.GreaterThan: ">", ComparisonOperator.LessThan: "<",
                    ComparisonOperator.LessEqual: "<=", ComparisonOperator.GreaterEqual: ">=",
                    ComparisonOperator.NotEqual: "!=", ComparisonOperator.Equal: "="}
_COMPARE = {ComparisonOperator.GreaterThan: operator.gt, ComparisonOperator.LessThan: operator.lt,
            ComparisonOperator.LessEqual: operator.le, ComparisonOperator.GreaterEqual: operator.ge,
            ComparisonOperator.NotEqual: operator.ne, ComparisonOperator.Equal: operator.eq}


def _value_text(value: clingo.Symbol, quantity: Quantity | None) -> str:
    """A value as a person reads it: a number in its unit where its quantity is known."""
    if quantity is not None and value.type == clingo.SymbolType.Number:
        return quantity.text(value.number)
    return str(value)


def _render(term: _Term, bindings: dict, quantities: dict | None = None) -> str:
    """A term as written in a rule file, its bound variables replaced by their values (in
    their units, where ``quantities`` says what a variable measures)."""
    if isinstance(term, _Var):
        if term.name not in bindings:
            return term.name
        return _value_text(bindings[term.name], quantities.get(term.name) if quantities else None)
    if isinstance(term, _Const):
        return str(term.symbol)
    if isinstance(term, _Fun):
        args = ",".join(_render(arg, bindings, quantities) for arg in term.args)
        sign = "" if term.positive else "-"
        if not term.name:
            return f"({args}{',' if len(term.args) == 1 else ''})"
        return f"{sign}{term.name}({args})" if term.args else f"{sign}{term.name}"
    if isinstance(term, _Pool):
        return "(" + ";".join(_render(alt, bindings, quantities) for alt in term.alternatives) + ")"
    if isinstance(term, _Interval):
        return f"{_render(term.low, bindings, quantities)}..{_render(term.high, bindings, quantities)}"
    if isinstance(term, _Unary):
        inner = _render(term.arg, bindings, quantities)
        if term.op == UnaryOperator.Absolute:
            return f"|{inner}|"
        if isinstance(term.arg, _Binary) or inner.startswith("-"):
            inner = f"({inner})"
        return ("-" if term.op == UnaryOperator.Minus else "~") + inner
    if isinstance(term, _Binary):
        return f"{_operand(term.left, term.op, bindings, False, quantities)}{_BINARY_TEXT[term.op]}" \
               f"{_operand(term.right, term.op, bindings, True, quantities)}"
    return term.text


def _operand(term: _Term, parent: BinaryOperator, bindings: dict, right: bool, quantities: dict | None = None) -> str:
    """An operand of a binary operation, parenthesised where clingo's precedence needs it."""
    text = _render(term, bindings, quantities)
    if isinstance(term, _Binary):
        inner, outer = _PRECEDENCE[term.op], _PRECEDENCE[parent]
        left_assoc = parent != BinaryOperator.Power
        if inner < outer or (inner == outer and right == left_assoc):
            return f"({text})"
    elif right and text.startswith("-"):
        return f"({text})"
    return text


def _comparison_text(operands, ops, values, bindings: dict, quantities: dict | None = None) -> str:
    """``14000 >= 10000``; with arithmetic, also its value: ``14000 < 22000+1000 [14000 < 23000]``
    (with ``quantities``: ``14 in < 22 in+1000 [14 in < 23 in]``; ``values`` None: as written)."""
    def chain(parts):
        return " ".join(itertools.chain.from_iterable(
            ((part,) if i == 0 else (_COMPARISON_TEXT[ops[i - 1]], part)) for i, part in enumerate(parts)))

    text = chain([_render(term, bindings, quantities) for term in operands])
    if values is None:
        return text
    evaluated = chain([_value_text(value, _quantity(term, quantities) if quantities else None)
                       for term, value in zip(operands, values)])
    if evaluated != text and not (len(ops) == 1 and ops[0] == ComparisonOperator.Equal):
        text += f" [{evaluated}]"
    return text


def _quantity(term: _Term, quantities: dict) -> Quantity | None:
    """What a term measures, from what its variables measure (engine/quantities.py)."""
    if isinstance(term, _Var):
        return quantities.get(term.name)
    if isinstance(term, _Const):
        return literal(term.symbol.number) if term.symbol.type == clingo.SymbolType.Number else None
    if isinstance(term, _Unary) and term.op != UnaryOperator.Negation:
        return _quantity(term.arg, quantities)
    if isinstance(term, _Binary):
        left, right = _quantity(term.left, quantities), _quantity(term.right, quantities)
        if term.op in (BinaryOperator.Plus, BinaryOperator.Minus):
            return sum_of(left, right)
        if left is None or right is None:
            return None
        if term.op == BinaryOperator.Multiplication:
            return left.times(right)
        if term.op == BinaryOperator.Division:
            return left.divided_by(right)
    return None


@dataclass(frozen=True)
class _Note:
    """A condition of a rule instance, shown once the instance's quantities are known."""

    render: Callable[[dict | None], str]
    absent: "_Fun | None" = None  # a negated atom that is missing, instantiated


def _text_note(text: str) -> _Note:
    return _Note(lambda quantities: text)


# --- literals: each knows when it can be evaluated and how -------------------------------------
#
# readiness(bindings) is None when the literal cannot be evaluated yet, else a sort key: tests
# (0) before bindings (1) before matching atoms of the model (2, fewest unbound arguments
# first). solve(bindings, explainer, avoid) yields (bindings, note, postponed): the note is the
# matched atom of a positive literal, else the condition's text (None: not shown).

_TEST, _BIND, _MATCH = 0, 1, 2


class _Literal:
    unsupported: str | None = None
    text: str = ""

    def variables(self) -> frozenset:
        return frozenset()


class _Positive(_Literal):
    """A positive body atom: matched against the model; becomes a child of the node."""

    def __init__(self, term: _Term):
        self.alternatives = list(term.alternatives) if isinstance(term, _Pool) else [term]
        self.term = term
        if not all(isinstance(alt, _Fun) and alt.name for alt in self.alternatives):
            self.unsupported = f"atom {_render(term, {})} is not a predicate"

    def variables(self):
        return self.term.vars - {"_"}

    def readiness(self, bindings):
        if self.unsupported:
            return None
        return (_MATCH, min(sum(not _is_ground(arg, bindings) for arg in alt.args) for alt in self.alternatives))

    def solve(self, bindings, explainer, avoid):
        for alternative in self.alternatives:
            for symbol in explainer.model.candidates(alternative, bindings):
                if avoid is not None and symbol in avoid:
                    continue
                for next_bindings, postponed in _unify(alternative, symbol, bindings):
                    yield next_bindings, symbol, postponed


class _Negative(_Literal):
    """``not p(X)`` (absent from the model) or ``not not p(X)`` (present)."""

    def __init__(self, term: _Term, double: bool):
        self.term, self.double = term, double
        self.alternatives = _expand_pools(term)  # a pool here stands for alternative rules
        if not all(isinstance(alt, _Fun) and alt.name for alt in self.alternatives):
            self.unsupported = f"atom {_render(term, {})} is not a predicate"

    def variables(self):
        return self.term.vars - {"_"}

    def readiness(self, bindings):
        if self.unsupported or not all(name in bindings for name in self.variables()):
            return None
        return (_TEST, 0)

    def solve(self, bindings, explainer, avoid):
        for alternative in self.alternatives:
            present = any(True for symbol in explainer.model.candidates(alternative, bindings)
                          for _ in _unify(alternative, symbol, bindings))
            if present == self.double:
                prefix = "not not " if self.double else "not "
                yield bindings, _Note(lambda q, alt=alternative, b=bindings: prefix + _render(alt, b, q),
                                      None if self.double else _ground_part(alternative, bindings)), ()
                return


class _Comparison(_Literal):
    """``A >= T``, ``1 < X < 5``; ``X = term`` (or ``Scene = scene(O, Or, S, _)``) binds the
    side that is not ground yet. A pool in an operand stands for alternative rules."""

    def __init__(self, operands: list[_Term], ops: list[ComparisonOperator], negated: bool):
        self.operands, self.ops, self.negated = operands, ops, negated
        self.alternatives = list(itertools.product(*map(_expand_pools, operands)))

    def variables(self):
        return frozenset().union(*(term.vars for term in self.operands)) - {"_"}

    def _binding_sides(self, operands, bindings):
        """(ground side, pattern side) of an ``=`` that can bind, else None."""
        if self.negated or len(self.ops) != 1 or self.ops[0] != ComparisonOperator.Equal:
            return None
        left, right = operands
        for ground, pattern in ((left, right), (right, left)):
            if _is_ground(ground, bindings) and _is_pattern(pattern, bindings):
                return ground, pattern
        return None

    def readiness(self, bindings):
        if all(_is_ground(term, bindings) for term in self.operands):
            return (_TEST, 0)
        return (_BIND, 0) if self._binding_sides(self.operands, bindings) else None

    def solve(self, bindings, explainer, avoid):
        if all(_is_ground(term, bindings) for term in self.operands):
            for operands in self.alternatives:
                for values in itertools.product(*(_values(term, bindings) for term in operands)):
                    holds = all(_COMPARE[op](values[i], values[i + 1]) for i, op in enumerate(self.ops))
                    if holds != self.negated:
                        prefix = "not " if self.negated else ""
                        yield bindings, _Note(lambda q, o=operands, v=values, b=bindings:
                                              prefix + _comparison_text(o, self.ops, v, b, q)), ()
                        return
            return
        for operands in self.alternatives:
            sides = self._binding_sides(operands, bindings)
            if sides is None:  # this alternative of a pool binds nothing: it cannot be evaluated
                continue
            ground, pattern = sides
            for value in _values(ground, bindings):
                for next_bindings, postponed in _unify(pattern, value, bindings):
                    yield next_bindings, _Note(lambda q, o=operands, v=(value, value), b=next_bindings:
                                               _comparison_text(o, self.ops, v, b, q)), postponed


class _Check(_Literal):
    """A postponed head argument (or body argument) computed by arithmetic: once its
    variables are bound, its value must be the matched symbol. Not shown."""

    def __init__(self, term: _Term, symbol: clingo.Symbol):
        self.term, self.symbol = term, symbol

    def readiness(self, bindings):
        return (_TEST, 0) if _is_ground(self.term, bindings) else None

    def solve(self, bindings, explainer, avoid):
        if self.symbol in _values(self.term, bindings):
            yield bindings, None, ()


class _Aggregate(_Literal):
    """``N = #count { P : handle(O, P) }``, ``Lo = #max { B; Low }``: evaluated over the model
    (a set aggregate ``{ l : c }`` counts like ``#count``); a guard ``X = ...`` with X unbound
    binds X."""

    def __init__(self, function, elements, left, right, negated: bool, text: str):
        # elements: [(terms, condition literals)]; left/right: (op, term) or None
        self.function, self.elements, self.left, self.right = function, elements, left, right
        self.negated, self.text = negated, text
        self.local_vars = frozenset().union(*(term.vars for terms, condition in elements for term in terms),
                                            *(lit.variables() for terms, condition in elements for lit in condition))
        self.global_vars = frozenset()  # set by _set_global_vars once the whole rule is known
        self.unsupported = next((lit.unsupported for terms, condition in elements for lit in condition
                                 if lit.unsupported), None)

    def variables(self):
        guards = [guard[1].vars for guard in (self.left, self.right) if guard]
        return (self.global_vars | frozenset().union(*guards)) - {"_"}

    def _binding_guard(self, bindings):
        if self.negated:
            return None
        for guard in (self.left, self.right):
            if guard and guard[0] == ComparisonOperator.Equal and not _is_ground(guard[1], bindings) \
                    and _is_pattern(guard[1], bindings):
                return guard
        return None

    def readiness(self, bindings):
        if self.unsupported or not all(name in bindings for name in self.global_vars):
            return None
        guards = [guard for guard in (self.left, self.right) if guard]
        if all(_is_ground(term, bindings) for _, term in guards):
            return (_TEST, 0)
        binding = self._binding_guard(bindings)
        if binding and all(_is_ground(guard[1], bindings) for guard in guards if guard is not binding):
            return (_BIND, 0)
        return None

    def value(self, bindings, explainer) -> clingo.Symbol:
        """The aggregate's value over the model."""
        tuples = set()
        for terms, condition in self.elements:
            for solution, _ in explainer.solve(condition, bindings, None):
                for values in itertools.product(*(_values(term, solution) for term in terms)):
                    tuples.add(values)
        weights = [values[0] for values in tuples if values]
        if self.function == AggregateFunction.Count:
            return clingo.Number(len(tuples))
        if self.function in (AggregateFunction.Sum, AggregateFunction.SumPlus):
            numbers = [w.number for w in weights if w.type == clingo.SymbolType.Number]
            if self.function == AggregateFunction.SumPlus:
                numbers = [n for n in numbers if n > 0]
            return clingo.Number(_wrap(sum(numbers)))
        if self.function == AggregateFunction.Max:
            return max(weights, default=clingo.Infimum)
        return min(weights, default=clingo.Supremum)

    def solve(self, bindings, explainer, avoid):
        binding = self._binding_guard(bindings)
        try:
            value = self.value(bindings, explainer)
        except _Unsupported:
            if binding is None:  # its guards are bound (e.g. by the head): take them on trust
                yield bindings, _text_note(f"{self.text} [not checked]"), ()
            return
        instances = _unify(binding[1], value, bindings) if binding else [(bindings, ())]
        for candidate, postponed in instances:
            holds = all(_COMPARE[op](left, right) for op, left, right in self._guard_pairs(value, candidate))
            if holds != self.negated:
                yield candidate, _text_note(f"{self.text} [= {value}]"), postponed
                return

    def _guard_pairs(self, value, bindings):
        if self.left:
            for guard_value in _values(self.left[1], bindings):
                yield self.left[0], guard_value, value
        if self.right:
            for guard_value in _values(self.right[1], bindings):
                yield self.right[0], value, guard_value


class _Conditional(_Literal):
    """``p(X) : q(X)`` in a body: for every instance of the condition, the literal holds."""

    def __init__(self, literal: _Literal, condition: list, text: str):
        self.literal, self.condition, self.text = literal, condition, text
        self.local_vars = literal.variables() | frozenset().union(*(lit.variables() for lit in condition))
        self.global_vars = frozenset()
        self.unsupported = literal.unsupported or next((lit.unsupported for lit in condition if lit.unsupported), None)

    def variables(self):
        return self.global_vars

    def readiness(self, bindings):
        if self.unsupported or not all(name in bindings for name in self.global_vars):
            return None
        return (_TEST, 0)

    def solve(self, bindings, explainer, avoid):
        for solution, _ in explainer.solve(self.condition, bindings, None):
            if next(explainer.solve([self.literal], solution, None), None) is None:
                return
        yield bindings, _text_note(self.text), ()


class _Constant(_Literal):
    """``#true``, ``#false``, or a fixed text shown as a condition (a choice head)."""

    def __init__(self, holds: bool, text: str | None = None):
        self.holds, self.text = holds, text

    def readiness(self, bindings):
        return (_TEST, 0)

    def solve(self, bindings, explainer, avoid):
        if self.holds:
            yield bindings, (_text_note(self.text) if self.text is not None else None), ()


class _Unknown(_Literal):
    """A body element this module cannot evaluate (e.g. a theory atom): the rule never applies."""

    def __init__(self, text: str, reason: str):
        self.text, self.unsupported = text, reason

    def readiness(self, bindings):
        return None


# --- compiling rules --------------------------------------------------------------------------


def _literal(node) -> _Literal:
    """Copy a body literal (or a condition's literal)."""
    if node.ast_type == ASTType.ConditionalLiteral:
        return _Conditional(_literal(node.literal), [_literal(lit) for lit in node.condition], str(node))
    if node.ast_type != ASTType.Literal:
        return _Unknown(str(node), f"body element {node} ({node.ast_type.name})")
    atom, sign = node.atom, node.sign
    kind = atom.ast_type
    if kind == ASTType.SymbolicAtom:
        term = _term(atom.symbol)
        return _Positive(term) if sign == Sign.NoSign else _Negative(term, sign == Sign.DoubleNegation)
    if kind == ASTType.Comparison:
        operands = [_term(atom.term)] + [_term(guard.term) for guard in atom.guards]
        return _Comparison(operands, [guard.comparison for guard in atom.guards], sign == Sign.Negation)
    if kind == ASTType.BooleanConstant:
        return _Constant(bool(atom.value) != (sign == Sign.Negation))
    if kind in (ASTType.BodyAggregate, ASTType.Aggregate):
        if kind == ASTType.BodyAggregate:
            function = atom.function
            elements = [([_term(t) for t in element.terms], [_literal(lit) for lit in element.condition])
                        for element in atom.elements]
        else:  # a set aggregate { l : c } counts the literals that hold
            function = AggregateFunction.Count
            elements = [([_term(element.literal.atom.symbol)] if element.literal.ast_type == ASTType.Literal
                         and element.literal.atom.ast_type == ASTType.SymbolicAtom else [],
                         [_literal(lit) for lit in element.condition] + [_literal(element.literal)])
                        for element in atom.elements]
        guard = lambda g: (g.comparison, _term(g.term)) if g is not None else None  # noqa: E731
        return _Aggregate(function, elements, guard(atom.left_guard), guard(atom.right_guard),
                          sign == Sign.Negation, str(node))
    return _Unknown(str(node), f"body literal {node} ({kind.name})")


def _term_problems(term: _Term) -> list[str]:
    if isinstance(term, _Opaque):
        return [f"term {term.text} cannot be evaluated"]
    children = {_Fun: lambda t: t.args, _Pool: lambda t: t.alternatives, _Interval: lambda t: (t.low, t.high),
                _Unary: lambda t: (t.arg,), _Binary: lambda t: (t.left, t.right)}.get(type(term))
    return [problem for child in (children(term) if children else ()) for problem in _term_problems(child)]


@dataclass
class _Rule:
    """One way a statement derives atoms: a head pattern (its alternatives) and a body."""

    heads: list[_Term]
    body: list[_Literal]
    filename: str
    line: int
    unsupported: list[str]

    @property
    def location(self) -> str:
        return f"{self.filename}:{self.line}"


def _head_literals(head) -> list[tuple[object, list]]:
    """(symbolic atom AST, condition literals ASTs) for each atom a head can derive."""
    if head.ast_type == ASTType.Literal:
        if head.sign == Sign.NoSign and head.atom.ast_type == ASTType.SymbolicAtom:
            return [(head.atom, [])]
        return []
    if head.ast_type in (ASTType.Aggregate, ASTType.Disjunction):
        return [(element.literal.atom, list(element.condition)) for element in head.elements
                if element.literal.ast_type == ASTType.Literal and element.literal.sign == Sign.NoSign
                and element.literal.atom.ast_type == ASTType.SymbolicAtom]
    return []


def _unsupported_head(head) -> str | None:
    if head.ast_type in (ASTType.HeadAggregate, ASTType.TheoryAtom):
        return f"head {head} ({head.ast_type.name})"
    return None


def _compile_rule(statement) -> list[_Rule]:
    """The rules of one statement: one per atom its head can derive (a choice or disjunctive
    head gives one per element, its condition joining the body)."""
    head = statement.head
    begin = statement.location.begin
    body = [_literal(node) for node in statement.body]
    rules = []
    for atom, condition in _head_literals(head):
        literals = list(body)
        if head.ast_type != ASTType.Literal:
            word = "choice" if head.ast_type == ASTType.Aggregate else "disjunction"
            literals.insert(0, _Constant(True, f"{word} {head}"))
        literals += [_literal(lit) for lit in condition]
        head_term = _term(atom.symbol)
        heads = list(head_term.alternatives) if isinstance(head_term, _Pool) else [head_term]
        _set_global_vars(heads, literals)
        problems = [lit.unsupported for lit in literals if lit.unsupported]
        problems += [problem for h in heads for problem in _term_problems(h)]
        rules.append(_Rule(heads, literals, begin.filename, begin.line, problems))
    return rules


def _set_global_vars(heads: list[_Term], literals: list[_Literal]) -> None:
    """The variables of an aggregate or conditional literal that also occur outside it."""
    for literal in literals:
        if isinstance(literal, (_Aggregate, _Conditional)):
            outside = frozenset().union(*(h.vars for h in heads),
                                        *(_all_variables(other) for other in literals if other is not literal))
            literal.global_vars = (literal.local_vars & outside) - {"_"}


def _all_variables(literal: _Literal) -> frozenset:
    return literal.variables() | getattr(literal, "local_vars", frozenset())


def _head_keys(statement) -> set[tuple[str, int, bool]]:
    """(name, arity, positive) of the atoms a rule's head can derive, read off the AST."""
    keys = set()
    for atom, _ in _head_literals(statement.head):
        stack = [atom.symbol]
        while stack:
            node = stack.pop()
            if node.ast_type == ASTType.Pool:
                stack.extend(node.arguments)
            elif node.ast_type == ASTType.Function and not node.external:
                keys.add((node.name, len(node.arguments), True))
            elif node.ast_type == ASTType.UnaryOperation and node.argument.ast_type == ASTType.Function:
                keys.add((node.argument.name, len(node.argument.arguments), False))
    return keys


class _Program:
    """The rules of a list of statements, indexed by the predicates their heads derive and
    compiled on first use."""

    def __init__(self, statements: list):
        self.statements = list(statements)
        self._by_key: dict[tuple, list[int]] = defaultdict(list)
        for index, statement in enumerate(self.statements):
            if statement.ast_type == ASTType.Rule:
                for key in _head_keys(statement):
                    self._by_key[key].append(index)
        self._compiled: dict[int, list[_Rule]] = {}

    def compiled(self, index: int) -> list[_Rule]:
        if index not in self._compiled:
            self._compiled[index] = _compile_rule(self.statements[index])
        return self._compiled[index]

    def rules_for(self, key: tuple) -> list[_Rule]:
        """The rules whose head can derive atoms of ``key``, in file order."""
        return [rule for index in self._by_key.get(key, ()) for rule in self.compiled(index)]

    def derives(self, key: tuple) -> bool:
        return key in self._by_key


#: Compiled programs, by the identities of their statements (the engine reuses one list).
_PROGRAMS: dict[tuple[int, ...], _Program] = {}


def _program(statements: list) -> _Program:
    key = tuple(map(id, statements))
    program = _PROGRAMS.get(key)
    if program is None:
        if len(_PROGRAMS) >= 4:
            _PROGRAMS.pop(next(iter(_PROGRAMS)))
        program = _PROGRAMS[key] = _Program(statements)  # it holds the statements, so ids stay theirs
    return program


# --- the model --------------------------------------------------------------------------------


@lru_cache(maxsize=1 << 16)
def _arguments(symbol: clingo.Symbol) -> tuple[clingo.Symbol, ...]:
    """A function symbol's arguments, remembered (as :func:`_key`)."""
    return tuple(symbol.arguments)


@lru_cache(maxsize=1 << 16)
def _key(symbol: clingo.Symbol) -> tuple[str, int, bool] | None:
    """An atom's predicate (name, arity, sign); None for a number or string. Remembered: each
    of the four reads is a call into clingo (the arguments a list built each time), and the
    same atoms are asked for again and again (a scene's explanations ask for 76,000)."""
    if symbol.type != clingo.SymbolType.Function:
        return None
    return symbol.name, len(_arguments(symbol)), symbol.positive


class _Model:
    """The atoms of an answer set, indexed by predicate and, on demand, by argument value."""

    def __init__(self, atoms: Iterable[clingo.Symbol]):
        self.atoms = atoms if isinstance(atoms, (set, frozenset)) else frozenset(atoms)
        self._by_key: dict[tuple, list[clingo.Symbol]] = defaultdict(list)
        for atom in sorted(self.atoms):  # in clingo's order: the first instance found does not depend on hashing
            key = _key(atom)
            if key:
                self._by_key[key].append(atom)
        self._by_argument: dict[tuple, dict[clingo.Symbol, list[clingo.Symbol]]] = {}

    def candidates(self, pattern: _Fun, bindings: dict) -> list[clingo.Symbol]:
        """The atoms of the model that may unify with a predicate pattern."""
        if _is_ground(pattern, bindings):
            try:
                return [value for value in _values(pattern, bindings) if value in self.atoms]
            except _Unsupported:
                pass
        key = (pattern.name, len(pattern.args), pattern.positive)
        for position, arg in enumerate(pattern.args):
            value = arg.symbol if isinstance(arg, _Const) else bindings.get(arg.name) if isinstance(arg, _Var) else None
            if value is not None:
                return self._argument_index(key, position).get(value, [])
        return self._by_key.get(key, [])

    def _argument_index(self, key: tuple, position: int) -> dict:
        index = self._by_argument.get((key, position))
        if index is None:
            index = defaultdict(list)
            for atom in self._by_key.get(key, ()):
                index[atom.arguments[position]].append(atom)
            self._by_argument[(key, position)] = index
        return index


# --- building the tree ------------------------------------------------------------------------


class _Explainer:
    """Explains atoms of one model with one program; remembers the subtrees it built."""

    #: How many rule instances one explanation may try in all while looking for a tree
    #: without cycle nodes (only recursive programs need more than one per atom).
    BUDGET = 2000

    def __init__(self, program: _Program, model: _Model, labels: dict, max_depth: int,
                 fact_quantities: Callable[[clingo.Symbol], tuple] | None = None):
        self.program, self.model, self.labels, self.max_depth = program, model, labels, max_depth
        self.fact_quantities = fact_quantities
        self._memo: dict[tuple[clingo.Symbol, int], Derivation] = {}
        self._budget = self.BUDGET

    def reset_budget(self) -> None:
        """A new explanation: the whole budget again (the subtrees built are kept)."""
        self._budget = self.BUDGET

    def explain(self, atom: clingo.Symbol, depth: int, path: frozenset) -> tuple[Derivation, bool]:
        """The derivation of ``atom`` and whether it contains a cycle node.

        Instances whose body avoids the atoms on ``path`` are tried first; if the tree of an
        instance still has a cycle node, the next instance is tried (within the budget), and
        failing all, the first tree found is kept."""
        if atom in path:
            return Derivation(atom, "cycle", None, None, (), ()), True
        key = _key(atom)
        if key is None or not self.program.derives(key):
            return self._fact(atom), False
        if depth >= self.max_depth:
            return Derivation(atom, "depth", None, None, (), ()), False
        if (atom, depth) in self._memo:
            return self._memo[(atom, depth)], False
        path = path | {atom}
        first = None
        for rule, children, notes, matched in itertools.chain(self._instances(atom, key, path),
                                                              self._instances(atom, key, None)):
            self._budget -= 1
            explained = [self.explain(child, depth + 1, path) for child in children]
            nodes = tuple(child for child, _ in explained)
            quantities = self._variable_quantities(rule, matched, nodes) if self.fact_quantities else None
            head = next((h for h in rule.heads if isinstance(h, _Fun) and h.name == atom.name
                         and len(h.args) == len(atom.arguments)), None)
            node = Derivation(atom, "rule", rule.location, self.labels.get((_resolved(rule.filename), rule.line)),
                              nodes, tuple(note.render(quantities) for note in notes),
                              tuple(_quantity(arg, quantities) for arg in head.args) if quantities is not None and head else (),
                              tuple(_render(note.absent, {}) if note.absent else None
                                    for note in notes))
            if not any(cycle for _, cycle in explained):
                self._memo[(atom, depth)] = node
                return node, False
            first = first or node
            if self._budget <= 0:
                break
        if first is None:
            return self._fact(atom), False  # no rule instance: an input fact (or a rule we cannot read)
        return first, True

    def _fact(self, atom: clingo.Symbol) -> Derivation:
        if atom not in self.model.atoms:
            raise ValueError(f"{atom} does not hold in this answer set")
        quantities = tuple(self.fact_quantities(atom)) if self.fact_quantities else ()
        return Derivation(atom, "fact", None, None, (), (), quantities)

    def _instances(self, atom, key, avoid) -> Iterator[tuple[_Rule, list, list, list]]:
        """The rule instances deriving ``atom``, rules in file order: (rule, body atoms,
        condition notes, the positive literals with the atoms they matched)."""
        for rule in self.program.rules_for(key):
            for head in rule.heads:
                for bindings, postponed in _unify(head, atom, {}):
                    literals = rule.body + [_Check(term, symbol) for term, symbol in postponed]
                    for _, notes in self.solve(literals, bindings, avoid):
                        positive = [(lit, notes[i]) for i, lit in enumerate(rule.body) if isinstance(lit, _Positive)]
                        conditions = [notes[i] for i, lit in enumerate(rule.body)
                                      if not isinstance(lit, _Positive) and notes.get(i)]
                        yield rule, [symbol for _, symbol in positive], conditions, positive

    @staticmethod
    def _variable_quantities(rule: _Rule, matched: list, children: tuple) -> dict:
        """What each variable of a rule instance measures: the quantity of the argument it
        was matched to in a body atom, or of the term an ``=`` binds it to."""
        quantities: dict = {}
        for (literal, symbol), child in zip(matched, children):
            pattern = next((alt for alt in literal.alternatives if alt.name == symbol.name
                            and len(alt.args) == len(symbol.arguments)), None)
            for arg, quantity in zip(pattern.args if pattern else (), child.quantities):
                if isinstance(arg, _Var) and quantity is not None:
                    quantities.setdefault(arg.name, quantity)
        for _ in range(2):  # a binding may use a variable another binding measures
            for literal in rule.body:
                if isinstance(literal, _Comparison) and literal.ops == [ComparisonOperator.Equal] and not literal.negated:
                    for var, other in ((literal.operands[0], literal.operands[1]), (literal.operands[1], literal.operands[0])):
                        if isinstance(var, _Var) and var.name not in quantities:
                            quantity = _quantity(other, quantities)
                            if quantity is not None:
                                quantities[var.name] = quantity
        return quantities

    def absence(self, pattern: _Fun, depth: int) -> Absence:
        """Why nothing matching ``pattern`` holds (see :func:`explain_absence`)."""
        key = (pattern.name, len(pattern.args), pattern.positive)
        text = _render(pattern, {})
        if not self.program.derives(key):
            first = pattern.args[0] if pattern.args and _is_ground(pattern.args[0], {}) else None
            given = [] if first is None else [str(a) for a in self.model._by_key.get(key, ())
                                                if a.arguments and a.arguments[0] in _values(first, {})]
            return Absence(text, (), tuple(sorted(given)[:5]), False, "input" if key in self.model._by_key else "unknown")
        if depth >= self.max_depth:
            return Absence(text, (), (), True)
        attempts = []
        for rule in self.program.rules_for(key):
            for head in rule.heads:
                for bindings, postponed in _pattern_unify(head, pattern, {}):
                    literals = tuple(rule.body) + tuple(_Check(term, symbol) for term, symbol in postponed)
                    search = _Deepest(self)
                    if search.search(literals, tuple(range(len(literals))), bindings, ()):
                        continue  # an instance holds after all (the pattern matched a head only in part)
                    if search.best is None:
                        continue
                    _, held, index, failing_bindings, kind, failing_literals = search.best
                    literal = failing_literals[index]
                    missing = None
                    if kind == "missing":
                        alternative = literal.alternatives[0]
                        missing = self.absence(_ground_part(alternative, failing_bindings), depth + 1)
                    quantities, held_texts = self._held(rule, held)
                    attempts.append(Attempt(rule.location, self.labels.get((_resolved(rule.filename), rule.line)),
                                            held_texts,
                                            tuple(note if isinstance(note, clingo.Symbol) else None for _, note in held),
                                            _failing_text(literal, failing_bindings, self, quantities), kind, missing))
        return Absence(text, tuple(attempts), (), False, "rules" if attempts else "no_head")

    def _held(self, rule: _Rule, held: tuple) -> tuple[dict | None, tuple[str, ...]]:
        """What the variables of a partial instance measure (as :meth:`_variable_quantities`),
        and its satisfied conditions as text (body atoms with their numbers in units)."""
        if not self.fact_quantities:
            return None, tuple(str(note) if isinstance(note, clingo.Symbol) else note.render(None) for _, note in held)
        matched = [(literal, note) for literal, note in held if isinstance(literal, _Positive)]
        nodes = {symbol: self.explain(symbol, 0, frozenset())[0] if self.program.derives(_key(symbol)) else self._fact(symbol)
                 for _, symbol in matched}
        quantities = self._variable_quantities(rule, matched, tuple(nodes[symbol] for _, symbol in matched))
        return quantities, tuple(_atom_text(note, nodes[note].quantities) if isinstance(note, clingo.Symbol)
                                 else note.render(quantities) for _, note in held)

    def solve(self, literals: list, bindings: dict, avoid) -> Iterator[tuple[dict, dict]]:
        """Every instantiation of a conjunction of literals in the model, as (bindings, notes
        by literal index); positive atoms in ``avoid`` are not used."""
        return self._search(tuple(literals), tuple(range(len(literals))), bindings, {}, avoid)

    def _search(self, literals, todo, bindings, notes, avoid):
        if not todo:
            yield bindings, notes
            return
        best = None
        for index in todo:
            readiness = literals[index].readiness(bindings)
            if readiness is not None and (best is None or readiness < best[0]):
                best = (readiness, index)
                if readiness[0] == _TEST:
                    break
        if best is None:
            return  # nothing left can be evaluated (an unsafe or unsupported body)
        index = best[1]
        rest = tuple(i for i in todo if i != index)
        try:
            for next_bindings, note, postponed in literals[index].solve(bindings, self, avoid):
                more = tuple(_Check(term, symbol) for term, symbol in postponed)
                yield from self._search(literals + more, rest + tuple(range(len(literals), len(literals) + len(more))),
                                        next_bindings, {**notes, index: note}, avoid)
        except _Unsupported:
            return


# --- why an atom does not hold ------------------------------------------------------------------


@dataclass(frozen=True)
class Attempt:
    """One rule whose head could give a missing atom, and how far its body gets.

    Of the rule's instantiations, the one that satisfies the most body conditions (tried in
    body order, a condition waiting until its variables are bound; the first such on ties):
    the conditions it satisfies, then the first one that fails."""

    location: str
    label: str | None
    held: tuple[str, ...]  # the satisfied conditions, in the order tried (body atoms as matched)
    held_atoms: tuple[clingo.Symbol | None, ...]  # the body atom each of ``held`` matched (None: a test)
    failed: str  # the first failing condition, instantiated
    kind: str  # "missing" (an atom not in the model), "present" (a negated atom holds),
    #            "comparison", "aggregate", "unsafe" (cannot be evaluated), "check" (a head's arithmetic)
    missing: "Absence | None"  # for "missing": why that atom does not hold, to the depth bound


@dataclass(frozen=True)
class Absence:
    """Why no atom matching ``atom`` holds: every rule that could give one, and how it fails.
    No rule and no fact: an input fact that was not given (``given`` lists the facts of the
    predicate that were, for the same first argument)."""

    atom: str
    attempts: tuple[Attempt, ...]
    given: tuple[str, ...]
    cut: bool  # the depth bound stopped the explanation here
    #: "rules" (rules could give it: ``attempts``), "no_head" (rules give the predicate, none
    #: this atom), "input" (an input predicate: not given), "unknown" (no rule, no fact of it)
    kind: str = "rules"


def explain_absence(
    atom: "clingo.Symbol | str",
    statements: list,
    atoms: "set[clingo.Symbol] | frozenset",
    labels: dict | None = None,
    max_depth: int = 4,
    quantities: Callable[[clingo.Symbol], tuple] | None = None,
) -> Absence:
    """Explain why ``atom`` (a ground atom, or a pattern such as ``hang_ring(box, flat, _)``)
    is not in the answer set ``atoms``: for each rule whose head could give it, its best
    instantiation and first failing condition; a missing body atom is explained the same
    way, to ``max_depth`` levels. Raises :class:`ValueError` if an atom matching it holds."""
    pattern = parse_atom_pattern(atom)
    model = index_model(atoms)
    if _matches(model, pattern):
        raise ValueError(f"{_render(pattern, {})} holds in this answer set: ask why, not why not")
    explainer = _Explainer(_program(statements), model, _normalised_labels(labels or {}), max_depth, quantities)
    return explainer.absence(pattern, 0)


def parse_atom_pattern(atom: "clingo.Symbol | str") -> "_Fun":
    """An atom as written (variables and ``_`` allowed) as a pattern to match."""
    from clingo.ast import parse_string

    text = str(atom)
    statements: list = []
    try:
        parse_string(f"__pattern :- {text}.", statements.append, logger=lambda code, message: None)
    except RuntimeError:
        raise ValueError(f"{text!r} is not an atom") from None
    body = statements[-1].body if statements and statements[-1].ast_type == ASTType.Rule else []
    if len(body) != 1 or body[0].ast_type != ASTType.Literal or body[0].sign != Sign.NoSign \
            or body[0].atom.ast_type != ASTType.SymbolicAtom:
        raise ValueError(f"{text!r} is not an atom")
    term = _term(body[0].atom.symbol)
    if not isinstance(term, _Fun) or not term.name:
        raise ValueError(f"{text!r} is not an atom")
    return term


def matching_atoms(atom: "clingo.Symbol | str", atoms) -> list[clingo.Symbol]:
    """The atoms of a model that match an atom pattern, in a stable order."""
    return sorted(_matches(index_model(atoms), parse_atom_pattern(atom)))


def _matches(model: "_Model", pattern: "_Fun") -> set[clingo.Symbol]:
    return {symbol for symbol in model.candidates(pattern, {}) if next(_unify(pattern, symbol, {}), None) is not None}


def absence_lines(absence: Absence, indent: str = "", seen: set | None = None) -> list[str]:
    """An absence as indented lines; an atom whose absence was explained above is not again."""
    seen = set() if seen is None else seen
    if absence.atom in seen and (absence.attempts or absence.given):
        return [f"{indent}{absence.atom} does not hold   (see above)"]
    seen.add(absence.atom)
    lines = [f"{indent}{absence.atom} does not hold" + ("   (explained no deeper)" if absence.cut else "")]
    if not absence.cut and not absence.attempts:
        given = f"; given: {', '.join(absence.given)}" if absence.given else ""
        lines.append(f"{indent}  {_ABSENCE_WORDS[absence.kind].format(name=_predicate(absence.atom))}{given}")
    for attempt in absence.attempts:
        where = " ".join(part for part in (attempt.label, _display_location(attempt.location)) if part)
        lines.append(f"{indent}  [{where}] fails at: {attempt.failed}" + _FAILURE_WORDS.get(attempt.kind, ""))
        if attempt.held:
            lines.append(f"{indent}    after: {'; '.join(attempt.held)}")
        if attempt.missing is not None:
            lines.extend(absence_lines(attempt.missing, indent + "    ", seen))
    return lines


def absence_record(absence: Absence) -> dict:
    """An absence as JSON-ready data."""
    return {"atom": absence.atom, "kind": absence.kind, "cut": absence.cut, "given": list(absence.given),
            "attempts": [{"location": a.location, "label": a.label, "held": list(a.held), "failed": a.failed,
                          "kind": a.kind, "missing": absence_record(a.missing) if a.missing else None}
                         for a in absence.attempts]}


_ABSENCE_WORDS = {"input": "not a given fact", "no_head": "no rule's head can give it (rules of {name} give others)",
                  "unknown": "the knowledge base has no rule and no fact of {name}",
                  "rules": "every rule that could give it has no instance"}


def _predicate(atom: str) -> str:
    try:
        pattern = parse_atom_pattern(atom)
    except ValueError:
        return atom
    return f"{pattern.name}/{len(pattern.args)}"


_FAILURE_WORDS = {"present": "   (it holds)", "comparison": "   (false)", "aggregate": "   (false)",
                  "unsafe": "   (cannot be evaluated)", "check": "   (the head's value differs)"}


def _pattern_unify(head: _Term, pattern: _Fun, bindings: dict) -> Iterator[tuple[dict, tuple]]:
    """Unify a rule head with an atom pattern: its ground arguments must match, its variables
    match anything."""
    if not isinstance(head, _Fun) or head.name != pattern.name or len(head.args) != len(pattern.args) \
            or head.positive != pattern.positive:
        return

    def chain(index: int, current: dict, postponed: tuple):
        if index == len(pattern.args):
            yield current, postponed
            return
        arg = pattern.args[index]
        if not _is_ground(arg, {}):
            yield from chain(index + 1, current, postponed)
            return
        for value in _values(arg, {}):
            for next_bindings, more in _unify(head.args[index], value, current):
                yield from chain(index + 1, next_bindings, postponed + more)

    yield from chain(0, bindings, ())


class _Deepest:
    """The best partial instantiation of a body: most conditions satisfied in body order."""

    BUDGET = 5000

    def __init__(self, explainer: "_Explainer"):
        self.explainer = explainer
        self.best: tuple | None = None  # (held count, held notes, failing index, bindings, kind)
        self.budget = self.BUDGET

    def search(self, literals: tuple, todo: tuple, bindings: dict, held: tuple) -> bool:
        """Depth-first; True if the whole body holds (the atom would hold)."""
        self.budget -= 1
        if not todo:
            return True
        index = next((i for i in todo if literals[i].readiness(bindings) is not None), None)
        if index is None:
            self._fail(held, todo[0], bindings, "unsafe", literals)
            return False
        literal = literals[index]
        rest = tuple(i for i in todo if i != index)
        found = False
        try:
            for next_bindings, note, postponed in literal.solve(bindings, self.explainer, None):
                found = True
                more = tuple(_Check(term, symbol) for term, symbol in postponed)
                shown = held + (((literal, note),) if note is not None else ())
                if self.search(literals + more, rest + tuple(range(len(literals), len(literals) + len(more))),
                               next_bindings, shown):
                    return True
                if self.budget <= 0:
                    return False
        except _Unsupported:
            self._fail(held, index, bindings, "unsafe", literals)
            return False
        if not found:
            self._fail(held, index, bindings, self._kind(literal), literals)
        return False

    @staticmethod
    def _kind(literal) -> str:
        return {_Positive: "missing", _Negative: "present", _Comparison: "comparison", _Aggregate: "aggregate",
                _Check: "check"}.get(type(literal), "unsafe")

    def _fail(self, held, index, bindings, kind, literals):
        if self.best is None or len(held) > self.best[0]:
            self.best = (len(held), held, index, bindings, kind, literals)


def _atom_text(atom: clingo.Symbol, quantities: tuple) -> str:
    """An atom with its numbers in units, where the quantities say what its arguments measure."""
    if atom.type != clingo.SymbolType.Function or not atom.arguments:
        return str(atom)
    args = [_value_text(a, quantities[i] if i < len(quantities) else None) for i, a in enumerate(atom.arguments)]
    return f"{'' if atom.positive else '-'}{atom.name}({','.join(args)})"


def _ground_part(term: _Fun, bindings: dict) -> _Fun:
    """A body atom with its bound variables replaced by their values (the rest left variables)."""
    def substitute(t):
        if isinstance(t, _Var) and t.name in bindings:
            return _Const(bindings[t.name])
        if not isinstance(t, (_Var, _Const, _Fun)) and _is_ground(t, bindings):
            try:
                values = _values(t, bindings)
                if len(values) == 1:
                    return _Const(values[0])
            except _Unsupported:
                pass
        if isinstance(t, _Fun):
            return _Fun(t.name, tuple(substitute(a) for a in t.args), t.positive)
        return t
    return substitute(term)


def _failing_text(literal, bindings: dict, explainer: "_Explainer", quantities: dict | None = None) -> str:
    """A failing condition, instantiated as far as its variables are bound."""
    if isinstance(literal, _Positive):
        return " ; ".join(_render(alt, bindings, quantities) for alt in literal.alternatives)
    if isinstance(literal, _Negative):
        return ("not not " if literal.double else "not ") + _render(literal.term, bindings, quantities)
    if isinstance(literal, _Comparison):
        operands = literal.alternatives[0]
        try:
            values = [_values(term, bindings)[0] for term in operands]
        except (_Unbound, _Unsupported, IndexError):
            values = None
        return ("not " if literal.negated else "") + _comparison_text(operands, literal.ops, values, bindings, quantities)
    if isinstance(literal, _Aggregate):
        try:
            return f"{literal.text} [= {literal.value(bindings, explainer)}]"
        except _Unsupported:
            return literal.text
    if isinstance(literal, _Check):
        return f"{_render(literal.term, bindings)} = {literal.symbol}"
    return getattr(literal, "text", "") or type(literal).__name__


# --- small helpers ----------------------------------------------------------------------------


@lru_cache(maxsize=256)
def _resolved(filename: str) -> str:
    try:
        return str(Path(filename).resolve())
    except (OSError, RuntimeError):
        return filename


def _normalised_labels(labels: dict) -> dict[tuple[str, int], str]:
    return {(_resolved(str(path)), int(line)): label for (path, line), label in labels.items()}


def _location(statement) -> str:
    begin = statement.location.begin
    return f"{begin.filename}:{begin.line}"


def _display_location(location: str | None) -> str | None:
    """``file:line`` with the file relative to the working directory when it is below it."""
    if not location:
        return location
    filename, _, line = location.rpartition(":")
    try:
        filename = str(Path(filename).resolve().relative_to(Path.cwd()))
    except (ValueError, OSError):
        pass
    return f"{filename}:{line}"


def _dot_string(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def _dot_id(name: str) -> str:
    return name if name.isidentifier() else _dot_string(name)
