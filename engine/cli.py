"""The ``manip`` commands: each loads the knowledge base, asks the reasoner and prints the
answer as text (default) or JSON (``--json``). Bad input exits with status 2 and one message."""

from __future__ import annotations

import io
import itertools
import json
import sys
import time
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from typing import Any

from .answers import Reason, label_text, read_affordances, read_configurations, read_repertoire, words
from .catalogue import derive_catalogue, display_support, draw, scene_record
from .derivation import to_dict, to_dot
from .errors import KBError
from .kb import display_path, kb_root, load_kb, pack_file, stderr_progress
from .parser import get_parser
from .pattern import find, parse_pattern
from .reasoner import Reasoner
from .ranking import RankedStrategy, network_tables, rank_plan, strategy_terms
from .render import derivation_text, plan_table, rejection_dot, scene_words, target_words
from .strategies import PlanScene, check_strategy, derivations, plan as plan_scene, resolve_scene, step_record, strategy_record
from .training import author_trials, dataset_path, open_catalogue
from .trials import TrialStore, read_csv as read_trials_csv, write_csv as write_trials_csv


def main(argv: list[str] | None = None) -> int:
    """Run ``manip``; returns the exit status."""
    args = get_parser().parse_args(argv)
    try:
        if args.command == "trials" and args.action != "author":  # the catalogue needs no knowledge base
            output = cmd_trials(args)
            return _print(output, args)
        rules = list(args.rules) + [pack_file(args.kb, name) for name in args.pack]
        kb = load_kb(args.kb, args.descriptors, rules, cache_dir=args.cache_dir, progress=stderr_progress)
        reasoner = Reasoner(kb, allow_scripts=args.allow_scripts)
        output = COMMANDS[args.command](reasoner, args)
    except KBError as error:
        print(f"manip: error: {error}", file=sys.stderr)
        return error.exit_code
    return _print(output, args)


def _print(output: dict, args) -> int:
    if args.json or getattr(args, "format", None) == "json":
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


# --- plan and explain -------------------------------------------------------------------------

def _scene_from_args(reasoner: Reasoner, args) -> PlanScene:
    missing = [f"--{key}" for key in ("object", "orientation", "support", "receiver") if not getattr(args, key)]
    if missing:
        raise KBError(f"a scene needs {', '.join(missing)} (or use --all)")
    return resolve_scene(reasoner, args.object, args.orientation, args.support, args.receiver,
                         args.manipulator, args.human_attentive == "yes")


def _step_names(reasoner: Reasoner, obj: str) -> dict[int, str]:
    """The thesis's names of the 8 steps, from the object's grounding (already there)."""
    return dict(reasoner.solve({"object": obj}).rows("step_name", 2))


def _impossible_summary(plan) -> tuple[int | None, list[str]]:
    """The first impossible step and its decisive labels: those that reject every value of the
    step (reach rejects every grasp), or else every label that rejects one."""
    step = plan.impossible_steps[0] if plan.impossible_steps else None
    if step is None:
        return None, []
    here = [r for r in plan.rejections if r.step == step]
    values = {str(r.value) for r in here}
    decisive = sorted(label for label in {r.reason.label for r in here}
                      if {str(r.value) for r in here if r.reason.label == label} == values)
    return step, decisive or sorted({r.reason.label for r in here})


def cmd_plan(reasoner: Reasoner, args) -> dict:
    if args.all:
        return _plan_all(reasoner, args)
    plan = plan_scene(reasoner, _scene_from_args(reasoner, args))
    names = _step_names(reasoner, plan.scene.object)
    ranked = _ranked(reasoner, plan, args)
    lines = [f"{scene_words(plan)}: " + (f"{len(plan.strategies)} feasible strategies" if plan.strategies else "impossible")]
    if plan.impossible:
        step, _ = _impossible_summary(plan)
        lines.append(f"impossible at step {step} ({names.get(step, '')}); every value is rejected:" if step
                     else "no combination of the steps' options satisfies the cross-step criteria")
        lines.extend(f"  - {r.text or r.value}: {reason_text(reasoner, r.reason)}" for r in plan.rejections if r.step == step)
        lines.append("(manip explain gives every rejection)")
    elif ranked is not None:
        lines.append(f"ranked by Constraint 5, the receiver's capabilities, one hand before two and the networks "
                     f"learned from {ranked.trials} catalogued trials (section 4.10.3)")
    shown = ranked.strategies if ranked is not None else plan.strategies
    for index, item in enumerate(shown[:args.top] if args.top else shown, start=1):
        strategy = item.strategy if ranked is not None else item
        head = f"rank {item.rank}" if ranked is not None else f"strategy {index}"
        if ranked is not None:
            informed = [n for n in range(1, 9) if n not in item.untrained_steps]
            head += f", probability of success {item.probability:.3f}"
            if item.untrained_steps and informed:
                head += f" ({item.informed_probability:.3f} over the steps trials inform: {', '.join(map(str, informed))})"
            head += f": {item.reason}"
        if args.compact:
            lines.append(f"{index:>3}. " + (f"[{head}] " if ranked is not None else "") + " | ".join(step.text for step in strategy.steps))
            continue
        lines.append(f"\n{head}")
        lines.extend(plan_table(strategy, names))
        if ranked is not None and item.untrained_steps:
            lines.append(f"  (no trial informs steps {', '.join(map(str, item.untrained_steps))} for these values yet: "
                         "an even chance is assumed there)")
    if args.top and len(shown) > args.top:
        lines.append(f"\n... {len(shown) - args.top} more (drop --top to see them all)")
    if plan.handoff and plan.strategies:
        lines.append("\nhanding over to the human (section 4.6.2):")
        lines.extend(f"  {i}. {text}" for i, text in enumerate(plan.handoff, start=1))
    if ranked is not None:
        records = [ranked_record(reasoner, r, plan.handoff) for r in ranked.strategies]
    else:
        records = [{**strategy_record(s), "handoff": plan.handoff, "rank": None} for s in plan.strategies]
    return {"text": "\n".join(lines), "json": records}


def ranked_record(reasoner: Reasoner, ranked: RankedStrategy, handoff: list[str]) -> dict:
    """A ranked strategy as JSON: its steps, rank, probability and the keys that placed it."""
    texts = ranked.key_texts
    return {**strategy_record(ranked.strategy), "handoff": handoff, "rank": ranked.rank,
            "probability": round(ranked.probability, 6), "step_probabilities": [round(p, 6) for p in ranked.step_probabilities],
            "untrained_steps": ranked.untrained_steps, "informed_probability": round(ranked.informed_probability, 6), "reason": ranked.reason, "tied": ranked.tied,
            "keys": [{"label": k.label, "priority": k.priority, "value": k.value, "text": texts.get((k.label, k.value)),
                      "location": (reasoner.kb.label(k.label).location() if reasoner.kb.label(k.label) else None)}
                     for k in ranked.keys],
            "executions": ranked.history, "unfit": ranked.unfit}


@dataclass
class _Ranking:
    strategies: list
    tables: dict
    trials: int


def _catalogue(args, reasoner: Reasoner | None = None) -> TrialStore:
    """The trial catalogue of ``--db`` (seeded with the shipped training data on first use)."""
    return open_catalogue(reasoner.kb.root if reasoner else kb_root(args.kb), args.db)


def _ranked(reasoner: Reasoner, plan, args) -> _Ranking | None:
    if args.no_rank or plan.impossible:
        return None
    store = _catalogue(args, reasoner)
    try:
        tables = network_tables(reasoner, store, stderr_progress)
        return _Ranking(rank_plan(reasoner, plan, store, tables), tables, store.count())
    finally:
        store.close()


def _plan_all(reasoner: Reasoner, args) -> dict:
    catalogue = derive_catalogue(reasoner, args.set)
    if catalogue.factor != "receiver":
        raise KBError(f"--all plans scenes with receivers; the {args.set} set has approach directions instead")
    store = None if args.no_rank else _catalogue(args, reasoner)
    try:
        tables = network_tables(reasoner, store, stderr_progress) if store else None
        records = []
        for entry in catalogue.scenes:
            s = entry.scene
            plan = plan_scene(reasoner, PlanScene(s.object, s.orientation, s.support, s.factor, args.manipulator,
                                                  args.human_attentive == "yes"))
            step, labels = _impossible_summary(plan)
            best = rank_plan(reasoner, plan, store, tables)[0] if store and plan.strategies else None
            records.append({**scene_record(reasoner, catalogue, entry), "feasible": len(plan.strategies),
                            "impossible_step": step, "reasons": labels,
                            "rank1": {"steps": [step_record(st) for st in best.strategy.steps],
                                      "probability": round(best.probability, 6), "reason": best.reason} if best else None})
    finally:
        if store:
            store.close()

    def result(r: dict) -> str:
        if not r["feasible"]:
            return f"impossible at step {r['impossible_step']}: {', '.join(r['reasons'])}"
        if not r["rank1"]:
            return str(r["feasible"])
        grasp = r["rank1"]["steps"][2]
        return f"{r['feasible']}; rank 1 grasps with {grasp['value']} at {target_words(grasp['grasp_target'])} (P {r['rank1']['probability']:.3f})"

    rows = [{**r, "result": result(r)} for r in records]
    impossible = sum(1 for r in records if not r["feasible"])
    header = f"{args.set}: {len(records)} scenes planned, {len(records) - impossible} feasible, {impossible} impossible"
    return {"text": header + "\n" + _table(rows, ["id", "object", "support", "orientation", "receiver", "result"]), "json": records}


def cmd_explain(reasoner: Reasoner, args) -> dict:
    if args.strategy:
        return _explain_strategy(reasoner, args)
    plan = plan_scene(reasoner, _scene_from_args(reasoner, args))
    names = _step_names(reasoner, plan.scene.object)
    rejections = [r for r in plan.rejections
                  if (args.step is None or r.step == args.step)
                  and (args.value is None or args.value.lower() in (r.text or str(r.value)).lower())]
    trees = derivations(reasoner, plan.scene, rejections)
    records = [{"step": r.step, "value": r.text, "term": str(r.value), **reason_record(reasoner, r.reason),
                "derivation": to_dict(tree)} for r, tree in zip(rejections, trees)]
    payload = {"scene": plan.scene.scope(), "feasible": len(plan.strategies), "impossible": plan.impossible,
               "impossible_steps": plan.impossible_steps, "rejected": records}
    if args.format == "dot" and len(trees) == 1:
        dot = to_dot(trees[0], "explanation")
        if args.png:
            _render_png(dot, args.png)
        return {"text": dot, "json": payload}
    if args.format == "dot":
        def location(label: str) -> str:
            found = reasoner.kb.label(label)
            return found.location() if found else "no annotation"
        dot = rejection_dot(plan, rejections, location)
        if args.png:
            _render_png(dot, args.png)
        return {"text": dot, "json": payload}
    lines = [f"{scene_words(plan)}: " + (f"{len(plan.strategies)} feasible strategies" if plan.strategies
                                         else f"impossible at step {', '.join(map(str, plan.impossible_steps)) or '?'}")]
    if not rejections:
        lines.append("no explanation: nothing was rejected" + (" for that step or value" if args.step or args.value else ""))
    shown: set = set()  # atoms already explained: later trees point back to them
    for step in sorted({r.step for r in rejections}):
        lines.append(f"\nstep {step} ({names.get(step, '')}):")
        for r in (r for r in rejections if r.step == step):
            label = reasoner.kb.label(r.reason.label)
            lines.append(f"  {r.text or r.value} [{r.value}] is rejected by {r.reason.label}"
                         + (f" ({label.location()})" if label else ""))
            if label:
                lines.append(f"      {label.text}")
            lines.append(f"      because: {words(r.reason.detail)}")
            lines.append("      derivation (down to descriptor and geometry facts):")
            lines.extend("        " + line for line in derivation_text(trees[rejections.index(r)], seen=shown))
    return {"text": "\n".join(lines), "json": payload}


def _explain_strategy(reasoner: Reasoner, args) -> dict:
    scene = _scene_from_args(reasoner, args)
    check = check_strategy(reasoner, scene, args.strategy.split("|"))
    verdict = "feasible" if check.feasible else "not feasible"
    lines = [f"the strategy is {verdict} for the {scene.object.replace('_', ' ')}, {scene.orientation}, on the "
             f"{scene.support.replace('_', ' ')}, to {scene.receiver}"]
    records = []
    for number, given in check.unknown:
        lines.append(f"  step {number}: {given!r} is not a value this scene offers for step {number}")
        records.append({"step": number, "value": given, "known": False, "rejected": []})
    for number, given, values, rejections in check.steps:
        all_rejected = len({str(r.value) for r in rejections}) == len(values)
        if rejections:
            lines.append(f"  step {number}: {given}" + (" is rejected:" if all_rejected else " is rejected in some forms:"))
            lines.extend(f"    {r.value}: {reason_text(reasoner, r.reason)}" for r in rejections)
        records.append({"step": number, "value": given, "known": True, "terms": values,
                        "rejected": [{"term": str(r.value), **reason_record(reasoner, r.reason)} for r in rejections]})
    for label, detail in check.clashes:
        lines.append(f"  across steps: {reason_text(reasoner, Reason(label_text(label), detail))}")
    if check.feasible:
        lines.append("  every step is allowed and the steps fit together")
    elif not check.unknown and not check.clashes and not any(rs for *_, rs in check.steps):
        lines.append("  no explanation: no criterion rejects it, yet no strategy has these values")
    payload = {"scene": scene.scope(), "feasible": check.feasible, "steps": records,
               "clashes": [reason_record(reasoner, Reason(label_text(l), d)) for l, d in check.clashes]}
    return {"text": "\n".join(lines), "json": payload}


def _render_png(dot: str, path) -> None:
    import shutil
    import subprocess

    if shutil.which("dot") is None:
        raise KBError("--png needs Graphviz's `dot` program, which is not installed here; drop --png to get the DOT source")
    subprocess.run(["dot", "-Tpng", "-o", str(path)], input=dot, text=True, check=True)


# --- navigation (section 4.7) ----------------------------------------------------------------

def cmd_navigate(reasoner: Reasoner, args) -> dict:
    from sim_check.navigation import draw_route, load_room, plan_route

    scene, object_approach, receiver_approach, defaults = _navigation_approaches(reasoner, args)
    route = plan_route(load_room(reasoner.kb, args.room), scene.support, scene.receiver, object_approach, receiver_approach)
    what = (f"{scene.object.replace('_', ' ')}, {scene.orientation.replace('_', '-')}, " if scene.object and scene.orientation
            else "the object ")
    words = f"{what}on the {scene.support.replace('_', ' ')}, to {scene.receiver}"
    if args.png:
        try:
            draw_route(route, args.png, title=f"{words} (room '{route.room.name}')")
        except OSError as error:
            raise KBError(f"--png: cannot write {args.png}: {error.strerror or error}") from None
    payload = route.record()
    payload["scene"].update(object=scene.object, orientation=scene.orientation, object_approach=object_approach,
                            receiver_approach=receiver_approach, approach_defaults=defaults)
    lines = [f"{words}: Nexi's route in room '{route.room.name}' ({display_path(route.room.path)})",
             f"approach directions: object {object_approach}, receiver {receiver_approach}"
             + (f" (from {defaults})" if defaults else ""),
             f"obstacles, inflated by Nexi's {route.room.robot_radius:g} in radius: "
             + ", ".join(obstacle.name for obstacle in route.obstacles)]
    for number, leg in enumerate(route.legs, start=1):
        target = f"the object on the {leg.target}" if leg.kind == "object" else f"the receiver ({leg.target})"
        approach = f"from the {leg.approach}" if leg.approach != "any" else "from any direction"
        if leg.forced_front:
            approach += " (a human always is" + (f"; {leg.asked!r} was asked)" if leg.asked != "front" else ")")
        waypoints = " -> ".join(f"({x:.0f}, {y:.0f})" for x, y in leg.waypoints)
        lines.append(f"leg {number} to {target}, {approach}: {leg.length:.1f} in ({leg.length / 12:.1f} ft); "
                     f"waypoints {waypoints}; final heading {leg.final_heading:.0f} deg")
    lines.append(f"total {route.length:.1f} in ({route.length / 12:.1f} ft)" + (f"; drawn to {args.png}" if args.png else ""))
    return {"text": "\n".join(lines), "json": payload}


def _navigation_approaches(reasoner: Reasoner, args) -> tuple[PlanScene, str, str, str | None]:
    """The scene and its approach directions: as given, else steps 1 and 5 of the scene's first
    strategy as `manip plan --no-rank` lists it (no trial catalogue needed); the last item says
    where defaults came from (None when both were given)."""
    given = bool(args.approach_object and args.approach_receiver)
    needed = ("support", "receiver") if given else ("object", "orientation", "support", "receiver")
    missing = [f"--{key}" for key in needed if not getattr(args, key)]
    if given and args.support == "hang" and not args.object:
        missing.append("--object (to choose the hanging support)")
    if missing:
        raise KBError(f"navigate needs {', '.join(missing)}"
                      + ("" if given else " (or both --approach-object and --approach-receiver)"))
    scene = resolve_scene(reasoner, args.object, args.orientation, args.support, args.receiver,
                          args.manipulator, args.human_attentive == "yes")
    if given:
        return scene, args.approach_object, args.approach_receiver, None
    plan = plan_scene(reasoner, scene)
    if plan.impossible:
        raise KBError(f"{scene_words(plan)} is impossible, so no strategy gives the approach directions: "
                      "give --approach-object and --approach-receiver")
    first = plan.strategies[0]
    return (scene, args.approach_object or step_record(first.value(1))["direction"],
            args.approach_receiver or step_record(first.value(5))["direction"],
            f"strategy 1 of {len(plan.strategies)}, unranked")


# --- the simulation check (sim_check/) ------------------------------------------------------

def cmd_simcheck(reasoner: Reasoner, args) -> dict:
    from sim_check.agreement import check_given, check_ranked

    if args.all:
        return _simcheck_all(reasoner, args)
    if args.tap:
        return _simcheck_tap(reasoner, args)
    plan = plan_scene(reasoner, _scene_from_args(reasoner, args))
    snapshots = _snapshots(args.render)
    if args.steps:
        verdict = check_strategy(reasoner, plan.scene, [t.strip() for t in args.steps.split("|")], "--steps")
        if verdict.unknown:
            raise KBError("--steps: " + "; ".join(f"step {n}: {words!r} names no value of the step" for n, words in verdict.unknown))
        terms = [values[0] for _, _, values, _ in verdict.steps]
        reasons = sorted({r.reason.label for *_, rejected in verdict.steps for r in rejected} | {str(c[0]) for c in verdict.clashes})
        check = check_given(reasoner.kb, plan.scene, terms, verdict.feasible, reasons, args.seed, args.noisy, snapshots)
    else:
        if plan.impossible:
            raise KBError(f"{scene_words(plan)} is impossible: there is no strategy to execute (give --steps to execute one anyway)")
        if not 1 <= args.strategy <= len(plan.strategies):
            raise KBError(f"--strategy: the scene has strategies ranked 1 to {len(plan.strategies)}, not {args.strategy}")
        store = _catalogue(args, reasoner)
        try:
            check = check_ranked(reasoner.kb, reasoner, plan.scene, store, network_tables(reasoner, store, stderr_progress),
                                 args.strategy, args.seed, args.noisy, snapshots, plan=plan)
        finally:
            store.close()
    outcome = check.outcome
    what = f"rank-{check.rank} strategy" if check.rank else "the given strategy"
    lines = [f"{scene_words(plan)}: {what} ({check.symbolic}"
             + (f": {', '.join(check.reasons)}" if check.reasons else "") + f"), seed {args.seed}, "
             + f"perception noise {'on' if args.noisy else 'off'}"]
    lines.extend(f"  {s.step}) {s.value:<52} {'ok' if s.ok else 'FAILED':<6} {s.detail}" for s in outcome.steps)
    lines.extend(_simcheck_summary(check))
    if snapshots is not None:
        lines.append(f"pictures: {len(snapshots.paths)} PNG in {args.render}")
    payload = check.record()
    payload["pictures"] = [str(path) for path in snapshots.paths] if snapshots is not None else []
    return {"text": "\n".join(lines), "json": payload}


def _simcheck_tap(reasoner: Reasoner, args) -> dict:
    """Figure 4-7: tap each surface configuration; physics against rules 9 and 30."""
    from sim_check.tap import agreement_table, tap_agreement

    if args.object and args.object not in {e.name for e in reasoner.kb.descriptors.objects}:
        raise KBError(f"--object: unknown object {args.object!r}")
    checks = tap_agreement(reasoner.kb, reasoner, [args.object] if args.object else None, seed=args.seed)
    records = [{"object": c.object, "orientation": c.orientation, "support": c.support, "rules": list(c.expected),
                "physics": {"verdict": c.outcome.verdict, "detail": c.outcome.detail, "toppled": c.outcome.toppled,
                            "rolled": c.outcome.rolled, "fell_off": c.outcome.fell_off, "tilt": round(c.outcome.tilt, 1),
                            "displacement": round(c.outcome.displacement, 2), "turn": round(c.outcome.turn, 1)},
                "agrees": c.agrees} for c in checks]
    return {"text": "a tap on each configuration resting on a surface (Figure 4-7), against roll_when_tapped (rule 9) "
                    "and topple_when_tapped (rule 30):\n" + agreement_table(checks), "json": records}


def _simcheck_summary(check) -> list[str]:
    outcome = check.outcome
    where = ", ".join(f"{v:.0f}" for v in outcome.position)
    physics = f"{outcome.final} - {outcome.detail}" + (f" (step {outcome.failed_step} failed)" if outcome.failed_step else "")
    agreement = ("agrees with the reasoner" if check.agrees else "DISAGREES with the reasoner") + \
        f" ({check.symbolic}; physics {'delivered' if outcome.success else 'did not deliver'})"
    speed = outcome.simulated_seconds / outcome.wall_seconds if outcome.wall_seconds else float("inf")
    return [f"physics: {physics}; expected {outcome.expected}; the object ends at ({where}) in", agreement,
            f"simulated {outcome.simulated_seconds:.1f} s in {outcome.wall_seconds:.2f} s of wall time ({speed:.0f}x real time)"]


def _snapshots(directory, name: str | None = None):
    """PNG snapshots for --render (None without it); a bad directory is a clear error."""
    if directory is None:
        return None
    from sim_check.render import Snapshots

    try:
        return Snapshots(directory / name if name else directory)
    except OSError as error:
        raise KBError(f"--render: cannot write to {directory}: {error.strerror or error}") from None


def _simcheck_all(reasoner: Reasoner, args) -> dict:
    from engine.progress import ProgressBar
    from sim_check.agreement import run_agreement

    ids = _scene_ids(args.scenes)
    store = _catalogue(args, reasoner)
    try:
        tables = network_tables(reasoner, store, stderr_progress)
        report = run_agreement(reasoner.kb, reasoner, args.set, store, tables, args.rejected, args.seed, args.noisy, ids,
                               progress=ProgressBar("rank-1 strategies"), rejected_progress=ProgressBar("rejected candidates"),
                               snapshots_for=(lambda name: _snapshots(args.render, name)) if args.render else None)
    finally:
        store.close()

    def share(checks) -> str:
        fraction = report.share(checks)
        return f"{sum(c.agrees for c in checks)} of {len(checks)} agree" + (f" ({100 * fraction:.1f} %)" if checks else "")

    lines = [f"{args.set}: rank-1 strategies of {len(report.feasible)} feasible scenes: {share(report.feasible)}; "
             f"{len(report.rejected)} rejected candidates: {share(report.rejected)}; "
             f"{len(report.impossible_scenes)} impossible scenes (nothing to execute); "
             f"seed {args.seed}, perception noise {'on' if args.noisy else 'off'}"]
    disagreements = report.disagreements()
    if disagreements:
        lines.append("disagreements:")
    for check in disagreements:
        which = f"rank {check.rank}" if check.rank else f"step {check.changed_step} swapped to {check.terms[check.changed_step - 1]} ({', '.join(check.reasons)})"
        failed = f" at step {check.outcome.failed_step}: {check.outcome.steps[check.outcome.failed_step - 1].detail}" \
            if check.outcome.failed_step and check.outcome.failed_step <= len(check.outcome.steps) else ""
        lines.append(f"  scene {check.catalogue_id} ({check.scene.object}, {check.scene.orientation}, {check.scene.support}, "
                     f"{check.scene.receiver}), {which}: reasoner {check.symbolic}, physics {check.outcome.final} - "
                     f"{check.outcome.detail}{failed}")
    rows = [{"id": c.catalogue_id, "object": c.scene.object, "orientation": c.scene.orientation, "support": c.scene.support,
             "receiver": c.scene.receiver, "strategy": f"rank {c.rank}" if c.rank else f"step {c.changed_step} rejected",
             "physics": c.outcome.final, "agrees": "yes" if c.agrees else "NO"} for c in report.feasible + report.rejected]
    lines.append(_table(rows, ["id", "object", "orientation", "support", "receiver", "strategy", "physics", "agrees"]))
    return {"text": "\n".join(lines), "json": report.record()}


# --- networks ---------------------------------------------------------------------------------

def cmd_bn(reasoner: Reasoner, args) -> dict:
    from .networks import factor_domains, learn, load_structure, training_rows

    spec = load_structure(reasoner.kb.root)[args.step - 1]
    store = _catalogue(args, reasoner)
    try:
        trials = store.trials()
    finally:
        store.close()
    payload = {"step": spec.step, "name": spec.name, "nodes": spec.nodes, "edges": [list(e) for e in spec.edges],
               "trials": len(trials), "success": None}
    lines = [f"network of step {spec.step} ({spec.name}): nodes {', '.join(spec.nodes)}",
             "edges: " + ", ".join(f"{a} -> {b}" for a, b in spec.edges)]
    if args.format == "dot":
        dot = ["digraph network {", "  rankdir=LR;", *(f'  "{a}" -> "{b}";' for a, b in spec.edges), "}"]
        return {"text": "\n".join(dot), "json": payload}
    if not trials:
        lines.append(f"no trial is catalogued in {store.path} yet: nothing to learn the success table from")
        return {"text": "\n".join(lines), "json": payload}
    rows_of_trials = training_rows(reasoner, trials, spec)
    model = learn(spec, rows_of_trials, factor_domains(reasoner), [])
    cpd = model.get_cpds("success")
    table = cpd.values.reshape(len(cpd.state_names["success"]), -1)
    parents = cpd.variables[1:]
    rows = []
    for column, combination in enumerate(itertools.product(*(cpd.state_names[p] for p in parents))):
        rows.append({"given": dict(zip(parents, combination)),
                     "p": {s: round(float(table[i, column]), 4) for i, s in enumerate(cpd.state_names["success"])}})
    payload["success"] = rows
    lines.append(f"success table, learned from {len(trials)} trials (BDeu prior), P(S = 0 / 1 / 2 | parents):")
    observed = {tuple(r[p] for p in parents) for r in rows_of_trials}
    for row in rows:
        if tuple(row["given"].values()) in observed:  # the combinations trials have seen, for brevity
            given = ", ".join(f"{k}={v}" for k, v in row["given"].items())
            lines.append(f"  {given}: " + " / ".join(f"{row['p'][s]:.2f}" for s in cpd.state_names["success"]))
    lines.append(f"({len(rows)} parent combinations in all; --format json lists every one)")
    return {"text": "\n".join(lines), "json": payload}


# --- training -----------------------------------------------------------------------------------

def cmd_train(reasoner: Reasoner, args) -> dict:
    """Learn the networks from the catalogue; with --sim, first catalogue simulated trials."""
    store = _training_catalogue(reasoner, args)
    payload: dict[str, Any] = {"db": str(store.path), "simulation": None, "comparison": None}
    lines = []
    try:
        if args.sim:
            payload["simulation"], sim_lines = _explore(reasoner, args, store)
            lines.extend(sim_lines)
        trials = store.trials()
        tables = network_tables(reasoner, store, stderr_progress)
        by_source = {source: sum(1 for t in trials if t.source == source) for source in sorted({t.source for t in trials})}
        payload |= {"trials": len(trials), "by_source": by_source, "networks": len(tables)}
        lines.append(f"the {len(tables)} networks learned from {len(trials)} catalogued trials in {store.path} ("
                     + ", ".join(f"{source} {count}" for source, count in by_source.items()) + ")")
        if args.compare:
            payload["comparison"], compare_lines = _compare(reasoner, tables)
            lines.extend(compare_lines)
    finally:
        store.close()
    return {"text": "\n".join(lines), "json": payload}


def _training_catalogue(reasoner: Reasoner, args) -> TrialStore:
    if not args.simulation_only:
        return _catalogue(args, reasoner)
    if args.db is None or args.db.exists():
        raise KBError("--simulation-only makes a new catalogue: give --db with a path that does not exist yet"
                      + (f" ({args.db} exists)" if args.db else ""))
    return TrialStore(args.db)  # not seeded with the shipped training data


def _explore(reasoner: Reasoner, args, store: TrialStore) -> tuple[dict, list[str]]:
    """``--sim``: plan, run and catalogue the self-exploration trials."""
    from engine.progress import ProgressBar
    from sim_check.exploration import catalogue_trials, explore, plan_trials
    from sim_check.params import load_physics

    ids = _scene_ids(args.scenes)
    workers = args.workers if args.workers is not None else load_physics(reasoner.kb.root)["training"]["workers"]
    if workers < 1:
        raise KBError(f"--workers must be at least 1, got {workers}")
    planned = plan_trials(reasoner, args.seed, ids)
    if not planned:
        raise KBError(f"--scenes {args.scenes}: no training scene has these ids")
    rules = list(args.rules) + [pack_file(args.kb, name) for name in args.pack]
    loader = (reasoner.kb.root, list(args.descriptors), rules, args.cache_dir)
    results = explore(reasoner.kb, planned, workers, loader, progress=ProgressBar("self-exploration"))
    added = store.record_all(catalogue_trials(results))
    labelled = [r for r in results if r.label.score is not None]
    by_score = {score: sum(1 for r in labelled if r.label.score == score) for score in (0, 1, 2)}
    agree = sum(1 for r in labelled if r.label.score == r.plan.authored)
    wall = sum(r.wall_seconds for r in results)
    simulated = sum(r.simulated_seconds for r in results)
    by_step = {}
    for step in sorted({r.plan.step for r in labelled}):
        mine = [r for r in labelled if r.plan.step == step]
        by_step[step] = {"trials": len(mine), "agree": sum(1 for r in mine if r.label.score == r.plan.authored)}
    record = {"trials": len(results), "catalogued": added, "unstable": len(results) - len(labelled),
              "scenes": len({r.plan.scene.id for r in results}), "by_score": by_score, "agree_with_label_rules": agree,
              "by_step": by_step, "workers": workers, "seed": args.seed,
              "simulated_seconds": round(simulated, 1), "simulation_wall_seconds": round(wall, 1),
              "results": [{"scene": r.plan.scene.id, "step": r.plan.step, "value": r.plan.value, "trial": r.plan.number,
                           "steps": list(r.plan.terms), "score": r.label.score, "label_rules": r.plan.authored,
                           "why": r.label.why, "seed": r.plan.seed} for r in results]}
    lines = [f"self-exploration: {len(results)} trials on {record['scenes']} training scenes ({workers} workers, seed "
             f"{args.seed}, perception noise on); S = 0: {by_score[0]}, 1: {by_score[1]}, 2: {by_score[2]}"
             + (f"; {record['unstable']} unstable simulations left out" if record["unstable"] else ""),
             f"catalogued {added} trials (source simulation); physics gives the label rules' S in {agree} of "
             f"{len(labelled)} trials (" + ", ".join(f"step {n}: {v['agree']}/{v['trials']}" for n, v in by_step.items()) + ")",
             f"simulated {simulated:.0f} s of physics in {wall:.0f} s of the workers' time"]
    return record, lines


def _compare(reasoner: Reasoner, tables) -> tuple[dict, list[str]]:
    """``--compare``: this catalogue's networks against those of the shipped training data alone."""
    import tempfile
    from pathlib import Path

    from .comparison import compare_rankings

    with tempfile.TemporaryDirectory() as folder:
        authored = open_catalogue(reasoner.kb.root, Path(folder) / "authored.sqlite3")
        try:
            reference = network_tables(reasoner, authored)
        finally:
            authored.close()
    compared = compare_rankings(reasoner, reference, tables)
    same = sum(1 for c in compared if c.same_rank_1)
    taus = [c.kendall_tau for c in compared if c.kendall_tau is not None]
    mean_tau = sum(taus) / len(taus) if taus else None
    lines = [f"rankings of the {len(compared)} feasible experiment scenes, these networks against the shipped training "
             f"data's: rank-1 the same in {same}, mean Kendall tau "
             + (f"{mean_tau:.2f}" if mean_tau is not None else "-")]
    for c in compared:
        if not c.same_rank_1:
            changed = "; ".join(f"step {n} {a} -> {b}" for n, (a, b) in enumerate(zip(*c.rank_1), start=1) if a != b)
            lines.append(f"  scene {c.id} ({c.scene.object}, {c.scene.orientation}, {c.scene.support}, {c.scene.receiver}): "
                         f"rank 1 changes at {changed}")
    return {"scenes": len(compared), "same_rank_1": same, "mean_kendall_tau": None if mean_tau is None else round(mean_tau, 4),
            "per_scene": [c.record() for c in compared]}, lines


def _scene_ids(text: str | None) -> set[int] | None:
    """``--scenes 4,10,31`` as a set of ids (None: every scene)."""
    if not text:
        return None
    try:
        return {int(part) for part in text.split(",")}
    except ValueError:
        raise KBError(f"--scenes must be catalogue ids separated by commas, e.g. 4,10,31, got {text!r}") from None


# --- the evaluation (issue 6) ---------------------------------------------------------------

class Interrupted(KBError):
    """Ctrl-C or a kill during a run: what is stored stays, --resume continues."""

    exit_code = 130


def cmd_evaluate(reasoner: Reasoner, args) -> dict:
    """Run (or resume) the experiment in simulation and write the report."""
    from engine.progress import ProgressBar
    from sim_check.evaluation import RunFolder, load_run, run_scenes, stored_scenes
    from sim_check.params import load_evaluation
    from sim_check.report import build_report, write_report

    if args.workers < 1:
        raise KBError(f"--workers must be at least 1, got {args.workers}")
    folder = RunFolder(args.out)
    store = _catalogue(args, reasoner)
    try:
        run_id = folder.resumable(store) if args.resume else _start_run(reasoner, store, args, folder)
        settings, tables, histories = load_run(store, run_id)
        entries = {e.id: e.scene for e in derive_catalogue(reasoner, settings.set).scenes}
        done = stored_scenes(store, run_id)
        remaining = [(i, PlanScene.of(entries[i])) for i in settings.scenes if i not in done]
        rules = list(args.rules) + [pack_file(args.kb, name) for name in args.pack]
        loader = (reasoner.kb.root, list(args.descriptors), rules, args.cache_dir, args.allow_scripts)
        started = time.perf_counter()
        try:
            run_scenes(reasoner.kb, reasoner, store, settings, tables, histories, remaining, args.workers, loader,
                       progress=ProgressBar(f"run {run_id}" + (f" (resumed, {len(done)} scenes stored)" if done else "")))
        except (KeyboardInterrupt, BrokenProcessPool) as error:  # Ctrl-C, or a worker process killed
            stored = len(stored_scenes(store, run_id))
            why = "interrupted" if isinstance(error, KeyboardInterrupt) else "a worker process died"
            raise Interrupted(f"{why}: run {run_id} has the attempts of {stored} scenes stored in {store.path}; "
                              f"`manip evaluate --resume --out {args.out}` continues it") from None
        scenes_seconds = time.perf_counter() - started
        folder.record(run_id, store, complete=True)
        report = build_report(reasoner, store, run_id, load_evaluation(reasoner.kb.root)["thesis"])
        paths = write_report(report, args.out)
    finally:
        store.close()
    record = report.record()
    overall = record["figures"]["overall"]
    thesis = report.thesis
    percent = lambda v: "-" if v is None else f"{100 * v:.0f} %"
    noise = "off" if not settings.noise else "on" + (f" (x{settings.noise:g})" if settings.noise != 1 else "")
    lines = [f"run {run_id}: {len(settings.scenes)} scenes of the {settings.set} set, seed {settings.seed}, perception noise "
             f"{noise}; {overall['attempts']} attempts (the thesis: {thesis['trials']} trials)",
             f"  overall success   {percent(overall['overall_success']):>5}   (thesis {percent(thesis['overall_success'])})",
             f"  pick-up success   {percent(overall['pick_up_success']):>5}   (thesis {percent(thesis['pick_up_success'])})",
             f"  delivery success  {percent(overall['delivery_success']):>5}   (thesis {percent(thesis['delivery_success'])}, of those picked up)",
             f"  failures: perception {percent(overall['sensor_failures'])}, poor strategy {percent(overall['strategy_failures'])}"
             f"   (thesis {percent(thesis['sensor_failures'])} / {percent(thesis['strategy_failures'])})"]
    rows = [{"id": r["id"], "object": r["object"], "orientation": r["orientation"], "support": r["support"],
             "receiver": r["receiver"], "attempts": ", ".join(r["outcomes"]) or "-", "result": r["result"]}
            for r in record["scenes"]]
    lines.append(_table(rows, ["id", "object", "orientation", "support", "receiver", "attempts", "result"]))
    if report.moved:
        lines.append(f"{len(report.moved)} strategies changed rank with the attempts recorded (the report lists them)")
    lines.append(f"report: {', '.join(str(p) for p in paths[:3])} and {len(paths) - 3} PNG plots")
    record["files"] = [str(p) for p in paths]
    record["timing"] = {"scenes_run": len(remaining), "workers": args.workers, "scenes_wall_seconds": round(scenes_seconds, 2)}
    return {"text": "\n".join(lines), "json": record}


def _start_run(reasoner: Reasoner, store: TrialStore, args, folder) -> str:
    """A new run of the chosen scenes; refused over an unfinished run in the same --out."""
    from sim_check.evaluation import new_run

    folder.check_free()
    if args.noise_scale < 0:
        raise KBError(f"--noise-scale must be 0 or more, got {args.noise_scale:g}")
    catalogue = derive_catalogue(reasoner, args.set)
    if args.random is not None:
        entries = draw(catalogue, args.random, args.seed)
    else:
        ids = _scene_ids(args.scenes)
        entries = [e for e in catalogue.scenes if ids is None or e.id in ids]
        if not entries:
            raise KBError(f"--scenes {args.scenes}: no {args.set} scene has these ids")
    noise = 0.0 if args.no_noise else args.noise_scale
    settings = new_run(store, reasoner, args.set, [(e.id, PlanScene.of(e.scene)) for e in entries], args.seed, noise,
                       stderr_progress)
    folder.record(settings.run_id, store, complete=False)
    return settings.run_id


# --- trials -----------------------------------------------------------------------------------

def cmd_trials(args, reasoner: Reasoner | None = None) -> dict:
    if args.action == "author":
        return _author(reasoner, args)
    store = _catalogue(args)
    try:
        if args.action == "import":
            if not args.file:
                raise KBError("manip trials import needs a CSV file")
            added = store.record_all(read_trials_csv(args.file))
            return {"text": f"imported {added} trials into {store.path} ({store.count()} in all)",
                    "json": {"imported": added, "total": store.count(), "db": str(store.path)}}
        if args.action == "export":
            trials = store.trials()
            if args.file:
                with open(args.file, "w", newline="", encoding="utf-8") as handle:
                    write_trials_csv(trials, handle)
                return {"text": f"exported {len(trials)} trials to {args.file}",
                        "json": {"exported": len(trials), "file": str(args.file)}}
            buffer = io.StringIO()
            write_trials_csv(trials, buffer)
            return {"text": buffer.getvalue(), "json": [t.__dict__ | {"steps": list(t.steps)} for t in trials]}
        return {"text": f"{store.count()} trials in {store.path}", "json": {"total": store.count(), "db": str(store.path)}}
    finally:
        store.close()


def _author(reasoner: Reasoner, args) -> dict:
    """Write the training dataset the label rules give (``manip trials author``)."""
    trials = author_trials(reasoner)
    path = args.file or dataset_path(reasoner.kb.root)
    with open(path, "w", newline="", encoding="utf-8") as handle:
        write_trials_csv(trials, handle)
    by_score = {score: sum(1 for t in trials if t.score == score) for score in (0, 1, 2)}
    scenes = len({(t.object, t.orientation, t.support, t.factor) for t in trials})
    return {"text": f"wrote {len(trials)} training trials ({scenes} scenes; S = 0: {by_score[0]}, 1: {by_score[1]}, "
                    f"2: {by_score[2]}) to {path}",
            "json": {"trials": len(trials), "scenes": scenes, "by_score": by_score, "file": str(path)}}


# --- feedback and the console (section 4.10.4) -----------------------------------------------

def cmd_feedback(reasoner: Reasoner, args) -> dict:
    from .protocol import after, attempt_trial, retry_pending

    scene = _scene_from_args(reasoner, args)
    plan = plan_scene(reasoner, scene)
    if plan.impossible:
        raise KBError(f"{scene_words(plan)} is impossible: there is no strategy to give feedback on")
    store = _catalogue(args, reasoner)
    try:
        ranked = rank_plan(reasoner, plan, store, network_tables(reasoner, store, stderr_progress))
        if not 1 <= args.rank <= len(ranked):
            raise KBError(f"--rank: the scene has strategies ranked 1 to {len(ranked)}, not {args.rank}")
        tried = ranked[args.rank - 1]
        terms = strategy_terms(tried.strategy)
        retried = retry_pending(store.scene_executions(*scene.where()), terms)
        trial_id = store.record(attempt_trial(scene, tried, args.outcome, "user", note="manip feedback"
                                              + ("; retry after a sensor error" if retried else "")))
        unfit = {strategy_terms(r.strategy) for r in ranked if r.unfit}  # never suggested again
        move = after(args.outcome, tried, ranked, retried, unfit)
        total = store.count()
    finally:
        store.close()
    lines = [f"{scene_words(plan)}: recorded {args.outcome} of the rank-{tried.rank} strategy (trial {trial_id}; {total} in the catalogue)",
             f"next: {move.message}"]
    if move.strategy is not None:
        lines.extend(f"  {step.step}) {step.text}" for step in move.strategy.strategy.steps)
    payload = {"scene": scene.scope(), "recorded": {"trial": trial_id, "rank": tried.rank, "outcome": args.outcome,
                                                     "steps": list(terms), "retry": retried},
               "next": {"action": move.action, "message": move.message,
                        "rank": move.strategy.rank if move.strategy else None,
                        "steps": list(strategy_terms(move.strategy.strategy)) if move.strategy else None}}
    return {"text": "\n".join(lines), "json": payload}


def cmd_console(reasoner: Reasoner, args) -> dict:
    from .console import run_console

    store = _catalogue(args, reasoner)
    try:
        records = run_console(reasoner, store, args.set, args.scenes, args.seed, sys.stdin,
                              sys.stderr if args.json else sys.stdout)
    finally:
        store.close()
    rows = [{"id": r.catalogue_id, **r.scene.scope(), "attempts": r.attempts, "result": r.result} for r in records]
    summary = ", ".join(f"{sum(1 for r in rows if r['result'] == k)} {k}" for k in sorted({r["result"] for r in rows}))
    return {"text": f"\nsession over: {len(rows)} scenes ({summary}); every attempt is in the catalogue", "json": rows}


COMMANDS = {"scenes": cmd_scenes, "repertoire": cmd_repertoire, "affordances": cmd_affordances, "query": cmd_query,
            "plan": cmd_plan, "explain": cmd_explain, "bn": cmd_bn, "feedback": cmd_feedback, "console": cmd_console,
            "navigate": cmd_navigate, "simcheck": cmd_simcheck, "train": cmd_train, "evaluate": cmd_evaluate,
            "trials": lambda reasoner, args: cmd_trials(args, reasoner)}
