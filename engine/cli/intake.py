"""``manip intake MESH``: derive an object descriptor from a mesh, check it loads, report it."""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

from ..errors import KBError
from ..intake import intake, intake_params, write_descriptor
from ..kb import kb_root, load_kb, load_parameters, read_yaml


def cmd_intake(args) -> dict:
    """Write the descriptor (and its part meshes) only once the knowledge base loads with it:
    its schema, its geometry and its name are checked first, so a bad intake leaves nothing."""
    root = kb_root(args.kb)
    parameters = load_parameters(root / "parameters.yaml")
    params = intake_params(parameters)
    if args.material is not None:
        _check_material(root, args.material)
    result = intake(args.mesh, params, name=args.name, units=args.units, scale=args.scale, material=args.material,
                    flexible=tuple(args.flexible))
    out = args.out or Path(f"{result.name}.yaml")
    if out.exists():
        raise KBError(f"{out}: already exists; remove it or give another --out (intake never overwrites a file)")
    with tempfile.TemporaryDirectory(prefix="manip-intake-") as folder:
        staged = write_descriptor(result, Path(folder) / out.name)
        try:   # the schema, the geometry, a name not taken: checked on the staged copy
            kb = load_kb(args.kb, [staged[0]], cache_dir=args.cache_dir)
        except KBError as error:   # said of the file the user asked for, not of the staged copy
            raise KBError(str(error).replace(str(staged[0]), str(out))) from None
        taken = [p for p in staged[1:] if (out.parent / p.name).exists()]
        if taken:
            raise KBError(f"{out.parent / taken[0].name}: already exists; remove it or give another --out")
        written = _move(staged, out.parent)
    metrics = kb.metrics[result.name]
    report = {
        "object": result.name,
        "descriptor": str(written[0]),
        "files": [str(p) for p in written],
        "source": str(result.source),
        "inches_per_unit": [round(float(v), 6) for v in result.inches_per_unit],
        "parts": [_part(part, metrics["parts"][part.name]) for part in result.parts],
        "orientations": {name: {"angles": angles, "dimensions": metrics["orientations"][name]["dimensions"]}
                         for name, angles in _all_orientations(result, parameters).items()},
        "review": result.review,
    }
    return {"json": report, "text": _text(report)}


def _move(staged: list[Path], folder: Path) -> list[Path]:
    """Move the staged files into ``folder``; on failure, none of them stays there."""
    moved: list[Path] = []
    try:
        folder.mkdir(parents=True, exist_ok=True)
        for path in staged:
            moved.append(Path(shutil.move(str(path), str(folder / path.name))))
    except OSError as error:
        for path in moved:
            path.unlink(missing_ok=True)
        raise KBError(f"{folder / staged[len(moved)].name}: cannot be written ({error.strerror or error})") from None
    return moved


def _check_material(root: Path, material: str) -> None:
    physics = root / "sim" / "physics.yaml"
    known = sorted((read_yaml(physics).get("materials") or {}).keys()) if physics.is_file() else []
    if known and material not in known:
        raise KBError(f"--material {material!r}: not a material of {physics} (known: {', '.join(known)})")


def _part(part, metrics: dict) -> dict:
    return {"name": part.name, "role": part.role, "found": part.found, "faces": int(len(part.mesh.faces)),
            "flexible": part.flexible, "genus": metrics["genus"], "ring": metrics["ring"], "round": metrics["round"],
            "flat_faces": len(metrics["flat_faces"]), "extent": metrics["extent"]}


def _all_orientations(result, parameters: dict) -> dict:
    """The descriptor's orientations with the defaults it does not override (flat, upside_down)."""
    merged = dict(parameters["geometry"]["default_orientations"])
    merged.update(result.orientations)
    return merged


def _text(report: dict) -> str:
    lines = [f"{report['object']}: {len(report['parts'])} part(s) from {report['source']}; wrote {report['descriptor']}"]
    for part in report["parts"]:
        ring = part["ring"]
        hole = f", hole {ring['inner_diameter']:.2f} in across" if ring else ""
        lines.append(f"  {part['name']:<10} {part['role']:<7} genus {part['genus']}{hole}, {part['flat_faces']} flat face(s), "
                     f"{'round' if part['round'] else 'not round'}: {part['found']}")
    lines.append("orientations (dimensions in inches, x y z):")
    for name, entry in report["orientations"].items():
        lines.append(f"  {name:<12} {' x '.join(f'{d:g}' for d in entry['dimensions'])}  (angles {entry['angles']})")
    lines.append("review:")
    lines.extend(f"  - {note}" for note in report["review"] or ["nothing"])
    return "\n".join(lines)
