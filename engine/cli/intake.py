"""``manip intake MESH``: derive an object descriptor from a mesh, check it loads, report it."""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path

from ..errors import KBError
from ..kb import kb_root, load_kb, load_parameters

#: The benchmark's measures as a person reads them.
MEASURES = {"rank1": "rank 1", "rejections": "rejections", "scenes": "whole scenes"}
#: Where the benchmark's objects come from: seeded families of descriptors, or meshes through intake.
SOURCES = ("procedural", "intake")
#: What --merge needs of a report.
REPORT_KEYS = ("objects", "object_names", "scenes", "seed", "overall", "by_source", "by_family", "by_label", "disagreements",
               "reliability")


def cmd_intake(args) -> dict:
    """Write the descriptor (and its part meshes) only once the knowledge base loads with it:
    its schema, its geometry and its name are checked first, so a bad intake leaves nothing."""
    from ..intake import intake, intake_params, write_descriptor   # trimesh and scipy: not at every CLI start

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
    from sim_check.params import load_physics

    known = sorted(load_physics(root)["materials"])
    if material not in known:
        raise KBError(f"--material {material!r}: not a material of {root / 'sim' / 'physics.yaml'} (known: {', '.join(known)})")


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


def cmd_generalise(args) -> dict:
    """The generalisation benchmark: every object of kb/generalise/families.yaml (or a seeded
    sample of ``--limit``), each scene's rank-1 strategy and up to two rejected candidates
    executed in PyBullet; agreement for procedural and intake objects apart."""
    import pybullet_data

    from ..progress import ProgressBar
    from ..ranking import network_tables
    from ..reasoner import Reasoner
    from ..catalogue import derive_catalogue
    from ..generalise import SET, generate, parse_shard, sample_scenes, targets
    from ..intake import intake_params
    from ..geometry_cache import default_cache_dir
    from .common import open_store, workers_from_args
    from sim_check.agreement import run_agreement
    from sim_check.workers import Loader, Pool

    workers_from_args(args, None, args.workers)  # a bad --workers is refused before the objects are made
    if args.scenes_per_object is not None and args.scenes_per_object < 1:
        raise KBError(f"--scenes-per-object must be at least 1, got {args.scenes_per_object}")
    root = kb_root(args.kb)
    goals = targets(root)
    shard = parse_shard(args.shard) if args.shard is not None else None
    if args.plot is not None:
        _refuse_unwritable(args.plot, "--plot")
    if args.merge:
        if args.shard is not None or args.limit is not None or args.scenes_per_object is not None:
            raise KBError("--merge adds up reports already run: it takes no --shard, --limit or --scenes-per-object")
        return _shown(merge_reports([_read_report(path) for path in args.merge], goals, args.merge), args.plot)
    params = intake_params(load_parameters(root / "parameters.yaml"))
    cache = Path(args.cache_dir) if args.cache_dir is not None else default_cache_dir()  # the workers' too
    with tempfile.TemporaryDirectory(prefix="manip-generalise-") as folder:
        objects = generate(root, Path(folder), params, Path(pybullet_data.getDataPath()), args.seed, args.limit, shard)
        descriptors = [o.descriptor for o in objects]
        workers = workers_from_args(args, Loader.of(root, descriptors, cache_dir=cache), args.workers)
        with Pool(workers) as pool:  # one cluster computes the geometry, plans and runs the checks
            def geometry_on_workers(function, jobs: list) -> list:
                bar, done = ProgressBar("geometry"), [0]

                def counted(_result) -> None:
                    done[0] += 1
                    bar(done[0], len(jobs))

                return pool.map(function, jobs, counted)

            kb = load_kb(root, descriptors, cache_dir=cache, map_jobs=geometry_on_workers)
            reasoner = Reasoner(kb)
            store = open_store(args, reasoner)
            try:
                tables = network_tables(reasoner, store)
                scene_ids = (None if args.scenes_per_object is None else
                             sample_scenes(derive_catalogue(reasoner, SET).scenes, args.scenes_per_object, args.seed))
                report = run_agreement(kb, reasoner, SET, store, tables, seed=args.seed, pool=pool, scene_ids=scene_ids,
                                       plan_progress=ProgressBar("planning the checks"), progress=ProgressBar("checks"),
                                       max_rejected=2)
            finally:
                store.close()
    summary = _generalisation_summary(objects, report, goals)
    summary["shard"] = args.shard
    summary["scenes_per_object"] = args.scenes_per_object
    return _shown(summary, args.plot)


def _shown(summary: dict, plot: Path | None) -> dict:
    """The command's result for a summary: its text, and its plot drawn if asked for."""
    text = _generalisation_text(summary)
    if plot is not None:
        from sim_check.report import plot_generalisation

        plot_generalisation(summary, plot)
        text += f"\nplot: {plot}"
    return {"json": summary, "text": text, "status": 0}


def _read_report(path: Path) -> dict:
    """A ``manip generalise --json`` report read back for --merge: one message naming the file
    if it is not one."""
    try:
        report = json.loads(path.read_text(encoding="utf-8"))
    except OSError as error:
        raise KBError(f"--merge {path}: cannot read it: {error.strerror or error}") from None
    except (UnicodeDecodeError, json.JSONDecodeError) as error:
        raise KBError(f"--merge {path}: not JSON ({error})") from None
    missing = [key for key in REPORT_KEYS if not isinstance(report, dict) or key not in report]
    if missing:
        raise KBError(f"--merge {path}: not a manip generalise --json report (no field {missing[0]!r})")
    return report


def _refuse_unwritable(path: Path, flag: str) -> None:
    """Refuse, before any work, an output file that cannot be written (a folder, a missing or
    read-only folder)."""
    if path.is_dir():
        raise KBError(f"{flag} {path}: is a folder; give a file name")
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise KBError(f"{flag} {path}: no such folder {folder}")
    if not os.access(folder, os.W_OK) or (path.exists() and not os.access(path, os.W_OK)):
        raise KBError(f"{flag} {path}: not writable")


def _generalisation_summary(objects, report, goals: dict[str, float]) -> dict:
    """Agreement on rank 1, on rejections and on whole scenes' feasibility, overall, by source
    (procedural, intake) and by family, and overall against the targets ``goals``."""
    family = {o.name: o.family for o in objects}
    source = {o.name: o.source for o in objects}
    checks = report.feasible + report.rejected
    impossible = set(report.impossible_scenes)
    scenes: dict[int, dict] = {}
    for check in checks:
        entry = scenes.setdefault(check.planned.catalogue_id, {"object": check.planned.scene.object, "delivered": False})
        entry["delivered"] |= check.outcome.success
    scene_verdicts = {sid: (sid not in impossible) == entry["delivered"] for sid, entry in scenes.items()}

    def shares(keep) -> dict:
        def share(items):
            return {"checked": len(items), "agree": sum(items), "share": sum(items) / len(items) if items else None}
        return {"rank1": share([c.agrees for c in report.feasible if keep(c.planned.scene.object)]),
                "rejections": share([c.agrees for c in report.rejected if keep(c.planned.scene.object)]),
                "scenes": share([ok for sid, ok in scene_verdicts.items() if keep(scenes[sid]["object"])])}

    forecasts = {kind: [[c.planned.probability, c.outcome.success] for c in report.feasible
                        if source.get(c.planned.scene.object) == kind] for kind in SOURCES}
    return _summary(
        objects=[o.name for o in objects], scenes=len(scenes), seed=report.seed, goals=goals, overall=shares(lambda name: True),
        by_source={kind: shares(lambda name, kind=kind: source.get(name) == kind) for kind in SOURCES},
        by_family={name: {"source": next(o.source for o in objects if o.family == name),
                          **shares(lambda o, name=name: family.get(o) == name)}
                   for name in dict.fromkeys(family.values())},
        by_label=report.record()["by_label"], disagreements=[c.record() for c in report.disagreements()],
        forecasts=forecasts)


def _summary(objects: list[str], scenes: int, seed, goals: dict, overall: dict, by_source: dict, by_family: dict,
             by_label: dict, disagreements: list, forecasts: dict[str, list]) -> dict:
    """The report's stable shape (docs/cli.md), from the objects' names and the counts; the
    fractions and the targets' verdicts follow from them. ``forecasts``: by source, each rank-1
    check's probability of success as ranked and whether physics delivered it, which the
    reliability (:mod:`sim_check.reliability`) is scored from."""
    from sim_check.reliability import Reliability

    return {
        "objects": len(objects), "object_names": objects, "scenes": scenes, "seed": seed,
        "rank1_agreement": overall["rank1"]["share"], "rejection_agreement": overall["rejections"]["share"],
        "scene_agreement": overall["scenes"]["share"],
        "overall": overall,
        "targets": {key: {"target": goal, "met": overall[key]["share"] is not None and overall[key]["share"] >= goal}
                    for key, goal in goals.items()},
        "by_source": by_source, "by_family": by_family, "by_label": by_label, "disagreements": disagreements,
        "reliability": {"overall": Reliability.of(f for kind in forecasts.values() for f in kind).record(),
                        "by_source": {kind: Reliability.of(items).record() for kind, items in forecasts.items()},
                        "forecasts": forecasts},
    }


def merge_reports(reports: list[dict], goals: dict, paths: list[Path]) -> dict:
    """Reports of disjoint objects (the shards of one run) added up: counts summed, fractions
    recomputed, disagreements side by side. They must share a seed (the rejected candidates'
    sample); an object in two of them is refused (it would be counted twice)."""
    seeds = {r["seed"] for r in reports}
    if len(seeds) > 1:
        raise KBError(f"--merge: the reports were run with different seeds ({', '.join(map(str, sorted(seeds)))})")
    samples = {r.get("scenes_per_object") for r in reports}
    if len(samples) > 1:
        raise KBError("--merge: the reports sampled different numbers of scenes per object "
                      f"({', '.join(sorted(str(n) if n is not None else 'all' for n in samples))})")
    seen: dict[str, Path] = {}
    for report, path in zip(reports, paths):
        for name in report["object_names"]:
            if name in seen:
                raise KBError(f"--merge: object {name!r} is in both {seen[name]} and {path}: shards must not overlap")
            seen[name] = path

    def added(cells: list[dict]) -> dict:
        checked, agree = sum(c["checked"] for c in cells), sum(c["agree"] for c in cells)
        return {"checked": checked, "agree": agree, "share": agree / checked if checked else None}

    def measures(entries: list[dict]) -> dict:
        return {key: added([e[key] for e in entries]) for key in MEASURES}

    families: dict[str, list[dict]] = {}
    labels: dict[str, list[dict]] = {}
    for report in reports:
        for name, entry in report["by_family"].items():
            families.setdefault(name, []).append(entry)
        for label, cell in report["by_label"].items():
            labels.setdefault(label, []).append(cell)
    summary = _summary(
        objects=list(seen), scenes=sum(r["scenes"] for r in reports), seed=seeds.pop(),
        goals=goals, overall=measures([r["overall"] for r in reports]),
        by_source={kind: measures([r["by_source"][kind] for r in reports]) for kind in SOURCES},
        by_family={name: {"source": entries[0]["source"], **measures(entries)} for name, entries in families.items()},
        by_label={label: added(cells) for label, cells in labels.items()},
        disagreements=[d for r in reports for d in r["disagreements"]],
        forecasts={kind: [f for r in reports for f in r["reliability"]["forecasts"][kind]] for kind in SOURCES})
    summary["shard"] = None
    summary["scenes_per_object"] = samples.pop()
    summary["merged"] = [str(p) for p in paths]
    return summary


def _generalisation_text(summary: dict) -> str:
    from sim_check.reliability import summary_words

    def cell(entry) -> str:
        return f"{entry['agree']} of {entry['checked']}" + (f" ({100 * entry['share']:.1f} %)" if entry["checked"] else "")

    lines = [f"generalisation: {summary['objects']} objects, {summary['scenes']} scenes checked (seed {summary['seed']})",
             f"{'':<24} {'rank 1':<20} {'rejections':<20} {'whole scenes':<20}"]
    rows = [("all", summary["overall"])] + list(summary["by_source"].items()) + \
        [(f"  {name}", entry) for name, entry in summary["by_family"].items()]
    lines.extend(f"{name:<24} {cell(e['rank1']):<20} {cell(e['rejections']):<20} {cell(e['scenes']):<20}" for name, e in rows)
    if summary["targets"]:
        lines.append("targets (all objects): " + ", ".join(
            f"{MEASURES[key]} at least {100 * t['target']:.0f} % {'met' if t['met'] else 'NOT met'}"
            for key, t in summary["targets"].items()))
    lines.append("by label (rejected candidates):")
    lines.extend(f"  {label:<40} {e['agree']} of {e['checked']}" for label, e in summary["by_label"].items())
    lines.append("the ranking's probability of success against the rank-1 checks:")
    lines.extend(f"  {name:<12} {summary_words(record)}" for name, record in
                 [("all", summary["reliability"]["overall"]), *summary["reliability"]["by_source"].items()])
    return "\n".join(lines)
