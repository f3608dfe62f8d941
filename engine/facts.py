"""The one place where Python values become ASP facts.

Facts carry a prefix that says where they come from: ``desc_`` (what a descriptor says),
``geom_`` (what the geometry computed from the meshes), ``obs_`` (transcribed observations),
``param`` (a numeric parameter) and ``scope`` (what a query is restricted to). Every
measure is an integer in thousandths of its unit: lengths in thousandths of an inch,
areas in thousandths of a square inch, volumes in thousandths of a cubic inch, angles in
thousandths of a degree. The vocabulary is documented in ``docs/kb-authoring.md``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Iterator

import clingo

from .descriptors import Descriptors, Entry
from .errors import KBError
from .schema import NAME_PATTERN

#: Facts are integers in thousandths of the knowledge base's units.
SCALE = 1000
#: clingo's integers are 32-bit: no measure in thousandths may pass this (2,147,483 of its unit).
MAX_NUMBER = 2**31 - 1


@dataclass(frozen=True)
class Fact:
    """A ground fact: a predicate name and its arguments (names, numbers, texts, nested facts)."""

    predicate: str
    args: tuple

    def symbol(self) -> clingo.Symbol:
        """The clingo symbol of this fact."""
        return clingo.Function(self.predicate, [_term(arg) for arg in self.args])


@dataclass(frozen=True)
class Text:
    """A quoted string argument (for labels and wording, never for names)."""

    value: str


def milli(value: float) -> int:
    """A measure in the KB's units as an integer in thousandths."""
    return int(round(float(value) * SCALE))


def _term(arg) -> clingo.Symbol:
    if isinstance(arg, Fact):
        return arg.symbol()
    if isinstance(arg, Text):
        return clingo.String(arg.value)
    if isinstance(arg, bool):
        return clingo.Function("true" if arg else "false")
    if isinstance(arg, int):
        return clingo.Number(arg)
    if isinstance(arg, str):
        return clingo.Function(arg)
    raise TypeError(f"cannot turn {arg!r} into an ASP term")


def fact(predicate: str, *args) -> Fact:
    """Shorthand for :class:`Fact`."""
    return Fact(predicate, args)


# --- descriptors ------------------------------------------------------------------------

def object_facts(entry: Entry) -> Iterator[Fact]:
    """What an object descriptor says (Table 3.2)."""
    name = entry.name
    yield fact("desc_object", name)
    yield fact("desc_object_set", name, entry.get("set"))
    yield fact("desc_label", name, Text(entry.get("label", name)))
    if entry.get("catalogue_order") is not None:
        yield fact("desc_catalogue_order", name, entry.get("catalogue_order"))
    for other in entry.get("hybrid_of", []):
        yield fact("desc_hybrid_of", name, other)
    for part in entry.get("parts"):
        part_name = part["name"]
        yield fact("desc_part", name, part_name)
        yield fact("desc_part_shape", name, part_name, part["shape"])
        if part.get("role"):
            yield fact("desc_part_role", name, part_name, part["role"])
        if part.get("material"):
            yield fact("desc_part_material", name, part_name, part["material"])
        if part.get("flexible"):
            yield fact("desc_part_flexible", name, part_name)
    conventions = entry.get("conventions", {})
    for orientation, same in (conventions.get("orientation") or {}).items():
        yield fact("desc_same_orientation", name, orientation, same)
    for approach, same in (conventions.get("approach") or {}).items():
        yield fact("desc_same_approach", name, approach, same)
    for key, value in (entry.get("properties") or {}).items():
        yield from _property_facts("desc_property", name, key, value)


def _property_facts(predicate: str, name: str, key: str, value) -> Iterator[Fact]:
    if isinstance(value, bool):
        yield fact(predicate, name, key, value)
    elif isinstance(value, (int, float)):
        yield fact(predicate, name, key, milli(value))
    elif isinstance(value, str):
        # a name-like value (``front``) is a constant; other wording stays a string
        yield fact(predicate, name, key, value if NAME_PATTERN.match(value) else Text(value))
    # lists (locations) and vectors are descriptive only and do not reach the solver


def agent_facts(entry: Entry) -> Iterator[Fact]:
    """What an agent descriptor says (Table 3.1)."""
    name = entry.name
    data = entry.data
    yield fact("desc_agent", name)
    yield fact("desc_agent_type", name, data["agent_type"])
    yield fact("desc_label", name, Text(entry.get("label", name)))
    for role in data["roles"]:
        yield fact("desc_role", name, role)
    yield fact("desc_height", name, milli(data["height"]))
    yield fact("desc_arms", name, data["arms"])
    for key in ("physical", "virtual", "mobile", "can_manipulate", "can_manipulate_magnets", "can_bend_forward", "has_face", "has_eyes"):
        if data.get(key):
            yield fact("desc_" + key, name)
    for key in ("shoulder_height", "arm_length"):
        if data.get(key) is not None:
            yield fact("desc_" + key, name, milli(data[key]))
    hands = data.get("end_effectors")
    if hands:
        yield fact("desc_end_effector", name, hands["type"], hands["count"])
        if hands.get("palm_area") is not None:
            yield fact("desc_palm_area", name, milli(hands["palm_area"]))
        if hands.get("palm_width") is not None:
            yield fact("desc_palm_width", name, milli(hands["palm_width"]))
        if hands.get("palm_opens_flat"):
            yield fact("desc_palm_opens_flat", name)
    for where, present in (data.get("tactile_sensors") or {}).items():
        if present:
            yield fact("desc_tactile", name, where)
    reach = data.get("reach")
    if reach:
        yield fact("desc_reach", name, milli(reach["safe_vertical_range"]), milli(reach["range_start_height"]))
    for key, value in (data.get("receiving") or {}).items():
        if isinstance(value, list):
            for index, element in enumerate(value, start=1):
                yield fact("desc_receiving", name, key, index, milli(element))
        else:
            yield from _property_facts("desc_receiving", name, key, value)


def support_facts(entry: Entry) -> Iterator[Fact]:
    """What a support descriptor says (Figure 2-8)."""
    name = entry.name
    yield fact("desc_support", name)
    yield fact("desc_support_type", name, entry.get("type"))
    yield fact("desc_label", name, Text(entry.get("label", name)))
    if entry.get("size_class"):
        yield fact("desc_support_size_class", name, entry.get("size_class"))
    if entry.get("hold_height") is not None:
        yield fact("desc_hold_height", name, milli(entry.get("hold_height")))


def maneuver_facts(descriptors: Descriptors) -> Iterator[Fact]:
    """The transcribed pilot-study maneuvers (section 4.3, Figure 4-4)."""
    for maneuver in descriptors.maneuvers:
        name, data = maneuver.name, maneuver.data
        yield fact("obs_maneuver", name)
        yield fact("obs_order", name, maneuver.order)
        yield fact("obs_label", name, Text(data["label"]))
        yield fact("obs_kind", name, data["kind"])
        if data.get("hands") is not None:
            yield fact("obs_hands", name, data["hands"])
        for requirement in data.get("requires") or []:
            yield fact("obs_requires", name, requirement)
        if data.get("robot_maneuver"):
            yield fact("obs_robot_maneuver", name, Text(data["robot_maneuver"]))
        if data.get("alternative"):
            yield fact("obs_alternative", name, data["alternative"])
        if data.get("direction"):
            yield fact("obs_direction", name, data["direction"])
        if data.get("grasp_style"):
            yield fact("obs_grasp_style", name, data["grasp_style"])


def parameter_facts(reasoning: dict) -> Iterator[Fact]:
    """``reasoning`` parameters of parameters.yaml, in thousandths."""
    for key, value in reasoning.items():
        yield fact("param", key, milli(value))


def world_facts(descriptors: Descriptors) -> Iterator[Fact]:
    """The ``desc_`` and ``obs_`` facts of the agents, supports and observations."""
    for entry in descriptors.agents:
        yield from agent_facts(entry)
    for entry in descriptors.supports:
        yield from support_facts(entry)
    yield from maneuver_facts(descriptors)


# --- geometry ---------------------------------------------------------------------------

def geometry_facts(metrics: dict) -> Iterator[Fact]:
    """The ``geom_`` facts of one object's metrics (see engine.geometry for their meaning);
    :class:`~engine.errors.KBError` if one is beyond what clingo's integers hold."""
    for built in _geometry_facts(metrics):
        for value in built.args:
            if isinstance(value, int) and not isinstance(value, bool) and abs(value) > MAX_NUMBER:
                raise KBError(f"object '{metrics['object']}': its {built.predicate.removeprefix('geom_')}, "
                              f"{value / SCALE:,.0f}, is beyond the {MAX_NUMBER / SCALE:,.0f} that clingo's 32-bit "
                              "integers hold in thousandths of its unit: the object is too large for the knowledge base")
        yield built


def _geometry_facts(metrics: dict) -> Iterator[Fact]:
    name = metrics["object"]
    yield fact("geom_volume", name, milli(metrics["volume"]))
    yield fact("geom_surface_area", name, milli(metrics["surface_area"]))
    yield fact("geom_bounding_volume", name, milli(metrics["bounding_volume"]))
    yield fact("geom_largest_dimension", name, milli(metrics["largest_dimension"]))
    yield fact("geom_thickness_ratio", name, milli(metrics["thickness_ratio"]))
    if metrics.get("single_shape"):
        yield fact("geom_single_shape", name, metrics["single_shape"])
    for first, second in metrics.get("mirror_parts", []):
        yield fact("geom_mirror_parts", name, first, second)
    for part_name, part in metrics["parts"].items():
        yield fact("geom_part_volume", name, part_name, milli(part["volume"]))
        yield fact("geom_part_area", name, part_name, milli(part["surface_area"]))
        yield fact("geom_part_genus", name, part_name, part["genus"])
        yield fact("geom_part_thickness", name, part_name, milli(min(part["extent"])))
        yield fact("geom_part_extent", name, part_name, *(milli(v) for v in part["extent"]))
        if part.get("ring"):
            ring = part["ring"]
            yield fact("geom_ring", name, part_name, milli(ring["inner_diameter"]), milli(ring["outer_diameter"]), milli(ring["tube_diameter"]))
        if part.get("round"):
            yield fact("geom_round", name, part_name)
        for index, face in enumerate(part.get("flat_faces") or [], start=1):
            yield fact("geom_flat_face", name, part_name, index, milli(face["area"]))
    for orientation, values in metrics["orientations"].items():
        yield fact("geom_orientation", name, orientation)
        dx, dy, dz = values["dimensions"]
        yield fact("geom_dimensions", name, orientation, milli(dx), milli(dy), milli(dz))
        yield fact("geom_vertical_dimension", name, orientation, milli(values["vertical_dimension"]))
        yield fact("geom_largest_horizontal_dimension", name, orientation, milli(values["largest_horizontal_dimension"]))
        yield fact("geom_body_largest_horizontal_dimension", name, orientation, milli(values["body_largest_horizontal_dimension"]))
        if values["footprint_symmetric_90"]:
            yield fact("geom_footprint_symmetric", name, orientation)
        if values["flexible_member_vertical"]:
            yield fact("geom_flexible_member_vertical", name, orientation)
        if values["rests_on_flat_face"]:
            yield fact("geom_rests_on_flat_face", name, orientation)
        for axis, offset in values["press_offsets"].items():
            yield fact("geom_press_offset", name, orientation, axis, milli(offset))
        for part_name, position in values["part_positions"].items():
            yield fact("geom_part_side", name, orientation, part_name, position["side"].replace("+", "pos_").replace("-", "neg_"))
            if position["at_top"]:
                yield fact("geom_part_at_top", name, orientation, part_name)
            if position["at_bottom"]:
                yield fact("geom_part_at_bottom", name, orientation, part_name)
            if position["above_center_of_mass"]:
                yield fact("geom_part_above_center_of_mass", name, orientation, part_name)
            for about, height in position["over_com_after_turn"].items():
                yield fact("geom_part_over_com_after_turn", name, orientation, part_name, about, milli(height))
        for support, rest in values["supports"].items():
            yield fact("geom_stability_margin", name, orientation, support, milli(rest["stability_margin"]))
            yield fact("geom_tipping_angle", name, orientation, support, milli(rest["tipping_angle"]))
            yield fact("geom_contact_area", name, orientation, support, milli(rest["contact_area"]))
            yield fact("geom_rest_height", name, orientation, support, milli(rest["rest_height"]))
            if rest["rolls"]:
                yield fact("geom_rolls", name, orientation, support)


def support_geometry_facts(name: str, top: dict) -> Iterator[Fact]:
    """The ``geom_`` facts of a surface support: its top's height and area."""
    yield fact("geom_support_top", name, milli(top["height"]), milli(top["area"]))


def navigation_facts(blocked: Iterable[tuple[str, str, str, tuple[str, ...]]]) -> Iterator[Fact]:
    """``approach_blocked(Target, Support, Approach, Blocker)``: in a scene on Support, the
    approach to Target (``object``, or a receiver) has no usable goal, and Blocker is in the way
    of one (:func:`engine.navigation.blocked_approaches`)."""
    for target, support, approach, blockers in blocked:
        for blocker in blockers:
            yield fact("approach_blocked", target, support, approach, blocker)


def scope_facts(scope: dict[str, str]) -> Iterator[Fact]:
    """Restrict the world to one scene: ``{"object": ..., "orientation": ..., ...}``."""
    for key, value in scope.items():
        yield fact("scope", key, value)


def symbols(facts: Iterable[Fact]) -> list[clingo.Symbol]:
    """The clingo symbols of some facts."""
    return [f.symbol() for f in facts]
