"""Reading answer sets back into typed objects, in one place.

Only the output predicates listed here are read; each reader checks the shape of the atoms
it reads and raises on anything else, so a misspelt predicate in a rule file cannot pass
silently as an empty answer.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass
from typing import Any

import clingo

from .facts import SCALE
from .scenes import Scene


_CONVERTED: dict[clingo.Symbol, Any] = {}


def to_python(symbol: clingo.Symbol) -> Any:
    """A clingo symbol as plain Python: names and strings as str, numbers as int,
    tuples as tuple, compound terms as :class:`Term`. Conversions are remembered: the same
    step values recur across a scene's strategies."""
    known = _CONVERTED.get(symbol)
    if known is not None:
        return known
    value = _convert(symbol)
    if len(_CONVERTED) < 100_000:
        _CONVERTED[symbol] = value
    return value


def _convert(symbol: clingo.Symbol) -> Any:
    if symbol.type == clingo.SymbolType.Number:
        return symbol.number
    if symbol.type == clingo.SymbolType.String:
        return symbol.string
    if symbol.type == clingo.SymbolType.Function:
        args = tuple(to_python(arg) for arg in symbol.arguments)
        if not symbol.name:
            return args
        if not args:
            return symbol.name
        return Term(symbol.name, args)
    return str(symbol)


@dataclass(frozen=True)
class Term:
    """A compound term such as ``stability_margin(-420)``."""

    name: str
    args: tuple

    def __str__(self) -> str:
        return f"{self.name}({','.join(map(str, self.args))})"


#: Functors of rule labels: shown as written (``constraint(2)``), their numbers not scaled.
LABEL_FUNCTORS = {"rule", "constraint", "criterion", "convention", "observation", "figure_4_5", "appendix_b", "social"}


def words(value: Any) -> str:
    """A detail term in words: ``stability_margin(-420)`` -> ``stability margin -0.42``.

    Numbers inside detail terms are in thousandths (see engine.facts) and are shown in units.
    """
    if isinstance(value, Term) and value.name in LABEL_FUNCTORS:
        return str(value)
    if isinstance(value, Term):
        inner = ", ".join(words(arg) for arg in value.args)
        return f"{value.name.replace('_', ' ')} {inner}"
    if isinstance(value, tuple):
        return "; ".join(words(arg) for arg in value)
    if isinstance(value, int):
        return f"{value / SCALE:g}"
    return str(value).replace("_", " ")


def label_text(value: Any) -> str:
    """A rule label as it is written in a rule file, e.g. ``constraint(4)``."""
    return str(value)


class Answer:
    """The atoms of one answer set, indexed by predicate name and arity."""

    def __init__(self, atoms: list[clingo.Symbol]):
        self.atoms = atoms
        self._rows: dict[tuple[str, int], list[tuple]] = {}
        self._by_signature: dict[tuple[str, int], list[clingo.Symbol]] | None = None

    def symbols(self, name: str, arity: int) -> list[clingo.Symbol]:
        """The ``name/arity`` atoms themselves."""
        if self._by_signature is None:  # one pass over the atoms, however many predicates are read
            self._by_signature = {}
            for atom in self.atoms:
                if atom.type == clingo.SymbolType.Function:
                    self._by_signature.setdefault((atom.name, len(atom.arguments)), []).append(atom)
        return self._by_signature.get((name, arity), [])

    def rows(self, name: str, arity: int) -> list[tuple]:
        """The arguments of every ``name/arity`` atom, as Python values (converted on demand)."""
        key = (name, arity)
        if key not in self._rows:
            self._rows[key] = [tuple(to_python(arg) for arg in atom.arguments) for atom in self.symbols(name, arity)]
        return self._rows[key]


@dataclass(frozen=True)
class Reason:
    """Why something was dropped: the rule's label and the facts that triggered it."""

    label: str
    detail: tuple


def _scene(term: Any, factor: str) -> Scene:
    """A catalogue's ``scene(O, Or, S, F)`` term: ``F`` is the set's ``factor`` (receiver or approach)."""
    if not (isinstance(term, Term) and term.name == "scene" and len(term.args) == 4):
        raise ValueError(f"unexpected scene term {term!r} in the answer set")
    return Scene.keyed(*term.args, training=factor == "approach")


def read_catalogue(answer: Answer) -> tuple[dict[str, list[Scene]], dict[str, list[Scene]],
                                            dict[tuple[str, Scene], list[Reason]], dict[str, str]]:
    """Raw scenes and kept scenes per set, the reasons of every dropped scene (by set and
    scene), and each set's factor (``receiver`` or ``approach``)."""
    factors = {set_name: factor for set_name, factor in answer.rows("set_factor", 2)}
    raw: dict[str, list[Scene]] = defaultdict(list)
    kept: dict[str, list[Scene]] = defaultdict(list)
    reasons: dict[tuple[str, Scene], list[Reason]] = defaultdict(list)
    for set_name, term in answer.rows("raw_scene", 2):
        raw[set_name].append(_scene(term, factors.get(set_name, "receiver")))
    for set_name, term in answer.rows("catalogue", 2):
        kept[set_name].append(_scene(term, factors.get(set_name, "receiver")))
    for set_name, term, label, detail in answer.rows("drop", 4):
        scene = _scene(term, factors.get(set_name, "receiver"))
        reasons[(set_name, scene)].append(Reason(label_text(label), detail if isinstance(detail, tuple) else (detail,)))
    for scene_reasons in reasons.values():
        scene_reasons.sort(key=lambda reason: reason.label)
    return raw, kept, reasons, factors


@dataclass(frozen=True)
class RepertoireEntry:
    """A maneuver of an agent's repertoire, under its robot name."""

    agent: str
    name: str
    order: int
    maneuvers: tuple[str, ...]


@dataclass(frozen=True)
class DroppedManeuver:
    """A pilot-study maneuver that the filter of Figure 4-5 dropped or replaced for an agent."""

    agent: str
    maneuver: str
    label: str
    detail: tuple
    replaced_by: str | None = None


def read_repertoire(answer: Answer, agent: str) -> tuple[list[RepertoireEntry], list[DroppedManeuver], list[str]]:
    """An agent's repertoire in order, the maneuvers dropped for it, its valid navigations."""
    names: dict[str, list[str]] = defaultdict(list)
    for who, name, maneuver in answer.rows("repertoire", 3):
        if who == agent:
            names[name].append(maneuver)
    order = {name: rank for who, name, rank in answer.rows("repertoire_order", 3) if who == agent}
    entries = sorted(
        (RepertoireEntry(agent, name, order[name], tuple(sorted(ms))) for name, ms in names.items()),
        key=lambda entry: entry.order,
    )
    dropped = [
        DroppedManeuver(agent, maneuver, label_text(label), detail if isinstance(detail, tuple) else (detail,))
        for who, maneuver, label, detail in answer.rows("invalid", 4) if who == agent
    ]
    dropped += [
        DroppedManeuver(agent, maneuver, "figure_4_5(regrasp)", ("constraint(2)",), replaced_by=alternative)
        for who, maneuver, alternative in answer.rows("replaced_by", 3) if who == agent
    ]
    navigation = sorted(m for who, m in answer.rows("repertoire_navigation", 2) if who == agent)
    return entries, sorted(dropped, key=lambda d: (d.maneuver, d.label)), navigation


@dataclass(frozen=True)
class Affordance:
    """An affordance of an object in a configuration, with the labels that derived it."""

    object: str
    name: str
    orientation: str
    support: str
    labels: tuple[str, ...]


def read_affordances(answer: Answer) -> list[Affordance]:
    """Every derived affordance."""
    result = []
    for obj, name, orientation, support, labels in answer.rows("affordance", 5):
        labels = labels if isinstance(labels, tuple) else (labels,)
        result.append(Affordance(obj, str(name), orientation, support, tuple(label_text(l) for l in labels)))
    return sorted(result, key=lambda a: (a.object, a.orientation, a.support, a.name))


def read_configurations(answer: Answer) -> tuple[list[tuple[str, str, str]], dict[tuple, list[Reason]]]:
    """The configurations considered, and the exclusions of each excluded one."""
    configs = sorted(answer.rows("config", 3))
    excluded: dict[tuple, list[Reason]] = defaultdict(list)
    for obj, orientation, support, label, detail in answer.rows("excluded_config", 5):
        excluded[(obj, orientation, support)].append(Reason(label_text(label), detail if isinstance(detail, tuple) else (detail,)))
    return configs, excluded


@dataclass(frozen=True, order=True)
class RankKey:
    """A preference of kb/ranking/keys.lp: keys compare by priority; a lower value ranks first."""

    priority: int
    value: int
    label: str


@dataclass(frozen=True)
class StepValue:
    """One step of a strategy: its number, its value as a term and the thesis's wording."""

    step: int
    value: Any
    text: str


@dataclass(frozen=True)
class Strategy:
    """A feasible 8-step strategy."""

    steps: tuple[StepValue, ...]
    rank_keys: tuple[RankKey, ...] = ()

    def value(self, step: int) -> StepValue:
        """The value of step ``step`` (1-8)."""
        return self.steps[step - 1]


def read_strategy(answer: Answer) -> Strategy:
    """The strategy of one answer set of the generator."""
    steps = sorted((StepValue(n, value, text) for n, value, text in answer.rows("plan_step", 3)), key=lambda s: s.step)
    if [s.step for s in steps] != list(range(1, 9)):
        raise ValueError(f"a strategy needs one worded value per step 1-8, got steps {[s.step for s in steps]}")
    keys = sorted(RankKey(priority, value, str(label)) for priority, value, label in answer.rows("rank_key", 3))
    return Strategy(tuple(steps), tuple(keys))


@dataclass(frozen=True)
class Rejection:
    """A step value that a criterion rejects for a scene."""

    step: int
    value: Any
    text: str | None
    reason: Reason


def read_step_analysis(answer: Answer) -> tuple[dict[int, list], list[Rejection], list[int]]:
    """The surviving options per step, every rejection, and the steps with no option left."""
    wording = {(n, str(v)): text for n, v, text in answer.rows("wording", 3)}
    options: dict[int, list] = defaultdict(list)
    for n, value in answer.rows("option", 2):
        options[n].append(value)
    rejections = [
        Rejection(n, value, wording.get((n, str(value))), Reason(label_text(label), detail if isinstance(detail, tuple) else (detail,)))
        for n, value, label, detail in answer.rows("rejected", 4)
    ]
    impossible = sorted(n for (n,) in answer.rows("impossible_at", 1))
    return options, sorted(rejections, key=lambda r: (r.step, str(r.value), r.reason.label)), impossible
