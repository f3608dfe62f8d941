"""The engine's Python API: load a knowledge base once, then solve it for queries.

    from engine import load_kb, Reasoner
    reasoner = Reasoner(load_kb())
    answer = reasoner.solve()                        # the whole world
    answer = reasoner.solve({"object": "cylinder"})  # restricted to a scene's parts

A query about one object (a scene, an object's affordances) is solved on a control grounded
for that object (and manipulator) alone: its facts and the rest of the world's (agents,
supports, parameters), so its cost does not grow with the number of objects. The rest of the
scope (orientation, support, receiver, ...) and the strategy generator (``generating``) are
external atoms switched between solves, so every scene of an object shares one grounding. A
query without an object uses a control grounded for the whole world.
"""

from __future__ import annotations

from pathlib import Path

import clingo

from . import facts as F
from .answers import Answer
from .errors import KBError
from .kb import KnowledgeBase
from .interrupts import interrupts_held
from .solver import Messages, add_statements, ground, make_control, parsed_programs


class Reasoner:
    """Solves a loaded knowledge base, optionally restricted to a scene."""

    #: Grounded controls kept, the least recently used dropped first: the world's and enough
    #: objects' for the built-in knowledge base's nine with room to spare (about 2.6 MB each).
    CACHED_CONTROLS = 16

    def __init__(self, kb: KnowledgeBase, allow_scripts: bool = False):
        self.kb = kb
        self.allow_scripts = allow_scripts
        # parsed once (per process, while the files do not change); explanations read them
        self.statements, self._defined, self._shown = parsed_programs(kb.rule_files, allow_scripts)
        self._readable: dict[tuple, frozenset] = {}  # each control's: defined predicates and its input facts'
        self._controls: dict[tuple, clingo.Control] = {}  # by (object, manipulator); None: all
        self._facts: dict[tuple, list[clingo.Symbol]] = {}  # each control's facts, for diagnosis
        self._on: dict[tuple, list[clingo.Symbol]] = {}  # each control's external atoms switched on
        self._freed: dict[tuple, dict[clingo.Symbol, int]] = {}  # each control's free externals: their literals
        self._world_facts = F.symbols(kb.world_facts())
        self._known_scope = self._scope_values()
        self.messages: Messages | None = None
        self._user_files = {str(p.resolve()) for p in kb.user_rule_files()}
        #: where a user rule file uses a predicate nothing gives (a misspelling?), once each
        self.warnings: dict[str, None] = {}

    def _control(self, facts: list[clingo.Symbol]) -> clingo.Control:
        control, messages = make_control()
        add_statements(control, self.statements)
        ground(control, messages, facts)
        self.messages = messages
        for text in messages.undefined:
            location, _, what = text.partition(": info: atom does not occur in any rule head: ")
            if what and str(Path(location.rsplit(":", 2)[0]).resolve()) in self._user_files:
                self.warnings.setdefault(f"{location}: {what} is used, but no rule, fact or #defined gives it "
                                         "(a misspelt predicate?)")
        return control

    #: Scope keys given as facts: each value gets a grounding of its own.
    GROUNDED_KEYS = ("object", "manipulator")
    _GENERATING = clingo.Function("generating")
    _ALLOW_CLASHES = clingo.Function("allow_clashes")

    def _switch(self, scope: dict[str, str], generating: bool, allow_clashes: bool = False,
                also: tuple[clingo.Symbol, ...] = ()) -> tuple[clingo.Control, list[int]]:
        """The grounded control of the scope's object and manipulator (or of the whole world),
        and the assumptions that switch on the rest of the scope, the generator and ``also``
        (external atoms) for one solve. Assumptions, not assigned values: each assignment
        costs clingo an update of its program, while an external atom freed once (the first
        time a solve wants it) is then switched by the solve's assumptions alone, true where
        wanted and false elsewhere; the externals never freed keep their default, false."""
        key = self._key(scope)
        control = self._grounded(scope)
        wanted = [f.symbol() for f in F.scope_facts({k: v for k, v in scope.items() if k not in self.GROUNDED_KEYS})]
        wanted += [atom for atom, on in ((self._GENERATING, generating), (self._ALLOW_CLASHES, allow_clashes)) if on]
        wanted += also
        freed = self._freed[key]
        for atom in wanted:
            if atom not in freed:
                found = control.symbolic_atoms[atom]
                if found is None or not found.is_external:   # not in this grounding: nothing to switch
                    continue
                control.assign_external(atom, None)
                freed[atom] = found.literal
        self._on[key] = wanted
        on = set(wanted)
        return control, [literal if atom in on else -literal for atom, literal in freed.items()]

    def _grounded(self, scope: dict[str, str]) -> clingo.Control:
        """The grounded control of the scope's object and manipulator: kept, or grounded now."""
        self._check_scope(scope)
        key = self._key(scope)
        control = self._controls.pop(key, None)
        if control is not None:
            self._controls[key] = control  # the most recently used last
        else:
            if len(self._controls) >= self.CACHED_CONTROLS:
                evicted = next(iter(self._controls))
                for cache in (self._controls, self._facts, self._on, self._freed, self._readable):
                    cache.pop(evicted, None)
            self._facts[key] = self._facts_of(key)
            self._readable[key] = self._defined | {(f.name, len(f.arguments)) for f in self._facts[key]}
            control = self._controls[key] = self._control(self._facts[key])
            self._on[key], self._freed[key] = [], {}
        return control

    def _facts_of(self, key: tuple) -> list[clingo.Symbol]:
        obj, manipulator = key
        fixed = F.symbols(F.scope_facts({k: v for k, v in zip(self.GROUNDED_KEYS, key) if v is not None}))
        objects = F.symbols(self.kb.object_facts(obj)) if obj is not None else [
            f.symbol() for entry in self.kb.descriptors.objects for f in self.kb.object_facts(entry.name)]
        return self._world_facts + objects + fixed

    def solve(self, scope: dict[str, str] | None = None, shown_only: bool = False,
              reading: frozenset[tuple[str, int]] | None = None) -> Answer:
        """The answer set of the knowledge base for a scope (stratified: exactly one); with
        ``shown_only``, only the atoms that kb/show.lp shows; with ``reading``, only the atoms
        of those predicates (name, arity), taken from the grounding's candidates rather than
        from the whole model, and reading any other predicate is an error — and when every
        candidate of those predicates is a fact of the grounding (the step names, which
        supports suit an object), they are the answer, without solving."""
        scope = scope or {}
        if reading is not None:
            grounded = self._grounded(scope)
            readable = self._readable[self._key(scope)]
            facts = self._facts_only(grounded, reading & readable)
            if facts is not None:
                return Answer(facts, readable, asked=reading)
        control, assumptions = self._switch(scope, generating=False)
        control.configuration.solve.models = 1
        readable = self._readable[self._key(scope)]
        with interrupts_held(), control.solve(yield_=True, assumptions=assumptions) as handle:
            for model in handle:
                if shown_only:
                    return self._shown_answer(model)
                if reading is not None:
                    return Answer(self._true_atoms(control, model, reading & readable), readable, asked=reading)
                return Answer(model.symbols(atoms=True), readable)
        from .diagnosis import minimal_conflict, unsatisfiable_error

        user_files = self.kb.user_rule_files()
        key = self._key(scope or {})
        raise unsatisfiable_error(minimal_conflict(self.statements, self._facts[key], self.kb.labels,
                                                   self._on.get(key, []), user_files))

    def enumerate(self, scope: dict[str, str], lifted: tuple[int, clingo.Symbol] | None = None,
                  allow_clashes: bool = False, limit: int = 0, fewest_clashes: bool = False) -> list[Answer]:
        """Every answer set with the strategy generator on: one per feasible strategy, each
        holding only the atoms that kb/show.lp shows (its steps). With ``lifted`` (a step and
        a value the criteria reject), the strategies that use that value as if nothing
        rejected it (kb/strategies/steps.lp, ``lifted/2``); with ``allow_clashes``, the
        cross-step clashes derived instead of forbidden; with ``fewest_clashes`` (which implies
        it), only the strategies with the fewest clashes, all of them (the weak constraint of
        kb/strategies/generate.lp, solved to proven optimality). At most ``limit`` (0: all)."""
        also, chosen = (), []
        if lifted is not None:
            step, value = lifted
            also = (clingo.Function("lifted", [clingo.Number(step), value]),)
            chosen = [(clingo.Function("chosen", [clingo.Number(step), value]), True)]
        control, assumptions = self._switch(scope, generating=True, allow_clashes=allow_clashes or fewest_clashes,
                                            also=also)
        control.configuration.solve.models = 0 if fewest_clashes else limit
        control.configuration.solve.opt_mode = "optN" if fewest_clashes else "ignore"
        try:
            with interrupts_held(), control.solve(yield_=True, assumptions=assumptions + chosen) as handle:
                return [self._shown_answer(model) for model in handle if not fewest_clashes or model.optimality_proven]
        finally:
            control.configuration.solve.opt_mode = "ignore"

    def check(self, scope: dict[str, str], chosen: dict[int, list[clingo.Symbol]], limit: int = 20) -> list[Answer]:
        """Answer sets of the generator with each step's value among ``chosen[step]`` and the
        cross-step clashes derived instead of forbidden (``allow_clashes``): how a given
        strategy fares. At most ``limit`` of them."""
        control, assumptions = self._switch(scope, generating=True, allow_clashes=True)
        control.configuration.solve.models = limit
        for atom in control.symbolic_atoms.by_signature("chosen", 2):
            step, value = atom.symbol.arguments
            if step.number in chosen and value not in chosen[step.number]:
                assumptions.append((atom.symbol, False))
        with interrupts_held(), control.solve(yield_=True, assumptions=assumptions) as handle:
            return [self._shown_answer(model) for model in handle]

    @staticmethod
    def _true_atoms(control: clingo.Control, model: clingo.Model,
                    signatures: frozenset[tuple[str, int]]) -> list[clingo.Symbol]:
        """The model's atoms of these predicates: the grounding's few candidates of each tested,
        instead of indexing every atom of the model."""
        return [atom.symbol for name, arity in sorted(signatures)
                for atom in control.symbolic_atoms.by_signature(name, arity) if model.is_true(atom.literal)]

    @staticmethod
    def _facts_only(control: clingo.Control, signatures: frozenset[tuple[str, int]]) -> list[clingo.Symbol] | None:
        """The atoms of these predicates if the grounding made every one of them a fact (true
        whatever the scene's external atoms say); None if any is not."""
        atoms = []
        for name, arity in sorted(signatures):
            for atom in control.symbolic_atoms.by_signature(name, arity):
                if not atom.is_fact:
                    return None
                atoms.append(atom.symbol)
        return atoms

    def _shown_answer(self, model: clingo.Model) -> Answer:
        return Answer(model.symbols(shown=True), self._shown, shown_only=True)

    def _key(self, scope: dict[str, str]) -> tuple:
        return tuple(scope.get(k) for k in self.GROUNDED_KEYS)

    def _check_scope(self, scope: dict[str, str]) -> None:
        known = self._known_scope
        for key, value in scope.items():
            if key not in known:
                raise KBError(f"unknown scene field {key!r} (known: {', '.join(known)})")
            if value not in known[key]:
                raise KBError(f"unknown {key} {value!r} (known: {', '.join(known[key])})")

    def _scope_values(self) -> dict[str, list[str]]:
        return {
            "object": [e.name for e in self.kb.descriptors.objects],
            "support": [e.name for e in self.kb.descriptors.supports],
            "orientation": sorted({o for m in self.kb.metrics.values() for o in m["orientations"]}),
            "receiver": [e.name for e in self.kb.descriptors.agents if "receiver" in e.data["roles"]],
            "manipulator": [e.name for e in self.kb.descriptors.agents if "manipulator" in e.data["roles"]],
            "human_attentive": ["yes", "no"],
            "approach": ["front", "side"],  # a training scene's (Appendix A): kb/training/scene.lp
        }
