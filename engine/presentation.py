"""How an explanation shows the knowledge base to a person, read from ``kb/explain/presentation.yaml``.

Three things, all data in the knowledge base: which predicates are *scaffolding* (they only
restate the scene or the vocabulary, and are folded into one line), the *units* of measures
(facts' arguments, rejection details, parameters), and *where an input fact comes from* (a
descriptor's file and field, or what the geometry layer computed it from)::

    presentation = kb.presentation
    presentation.atom_text(clingo.parse_term("desc_receiving(xylo,arm_gap,22000)"))
    # 'desc_receiving(xylo,arm_gap,22 in)'
    presentation.source(clingo.parse_term("desc_receiving(xylo,arm_gap,22000)"), kb)
    # 'kb/descriptors/agents/xylo.yaml: receiving.arm_gap'
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import clingo

from .answers import LABEL_FUNCTORS
from .descriptors import read_yaml
from .errors import KBError
from .quantities import PLAIN, Quantity
from .schema import SCHEMAS, Validator

#: The presentation file, relative to the knowledge base's folder.
PRESENTATION_FILE = Path("explain") / "presentation.yaml"

_SIGNATURE = re.compile(r"^(?P<name>[a-z_][A-Za-z0-9_]*)/(?P<arity>\d+)$")
_PLACEHOLDER = re.compile(r"\{(\d+)\}")
#: An argument's unit is that of the name in the argument before it (``desc_receiving(A, arm_gap, V)``).
KEYED = "key"

Signature = tuple[str, int]


@dataclass(frozen=True)
class Fold:
    """A group of scaffolding predicates and the one line that stands for them."""

    name: str
    says: str


@dataclass(frozen=True)
class FactSpec:
    """An input fact's measures and origin (see presentation.yaml's ``units.facts``)."""

    units: tuple[str | None, ...]  # a unit, KEYED, or None (not a measure), per argument
    field: str | None  # the field, {N} for argument N, of ...
    file: str | None  # ... this file of the knowledge base, else the descriptor its first argument names
    computed: str | None  # what the geometry layer computed it from


@dataclass
class Presentation:
    """Scaffolding, units and fact origins (the module's docstring)."""

    folds: list[Fold] = field(default_factory=list)
    scaffolding: dict[Signature, Fold] = field(default_factory=dict)
    term_units: dict[str, Quantity] = field(default_factory=dict)
    facts: dict[Signature, FactSpec] = field(default_factory=dict)
    titles: dict[str, str] = field(default_factory=dict)  # label -> a few words

    def title(self, label: str) -> str:
        """A label as a person reads it: ``Constraint 2, may not rotate the object about an axis on its body``."""
        words = self.titles.get(label.replace(" ", ""))
        return f"{label_title(label)}, {words}" if words else label_title(label)

    def fold_of(self, atom: clingo.Symbol) -> Fold | None:
        """The scaffolding group the atom belongs to, if any."""
        return self.scaffolding.get(_signature(atom))

    def fold_of_text(self, atom: str) -> Fold | None:
        """:meth:`fold_of` for an atom pattern as written (``hang_ring(O,flat,_)``)."""
        from .derivation import parse_atom_pattern

        try:
            pattern = parse_atom_pattern(atom)
        except ValueError:
            return None
        return self.scaffolding.get((pattern.name, len(pattern.args)))

    def argument_quantities(self, atom: clingo.Symbol) -> tuple[Quantity | None, ...]:
        """The quantity of each argument of an input fact (None where it is not a measure)."""
        signature = _signature(atom)
        spec = self.facts.get(signature) if signature else None
        if spec is None:
            return (None,) * len(atom.arguments) if atom.type == clingo.SymbolType.Function else ()
        result = []
        for index, unit in enumerate(spec.units):
            if unit == KEYED:
                key = next((a.name for a in reversed(atom.arguments[:index])
                            if a.type == clingo.SymbolType.Function and not a.arguments), None)
                result.append(self.term_units.get(key) if key else None)
            else:
                result.append(Quantity.measure(unit) if unit else None)
        return tuple(result)

    def term_text(self, term: clingo.Symbol, quantities: tuple | None = None) -> str:
        """A term as written, its numbers in their units: ``needs(23 in)``, ``param(grasp_ratio,0.84)``.

        ``quantities`` are the top-level arguments' (an input fact's are looked up); a nested
        term of one number whose name has a unit (a rejection's detail) shows it too."""
        if term.type != clingo.SymbolType.Function or not term.arguments:
            return str(term)
        if quantities is None:
            quantities = self.argument_quantities(term)
        args = [self._argument_text(arg, quantities[i] if i < len(quantities) else None)
                for i, arg in enumerate(term.arguments)]
        inner = ",".join(args) + ("," if not term.name and len(args) == 1 else "")
        return f"{'' if term.positive else '-'}{term.name}({inner})"

    def _argument_text(self, arg: clingo.Symbol, quantity: Quantity | None) -> str:
        if arg.type == clingo.SymbolType.Number:
            return (quantity or PLAIN).text(arg.number)
        if arg.type == clingo.SymbolType.Function and arg.arguments:
            if len(arg.arguments) == 1 and arg.name in self.term_units:
                return self.term_text(arg, (self.term_units[arg.name],))
            return self.term_text(arg, ())
        return str(arg)

    def detail_words(self, detail) -> str:
        """A rejection's triggering values in words, with units: ``largest horizontal dimension 14 in``."""
        if isinstance(detail, tuple):
            return "; ".join(self.detail_words(part) for part in detail)
        try:
            symbol = detail if isinstance(detail, clingo.Symbol) else clingo.parse_term(str(detail))
        except RuntimeError:  # wording that is not a term
            return str(detail).replace("_", " ")
        if symbol.type == clingo.SymbolType.Number:
            return str(symbol.number)
        if symbol.type != clingo.SymbolType.Function:
            return str(symbol)
        if not symbol.name:
            return "; ".join(self.detail_words(arg) for arg in symbol.arguments)
        if not symbol.arguments:
            return symbol.name.replace("_", " ")
        if symbol.name in LABEL_FUNCTORS:
            return label_title(str(symbol))
        quantity = self.term_units.get(symbol.name)
        parts = [(quantity or PLAIN).text(a.number) if a.type == clingo.SymbolType.Number else self.detail_words(a)
                 for a in symbol.arguments]
        return f"{symbol.name.replace('_', ' ')} {', '.join(parts)}"

    def source(self, atom: clingo.Symbol, kb) -> str | None:
        """Where an input fact comes from: ``file: field`` of a descriptor (or of parameters.yaml),
        or ``computed from ...`` for geometry; None when the file does not say."""
        signature = _signature(atom)
        spec = self.facts.get(signature) if signature else None
        if spec is None:
            return None
        if spec.computed:
            return "computed from " + _fill(spec.computed, atom)
        if not spec.field:
            return None
        if spec.file:
            path = Path(kb.root) / spec.file
        else:
            first = atom.arguments[0] if atom.arguments else None
            entry = kb.descriptors.by_name(first.name) if first is not None and first.type == clingo.SymbolType.Function else None
            if entry is None:
                return None
            path = entry.path
        from .kb import display_path

        return f"{display_path(path)}: {_fill(spec.field, atom)}"


def label_title(label: str) -> str:
    """A label as the thesis words it: ``constraint(2)`` -> ``Constraint 2``, ``rule(6)`` -> ``Rule 6``
    (other labels, e.g. ``criterion(xylo_lay_across)``, as written)."""
    for prefix, word in (("constraint(", "Constraint"), ("rule(", "Rule")):
        if label.startswith(prefix) and label.endswith(")"):
            return f"{word} {label[len(prefix):-1]}"
    return label


def load_presentation(root: Path) -> Presentation:
    """Read ``explain/presentation.yaml`` of a knowledge base (none: nothing folded, no units)."""
    path = Path(root) / PRESENTATION_FILE
    if not path.is_file():
        return Presentation()
    data = read_yaml(path)
    validator = Validator(path, "presentation")
    validator.check_mapping(data, SCHEMAS["presentation"])
    result = Presentation()
    for index, group in enumerate(data["scaffolding"]):
        fold = Fold(group["name"], group["says"])
        result.folds.append(fold)
        for position, text in enumerate(group["predicates"]):
            result.scaffolding[_parse_signature(validator, text, f"scaffolding[{index}].predicates[{position}]")] = fold
    titles = data.get("titles") or {}
    if not isinstance(titles, dict) or not all(isinstance(k, str) and isinstance(v, str) for k, v in titles.items()):
        raise validator.fail("titles", "must map each label (e.g. constraint(2)) to a few words of text")
    result.titles = {label.replace(" ", ""): words for label, words in titles.items()}
    terms = data["units"]["terms"]
    if not isinstance(terms, dict):
        raise validator.fail("units.terms", "must map each unit to a list of names")
    for unit, names in terms.items():
        if not isinstance(unit, str) or not unit or not isinstance(names, list):
            raise validator.fail(f"units.terms.{unit}", "must be a unit (text) with a list of names")
        for position, name in enumerate(names):
            if not isinstance(name, str) or not _SIGNATURE.match(f"{name}/0"):
                raise validator.fail(f"units.terms.{unit}[{position}]", f"must be a lower-case name, got {name!r}")
            result.term_units[name] = Quantity.measure(unit)
    facts = data["units"]["facts"]
    if not isinstance(facts, dict):
        raise validator.fail("units.facts", "must map each predicate (name/arity) to its units and origin")
    for text, spec in facts.items():
        where = f"units.facts.{text}"
        signature = _parse_signature(validator, text, where)
        if not isinstance(spec, dict) or set(spec) - {"units", "field", "file", "computed"}:
            raise validator.fail(where, "must be a mapping of units, field, file and computed")
        units = spec.get("units") or [None] * signature[1]
        if not isinstance(units, list) or len(units) != signature[1]:
            raise validator.fail(f"{where}.units", f"must list one unit (or ~) per argument: {signature[1]}")
        if any(u is not None and (not isinstance(u, str) or not u) for u in units):
            raise validator.fail(f"{where}.units", "each unit must be text (in, in², °, 1, key) or ~")
        for key in ("field", "file", "computed"):
            if spec.get(key) is not None and not isinstance(spec[key], str):
                raise validator.fail(f"{where}.{key}", "must be text")
            for number in _PLACEHOLDER.findall(spec.get(key) or ""):
                if not 1 <= int(number) <= signature[1]:
                    raise validator.fail(f"{where}.{key}", f"{{{number}}} names no argument of {text}")
        result.facts[signature] = FactSpec(tuple(units), spec.get("field"), spec.get("file"), spec.get("computed"))
    return result


def _parse_signature(validator: Validator, text, where: str) -> Signature:
    match = _SIGNATURE.match(text) if isinstance(text, str) else None
    if not match:
        raise validator.fail(where, f"must be a predicate as name/arity, got {text!r}")
    return match["name"], int(match["arity"])


def _signature(atom: clingo.Symbol) -> Signature | None:
    if atom.type != clingo.SymbolType.Function or not atom.name:
        return None
    return atom.name, len(atom.arguments)


def _fill(template: str, atom: clingo.Symbol) -> str:
    return _PLACEHOLDER.sub(lambda m: str(atom.arguments[int(m[1]) - 1]), template)
