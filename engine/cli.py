"""The ``manip`` commands: each loads the knowledge base, asks the reasoner and prints the
answer as text (default) or JSON (``--json``). Bad input exits with status 2 and one message."""

from __future__ import annotations

import json
import sys
from typing import Any

from .answers import Reason, read_affordances, read_configurations, read_repertoire, words
from .catalogue import derive_catalogue, display_support, draw, scene_record
from .errors import KBError
from .kb import load_kb, stderr_progress
from .parser import get_parser
from .pattern import find, parse_pattern
from .reasoner import Reasoner


def main(argv: list[str] | None = None) -> int:
    """Run ``manip``; returns the exit status."""
    args = get_parser().parse_args(argv)
    try:
        kb = load_kb(args.kb, args.descriptors, args.rules, cache_dir=args.cache_dir, progress=stderr_progress)
        reasoner = Reasoner(kb, allow_scripts=args.allow_scripts)
        output = COMMANDS[args.command](reasoner, args)
    except KBError as error:
        print(f"manip: error: {error}", file=sys.stderr)
        return error.exit_code
    if args.json:
        json.dump(output["json"], sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        sys.stdout.write(output["text"].rstrip("\n") + "\n")
    return 0


# --- reasons, shared by every command that explains ---------------------------------------

def reason_record(reasoner: Reasoner, reason: Reason) -> dict:
    """A reason as JSON: its label, the rule's text and location, and the triggering facts."""
    label = reasoner.kb.label(reason.label)
    return {
        "label": reason.label,
        "text": label.text if label else None,
        "location": label.location() if label else None,
        "detail": [str(d) for d in reason.detail],
    }


def reason_text(reasoner: Reasoner, reason: Reason) -> str:
    """A reason in one line: ``label (file:line): facts``."""
    label = reasoner.kb.label(reason.label)
    where = f" ({label.location()})" if label else ""
    return f"{reason.label}{where}: {words(reason.detail)}"


# --- scenes ---------------------------------------------------------------------------------

def cmd_scenes(reasoner: Reasoner, args) -> dict:
    catalogue = derive_catalogue(reasoner, args.set)
    entries = draw(catalogue, args.random, args.seed) if args.random is not None else catalogue.scenes
    records = [scene_record(reasoner, catalogue, entry) for entry in entries]
    header = f"{catalogue.set} scene catalogue: {len(catalogue.raw)} raw combinations, " \
             f"{len(catalogue.dropped)} dropped, {len(catalogue.scenes)} kept"
    if args.random is not None:
        header += f"; {len(entries)} drawn with seed {args.seed}"
    lines = [header, _table(records, ["id", "object", "support", "orientation", catalogue.factor])]
    payload: Any = records
    if args.explain:
        dropped = []
        lines.append(f"\ndropped combinations ({len(catalogue.dropped)}):")
        for scene, reasons in catalogue.dropped:
            fields = [scene.object, scene.orientation, scene.support, scene.factor]
            lines.append("  " + " ".join(f"{f:<17}" for f in fields).rstrip())
            lines.extend(f"      - {reason_text(reasoner, r)}" for r in reasons)
            dropped.append({
                "object": scene.object, "orientation": scene.orientation,
                "support": display_support(reasoner, scene.support), "support_name": scene.support,
                catalogue.factor: scene.factor,
                "reasons": [reason_record(reasoner, r) for r in reasons],
            })
        lines.append("\ndropped by label:")
        counts: dict[str, int] = {}
        for _, reasons in catalogue.dropped:
            for r in reasons:
                counts[r.label] = counts.get(r.label, 0) + 1
        lines.extend(f"  {label}: {count}" for label, count in sorted(counts.items()))
        payload = {"set": catalogue.set, "raw": len(catalogue.raw), "dropped_count": len(catalogue.dropped),
                   "kept": len(catalogue.scenes), "scenes": records, "dropped": dropped}
    return {"text": "\n".join(lines), "json": payload}


def _table(records: list[dict], columns: list[str]) -> str:
    widths = {c: max([len(c)] + [len(str(r.get(c, ""))) for r in records]) for c in columns}
    rows = ["  ".join(c.ljust(widths[c]) for c in columns)]
    rows += ["  ".join(str(r.get(c, "")).ljust(widths[c]) for c in columns) for r in records]
    return "\n".join(row.rstrip() for row in rows)


# --- repertoire -----------------------------------------------------------------------------

def cmd_repertoire(reasoner: Reasoner, args) -> dict:
    agent = args.agent
    entry = reasoner.kb.descriptors.by_name(agent)
    if entry is None or entry.kind != "agent" or "manipulator" not in entry.data["roles"]:
        manipulators = [e.name for e in reasoner.kb.descriptors.agents if "manipulator" in e.data["roles"]]
        raise KBError(f"unknown manipulator {agent!r} (known: {', '.join(manipulators)})")
    entries, dropped, navigation = read_repertoire(reasoner.solve(), agent)
    records = [{"number": index, "name": e.name, "observed": list(e.maneuvers)}
               for index, e in enumerate(entries, start=1)]
    lines = [f"repertoire of {entry.get('label', agent)}: {len(records)} maneuvers"]
    lines += [f"  {r['number']:>2}  {r['name']}" for r in records]
    payload: Any = records
    if args.explain:
        drops = []
        lines.append(f"\nnavigation kept: {', '.join(navigation) or 'none'}")
        lines.append(f"human maneuvers dropped or replaced ({len(dropped)}):")
        for d in dropped:
            reason = Reason(d.label, d.detail)
            if d.replaced_by:
                lines.append(f"  {d.maneuver}: replaced by {d.replaced_by} - {reason_text(reasoner, reason)}")
            else:
                lines.append(f"  {d.maneuver}: {reason_text(reasoner, reason)}")
            drops.append({"maneuver": d.maneuver, "replaced_by": d.replaced_by, **reason_record(reasoner, reason)})
        payload = {"agent": agent, "repertoire": records, "navigation": navigation, "dropped": drops}
    return {"text": "\n".join(lines), "json": payload}


# --- affordances ----------------------------------------------------------------------------

def cmd_affordances(reasoner: Reasoner, args) -> dict:
    scope = {"object": args.object}
    if args.orientation:
        scope["orientation"] = args.orientation
    supports = resolve_support(reasoner, args.object, args.support) if args.support else None
    answer = reasoner.solve(scope)
    configs, excluded = read_configurations(answer)
    affordances = read_affordances(answer)
    records, lines = [], []
    for obj, orientation, support in configs:
        if supports is not None and support not in supports:
            continue
        found = [a for a in affordances if (a.orientation, a.support) == (orientation, support)]
        reasons = excluded.get((obj, orientation, support), [])
        records.append({
            "object": obj, "orientation": orientation, "support": support,
            "excluded": [reason_record(reasoner, r) for r in reasons],
            "affordances": [{"name": a.name, "labels": list(a.labels)} for a in found],
        })
        lines.append(f"{obj}, {orientation}, on {support}:")
        lines.extend(f"  not considered - {reason_text(reasoner, r)}" for r in reasons)
        lines.extend(f"  {a.name:<28} {', '.join(a.labels)}" for a in found)
        if not found and not reasons:
            lines.append("  (no affordance derived)")
    return {"text": "\n".join(lines), "json": records}


def resolve_support(reasoner: Reasoner, obj: str, support: str) -> list[str]:
    """A support name, where ``hang`` stands for either hanging support."""
    names = [e.name for e in reasoner.kb.descriptors.supports]
    if support == "hang":
        return [e.name for e in reasoner.kb.descriptors.supports if e.get("type") == "hanging"]
    if support not in names:
        raise KBError(f"unknown support {support!r} (known: hang, {', '.join(names)})")
    return [support]


# --- query ----------------------------------------------------------------------------------

def cmd_query(reasoner: Reasoner, args) -> dict:
    pattern = parse_pattern(args.pattern)
    scope = {key: getattr(args, key) for key in ("object", "orientation", "support") if getattr(args, key)}
    if args.scene:
        scope.update(scene_scope(reasoner, args.scene))
    answer = reasoner.solve(scope)
    found = find(pattern, answer.atoms)
    records = [{"atom": str(atom), "bindings": {k: str(v) for k, v in bindings.items()}} for atom, bindings in found]
    text = "\n".join(r["atom"] for r in records) if records else f"no atom matches {args.pattern}"
    return {"text": text, "json": records}


def scene_scope(reasoner: Reasoner, spec: str) -> dict:
    """``SET:ID`` of a catalogue scene as a scope (object, orientation, support, receiver)."""
    set_name, _, number = spec.partition(":")
    if not number.isdigit():
        raise KBError(f"--scene must be SET:ID, e.g. experiment:12, got {spec!r}")
    catalogue = derive_catalogue(reasoner, set_name)
    entries = {entry.id: entry.scene for entry in catalogue.scenes}
    scene = entries.get(int(number))
    if scene is None:
        raise KBError(f"--scene: the {set_name} catalogue has scenes 1 to {len(entries)}, not {number}")
    scope = {"object": scene.object, "orientation": scene.orientation, "support": scene.support}
    if catalogue.factor == "receiver":
        scope["receiver"] = scene.factor
    return scope


COMMANDS = {"scenes": cmd_scenes, "repertoire": cmd_repertoire, "affordances": cmd_affordances, "query": cmd_query}
