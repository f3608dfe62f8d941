"""Declarative schemas of the knowledge base's YAML files, and the validator that checks them.

A schema is a mapping from field name to :class:`Field`. The validator reports the first
problem as a :class:`KBError` naming the file, the entry and the dotted field path.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .errors import KBError

NAME_PATTERN = re.compile(r"^[a-z][a-z0-9_]*$")

#: The largest magnitude a number may have: facts are integers in thousandths and clingo's
#: integers have 32 bits.
MAX_MAGNITUDE = 2_000_000


@dataclass(frozen=True)
class Field:
    """One field of a schema.

    ``kind`` is one of: ``name`` (an identifier usable as an ASP constant), ``text``,
    ``bool``, ``int`` (non-negative integer), ``positive`` (a number > 0), ``number``,
    ``nonnegative``, ``vector`` (``length`` numbers), ``size`` (``length`` positive numbers),
    ``enum`` (one of ``choices``), ``mapping`` (nested ``schema``), ``dict`` (free keys that
    are names, each value checked as ``item``), ``list`` (each element checked as ``item``),
    ``ref`` (the name of another entry of kind ``ref``), ``any``.
    """

    kind: str
    required: bool = False
    choices: tuple = ()
    schema: dict | None = None
    item: "Field | None" = None
    length: int = 3
    ref: str | None = None
    non_empty: bool = False
    bounds: tuple[int, int] | None = None   # an int's least and greatest value
    count: int | None = None                # a list's exact length


@dataclass
class Reference:
    """A reference to another entry, checked once every file is loaded."""

    path: Path
    entry: str
    field_path: str
    kind: str
    name: str


@dataclass
class Validator:
    """Validates one entry of one file, collecting references for a later check."""

    path: Path
    entry: str
    references: list[Reference] = field(default_factory=list)

    def fail(self, field_path: str, message: str) -> KBError:
        where = f"{self.path}: {self.entry}"
        if field_path:
            where += f", field '{field_path}'"
        return KBError(f"{where}: {message}")

    def check_mapping(self, data: Any, schema: dict, field_path: str = "") -> None:
        """Check a mapping against a schema: types, required fields, no unknown fields."""
        if not isinstance(data, dict):
            raise self.fail(field_path, f"must be a mapping, got {_describe(data)}")
        for key in data:
            if key not in schema:
                known = ", ".join(sorted(schema))
                raise self.fail(_join(field_path, str(key)), f"unknown field (known fields: {known})")
        for key, spec in schema.items():
            if key not in data or data[key] is None:
                if spec.required:
                    raise self.fail(_join(field_path, key), "missing required field")
                continue
            self.check_value(data[key], spec, _join(field_path, key))

    def check_value(self, value: Any, spec: Field, field_path: str) -> None:
        """Check one value against its field specification."""
        kind = spec.kind
        if kind == "any":
            return
        if kind == "name" or kind == "ref":
            if not isinstance(value, str) or not NAME_PATTERN.match(value):
                raise self.fail(field_path, f"must be a lower-case name (letters, digits, _), got {_describe(value)}")
            if kind == "ref":
                self.references.append(Reference(self.path, self.entry, field_path, spec.ref, value))
            return
        if kind == "text":
            if not isinstance(value, str):
                raise self.fail(field_path, f"must be text, got {_describe(value)}")
            return
        if kind == "bool":
            if not isinstance(value, bool):
                raise self.fail(field_path, f"must be true or false, got {_describe(value)}")
            return
        if kind == "int":
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                raise self.fail(field_path, f"must be a non-negative integer, got {_describe(value)}")
            if spec.bounds and not spec.bounds[0] <= value <= spec.bounds[1]:
                raise self.fail(field_path, f"must be an integer from {spec.bounds[0]} to {spec.bounds[1]}, got {value}")
            return
        if kind in ("number", "positive", "nonnegative"):
            self._check_number(value, kind, field_path)
            return
        if kind in ("vector", "size"):
            if not isinstance(value, list) or len(value) != spec.length:
                raise self.fail(field_path, f"must be a list of {spec.length} numbers, got {_describe(value)}")
            for index, element in enumerate(value):
                self._check_number(element, "positive" if kind == "size" else "number", f"{field_path}[{index}]")
            return
        if kind == "enum":
            if value not in spec.choices:
                raise self.fail(field_path, f"must be one of {', '.join(map(str, spec.choices))}, got {_describe(value)}")
            return
        if kind == "mapping":
            self.check_mapping(value, spec.schema or {}, field_path)
            return
        if kind == "dict":
            if not isinstance(value, dict):
                raise self.fail(field_path, f"must be a mapping, got {_describe(value)}")
            for key, element in value.items():
                if not isinstance(key, str) or not NAME_PATTERN.match(key):
                    raise self.fail(_join(field_path, str(key)), "keys must be lower-case names")
                self.check_value(element, spec.item, _join(field_path, key))
            return
        if kind == "list":
            if not isinstance(value, list):
                raise self.fail(field_path, f"must be a list, got {_describe(value)}")
            if spec.non_empty and not value:
                raise self.fail(field_path, "must not be empty")
            if spec.count is not None and len(value) != spec.count:
                raise self.fail(field_path, f"must be a list of {spec.count}, got {len(value)}")
            for index, element in enumerate(value):
                self.check_value(element, spec.item, f"{field_path}[{index}]")
            return
        raise AssertionError(f"unknown field kind {kind}")

    def _check_number(self, value: Any, kind: str, field_path: str) -> None:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.fail(field_path, f"must be a number, got {_describe(value)}")
        if not abs(value) <= MAX_MAGNITUDE:  # also refuses NaN
            raise self.fail(field_path, f"must be between -{MAX_MAGNITUDE:,} and {MAX_MAGNITUDE:,}, got {value}")
        if kind == "positive" and not value > 0:
            raise self.fail(field_path, f"must be greater than zero, got {value}")
        if kind == "nonnegative" and value < 0:
            raise self.fail(field_path, f"must not be negative, got {value}")


def _join(prefix: str, key: str) -> str:
    return f"{prefix}.{key}" if prefix else key


def _describe(value: Any) -> str:
    if value is None:
        return "nothing"
    if isinstance(value, bool):
        return f"the boolean {str(value).lower()}"
    if isinstance(value, str):
        return f"the text {value!r}"
    if isinstance(value, (int, float)):
        return f"the number {value}"
    if isinstance(value, list):
        return f"a list of {len(value)}"
    if isinstance(value, dict):
        return "a mapping"
    return type(value).__name__


# --- the schemas -----------------------------------------------------------------------

NAME = Field("name", required=True)
LABEL = Field("text")
BOOL = Field("bool")

PART_COMMON = {
    "name": NAME,
    "shape": Field("enum", required=True, choices=("box", "sphere", "cylinder", "rope", "torus", "half_cylinder", "mesh")),
    "center": Field("vector"),
    "material": Field("name"),
    "role": Field("enum", choices=("body", "handle", "ring", "grip", "lever", "knob", "rod")),
    "flexible": BOOL,
}

#: Shape-specific fields of a part (Table 3.2's shape classes, as composed primitives).
PART_SHAPES = {
    "box": {"size": Field("size", required=True)},
    "sphere": {"radius": Field("positive", required=True)},
    "cylinder": {"radius": Field("positive", required=True), "length": Field("positive", required=True), "axis": Field("vector")},
    "rope": {"radius": Field("positive", required=True), "length": Field("positive", required=True), "axis": Field("vector")},
    "torus": {"major_radius": Field("positive", required=True), "minor_radius": Field("positive", required=True), "axis": Field("vector")},
    "half_cylinder": {
        "radius": Field("positive", required=True),
        "length": Field("positive", required=True),
        "axis": Field("vector"),
        "flat_normal": Field("vector"),
    },
    "mesh": {"path": Field("text", required=True), "scale": Field("positive")},
}

#: Table 3.2: object physical properties beyond the shape (all optional; "room for the rest").
OBJECT_PROPERTIES = {
    **{key: BOOL for key in (
        "has_handles", "has_sharp_feature", "is_box", "has_box_feature", "is_pyramid", "has_pyramid_feature",
        "is_polygon_3d", "has_polygon_3d_feature", "is_polygon_2d", "has_polygon_2d_feature", "is_cylinder",
        "has_cylinder_feature", "is_cone", "has_cone_feature", "is_sphere", "has_sphere_feature", "is_toroid",
        "has_toroid_feature", "is_rigid", "is_flexible", "has_cavity", "conductive", "magnetic", "reflective",
        "has_flat_surface", "is_solid", "is_liquid", "is_gas", "has_light_source", "toxic", "has_smell", "edible",
        "alive", "is_gift")},
    "number_of_handles": Field("int"),
    "actual_volume": Field("positive"),
    "bounding_volume": Field("positive"),
    "weight": Field("positive"),
    "center_of_mass_vicon": Field("vector"),
    "center_of_mass_ground": Field("vector"),
    "cavity_volume": Field("positive"),
    "temperature": Field("number"),
    "conductive_locations": Field("list", item=Field("text")),
    "magnetic_locations": Field("list", item=Field("text")),
    "reflective_locations": Field("list", item=Field("text")),
    "flat_surface_locations": Field("list", item=Field("text")),
    "material": Field("text"),
    "colour": Field("text"),
}

OBJECT = {
    "kind": Field("enum", required=True, choices=("object",)),
    "name": NAME,
    "label": LABEL,
    "set": Field("name", required=True),
    "catalogue_order": Field("int"),
    # per orientation, the order a training catalogue lists the navigation approaches in
    # (alphabetical where not given: front, side)
    "catalogue_approach_order": Field("dict", item=Field("list", item=Field("enum", choices=("front", "side")))),
    "hybrid_of": Field("list", item=Field("ref", ref="object")),
    "parts": Field("list", required=True, non_empty=True, item=Field("any")),
    "orientations": Field("dict", item=Field("vector")),
    "conventions": Field("mapping", schema={
        "orientation": Field("dict", item=Field("name")),
        "approach": Field("dict", item=Field("name")),
    }),
    "properties": Field("mapping", schema=OBJECT_PROPERTIES),
    "notes": LABEL,
}

#: Table 3.1: agent descriptors.
AGENT = {
    "kind": Field("enum", required=True, choices=("agent",)),
    "name": NAME,
    "label": LABEL,
    "agent_type": Field("enum", required=True, choices=("robot", "human", "receptacle")),
    "physical": BOOL,
    "virtual": BOOL,
    "roles": Field("list", required=True, non_empty=True, item=Field("enum", choices=("manipulator", "receiver"))),
    "height": Field("positive", required=True),
    "shoulder_height": Field("positive"),
    "arm_length": Field("positive"),
    "arms": Field("int", required=True),
    "mobile": BOOL,
    "can_manipulate": BOOL,
    "can_manipulate_magnets": BOOL,
    "can_bend_forward": BOOL,
    "has_face": BOOL,
    "has_eyes": BOOL,
    "end_effectors": Field("mapping", schema={
        "type": Field("name", required=True),
        "count": Field("int", required=True),
        "palm_area": Field("positive"),
        "palm_width": Field("positive"),
        "palm_opens_flat": BOOL,
    }),
    "tactile_sensors": Field("mapping", schema={key: BOOL for key in ("end_effectors", "head", "whole_body", "whole_arm")}),
    "reach": Field("mapping", schema={
        "safe_vertical_range": Field("positive", required=True),
        "range_start_height": Field("nonnegative", required=True),
    }),
    "receiving": Field("mapping", schema={
        "arm_gap": Field("positive"),
        "rod_diameter": Field("positive"),
        "unbounded_range": BOOL,
        "own_grasp": BOOL,
        "cavity_opening": Field("size", length=2),
        "cavity_depth": Field("positive"),
        "approach": Field("enum", choices=("front", "any")),
    }),
    "notes": LABEL,
}

SUPPORT = {
    "kind": Field("enum", required=True, choices=("support",)),
    "name": NAME,
    "label": LABEL,
    "type": Field("enum", required=True, choices=("surface", "hanging")),
    "catalogue_order": Field("int"),
    "parts": Field("list", non_empty=True, item=Field("any")),
    "size_class": Field("enum", choices=("large", "small")),
    "hold_height": Field("positive"),
    "notes": LABEL,
}

#: Section 4.3: one transcribed human maneuver of the pilot study.
MANEUVER = {
    "name": NAME,
    "label": Field("text", required=True),
    "kind": Field("enum", required=True, choices=("grasp", "retract", "release", "carry", "navigation")),
    "hands": Field("int"),
    "requires": Field("list", item=Field("enum", choices=(
        "whole_body_manipulation", "whole_arm_manipulation", "flat_open_palm", "approach_behind_human",
        "regrasp", "reach_above_head"))),
    "direction": Field("enum", choices=("upward", "downward", "outward")),
    "grasp_style": Field("enum", choices=("press", "wrap", "push", "closure", "scoop", "turn")),
    "robot_maneuver": Field("text"),
    "alternative": Field("ref", ref="maneuver"),
    "source": Field("text"),
    "notes": LABEL,
}

OBSERVATIONS = {
    "kind": Field("enum", required=True, choices=("observations",)),
    "name": NAME,
    "label": LABEL,
    "source": LABEL,
    "maneuvers": Field("list", required=True, non_empty=True, item=Field("mapping", schema=MANEUVER)),
}

PARAMETERS = {
    "kind": Field("enum", required=True, choices=("parameters",)),
    "geometry": Field("mapping", required=True, schema={
        # mesh resolutions: too few facets make no solid, too many no end of computing
        "cylinder_sections": Field("int", required=True, bounds=(3, 1024)),
        "sphere_subdivisions": Field("int", required=True, bounds=(0, 7)),
        "torus_sections": Field("list", required=True, item=Field("int", bounds=(3, 512)), count=2),   # around the ring, the tube
        "tilt_degrees": Field("positive", required=True),
        "tilt_directions": Field("int", required=True, bounds=(1, 360)),
        "roll_tilt_degrees": Field("positive", required=True),
        "contact_band": Field("positive", required=True),
        "min_flat_face_area": Field("positive", required=True),
        "flat_face_sharp_share": Field("positive", required=True),
        "face_down_degrees": Field("positive", required=True),
        "press_contact_depth": Field("positive", required=True),
        "vertical_member_degrees": Field("positive", required=True),
        "part_centre_offset": Field("positive", required=True),
        "part_end_tolerance": Field("positive", required=True),
        "hang_over_com_horizontal": Field("positive", required=True),
        "hang_over_com_height": Field("positive", required=True),
        "default_orientations": Field("dict", required=True, item=Field("vector")),
    }),
    "reasoning": Field("dict", required=True, item=Field("number")),
    "limits": Field("mapping", schema={   # engine/limits.py: grounding a knowledge base with user rule files
        "grounding_seconds": Field("positive", required=True),
        "grounding_memory_mb": Field("positive", required=True),
    }),
    "intake": Field("mapping", schema={   # engine/intake.py: deriving a descriptor from a mesh
        "attachment_tolerance": Field("positive", required=True),
        "rod_max_thickness": Field("positive", required=True),
        "rod_min_aspect": Field("positive", required=True),
        "rod_min_length": Field("positive", required=True),
        "rod_slice_step": Field("positive", required=True),
    }),
    "ranking": Field("mapping", required=True, schema={
        "unfit_after_failures": Field("int", required=True),
        "equivalent_sample_size": Field("positive", required=True),
        "tie_seed": Field("int", required=True),
    }),
}

#: Section 2.5, 4.7: the room the robot navigates (positions in inches, directions in degrees
#: counter-clockwise from +x). Which names ``places`` and ``footprints`` may use is checked
#: once every file is loaded (engine/descriptors.py).
PLACE = {
    "position": Field("vector", required=True, length=2),
    "facing": Field("number", required=True),
}

#: A box in the room's way (thesis 7.3.1): its size (width across its front, depth, height), its
#: centre on the floor, the direction its front faces, and the height of its underside.
OBSTACLE = {
    "box": Field("size", required=True, length=3),
    "position": Field("vector", required=True, length=2),
    "facing": Field("number"),
    "base": Field("nonnegative"),
}

ROOM = {
    "kind": Field("enum", required=True, choices=("room",)),
    "name": NAME,
    "label": LABEL,
    "size": Field("size", required=True, length=2),
    "robot_start": Field("mapping", required=True, schema={
        "position": Field("vector", required=True, length=2),
        "heading": Field("number", required=True),
    }),
    "places": Field("dict", required=True, item=Field("mapping", schema=PLACE)),
    "footprints": Field("dict", item=Field("positive")),
    "obstacles": Field("dict", item=Field("mapping", schema=OBSTACLE)),
    "navigation": Field("mapping", required=True, schema={
        "grid_step": Field("positive", required=True),
        "robot_radius": Field("positive", required=True),
        "approach_distance": Field("mapping", required=True, schema={
            "object": Field("positive", required=True),
            "receiver": Field("positive", required=True),
        }),
    }),
    "notes": LABEL,
}

#: kb/explain/presentation.yaml: how explanations show the knowledge base (engine/presentation.py
#: checks the units' names and the predicates' signatures).
PRESENTATION = {
    "kind": Field("enum", required=True, choices=("presentation",)),
    "scaffolding": Field("list", required=True, item=Field("mapping", schema={
        "name": Field("name", required=True),
        "says": Field("text", required=True),
        "predicates": Field("list", required=True, item=Field("text")),
    })),
    "titles": Field("any"),
    "units": Field("mapping", required=True, schema={
        "terms": Field("any", required=True),
        "facts": Field("any", required=True),
    }),
}

SCHEMAS = {"object": OBJECT, "agent": AGENT, "support": SUPPORT, "observations": OBSERVATIONS, "parameters": PARAMETERS,
           "room": ROOM, "presentation": PRESENTATION}


def check_part(validator: Validator, part: Any, field_path: str) -> None:
    """Check one part of an object or support: the common fields plus its shape's fields."""
    if not isinstance(part, dict):
        raise validator.fail(field_path, f"must be a mapping, got {_describe(part)}")
    shape = part.get("shape")
    if shape is None:
        raise validator.fail(f"{field_path}.shape", "missing required field")
    validator.check_value(shape, PART_COMMON["shape"], f"{field_path}.shape")
    validator.check_mapping(part, {**PART_COMMON, **PART_SHAPES[shape]}, field_path)
