"""Numbers of the knowledge base as quantities a person reads: ``14000`` -> ``14 in``.

Every measure reaches clingo as an integer in thousandths of its unit (engine/facts.py). A
:class:`Quantity` is how a raw integer relates to what it measures: its unit (a product of
powers of base units: ``in``, ``°``, ``lb``, ...) and its scale ``s``, the raw value being the
true value times ``1000 ** s``. A fact's measure has scale 1; a count has no unit and scale 0.
Arithmetic in rules combines them as the integers combine: a product adds units' powers and
scales, a quotient subtracts them, a sum keeps its measured operand's. A literal ``1000``
in a rule is read as 1 at scale 1 (the knowledge base's way of keeping a ratio in
thousandths: ``Palm * 1000 / Area``); other literals are plain numbers at scale 0.
"""

from __future__ import annotations

from dataclasses import dataclass

SCALE = 1000

#: How unit names are written; a power above 1 of ``in`` is written ``in²``, ``in³``.
_SUPERSCRIPTS = {2: "²", 3: "³"}
_WRITTEN = {"in²": (("in", 2),), "in³": (("in", 3),)}


@dataclass(frozen=True)
class Quantity:
    """The unit and the scale of a raw integer (see the module's docstring)."""

    unit: tuple[tuple[str, int], ...] = ()  # (base unit, power), sorted, no zero powers
    scale: int = 0

    @classmethod
    def measure(cls, unit: str) -> "Quantity":
        """A fact's measure in ``unit`` (``in``, ``in²``, ``°``, ``1`` for a ratio, ...)."""
        if unit == "1":
            return cls((), 1)
        return cls(_WRITTEN.get(unit, ((unit, 1),)), 1)

    def times(self, other: "Quantity") -> "Quantity":
        return Quantity(_combine(self.unit, other.unit, 1), self.scale + other.scale)

    def divided_by(self, other: "Quantity") -> "Quantity":
        return Quantity(_combine(self.unit, other.unit, -1), self.scale - other.scale)

    @property
    def is_measure(self) -> bool:
        return bool(self.unit) or self.scale != 0

    def text(self, raw: int) -> str:
        """The raw integer as the quantity it stands for: ``14 in``, ``0.84``, ``7``."""
        if not self.is_measure:
            return str(raw)
        value = f"{raw / SCALE ** self.scale:.6g}" if self.scale else str(raw)
        unit = _unit_text(self.unit)
        if not unit:
            return value
        return f"{value}{unit}" if unit == "°" else f"{value} {unit}"  # 5°, but 60 °C and 14 in


PLAIN = Quantity()
#: A literal 1000 in a rule (see the module's docstring).
LITERAL_THOUSAND = Quantity((), 1)


def literal(value: int) -> Quantity:
    """The quantity of a number written in a rule."""
    return LITERAL_THOUSAND if value == SCALE else PLAIN


def sum_of(left: Quantity | None, right: Quantity | None) -> Quantity | None:
    """A sum or difference: its measured operand's quantity (the other may be a literal)."""
    for side in (left, right):
        if side is not None and side.unit:
            return side
    for side in (left, right):
        if side is not None and side.is_measure:
            return side
    return left if left is not None else right


def _combine(a: tuple, b: tuple, sign: int) -> tuple:
    powers: dict[str, int] = dict(a)
    for base, power in b:
        powers[base] = powers.get(base, 0) + sign * power
    return tuple(sorted((base, power) for base, power in powers.items() if power))


def _unit_text(unit: tuple) -> str:
    def written(base, power):
        return base if power == 1 else base + _SUPERSCRIPTS.get(power, f"^{power}")

    above = "·".join(written(b, p) for b, p in unit if p > 0)
    below = "·".join(written(b, -p) for b, p in unit if p < 0)
    return f"{above or '1'}/{below}" if below else above
