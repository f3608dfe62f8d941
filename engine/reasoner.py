"""The engine's Python API: load a knowledge base once, then solve it for queries.

    from engine import load_kb, Reasoner
    reasoner = Reasoner(load_kb())
    answer = reasoner.solve()                        # the whole world
    answer = reasoner.solve({"object": "cylinder"})  # restricted to a scene's parts

The knowledge base is grounded once per :class:`Reasoner`, on first use, with the scene
(``scope``) and the strategy generator (``generating``) as external atoms; every solve
switches them and solves again (multi-shot solving), so a query costs a solve, not a
grounding.
"""

from __future__ import annotations

import clingo

from . import facts as F
from .answers import Answer
from .errors import KBError
from .kb import KnowledgeBase
from .solver import Messages, add_statements, ground, make_control, parse_programs, show_signatures

#: Predicates read back from every model when enumerating strategies (see engine.strategies).
ENUMERATED = {("plan_step", 3), ("planning_scene", 5), ("option", 2), ("rejected", 4), ("impossible_at", 1),
              ("wording", 3), ("handoff", 2)}


class Reasoner:
    """Solves a loaded knowledge base, optionally restricted to a scene."""

    def __init__(self, kb: KnowledgeBase, allow_scripts: bool = False):
        self.kb = kb
        self.allow_scripts = allow_scripts
        self._statements = parse_programs(kb.rule_files, allow_scripts)
        self._control: clingo.Control | None = None
        self.messages: Messages | None = None
        self._switched: list[clingo.Symbol] = []

    def _grounded(self) -> clingo.Control:
        if self._control is None:
            control, messages = make_control()
            add_statements(control, self._statements)
            show_signatures(control, ENUMERATED)
            ground(control, messages, F.symbols(self.kb.facts()))
            self._control, self.messages = control, messages
        return self._control

    def _switch(self, scope: dict[str, str], generating: bool) -> clingo.Control:
        self._check_scope(scope)
        control = self._grounded()
        for atom in self._switched:
            control.assign_external(atom, False)
        self._switched = [fact.symbol() for fact in F.scope_facts(scope)]
        if generating:
            self._switched.append(clingo.Function("generating"))
        for atom in self._switched:
            control.assign_external(atom, True)
        return control

    def solve(self, scope: dict[str, str] | None = None, shown_only: bool = False) -> Answer:
        """The answer set of the knowledge base for a scope (stratified: exactly one); with
        ``shown_only``, only its atoms of the predicates in :data:`ENUMERATED`."""
        control = self._switch(scope or {}, generating=False)
        control.configuration.solve.models = 1
        with control.solve(yield_=True) as handle:
            for model in handle:
                return Answer(model.symbols(shown=True) if shown_only else model.symbols(atoms=True))
        from .diagnosis import minimal_conflict, unsatisfiable_error

        user_files = [p for p in self.kb.rule_files if self.kb.root.resolve() not in p.resolve().parents]
        raise unsatisfiable_error(minimal_conflict(self._statements, F.symbols(self.kb.facts()), self.kb.labels,
                                                   self._switched, user_files))

    def enumerate(self, scope: dict[str, str]) -> list[Answer]:
        """Every answer set with the strategy generator on: one per feasible strategy, each
        holding only the predicates in :data:`ENUMERATED`."""
        control = self._switch(scope, generating=True)
        control.configuration.solve.models = 0
        with control.solve(yield_=True) as handle:
            return [Answer(model.symbols(shown=True)) for model in handle]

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
