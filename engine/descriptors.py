"""Loading the knowledge base's YAML files into typed, validated entries.

Every file under ``kb/descriptors/`` and ``kb/observations/`` holds one entry (a mapping) or
a list of entries. Each entry says its ``kind``; it is checked against its schema
(:mod:`engine.schema`), then names must be unique across the whole knowledge base and every
reference must name a known entry. The first problem found is raised as a
:class:`~engine.errors.KBError` naming the file, the entry and the field.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from .errors import KBError
from .schema import SCHEMAS, Validator, check_part

try:  # the C loader is several times faster; PyYAML falls back to Python where it is absent
    from yaml import CSafeLoader as _FastLoader
except ImportError:  # pragma: no cover
    from yaml import SafeLoader as _FastLoader


class _Loader(_FastLoader):
    """The safe loader, refusing a key written twice in one mapping (YAML would keep the last)."""

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            first: dict = {}
            for key_node, _ in node.value:
                if key_node.tag == "tag:yaml.org,2002:merge":
                    continue  # merged keys may be overridden: that is what a merge is for
                key = self.construct_object(key_node, deep=True)
                try:
                    if key in first:
                        raise yaml.constructor.ConstructorError(
                            None, None, f"the key {key!r} is written twice (first on line {first[key]})",
                            key_node.start_mark)
                    first[key] = key_node.start_mark.line + 1
                except TypeError:  # an unhashable key: the constructor says so below
                    pass
        return super().construct_mapping(node, deep)


@dataclass(frozen=True)
class Entry:
    """A validated descriptor: its kind, name, source file and the YAML mapping itself."""

    kind: str
    name: str
    path: Path
    data: dict

    def get(self, key: str, default: Any = None) -> Any:
        """A top-level field of the descriptor, or ``default``."""
        value = self.data.get(key, default)
        return default if value is None else value

    def resolved(self) -> dict:
        """The descriptor with its mesh parts' paths made absolute (they are relative to its file)."""
        parts = self.data.get("parts") or []
        if not any(part.get("shape") == "mesh" for part in parts):
            return dict(self.data)
        return {**self.data, "parts": [{**part, "path": str((self.path.parent / part["path"]).resolve())}
                                       if part.get("shape") == "mesh" else part for part in parts]}


@dataclass(frozen=True)
class Maneuver:
    """One transcribed human maneuver of an observation file (section 4.3)."""

    name: str
    path: Path
    order: int
    data: dict


@dataclass
class Descriptors:
    """All entries of a knowledge base, by kind, in load order."""

    objects: list[Entry] = field(default_factory=list)
    agents: list[Entry] = field(default_factory=list)
    supports: list[Entry] = field(default_factory=list)
    observations: list[Entry] = field(default_factory=list)
    maneuvers: list[Maneuver] = field(default_factory=list)
    rooms: list[Entry] = field(default_factory=list)

    def by_name(self, name: str) -> Entry | None:
        """The object, agent or support called ``name``, if any."""
        for entry in (*self.objects, *self.agents, *self.supports):
            if entry.name == name:
                return entry
        return None


#: The largest YAML file read (the shipped knowledge base's largest is under 50 KiB): a bigger
#: one is refused before it is read, not parsed into memory.
MAX_YAML_BYTES = 4 * 1024 * 1024


def read_yaml(path: Path) -> Any:
    """Parse one YAML file; a syntax error becomes ``file:line:col: message``."""
    try:
        size = path.stat().st_size
        if size > MAX_YAML_BYTES:
            raise KBError(f"{path}: {size:,} bytes; a YAML file manip reads may have at most {MAX_YAML_BYTES:,}")
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise KBError(f"{path}: cannot read: {error.strerror}") from None
    except UnicodeDecodeError:
        raise KBError(f"{path}: not UTF-8 text") from None
    try:
        return yaml.load(text, Loader=_Loader)
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        line, column = (mark.line + 1, mark.column + 1) if mark else (1, 1)
        problem = error.problem or error.context or "malformed YAML"
        raise KBError(f"{path}:{line}:{column}: malformed YAML: {problem}") from None
    except yaml.YAMLError as error:
        raise KBError(f"{path}: malformed YAML: {error}") from None


def load_descriptors(paths: list[Path]) -> Descriptors:
    """Load and validate descriptor and observation files, then check names and references."""
    result = Descriptors()
    seen: dict[str, Path] = {}
    references = []
    for path in paths:
        document = read_yaml(path)
        entries = document if isinstance(document, list) else [document]
        for index, data in enumerate(entries):
            entry, refs = _validate_entry(path, index, data)
            if entry.name in seen:
                raise KBError(
                    f"{path}: {entry.kind} '{entry.name}', field 'name': duplicate name "
                    f"(already defined in {seen[entry.name]})"
                )
            seen[entry.name] = path
            references.extend(refs)
            if entry.kind == "observations":
                result.observations.append(entry)
                for maneuver in entry.data["maneuvers"]:
                    name = maneuver["name"]
                    if name in seen:
                        raise KBError(
                            f"{path}: maneuver '{name}', field 'name': duplicate name (already defined in {seen[name]})"
                        )
                    seen[name] = path
                    result.maneuvers.append(Maneuver(name, path, len(result.maneuvers) + 1, maneuver))
            else:
                getattr(result, entry.kind + "s").append(entry)
    _check_references(result, references)
    _check_conventions(result)
    _check_rooms(result)
    return result


def _validate_entry(path: Path, index: int, data: Any) -> tuple[Entry, list]:
    where = f"entry {index + 1}"
    if not isinstance(data, dict):
        raise KBError(f"{path}: {where}: must be a mapping of fields, got {type(data).__name__}")
    kind = data.get("kind")
    name = data.get("name")
    if isinstance(name, str):
        where = f"{kind if isinstance(kind, str) else 'entry'} '{name}'"
    if kind is None:
        raise KBError(f"{path}: {where}, field 'kind': missing required field")
    if not isinstance(kind, str) or kind not in SCHEMAS or kind == "parameters":
        kinds = ", ".join(k for k in SCHEMAS if k != "parameters")
        raise KBError(f"{path}: {where}, field 'kind': must be one of {kinds}, got {kind!r}")
    validator = Validator(path, where)
    validator.check_mapping(data, SCHEMAS[kind])
    for part_index, part in enumerate(data.get("parts") or []):
        check_part(validator, part, f"parts[{part_index}]")
        if part.get("shape") == "mesh":
            mesh_path = (path.parent / part["path"]).resolve()
            if not mesh_path.is_file():
                raise validator.fail(f"parts[{part_index}].path", f"no such mesh file: {mesh_path}")
    if kind == "support" and data["type"] == "surface" and not data.get("parts"):
        raise validator.fail("parts", "missing required field (a surface support needs its shape)")
    if kind == "support" and data["type"] == "hanging" and not data.get("size_class"):
        raise validator.fail("size_class", "missing required field (a hanging support is for large or small objects)")
    part_names = [part["name"] for part in data.get("parts") or []]
    for part_index, part_name in enumerate(part_names):
        if part_names.index(part_name) != part_index:
            raise validator.fail(f"parts[{part_index}].name", f"duplicate part name {part_name!r}")
    return Entry(kind, name, path, data), validator.references


def _check_references(descriptors: Descriptors, references: list) -> None:
    known = {
        "object": {entry.name for entry in descriptors.objects},
        "maneuver": {maneuver.name for maneuver in descriptors.maneuvers},
    }
    for ref in references:
        if ref.name not in known[ref.kind]:
            raise KBError(f"{ref.path}: {ref.entry}, field '{ref.field_path}': unknown {ref.kind} '{ref.name}'")


APPROACHES = ("front", "side")


def _check_conventions(descriptors: Descriptors) -> None:
    """Appendix B conventions must name orientations and approach directions that exist."""
    for entry in descriptors.objects:
        conventions = entry.get("conventions", {})
        orientations = set(entry.get("orientations", {})) | {"flat", "upright", "upside_down"}
        for kind, names in (("orientation", orientations), ("approach", set(APPROACHES))):
            for key, value in (conventions.get(kind) or {}).items():
                for field_name, name in ((f"conventions.{kind}.{key}", key), (f"conventions.{kind}.{key}", value)):
                    if name not in names:
                        raise KBError(
                            f"{entry.path}: object '{entry.name}', field '{field_name}': unknown {kind} '{name}' "
                            f"(known: {', '.join(sorted(names))})"
                        )


#: A room's navigation grid may have at most this many points (a finer grid_step is refused
#: rather than left to exhaust memory).
MAX_GRID_POINTS = 50_000


def _check_rooms(descriptors: Descriptors) -> None:
    """A room's places must name supports and receivers, its footprints agents; every place and
    the robot's start must lie inside the room, every placed receiver must have a footprint
    (``footprints`` or its descriptor's ``receiving.cavity_opening``), and the grid must not be
    too fine."""
    supports = {entry.name for entry in descriptors.supports}
    agents = {entry.name: entry for entry in descriptors.agents}
    receivers = {name for name, entry in agents.items() if "receiver" in entry.data["roles"]}
    for entry in descriptors.rooms:
        validator = Validator(entry.path, f"room '{entry.name}'")
        width, depth = entry.data["size"]
        footprints = entry.get("footprints", {})
        for name in footprints:
            if name not in agents:
                raise validator.fail(f"footprints.{name}", f"unknown agent '{name}' (known: {', '.join(sorted(agents))})")
        placed = [("robot_start.position", entry.data["robot_start"]["position"])]
        for name, place in entry.data["places"].items():
            if name not in supports | receivers:
                known = ", ".join(sorted(supports | receivers))
                raise validator.fail(f"places.{name}", f"unknown support or receiver '{name}' (known: {known})")
            if name in receivers and name not in footprints and not agents[name].get("receiving", {}).get("cavity_opening"):
                raise validator.fail(f"footprints.{name}", f"missing: receiver '{name}' has a place but no footprint "
                                                           "(give its radius here, or a receiving.cavity_opening in its descriptor)")
            placed.append((f"places.{name}.position", place["position"]))
        for field_path, (x, y) in placed:
            if not (0 <= x <= width and 0 <= y <= depth):
                raise validator.fail(field_path, f"({x}, {y}) lies outside the {width} x {depth} in room")
        step = entry.data["navigation"]["grid_step"]
        points = (width / step + 1) * (depth / step + 1)
        if points > MAX_GRID_POINTS:
            raise validator.fail("navigation.grid_step", f"{step} in is too fine for a {width} x {depth} in room: "
                                                         f"{points:,.0f} grid points (at most {MAX_GRID_POINTS:,})")


def orientations_of(descriptor: dict, params: dict) -> dict:
    """Orientation name -> Euler angles: the defaults overridden by the descriptor."""
    merged = dict(params.get("default_orientations", {}))
    merged.update(descriptor.get("orientations") or {})
    return merged
