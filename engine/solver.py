"""Driving clingo: every knowledge file is parsed from its file, checked, grounded and solved.

One factory builds every :class:`clingo.Control` with a logger that collects clingo's
messages; a parse or grounding error becomes a :class:`~engine.errors.KBError` listing
them as ``file:line:col: message``. A ``#script`` block is refused unless scripts are
explicitly allowed.
"""

from __future__ import annotations

import functools
import hashlib
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable

import clingo
import clingo.ast

from .errors import KBError
from .interrupts import interrupts_held


#: clingo writes ``file:line:col-endcol:`` (or ``-endline:endcol``); we report ``file:line:col:``.
_LOCATION_RANGE = re.compile(r"^(.+?):(\d+):(\d+)(?:-\d+(?::\d+)?)?:")


@dataclass
class Messages:
    """clingo's messages for one control, in arrival order."""

    errors: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    undefined: list[str] = field(default_factory=list)

    def __call__(self, code: clingo.MessageCode, message: str) -> None:
        text = " ".join(_LOCATION_RANGE.sub(r"\1:\2:\3:", line.strip()) for line in message.strip().splitlines())
        if code == clingo.MessageCode.AtomUndefined:
            self.undefined.append(text)
        elif code in (clingo.MessageCode.RuntimeError, clingo.MessageCode.OperationUndefined):
            (self.errors if code == clingo.MessageCode.RuntimeError else self.warnings).append(text)
        else:
            self.warnings.append(text)


def make_control(arguments: Iterable[str] = ()) -> tuple[clingo.Control, Messages]:
    """A Control whose messages are collected rather than printed. Weak constraints are ignored
    unless a solve asks for optimal models (``Reasoner.enumerate(fewest_clashes=True)``)."""
    messages = Messages()
    control = clingo.Control(["--opt-mode=ignore", *arguments], logger=messages, message_limit=100)
    return control, messages


def _location(stm) -> str:
    begin = stm.location.begin
    return f"{begin.filename}:{begin.line}:{begin.column}"


def parsed_programs(files: list[Path], allow_scripts: bool = False) -> tuple[list, frozenset, frozenset]:
    """:func:`parse_programs` and :func:`program_signatures` of the files, remembered in this
    process while no file's content changes (a time of change can repeat within a tick): the
    statements are only read, and a process that loads the knowledge base again (a test suite,
    a console) need not parse it again."""
    statements, defined, shown = _parsed_versions(allow_scripts, tuple((str(p), _digest(p)) for p in files))
    return list(statements), defined, shown


@functools.lru_cache(maxsize=8)
def _parsed_versions(allow_scripts: bool, files: tuple[tuple[str, str | None], ...]) -> tuple[tuple, frozenset, frozenset]:
    statements = parse_programs([Path(path) for path, _ in files], allow_scripts)
    return (tuple(statements), *program_signatures(statements))


def _digest(path: Path) -> str | None:
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest()
    except OSError:   # parse_programs says so
        return None


def parse_programs(files: list[Path], allow_scripts: bool = False) -> list:
    """Parse knowledge files into AST statements, refusing ``#script`` unless allowed.

    Parsing happens once; the statements can be added to any number of controls.
    """
    statements: list = []
    messages = Messages()
    scripts: list[str] = []

    def add(statement) -> None:
        # Exceptions must not cross clingo's C callback: record the block and refuse afterwards.
        if statement.ast_type == clingo.ast.ASTType.Script and not allow_scripts:
            scripts.append(_location(statement))
            return
        statements.append(statement)

    if allow_scripts:  # the clingo wheel ships Python scripting switched off: --allow-scripts switches it on
        from clingo.script import enable_python

        enable_python()
    for path in files:
        if not path.is_file():
            raise KBError(f"{path}: no such rule file")
        _check_utf8(path)  # clingo's logger cannot pass on a message holding bytes that are not UTF-8
        try:
            with interrupts_held():
                clingo.ast.parse_files([str(path)], add, logger=messages, message_limit=100)
        except RuntimeError:
            raise KBError(_format_errors(messages, f"{path}: parsing failed")) from None
        if scripts:
            raise KBError(f"{scripts[0]}: a #script block runs code; it is refused unless --allow-scripts is given")
    return statements


def _check_utf8(path: Path) -> None:
    """A rule file must be UTF-8 text: else ``file:line:column`` of the first bad byte."""
    data = path.read_bytes()
    try:
        data.decode("utf-8")
    except UnicodeDecodeError as error:
        line = data.count(b"\n", 0, error.start) + 1
        column = error.start - (data.rfind(b"\n", 0, error.start) + 1) + 1
        raise KBError(f"{path}:{line}:{column}: not UTF-8 text (byte 0x{data[error.start]:02x})") from None


Signature = tuple[str, int]


def program_signatures(statements: list) -> tuple[frozenset[Signature], frozenset[Signature]]:
    """The predicates the statements define (in a rule's head, ``#external`` or ``#defined``)
    and those they show (``#show p/n`` and ``#show p(...) : ...``)."""
    defined: set[Signature] = set()
    shown: set[Signature] = set()
    for statement in statements:
        kind = statement.ast_type
        if kind == clingo.ast.ASTType.Rule:
            defined.update(filter(None, (_signature(literal.atom) for literal in _head_literals(statement.head))))
        elif kind == clingo.ast.ASTType.External:
            defined.add(_signature(statement.atom))
        elif kind == clingo.ast.ASTType.Defined:
            defined.add((statement.name, statement.arity))
        elif kind == clingo.ast.ASTType.ShowSignature:
            shown.add((statement.name, statement.arity))
        elif kind == clingo.ast.ASTType.ShowTerm:
            shown.add(_term_signature(statement.term))
    return frozenset(s for s in defined if s), frozenset(s for s in shown if s)


def head_signatures(statement) -> list[Signature]:
    """The predicates a rule statement's head gives (none for other statements)."""
    if statement.ast_type != clingo.ast.ASTType.Rule:
        return []
    return [s for s in (_signature(literal.atom) for literal in _head_literals(statement.head)) if s]


def _head_literals(head):
    kind = head.ast_type
    if kind == clingo.ast.ASTType.Literal:
        yield head
    elif kind in (clingo.ast.ASTType.Disjunction, clingo.ast.ASTType.Aggregate):
        for element in head.elements:
            yield element.literal
    elif kind == clingo.ast.ASTType.HeadAggregate:
        for element in head.elements:
            yield element.condition.literal


def _signature(atom) -> Signature | None:
    if atom.ast_type != clingo.ast.ASTType.SymbolicAtom:
        return None  # #true, #false, a comparison or a theory atom
    return _term_signature(atom.symbol)


def _term_signature(term) -> Signature | None:
    if term.ast_type == clingo.ast.ASTType.UnaryOperation:  # classical negation: -p(X)
        term = term.argument
    if term.ast_type == clingo.ast.ASTType.Function:
        return (term.name, len(term.arguments))
    if term.ast_type == clingo.ast.ASTType.SymbolicTerm and term.symbol.type == clingo.SymbolType.Function:
        return (term.symbol.name, len(term.symbol.arguments))
    return None


def add_statements(control: clingo.Control, statements: list) -> None:
    """Add parsed statements to a control."""
    with interrupts_held(), clingo.ast.ProgramBuilder(control) as builder:
        for statement in statements:
            try:
                builder.add(statement)
            except RuntimeError as error:  # e.g. a #script block this clingo cannot run
                message = str(error).strip().splitlines()[0] if str(error).strip() else "cannot add this statement"
                if not _LOCATION_RANGE.match(message):
                    message = f"{_location(statement)}: error: {message}"
                raise KBError(_LOCATION_RANGE.sub(r"\1:\2:\3:", message)) from None


def ground(control: clingo.Control, messages: Messages, facts: list[clingo.Symbol]) -> None:
    """Add the facts and ground the base program; grounding errors become a KBError."""
    with control.backend() as backend:
        for symbol in facts:
            backend.add_rule([backend.add_atom(symbol)])
    try:
        with interrupts_held():
            control.ground([("base", [])])
    except RuntimeError:
        raise KBError(_format_errors(messages, "grounding stopped because of errors")) from None
    if messages.errors:
        raise KBError(_format_errors(messages, "grounding stopped because of errors"))


def _format_errors(messages: Messages, fallback: str) -> str:
    lines = messages.errors or messages.warnings or [fallback]
    return "\n".join(lines)
