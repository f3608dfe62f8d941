"""The engine's Python API: load a knowledge base once, then solve it for queries.

    from engine import load_kb, Reasoner
    reasoner = Reasoner(load_kb())
    answer = reasoner.solve()                        # the whole world
    answer = reasoner.solve({"object": "cylinder"})  # restricted to a scene's parts

The rule files are parsed once per :class:`Reasoner`; each :meth:`Reasoner.solve` builds a
fresh control from the parsed statements, adds the facts and grounds.
"""

from __future__ import annotations

from . import facts as F
from .answers import Answer
from .errors import KBError
from .kb import KnowledgeBase
import clingo

from .solver import Messages, add_statements, ground_and_enumerate, ground_and_solve, make_control, parse_programs


class Reasoner:
    """Solves a loaded knowledge base, optionally restricted to a scene."""

    def __init__(self, kb: KnowledgeBase, allow_scripts: bool = False):
        self.kb = kb
        self.allow_scripts = allow_scripts
        self._statements = parse_programs(kb.rule_files, allow_scripts)
        self._facts = F.symbols(kb.facts())
        self.last_messages: Messages | None = None

    def solve(self, scope: dict[str, str] | None = None, extra_facts: list[F.Fact] = ()) -> Answer:
        """Ground and solve the knowledge base with an optional scope; the answer's atoms."""
        self._check_scope(scope or {})
        control, messages = make_control()
        self.last_messages = messages
        add_statements(control, self._statements)
        facts = self._facts + F.symbols(F.scope_facts(scope or {})) + F.symbols(extra_facts)
        return Answer(ground_and_solve(control, messages, facts))

    def enumerate(self, scope: dict[str, str], switch_on: list[str], shown: set[str]) -> list[Answer]:
        """Every answer set with the named external atoms true (e.g. the strategy generator),
        each restricted to the predicates in ``shown``."""
        self._check_scope(scope)
        control, messages = make_control()
        self.last_messages = messages
        add_statements(control, self._statements)
        facts = self._facts + F.symbols(F.scope_facts(scope))
        externals = [clingo.Function(name) for name in switch_on]
        return [Answer(atoms) for atoms in ground_and_enumerate(control, messages, facts, externals, shown)]

    def _check_scope(self, scope: dict[str, str]) -> None:
        known = {
            "object": [e.name for e in self.kb.descriptors.objects],
            "support": [e.name for e in self.kb.descriptors.supports],
            "orientation": sorted({o for m in self.kb.metrics.values() for o in m["orientations"]}),
            "receiver": [e.name for e in self.kb.descriptors.agents if "receiver" in e.data["roles"]],
            "manipulator": [e.name for e in self.kb.descriptors.agents if "manipulator" in e.data["roles"]],
            "human_attentive": ["yes", "no"],
        }
        for key, value in scope.items():
            if key not in known:
                raise KBError(f"unknown scene field {key!r} (known: {', '.join(known)})")
            if value not in known[key]:
                raise KBError(f"unknown {key} {value!r} (known: {', '.join(known[key])})")
