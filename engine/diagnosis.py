"""Why a knowledge base is unsatisfiable: a minimal set of conflicting rules.

Every rule of the knowledge files is guarded by an assumption ``__rule_enabled(I)``; the set of
all rules is unsatisfiable, and it is shrunk by deletion (whole chunks first, then single
rules) to a minimal unsatisfiable set, reported by label (``constraint(4)``, ``rule(28)``) and
``file:line``. A rule whose removal makes the rest satisfiable is part of the conflict.
Facts from descriptors and geometry are not guarded: they are the world, not the theory.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import clingo
import clingo.ast

from .errors import KBError
from .kb import Label, display_path

_GUARD = "__rule_enabled"


@dataclass(frozen=True)
class RuleSite:
    """A rule of a knowledge file: where it is and the label annotating it, if any."""

    path: str
    line: int
    label: str | None

    def describe(self) -> str:
        """``label (file:line)`` or ``an unlabelled rule (file:line)``."""
        return f"{self.label or 'an unlabelled rule'} ({self.path}:{self.line})"


def _guarded(statements: list, guard) -> tuple[list, list]:
    """The statements with the rules ``guard(statement)`` selects guarded, the guard
    externals, and each guarded rule's site."""
    result, sites = [], []
    for statement in statements:
        if statement.ast_type != clingo.ast.ASTType.Rule or not guard(statement):
            result.append(statement)
            continue
        location = statement.location
        index = len(sites)
        sites.append((location.begin.filename, location.begin.line))
        guard_atom = clingo.ast.SymbolicAtom(
            clingo.ast.Function(location, _GUARD, [clingo.ast.SymbolicTerm(location, clingo.Number(index))], False))
        literal = clingo.ast.Literal(location, clingo.ast.Sign.NoSign, guard_atom)
        result.append(statement.update(body=[*statement.body, literal]))
        # free, not false: a false external is fixed, and assuming it true would clash
        result.append(clingo.ast.External(location, guard_atom, [], clingo.ast.SymbolicTerm(location, clingo.Function("free"))))
    return result, sites


def minimal_conflict(statements: list, facts: list[clingo.Symbol], labels: dict[str, Label],
                     externals_on: list[clingo.Symbol], user_files: list[Path]) -> list[RuleSite]:
    """A minimal set of rules whose conjunction, with the facts, has no answer set.

    The candidates are the labelled rules and every rule of the user's own files
    (``user_files``), the unlabelled plumbing of the shipped knowledge base held fixed. Where the
    plumbing conflicts by itself (an unlabelled rule edited in a copy of the knowledge base), no
    candidate is to blame, and the candidates become every rule: the unlabelled ones are named
    by file and line (was: an innocent labelled rule named, as the last one the shrinking kept).
    """
    labelled = {(str(l.path), line) for l in labels.values() for line in (l.rule_lines or (l.line,))}
    users = {str(Path(p).resolve()) for p in user_files}

    def candidate(statement) -> bool:
        begin = statement.location.begin
        return (begin.filename, begin.line) in labelled or str(Path(begin.filename).resolve()) in users

    sites = _shrunk(statements, facts, externals_on, candidate)
    if sites is None:   # the fixed rules conflict by themselves
        sites = _shrunk(statements, facts, externals_on, lambda statement: True) or []
    by_site = {}
    for l in labels.values():
        for line in l.rule_lines or (l.line,):
            by_site.setdefault((str(l.path), line), l.label)
    return [RuleSite(display_path(path), line, by_site.get((str(Path(path)), line))) for path, line in sites]


def _shrunk(statements: list, facts: list[clingo.Symbol], externals_on: list[clingo.Symbol],
            guard) -> list[tuple[str, int]] | None:
    """The sites of a minimal set of the ``guard``-ed rules that conflict with the rest: [] when
    all of them together do not, None when the rest conflicts without any of them."""
    guarded, sites = _guarded(statements, guard)
    control = clingo.Control(["--warn=none"])
    with clingo.ast.ProgramBuilder(control) as builder:
        for statement in guarded:
            builder.add(statement)
    with control.backend() as backend:
        for symbol in facts:
            backend.add_rule([backend.add_atom(symbol)])
    control.ground([("base", [])])
    for atom in externals_on:
        control.assign_external(atom, True)
    # each guard is assumed true (rule in) or false (rule out): program literals
    literal = {}
    for i in range(len(sites)):
        atom = control.symbolic_atoms[clingo.Function(_GUARD, [clingo.Number(i)])]
        if atom is not None:
            literal[i] = atom.literal

    def unsat(indices: list[int]) -> bool:
        enabled = set(indices)
        assumptions = [lit if i in enabled else -lit for i, lit in literal.items()]
        return control.solve(assumptions=assumptions).unsatisfiable

    core = [i for i in range(len(sites)) if i in literal]
    if not unsat(core):
        return []
    if unsat([]):
        return None
    # Deletion-based shrinking: drop each rule whose absence leaves the conflict in place;
    # halves first, so a core of a few rules among hundreds takes few solves.
    chunk = max(1, len(core) // 2)
    while chunk >= 1:
        index = 0
        while index < len(core):
            trial = core[:index] + core[index + chunk:]
            if trial and unsat(trial):
                core = trial
            else:
                index += chunk
        chunk //= 2
    return [sites[i] for i in core]


def unsatisfiable_error(sites: list[RuleSite]) -> KBError:
    """The error for an unsatisfiable knowledge base, naming the conflicting rules."""
    if not sites:
        return KBError("the knowledge base is unsatisfiable, and no set of its rules alone explains it")
    listed = "; ".join(site.describe() for site in sites)
    return KBError(f"the knowledge base is unsatisfiable: these rules cannot hold together: {listed}")


def unreadable_answer_error(statements: list, user_files: list[Path], error: Exception) -> KBError:
    """The engine could not read an answer set that user rule files took part in: most likely
    they give one of the predicates the engine reads (``catalogue/2``, ``rank_key/3``, ...) with
    other arguments. Names the user rules that give a predicate the knowledge base's own rules give."""
    from .solver import head_signatures

    users = {str(Path(p).resolve()) for p in user_files}
    shipped, sites = set(), {}
    for statement in statements:
        begin = statement.location.begin
        for signature in head_signatures(statement):
            if str(Path(begin.filename).resolve()) in users:
                sites.setdefault(signature, []).append(f"{display_path(begin.filename)}:{begin.line}")
            else:
                shipped.add(signature)
    shared = [f"{name}/{arity} ({', '.join(where)})" for (name, arity), where in sorted(sites.items()) if (name, arity) in shipped]
    cause = f"{type(error).__name__}: {error}"
    if shared:
        return KBError(f"the engine cannot read the answer set ({cause}): user rules give predicates the knowledge "
                       f"base's own rules give, perhaps with other arguments: {'; '.join(shared)} "
                       "(docs/kb-authoring.md lists the predicates the engine reads)")
    return KBError(f"the engine cannot read the answer set ({cause}); the user rule files loaded "
                   f"({', '.join(display_path(p) for p in user_files)}) may give a predicate it reads other arguments "
                   "(docs/kb-authoring.md lists them)")
