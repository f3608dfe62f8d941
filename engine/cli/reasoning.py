"""The reasoning commands: scenes, repertoire, affordances, query, plan and explain."""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from ..answers import Reason, label_text, read_affordances, read_configurations, read_repertoire
from ..catalogue import derive_catalogue, display_support, draw, scene_record
from ..derivation import to_dict, to_dot
from ..errors import KBError
from ..derivation import absence_lines, absence_record
from ..explanation import SceneExplainer, fold, fold_absence, folded_dot, folded_lines, folded_record, summary
from ..presentation import label_title
from ..kb import stderr_progress
from ..pattern import find, parse_pattern
from ..reasoner import Reasoner
from ..ranking import RankedStrategy, against, network_tables, probability_text, rank_plan
from ..render import derivation_text, plan_table, scene_text, scene_words, target_words
from ..strategies import check_strategy, fewest_clashes, plan as plan_scene, step_names, step_record, strategy_record
from .common import impossible_summary, open_store, reason_record, reason_text, scene_from_args, table


def cmd_scenes(reasoner: Reasoner, args) -> dict:
    catalogue = derive_catalogue(reasoner, args.set)
    entries = draw(catalogue, args.random, args.seed) if args.random is not None else catalogue.scenes
    records = [scene_record(reasoner, catalogue, entry) for entry in entries]
    header = f"{catalogue.set} scene catalogue: {len(catalogue.raw)} raw combinations, " \
             f"{len(catalogue.dropped)} dropped, {len(catalogue.scenes)} kept"
    if args.random is not None:
        header += f"; {len(entries)} drawn with seed {args.seed}"
    lines = [header, table(records, ["id", "object", "support", "orientation", catalogue.factor])]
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


def cmd_plan(reasoner: Reasoner, args) -> dict:
    if args.all:
        return _plan_all(reasoner, args)
    if args.top is not None and args.top < 1:
        raise KBError(f"--top must be at least 1, got {args.top}")
    plan = plan_scene(reasoner, scene_from_args(reasoner, args))
    ranked = _ranked(reasoner, plan, args)
    if ranked is not None:
        records = [ranked_record(reasoner, r, plan.handoff) for r in ranked.strategies]
    else:
        records = [{**strategy_record(s), "handoff": plan.handoff, "rank": None} for s in plan.strategies]
    text = "" if args.json else _plan_text(reasoner, plan, ranked, args)   # a service asks for the JSON alone
    return {"text": text, "json": records[:args.top] if args.top else records}


def _plan_text(reasoner: Reasoner, plan, ranked, args) -> str:
    """``manip plan``'s text: the scene, the ranking's basis, the strategies, the hand-off."""
    names = step_names(reasoner, plan.scene)
    lines = [f"{scene_words(plan)}: " + (f"{len(plan.strategies)} feasible strategies" if plan.strategies else "impossible")]
    if plan.impossible:
        step, _ = impossible_summary(plan)
        lines.append(f"impossible at step {step} ({names.get(step, '')}); every value is rejected:" if step
                     else "no combination of the steps' options satisfies the cross-step criteria")
        lines.extend(f"  - {r.text or r.value}: {reason_text(reasoner, r.reason)}" for r in plan.rejections if r.step == step)
        lines.append("(manip explain gives every rejection)")
    elif ranked is not None:
        lines.append(f"ranked by Constraint 5, the receiver's capabilities, one hand before two and the networks "
                     f"learned from {ranked.trials} catalogued trials (section 4.10.3), then the tie criteria (kb/ranking/ties.lp)")
    shown = ranked.strategies if ranked is not None else plan.strategies
    listed = shown[:args.top] if args.top else shown
    if args.compact:
        lines.extend(_compact_lines(listed, ranked is not None))
    elif ranked is not None and not (args.detail or args.top):
        lines.extend(_ranked_summary(listed))
    else:
        lines.extend(_detailed_lines(listed, names, ranked is not None))
    if args.top and len(shown) > args.top:
        lines.append(f"\n... {len(shown) - args.top} more (drop --top to see them all)")
    if plan.handoff and plan.strategies:
        lines.append("\nhanding over to the human (section 4.6.2):")
        lines.extend(f"  {i}. {text}" for i, text in enumerate(plan.handoff, start=1))
    return "\n".join(lines)


def _ranked_summary(listed: list[RankedStrategy]) -> list[str]:
    """The ranked strategies as a short table: one line each with its probability over the
    steps with evidence, the trials behind each step and why it ranks there."""
    varying = [n for n in range(1, 9) if len({str(r.strategy.steps[n - 1].value) for r in listed}) > 1]
    rows = [{"rank": r.rank, "P": probability_text(r.probability),
             "trials at steps 1-8": _trials_text(r),
             "no evidence": _step_ranges(r.untrained_steps) or "-",
             "strategy": " | ".join(f"{n}: {_step_detail(r.strategy.steps[n - 1])}" for n in varying) or "(the only one)",
             "why": r.reason} for r in listed]
    lines = ["", table(rows, ["rank", "P", "trials at steps 1-8", "no evidence", "strategy", "why"])]
    lines.append("\nP: the probability of success over the steps with evidence (no even chance is assumed for a step "
                 "no trial informs); strategy: the steps whose values differ between the strategies listed; "
                 "--detail (or --top N) gives each strategy's 8 steps")
    return lines


def _compact_lines(listed: list, ranked: bool) -> list[str]:
    """One line per strategy with its 8 steps' wording."""
    lines = []
    for index, item in enumerate(listed, start=1):
        strategy = item.strategy if ranked else item
        head = f"[{_ranked_head(item)}] " if ranked else ""
        lines.append(f"{index:>3}. {head}" + " | ".join(step.text for step in strategy.steps)
                     + (f" (+{len(strategy.variants)} variant(s))" if strategy.variants else ""))
    return lines


def _detailed_lines(listed: list, names: dict[int, str], ranked: bool) -> list[str]:
    """Each strategy as Table 4.1 prints it, with its variants and the steps without evidence."""
    lines = []
    for index, item in enumerate(listed, start=1):
        strategy = item.strategy if ranked else item
        lines.append(f"\n{_ranked_head(item)}" if ranked else f"\nstrategy {index}")
        lines.extend(plan_table(strategy, names))
        for variant in strategy.variants:
            differs = [f"step {mine.step}: {_step_detail(theirs)}" for mine, theirs in zip(strategy.steps, variant.steps)
                       if mine.value != theirs.value]
            lines.append(f"  (the same strategy, a symmetry apart: {'; '.join(differs)})")
        if ranked:
            lines.append("  trials behind steps 1-8: " + _trials_text(item)
                         + (f"; no trial informs {_step_ranges(item.untrained_steps, 'step')} for these values yet"
                            if item.untrained_steps else ""))
    return lines


def _trials_text(item: RankedStrategy) -> str:
    """The trials behind each of steps 1-8: "24/12/54/84/54/20/43/41"."""
    return "/".join(map(str, item.step_trials))


def _ranked_head(item: RankedStrategy) -> str:
    """A ranked strategy's heading: rank, probability over the steps with evidence, reason."""
    over = (f" over steps {_step_ranges([n for n in range(1, 9) if n not in item.untrained_steps])}"
            if item.untrained_steps and item.probability is not None else "")
    return f"rank {item.rank}, probability of success {probability_text(item.probability)}{over}: {item.reason}"


def _step_ranges(steps: list[int], noun: str = "") -> str:
    """Steps as runs: [1, 5, 6, 7, 8] -> "1, 5-8" (with ``noun``: "steps 1, 5-8")."""
    runs: list[list[int]] = []
    for step in steps:
        if runs and step == runs[-1][-1] + 1:
            runs[-1].append(step)
        else:
            runs.append([step])
    text = ", ".join(f"{r[0]}-{r[-1]}" if len(r) > 2 else ", ".join(map(str, r)) for r in runs)
    if noun and text:
        return f"{noun}{'s' if len(steps) > 1 else ''} {text}"
    return text


def _step_detail(step) -> str:
    """A step value's wording with its grasp target where it has one."""
    target = getattr(step.value, "target", None)
    return f"{step.text} at {target_words(target)}" if target is not None else step.text


def _key_record(reasoner: Reasoner, key, texts: dict) -> dict:
    """A rank or tie key as JSON: its label, priority, value, what the value means and where the rule is."""
    label = reasoner.kb.label(key.label)
    return {"label": key.label, "priority": key.priority, "value": key.value, "text": texts.get((key.label, key.value)),
            "location": label.location() if label else None}


def ranked_record(reasoner: Reasoner, ranked: RankedStrategy, handoff: list[str]) -> dict:
    """A ranked strategy as JSON: its steps, rank, probability and the keys that placed it."""
    texts = ranked.key_texts
    return {**strategy_record(ranked.strategy), "handoff": handoff, "rank": ranked.rank,
            "probability": _rounded(ranked.probability), "informed_probability": _rounded(ranked.probability),
            "ranking_probability": round(ranked.ranking_probability, 6),
            "step_probabilities": [None if n in ranked.untrained_steps else round(p, 6)
                                   for n, p in enumerate(ranked.step_probabilities, start=1)],
            "step_trials": ranked.step_trials, "untrained_steps": ranked.untrained_steps,
            "reason": ranked.reason, "tied": ranked.tied,
            "keys": [_key_record(reasoner, k, texts) for k in ranked.keys],
            "tie_keys": [_key_record(reasoner, k, texts) for k in ranked.strategy.tie_keys],
            "executions": ranked.history, "unfit": ranked.unfit}


def _rounded(probability: float | None) -> float | None:
    return None if probability is None else round(probability, 6)


@dataclass
class _Ranking:
    strategies: list
    tables: dict
    trials: int


def _ranked(reasoner: Reasoner, plan, args) -> _Ranking | None:
    if args.no_rank or plan.impossible:
        return None
    store = open_store(args, reasoner)
    try:
        tables = network_tables(reasoner, store, stderr_progress)
        return _Ranking(rank_plan(reasoner, plan, store, tables), tables, store.count())
    finally:
        store.close()


def _plan_all(reasoner: Reasoner, args) -> dict:
    catalogue = derive_catalogue(reasoner, args.set)
    if catalogue.factor != "receiver":
        raise KBError(f"--all plans scenes with receivers; the {args.set} set has approach directions instead")
    store = None if args.no_rank else open_store(args, reasoner)
    try:
        tables = network_tables(reasoner, store, stderr_progress) if store else None
        records = []
        for entry in catalogue.scenes:
            plan = plan_scene(reasoner, replace(entry.scene, manipulator=args.manipulator,
                                                human_attentive=args.human_attentive == "yes"))
            step, labels = impossible_summary(plan)
            best = rank_plan(reasoner, plan, store, tables)[0] if store and plan.strategies else None
            records.append({**scene_record(reasoner, catalogue, entry), "feasible": len(plan.strategies),
                            "impossible_step": step, "reasons": labels,
                            "rank1": {"steps": [step_record(st) for st in best.strategy.steps],
                                      "probability": _rounded(best.probability), "reason": best.reason} if best else None})
    finally:
        if store:
            store.close()

    def result(r: dict) -> str:
        if not r["feasible"]:
            return f"impossible at step {r['impossible_step']}: {', '.join(r['reasons'])}"
        if not r["rank1"]:
            return str(r["feasible"])
        grasp = r["rank1"]["steps"][2]
        return f"{r['feasible']}; rank 1 grasps with {grasp['value']} at {target_words(grasp['grasp_target'])} (P {probability_text(r['rank1']['probability'])})"

    rows = [{**r, "result": result(r)} for r in records]
    impossible = sum(1 for r in records if not r["feasible"])
    header = f"{args.set}: {len(records)} scenes planned, {len(records) - impossible} feasible, {impossible} impossible"
    return {"text": header + "\n" + table(rows, ["id", "object", "support", "orientation", "receiver", "result"]), "json": records}


def cmd_explain(reasoner: Reasoner, args) -> dict:
    """The cause first (the step with no option, its values' rejections), then the other steps'
    rejections; ``--full`` adds each rejection's derivation, scaffolding folded (engine/explanation.py)."""
    if args.strategy:
        return _explain_strategy(reasoner, args)
    if args.why or args.why_not:
        return _explain_atom(reasoner, args)
    plan = plan_scene(reasoner, scene_from_args(reasoner, args))
    names = step_names(reasoner, plan.scene)
    rejections = [r for r in plan.rejections
                  if (args.step is None or r.step == args.step)
                  and (args.value is None or args.value.lower() in (r.text or str(r.value)).lower())]
    scene = scene_words(plan)
    brief = summary(reasoner.kb, plan, rejections, scene, names)
    payload = {"summary": brief.record(), "scene": plan.scene.scope(), "feasible": len(plan.strategies),
               "impossible": plan.impossible, "impossible_steps": plan.impossible_steps, "rejected": [], "clashes": []}
    lines = brief.lines()
    if not plan.strategies and not plan.impossible_steps:   # every step has options that do not fit together
        clashes = [Reason(label_text(label), detail) for label, detail in fewest_clashes(reasoner, plan.scene)]
        lines.append("every combination of the options left breaks a criterion across steps; the fewest break:")
        lines.extend(f"  {reason_text(reasoner, reason)}" for reason in clashes)
        payload["clashes"] = [reason_record(reasoner, reason) for reason in clashes]
    if not rejections:
        lines.append("no explanation: nothing was rejected" + (" for that step or value" if args.step or args.value else ""))
    if not args.full and args.format == "text" and not args.json:  # the summary alone: no trees to build
        if rejections:
            lines.append("(--full: each rejection's derivation down to the descriptor and geometry facts)")
        return {"text": "\n".join(lines), "json": payload}
    explainer = SceneExplainer(reasoner, plan.scene.scope())
    trees = [explainer.rejection(r) for r in rejections]
    folded = [fold(tree, reasoner.kb, explainer.why_not) for tree in trees]
    payload["rejected"] = [{"step": r.step, "value": r.text, "term": str(r.value), **reason_record(reasoner, r.reason),
                            "detail_words": reasoner.kb.presentation.detail_words(r.reason.detail),
                            "explanation": folded_record(f, scene), "derivation": to_dict(tree)}
                           for r, tree, f in zip(rejections, trees, folded)]
    if args.format == "dot":
        titles = [f"step {r.step}: {r.text or r.value}, rejected by {label_title(r.reason.label)}" for r in rejections]
        dot = to_dot(trees[0], "explanation") if args.unfold and len(trees) == 1 else folded_dot(folded, scene, titles)
        if args.png:
            _render_png(dot, args.png)
        return {"text": dot, "json": payload}
    shown: set = set()  # atoms already explained: later trees point back to them
    for r, tree, f in zip(rejections, trees, folded):
        lines.append(f"\nstep {r.step} ({names.get(r.step, '')}): {r.text or r.value} [{r.value}], "
                     f"rejected by {r.reason.label}:")
        if args.unfold:
            lines.extend("  " + line for line in derivation_text(tree, seen=shown))
        else:
            lines.extend(folded_lines(f, scene, "  ", shown))
    return {"text": "\n".join(lines), "json": payload}


def _explain_atom(reasoner: Reasoner, args) -> dict:
    """``--why ATOM`` / ``--why-not ATOM`` in the scene of the scene options (the world without them)."""
    option, atom = ("--why", args.why) if args.why else ("--why-not", args.why_not)
    given = {key: getattr(args, key) for key in ("object", "orientation", "support", "receiver") if getattr(args, key)}
    if len(given) == 4:
        scene = scene_from_args(reasoner, args)
        scope, where = scene.scope(), f"the scene {scene_text(scene)}"
    else:
        scope, where = given, ", ".join(f"{k} {v}" for k, v in given.items()) or "the whole world"
    explainer = SceneExplainer(reasoner, scope)
    try:
        matches = explainer.matching(atom)
    except ValueError as error:
        raise KBError(f"{option}: {error}") from None
    if matches:
        trees = [fold(explainer.why(m), reasoner.kb, explainer.why_not) for m in matches[:3]]
        lines = [f"{atom} holds in {where}" + (f" ({len(matches)} atoms match; the first 3:)" if len(matches) > 3 else "")
                 + (": why not does not apply; why:" if args.why_not else ":")]
        shown: set = set()
        for tree in trees:
            lines.extend(folded_lines(tree, where, "  ", shown))
        return {"text": "\n".join(lines), "json": {"atom": atom, "scope": scope, "holds": True, "matches": [str(m) for m in matches],
                                                  "why": [folded_record(t, where) for t in trees]}}
    absence = fold_absence(explainer.why_not(atom), reasoner.kb)
    lines = [f"{atom} does not hold in {where}" + (": why does not apply; why not:" if args.why else ":")]
    lines.extend(absence_lines(absence, "  "))
    return {"text": "\n".join(lines), "json": {"atom": atom, "scope": scope, "holds": False, "matches": [],
                                              "why_not": absence_record(absence)}}


def _explain_strategy(reasoner: Reasoner, args) -> dict:
    scene = scene_from_args(reasoner, args)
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
        records.append({"step": number, "value": given, "known": True, "terms": [str(v) for v in values],
                        "rejected": [{"term": str(r.value), **reason_record(reasoner, r.reason)} for r in rejections]})
    for label, detail in check.clashes:
        lines.append(f"  across steps: {reason_text(reasoner, Reason(label_text(label), detail))}")
    ranking = None
    if check.feasible:
        lines.append("  every step is allowed and the steps fit together")
        ranking = _rank_against_first(reasoner, scene, check, args)
        lines.append("  " + ranking["text"])
    elif not check.unknown and not check.clashes and not any(rs for *_, rs in check.steps):
        lines.append("  no explanation: no criterion rejects it, yet no strategy has these values")
    payload = {"scene": scene.scope(), "feasible": check.feasible, "steps": records,
               "clashes": [reason_record(reasoner, Reason(label_text(l), d)) for l, d in check.clashes],
               "ranking": {k: v for k, v in ranking.items() if k != "text"} if ranking else None}
    return {"text": "\n".join(lines), "json": payload}


def _rank_against_first(reasoner: Reasoner, scene, check, args) -> dict:
    """Where a feasible strategy ranks, and what puts it behind rank 1 (the first key, or the
    networks' probability, that tells them apart)."""
    store = open_store(args, reasoner)
    try:
        ranked = rank_plan(reasoner, plan_scene(reasoner, scene), store)
    finally:
        store.close()
    meant = {number: {str(v) for v in values} for number, _, values, _ in check.steps}
    mine = next((r for r in ranked if all(str(st.value) in meant[st.step] for st in r.strategy.steps)), None)
    if mine is None:  # a variant the plan folds into another (kb/strategies/variants.lp)
        return {"text": "it is a variant of a listed strategy: `manip plan` lists it under that one", "rank": None}
    first = ranked[0]
    record = {"rank": mine.rank, "of": len(ranked), "probability": _rounded(mine.probability),
              "rank1": {"steps": [step_record(st) for st in first.strategy.steps], "probability": _rounded(first.probability)}}
    if mine.rank == 1:
        return {**record, "text": f"it is the rank-1 strategy of {len(ranked)}: {mine.reason}", "behind_rank1": None}
    why = against(mine, first)
    return {**record, "text": f"it ranks {mine.rank} of {len(ranked)}, {why}", "behind_rank1": why}


def _render_png(dot: str, path) -> None:
    import shutil
    import subprocess

    if shutil.which("dot") is None:
        raise KBError("--png needs Graphviz's `dot` program, which is not installed here: install the system package "
                      "(apt-get install graphviz, dnf install graphviz, brew install graphviz), or drop --png to get "
                      "the DOT source")
    subprocess.run(["dot", "-Tpng", "-o", str(path)], input=dot, text=True, check=True)
