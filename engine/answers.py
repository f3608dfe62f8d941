"""Reading answer sets back into typed objects, in one place.

Only the output predicates listed here are read; each reader checks the shape of the atoms
it reads and raises on anything else, so a misspelt predicate in a rule file cannot pass
silently as an empty answer.
"""

from __future__ import annotations

import functools
from collections import defaultdict
from dataclasses import dataclass
from typing import Any

import clingo

from .errors import KBError
from .scenes import Scene


#: How many symbols' conversions are remembered (a scene's strategies share most of their atoms
#: and step values, and asking clingo for them costs more than looking them up).
REMEMBERED = 100_000


# Conversions are remembered by the symbol's representation, a Python int: clingo keeps one
# copy of every symbol, so two symbols are equal exactly when their representations are, and
# hashing an int costs nothing, where a Symbol's hash and equality are calls into clingo (half
# the time of reading a plan's answer sets, measured).

def to_python(symbol: clingo.Symbol) -> Any:
    """A clingo symbol as plain Python: names and strings as str, numbers as int,
    tuples as tuple, compound terms as :class:`Term`. Conversions are remembered."""
    return _to_python(symbol._rep)


@functools.lru_cache(maxsize=REMEMBERED)
def _to_python(representation: int) -> Any:
    return _convert(clingo.Symbol(representation))


def _parts(atom: clingo.Symbol) -> tuple[tuple[str, int], list[clingo.Symbol]]:
    """An atom's signature and arguments, remembered."""
    return _parts_of(atom._rep)


@functools.lru_cache(maxsize=REMEMBERED)
def _parts_of(representation: int) -> tuple[tuple[str, int], list[clingo.Symbol]]:
    atom = clingo.Symbol(representation)
    arguments = atom.arguments
    return (atom.name, len(arguments)), arguments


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


def label_text(value: Any) -> str:
    """A rule label as it is written in a rule file, e.g. ``constraint(4)``."""
    return str(value)


class Answer:
    """The atoms of one answer set, indexed by predicate name and arity.

    ``readable`` is what the answer set can hold: the predicates the knowledge base defines
    (rule heads, ``#external``, ``#defined``, the input facts) or, for an answer of shown
    atoms only, those it shows. Reading any other predicate is an error, not an empty answer.
    """

    def __init__(self, atoms: list[clingo.Symbol], readable: frozenset[tuple[str, int]] | None = None,
                 shown_only: bool = False, asked: frozenset[tuple[str, int]] | None = None):
        self.atoms = atoms
        self.readable = readable
        self.shown_only = shown_only
        self.asked = asked  # an answer of these predicates only (Reasoner.solve's ``reading``)
        self._rows: dict[tuple[str, int], list[tuple]] = {}
        # each atom with its arguments, by signature: built on the first read, in one pass
        self._by_signature: dict[tuple[str, int], list[tuple[clingo.Symbol, list[clingo.Symbol]]]] | None = None

    def symbols(self, name: str, arity: int) -> list[clingo.Symbol]:
        """The ``name/arity`` atoms themselves."""
        self._check_readable(name, arity)
        return [atom for atom, _ in self._atoms_of(name, arity)]

    def _check_readable(self, name: str, arity: int) -> None:
        """Raise unless this answer can hold ``name/arity`` (a misspelt predicate is no empty answer)."""
        if self.readable is not None and (name, arity) not in self.readable:
            if self.shown_only:
                raise KBError(f"the knowledge base never shows (kb/show.lp) {name}/{arity}, which the engine reads "
                              "from the answer sets of shown atoms")
            raise KBError(f"the knowledge base never defines {name}/{arity} (in a rule head, #external, #defined or an "
                          "input fact), which the engine reads: a rule file that defined it is missing or misspells it")
        if self.asked is not None and (name, arity) not in self.asked:
            raise ValueError(f"{name}/{arity} read from an answer that holds only {sorted(self.asked)}")

    def _atoms_of(self, name: str, arity: int) -> list[tuple[clingo.Symbol, list[clingo.Symbol]]]:
        if self._by_signature is None:  # one pass over the atoms (all functions), however many predicates are read
            self._by_signature = {}
            for atom in self.atoms:
                signature, arguments = _parts(atom)
                self._by_signature.setdefault(signature, []).append((atom, arguments))
        return self._by_signature.get((name, arity), [])

    def rows(self, name: str, arity: int) -> list[tuple]:
        """The arguments of every ``name/arity`` atom, as Python values (converted on demand)."""
        key = (name, arity)
        if key not in self._rows:
            self._check_readable(name, arity)
            self._rows[key] = [tuple(map(to_python, arguments)) for _, arguments in self._atoms_of(name, arity)]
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


# --- step values (section 4.2): typed, and printed as the knowledge base writes them ------

@dataclass(frozen=True)
class Approach:
    """Steps 1 and 5: the direction the robot approaches from (front, side, any)."""

    direction: str

    def __str__(self) -> str:
        return f"approach({self.direction})"


@dataclass(frozen=True)
class Extend:
    """Steps 2 and 6: the hands extended (forward, upward, outwards) with one or two hands."""

    direction: str
    hands: int

    def __str__(self) -> str:
        return f"extend({self.direction},{self.hands})"


@dataclass(frozen=True)
class Lateral:
    """A grasp target: the two opposite faces the hands meet when approached from ``direction``."""

    direction: str

    def __str__(self) -> str:
        return f"lateral({self.direction})"


@dataclass(frozen=True)
class Part:
    """A grasp target: one part of the object (a thin member or a compact part)."""

    name: str

    def __str__(self) -> str:
        return f"part({self.name})"


@dataclass(frozen=True)
class Turn:
    """A grasp target of a regrasp (Figure 3-1, kb/strategies/regrasp.lp): each hand takes one
    of two opposite handles; the hands turn the object a quarter turn between them until ``top``
    is over its centre of mass, and the hand on ``free`` lets go, leaving it to the receiver."""

    top: str
    free: str

    def __str__(self) -> str:
        return f"turn({self.top},{self.free})"


#: The grasp targets that are plain names: the object's top, one end and then the other, from
#: under it (a scoop's open palms).
TOP, ENDS, UNDER = "top", "ends", "under"


@dataclass(frozen=True)
class Grasp:
    """Step 3: a grasp maneuver on a target (:class:`Lateral`, :class:`Part`, :class:`Turn`, ``top``,
    ``ends``, ``under``)."""

    maneuver: str
    target: Any
    hands: int

    @property
    def part(self) -> str | None:
        """The part held, when the target is one."""
        return self.target.name if isinstance(self.target, Part) else None

    def __str__(self) -> str:
        return f"grasp({self.maneuver},{self.target},{self.hands})"


@dataclass(frozen=True)
class Retract:
    """Steps 4 and 8: a retraction maneuver of the repertoire."""

    maneuver: str

    def __str__(self) -> str:
        return f"retract({self.maneuver})"


@dataclass(frozen=True)
class HandOver:
    """A release mode: a robot receiver takes the object with its own ``grasp`` (section 7.3.2)."""

    grasp: "Grasp"

    def __str__(self) -> str:
        return f"to_grasp({self.grasp})"


@dataclass(frozen=True)
class Release:
    """Step 7: a release maneuver and how the receiver takes the object (a name, or a
    :class:`HandOver`)."""

    maneuver: str
    mode: Any

    def __str__(self) -> str:
        return f"release({self.maneuver},{self.mode})"


_TARGETS = {("lateral", 1): Lateral, ("part", 1): Part, ("turn", 2): Turn}
_STEP_FORMS = {("approach", 1): Approach, ("extend", 2): Extend, ("grasp", 3): Grasp, ("retract", 1): Retract,
               ("release", 2): Release}


def step_value(value: Any) -> Any:
    """A step value read from an answer set (a :class:`Term`) as its typed form; a form the
    simulation does not know stays a :class:`Term` (a rule file may add new ones). Remembered:
    a scene's strategies share most of their step values."""
    return _typed(value) if isinstance(value, Term) else value


@functools.lru_cache(maxsize=REMEMBERED)
def _typed(value: Term) -> Any:
    form = _STEP_FORMS.get((value.name, len(value.args)))
    if form is None:
        return value
    args = list(value.args)
    if form is Grasp and isinstance(args[1], Term) and (args[1].name, len(args[1].args)) in _TARGETS:
        args[1] = _TARGETS[args[1].name, len(args[1].args)](*args[1].args)
    if form is Release and isinstance(args[1], Term) and (args[1].name, len(args[1].args)) == ("to_grasp", 1):
        args[1] = HandOver(step_value(args[1].args[0]))
    return form(*args)


def words(text: Any) -> str:
    """A step value's wording as a person reads it: the thesis's words, or for a hand-over to a
    robot (``hand_over(Release, Receiver, Grasp)``, kb/strategies/vocabulary.lp) both maneuvers."""
    if isinstance(text, Term) and (text.name, len(text.args)) == ("hand_over", 3):
        release, receiver, grasp = text.args
        return f"{release} once {receiver}'s {grasp} holds"
    return text


_PARSED: dict[str, Any] = {}


def parse_step(text: str) -> Any:
    """A step value as the catalogue stores it (its term as text) in its typed form; a
    :class:`~engine.errors.KBError` when the text is not a term."""
    known = _PARSED.get(text)
    if known is None:
        try:
            symbol = clingo.parse_term(text)
        except RuntimeError:
            symbol = None
        if symbol is None or symbol.type != clingo.SymbolType.Function:
            raise KBError(f"not a step value: {text!r} (a term such as grasp(unimanual_power_grab,part(rope),1))")
        known = _PARSED[text] = step_value(to_python(symbol))
    return known


@dataclass(frozen=True)
class StepValue:
    """One step of a strategy: its number, its typed value and the thesis's wording."""

    step: int
    value: Any
    text: str


@dataclass(frozen=True)
class Strategy:
    """A feasible 8-step strategy."""

    steps: tuple[StepValue, ...]
    rank_keys: tuple[RankKey, ...] = ()
    tie_keys: tuple[RankKey, ...] = ()   # kb/ranking/ties.lp: applied after the learned S
    variants: tuple["Strategy", ...] = ()   # the same strategy by a known symmetry (kb/strategies/variants.lp)

    def value(self, step: int) -> StepValue:
        """The value of step ``step`` (1-8)."""
        return self.steps[step - 1]

    def values(self) -> tuple:
        """The 8 typed step values."""
        return tuple(step.value for step in self.steps)


def read_strategy(answer: Answer) -> Strategy:
    """The strategy of one answer set of the generator."""
    steps = sorted((StepValue(n, step_value(value), words(text)) for n, value, text in answer.rows("plan_step", 3)),
                   key=lambda s: s.step)
    if [s.step for s in steps] != list(range(1, 9)):
        raise ValueError(f"a strategy needs one worded value per step 1-8, got steps {[s.step for s in steps]}")
    keys = sorted(RankKey(priority, value, str(label)) for priority, value, label in answer.rows("rank_key", 3))
    ties = sorted(RankKey(priority, value, str(label)) for priority, value, label in answer.rows("tie_key", 3))
    return Strategy(tuple(steps), tuple(keys), tuple(ties))


@dataclass(frozen=True)
class Rejection:
    """A step value that a criterion rejects for a scene."""

    step: int
    value: Any
    text: str | None
    reason: Reason


def read_step_analysis(answer: Answer) -> tuple[dict[int, list], list[Rejection], list[int]]:
    """The surviving options per step, every rejection, and the steps with no option left."""
    wording = {(n, str(v)): words(text) for n, v, text in answer.rows("wording", 3)}
    options: dict[int, list] = defaultdict(list)
    for n, value in answer.rows("option", 2):
        options[n].append(step_value(value))
    rejections = [
        Rejection(n, step_value(value), wording.get((n, str(value))),
                  Reason(label_text(label), detail if isinstance(detail, tuple) else (detail,)))
        for n, value, label, detail in answer.rows("rejected", 4)
    ]
    impossible = sorted(n for (n,) in answer.rows("impossible_at", 1))
    return options, sorted(rejections, key=lambda r: (r.step, str(r.value), r.reason.label)), impossible


def read_variants(answer: Answer) -> dict[tuple[int, str], Any]:
    """Step values that are variants of another by a known symmetry: (step, value term) ->
    the canonical (typed) value (kb/strategies/variants.lp)."""
    return {(step, str(value)): step_value(canonical) for step, value, canonical in answer.rows("variant_of", 3)}


def read_handoff(answer: Answer) -> list[str]:
    """The social hand-off's utterances and actions of a scene, in order (section 4.6.2)."""
    return [text for _, text in sorted(answer.rows("handoff", 2))]


def is_planning_scene(answer: Answer) -> bool:
    """Whether the scope is a scene the strategy generator plans (a manipulator, a receiver)."""
    return bool(answer.rows("planning_scene", 5))


def read_wordings(answer: Answer) -> dict[int, dict[str, list[clingo.Symbol]]]:
    """Each step's candidate values by the thesis's wording: step -> words -> the values
    (as clingo symbols: :meth:`engine.reasoner.Reasoner.check` assumes them)."""
    wordings: dict[int, dict[str, list[clingo.Symbol]]] = {}
    for atom in answer.symbols("wording", 3):
        step, value, text = atom.arguments
        wordings.setdefault(step.number, {}).setdefault(words(to_python(text)), []).append(value)
    return wordings


def read_clashes(answer: Answer) -> list[tuple]:
    """The cross-step criteria a strategy breaks: (label, detail) pairs."""
    return answer.rows("clash", 2)


def rejection_atoms(answer: Answer) -> dict[tuple[int, str, str], clingo.Symbol]:
    """The ``rejected/4`` atoms themselves (what a derivation explains), by step, value and label."""
    return {(s.arguments[0].number, str(s.arguments[1]), str(s.arguments[2])): s for s in answer.symbols("rejected", 4)}


#: What :func:`read_step_names` reads.
STEP_NAMES = frozenset({("step_name", 2)})


def read_step_names(answer: Answer) -> dict[int, str]:
    """The thesis's names of the 8 steps (section 4.2)."""
    return dict(answer.rows("step_name", 2))


#: What :func:`read_suited_supports` reads (the solve need hold nothing else).
SUITS = frozenset({("suits", 2)})


def read_suited_supports(answer: Answer, obj: str) -> list[str]:
    """The hanging supports that suit an object, sorted."""
    return sorted(support for support, suited in answer.rows("suits", 2) if suited == obj)


@dataclass(frozen=True)
class TrainingLabel:
    """A training trial's label (kb/training/labels.lp): the step, the value tried, S and the rule."""

    step: int
    value: Any
    score: int
    label: str
    authored: bool = True           # False: unauthored/1 (it restates a rejection or was fitted: no trial)


def read_training_labels(answer: Answer) -> list[TrainingLabel]:
    """The label of every step value a training scene tries, by step and value."""
    unauthored = {str(label) for (label,) in answer.rows("unauthored", 1)}
    labels = [TrainingLabel(step, step_value(value), score, str(label), str(label) not in unauthored)
              for step, value, score, label in answer.rows("training_label", 4)]
    return sorted(labels, key=lambda l: (l.step, str(l.value)))


def read_maneuver_hands(answer: Answer) -> dict[str, int]:
    """How many hands each observed maneuver uses (the pilot study's observations)."""
    return {str(maneuver): hands for maneuver, hands in answer.rows("obs_hands", 2)}


#: What a scene's network evidence and rank texts read: an answer of these alone is enough.
SCENE_EVIDENCE = frozenset({("bn_factor", 2), ("bn_target", 2), ("rank_value_text", 3)})


def read_network_factors(answer: Answer) -> dict[str, str]:
    """The networks' scene factors (kb/bn/factors.lp): factor -> value."""
    return {name: str(value) for name, value in answer.rows("bn_factor", 2)}


def read_network_domains(answer: Answer) -> dict[str, list[str]]:
    """Every value each network factor can take, sorted."""
    domains: dict[str, list[str]] = {}
    for name, value in sorted(answer.rows("bn_domain", 2)):
        domains.setdefault(name, []).append(str(value))
    return domains


def read_grasp_targets(answer: Answer) -> dict[str, str]:
    """The kind of each grasp target of the scene's object: ``part(rope)`` -> ``flexible_member``."""
    return {str(target): str(kind) for target, kind in answer.rows("bn_target", 2)}


def read_rank_value_texts(answer: Answer) -> dict[tuple[str, Any], str]:
    """The words of each rank or tie key's values (kb/ranking/): (label, value) -> text."""
    return {(str(label), value): text for label, value, text in answer.rows("rank_value_text", 3)}
