"""The generalisation benchmark's objects (issue 14, item 3): descriptors drawn from the seeded
procedural families of kb/generalise/families.yaml, and meshes taken in through
:mod:`engine.intake`. Every object is written as a descriptor of the scene set ``generalise``,
so the catalogue rules give its scenes and the physics issue's agreement check runs on them.
"""

from __future__ import annotations

import functools
import random
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from .descriptors import read_yaml
from .errors import KBError
from .intake import intake, write_descriptor

SET = "generalise"
FAMILIES = Path("generalise") / "families.yaml"
TARGETS = ("rank1", "rejections", "scenes")   # the measures, as the summary names them


@dataclass(frozen=True)
class BenchmarkObject:
    """One object of the benchmark: its name, family, where it came from and its descriptor."""

    name: str
    family: str
    source: str          # "procedural" or "intake"
    descriptor: Path


@dataclass(frozen=True)
class PlannedObject:
    """One benchmark object before it is written: its family entry of the families file (a
    procedural family, or a mesh entry) and its index in that family."""

    name: str
    family: str
    source: str          # "procedural" or "intake"
    index: int
    entry: dict = field(compare=False, repr=False)


def plan_objects(kb_root: Path, mesh_root: Path, seed: int | None = None, limit: int | None = None,
                 shard: tuple[int, int] | None = None) -> tuple[list[PlannedObject], int]:
    """The benchmark's objects, in order, and the seed they are drawn with: every family's
    (a mesh entry counts the meshes it names); with ``limit``, a seeded sample of that many
    (procedural and intake objects in proportion); with ``shard`` (K, N), only every N-th of
    them from the K-th (the shares of N runs, disjoint, together all)."""
    data = _families(kb_root / FAMILIES)
    seed = data.get("seed", 0) if seed is None else seed
    planned = [("procedural", family["name"], index, family) for family in data.get("families") or []
               for index in range(int(family.get("count", 1)))]
    planned += [("intake", _mesh_family(entry), index, entry) for entry in data.get("meshes") or []
                for index in range(_mesh_count(entry, mesh_root))]
    if limit is not None:
        if limit < 1:
            raise KBError(f"--limit must be at least 1, got {limit}")
        planned = sorted(random.Random(seed).sample(planned, min(limit, len(planned))), key=planned.index)
    if shard is not None:
        planned = planned[shard[0] - 1::shard[1]]
    return [PlannedObject(f"{family}_{index + 1:03d}", family, source, index, entry)
            for source, family, index, entry in planned], seed


def write_object(planned: PlannedObject, kb_root: Path, folder: Path, intake_params: dict, mesh_root: Path,
                 seed: int) -> BenchmarkObject:
    """Write one planned object's descriptor into ``folder``: a procedural family's drawn with
    the object's own seeded generator, a mesh's through :func:`engine.intake.intake`."""
    folder.mkdir(parents=True, exist_ok=True)
    name, family, entry = planned.name, planned.family, planned.entry
    if planned.source == "procedural":
        descriptor = _procedural(kb_root / FAMILIES, entry, name, random.Random(f"{seed}:{family}:{planned.index}"))
        target = folder / f"{name}.yaml"
        target.write_text(yaml.safe_dump(descriptor, sort_keys=False), encoding="utf-8")
    else:
        result = intake(_mesh_path(entry, mesh_root, planned.index), intake_params, name=name, units=entry.get("units"),
                        scale=entry.get("scale"), material=entry.get("material"))
        target = write_descriptor(result, folder / f"{name}.yaml", set_name=SET)[0]
    return BenchmarkObject(name, family, planned.source, target)


def generate(kb_root: Path, folder: Path, intake_params: dict, mesh_root: Path, seed: int | None = None,
             limit: int | None = None, shard: tuple[int, int] | None = None) -> list[BenchmarkObject]:
    """Write the descriptor of every benchmark object :func:`plan_objects` gives into ``folder``."""
    planned, seed = plan_objects(kb_root, mesh_root, seed, limit, shard)
    return [write_object(one, kb_root, folder, intake_params, mesh_root, seed) for one in planned]


def sample_scenes(entries: list, per_object: int, seed: int) -> set[int]:
    """The catalogue ids of a seeded sample of ``per_object`` scenes of each object: drawn by
    the object's name and the scenes themselves, not their ids, so a shard draws for its
    objects what the whole run draws."""
    by_object: dict[str, list] = {}
    for entry in entries:
        by_object.setdefault(entry.scene.object, []).append(entry)
    chosen = set()
    for name, found in by_object.items():
        found.sort(key=lambda e: (e.scene.orientation, e.scene.support, e.scene.receiver, e.scene.manipulator))
        rng = random.Random(f"{seed}:{name}")
        chosen.update(e.id for e in rng.sample(found, min(per_object, len(found))))
    return chosen


def parse_shard(text: str) -> tuple[int, int]:
    """``K/N`` (1 <= K <= N) as (K, N), or one message."""
    head, _, tail = text.partition("/")
    if not (head.isdigit() and tail.isdigit()) or not 1 <= int(head) <= int(tail):
        raise KBError(f"--shard {text}: K/N expected, with 1 <= K <= N (e.g. 1/2)")
    return int(head), int(tail)


def targets(kb_root: Path) -> dict[str, float]:
    """The least agreement the benchmark asks for, by measure (``targets`` of families.yaml;
    none if it gives none)."""
    path = kb_root / FAMILIES
    given = _families(path).get("targets")
    if given is None:
        return {}
    if not isinstance(given, dict):
        raise KBError(f"{path}: field 'targets': a mapping of {', '.join(TARGETS)} to fractions expected")
    unknown = sorted(set(given) - set(TARGETS))
    if unknown:
        raise KBError(f"{path}: targets: unknown field {unknown[0]!r} (known: {', '.join(TARGETS)})")
    found = {}
    for key in (k for k in TARGETS if k in given):
        value = given[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0 <= value <= 1:
            raise KBError(f"{path}: targets, field {key!r}: a fraction from 0 to 1 expected, got {value!r}")
        found[key] = float(value)
    return found


def _families(path: Path) -> dict:
    data = read_yaml(path)
    if not isinstance(data, dict) or data.get("kind") != "generalise":
        raise KBError(f"{path}: not a generalisation families file (kind: generalise)")
    return data


def _procedural(path: Path, family: dict, name: str, rng: random.Random) -> dict:
    parts, drawn = [], {}
    for index, spec in enumerate(family.get("parts") or []):
        where = f"{path}: family {family.get('name')!r}, part {index + 1}"
        if "same_as" in spec:
            if spec["same_as"] not in drawn:
                raise KBError(f"{where}: field 'same_as': no earlier part {spec['same_as']!r}")
            part = {**drawn[spec["same_as"]], "name": spec.get("name", spec["same_as"])}
        else:
            part = {key: _draw(value, rng, where, key) for key, value in spec.items() if key != "at"}
        part.pop("same_as", None)
        if "at" in spec:
            part["center"] = _placed(spec["at"], part, parts, where)
        drawn[part["name"]] = {k: v for k, v in part.items() if k != "center"}
        parts.append(part)
    flexible = any(p.get("flexible") for p in parts)
    return {"kind": "object", "name": name, "label": name.replace("_", " "), "set": SET, "parts": parts,
            "properties": {"is_rigid": not flexible, "is_flexible": flexible, "is_solid": True,
                           "has_handles": any(p.get("role") == "handle" for p in parts)}}


def _draw(value, rng: random.Random, where: str, key: str):
    """A part field: a [low, high] range drawn uniformly (rounded to 0.01 in), a box's size of
    three numbers or ranges, or the value itself (an axis, a name)."""
    if key == "size":
        if not isinstance(value, list) or len(value) != 3:
            raise KBError(f"{where}: field 'size': three numbers or ranges expected")
        return [_uniform(side, rng) if _is_range(side) else side for side in value]
    if key not in ("axis", "center") and _is_range(value):
        return _uniform(value, rng)
    return value


def _is_range(value) -> bool:
    return isinstance(value, list) and len(value) == 2 and all(isinstance(v, (int, float)) for v in value)


def _uniform(bounds: list, rng: random.Random) -> float:
    low, high = sorted(float(v) for v in bounds)
    return round(rng.uniform(low, high), 2)


def _placed(at: str, part: dict, earlier: list[dict], where: str) -> list[float]:
    """Where a part sits against the body (the family file's ``at``)."""
    body = next((p for p in earlier if p.get("role", "body") == "body" or p["shape"] == "torus"), None)
    if body is None:
        raise KBError(f"{where}: field 'at': no body before it to place it against")
    if at in ("end_x", "-end_x"):
        sign = 1.0 if at == "end_x" else -1.0
        half = float(body["size"][0]) / 2 if body["shape"] == "box" else float(body.get("radius", 0))
        sunk = 0.3 * float(part["minor_radius"])
        return [round(sign * (half + float(part["major_radius"]) - sunk), 3), 0.0, 0.0]
    if at == "end_of_ring":
        outer = float(body["major_radius"]) + float(body["minor_radius"])
        return [round(outer + float(part["length"]) / 2 - float(part["radius"]), 3), 0.0, 0.0]
    raise KBError(f"{where}: field 'at': {at!r} is not end_x, -end_x or end_of_ring")


def _mesh_family(entry: dict) -> str:
    stem = Path(str(entry["path"])).stem
    return "".join(c if c.isalnum() else "_" for c in stem.lower()).strip("_") or "mesh"


def _mesh_count(entry: dict, mesh_root: Path) -> int:
    folder = mesh_root / str(entry["path"])
    if folder.is_dir():
        return min(int(entry.get("count", 1)), len(_urdfs(folder)))
    return 1


@functools.cache
def _urdfs(folder: Path) -> tuple[Path, ...]:
    """The URDF files under ``folder``, sorted; looked for once per folder (random_urdfs holds
    a thousand, and each of its objects asks)."""
    return tuple(sorted(folder.rglob("*.urdf")))


def _mesh_path(entry: dict, mesh_root: Path, index: int) -> Path:
    path = mesh_root / str(entry["path"])
    return _urdfs(path)[index] if path.is_dir() else path
