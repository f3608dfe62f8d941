"""The commands that drive sim_check/ (imported lazily, so the reasoning commands never load
pybullet): navigate, simcheck, train and evaluate."""

from __future__ import annotations

import time
from typing import Any

from ..catalogue import derive_catalogue
from ..errors import KBError
from ..kb import display_path, pack_file, stderr_progress
from ..reasoner import Reasoner
from ..ranking import network_tables
from ..render import scene_words
from ..scenes import Scene
from ..strategies import check_strategy, plan as plan_scene, resolve_scene, step_record
from ..trials import TrialStore
from .common import chosen_scenes, open_store, scene_from_args, scene_ids, table, workers_from_args


def cmd_navigate(reasoner: Reasoner, args) -> dict:
    from engine.navigation import draw_route, load_room, plan_route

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


def _navigation_approaches(reasoner: Reasoner, args) -> tuple[Scene, str, str, str | None]:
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


def cmd_simcheck(reasoner: Reasoner, args) -> dict:
    from sim_check.agreement import check_given, check_ranked

    if args.all:
        return _simcheck_all(reasoner, args)
    if args.tap:
        return _simcheck_tap(reasoner, args)
    if args.calibrate:
        return _simcheck_calibrate(reasoner, args)
    plan = plan_scene(reasoner, scene_from_args(reasoner, args))
    snapshots = _snapshots(args.render)
    if args.steps:
        verdict = check_strategy(reasoner, plan.scene, [t.strip() for t in args.steps.split("|")], "--steps")
        if verdict.unknown:
            raise KBError("--steps: " + "; ".join(f"step {n}: {words!r} names no value of the step" for n, words in verdict.unknown))
        steps = tuple(values[0] for _, _, values, _ in verdict.steps)
        reasons = sorted({r.reason.label for *_, rejected in verdict.steps for r in rejected} | {str(c[0]) for c in verdict.clashes})
        check = check_given(reasoner.kb, plan.scene, steps, verdict.feasible, reasons, args.seed, args.noisy, snapshots)
    else:
        if plan.impossible:
            raise KBError(f"{scene_words(plan)} is impossible: there is no strategy to execute (give --steps to execute one anyway)")
        if not 1 <= args.strategy <= len(plan.strategies):
            raise KBError(f"--strategy: the scene has strategies ranked 1 to {len(plan.strategies)}, not {args.strategy}")
        store = open_store(args, reasoner)
        try:
            check = check_ranked(reasoner.kb, reasoner, plan.scene, store, network_tables(reasoner, store, stderr_progress),
                                 args.strategy, args.seed, args.noisy, snapshots, plan=plan)
        finally:
            store.close()
    outcome, planned = check.outcome, check.planned
    what = f"rank-{planned.rank} strategy" if planned.rank else "the given strategy"
    lines = [f"{scene_words(plan)}: {what} ({planned.symbolic}"
             + (f": {', '.join(planned.reasons)}" if planned.reasons else "") + f"), seed {args.seed}, "
             + f"perception noise {'on' if args.noisy else 'off'}"]
    lines.extend(f"  {s.step}) {s.value:<52} {'ok' if s.ok else 'FAILED':<6} {s.detail}" for s in outcome.steps)
    lines.extend(_simcheck_summary(check))
    if snapshots is not None:
        lines.append(f"pictures: {len(snapshots.paths)} PNG in {args.render}")
    payload = check.record()
    payload["pictures"] = [str(path) for path in snapshots.paths] if snapshots is not None else []
    return {"text": "\n".join(lines), "json": payload, "status": 0 if check.agrees else 1}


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
                    "and topple_when_tapped (rule 30):\n" + agreement_table(checks), "json": records,
            "status": 0 if all(c.agrees for c in checks) else 1}


def _simcheck_calibrate(reasoner: Reasoner, args) -> dict:
    """The calibration experiments (kb/sim/calibration.yaml) in physics, beside the thesis."""
    from engine.progress import ProgressBar
    from sim_check.calibration import calibrate, draw_balls, draw_reach
    from sim_check.params import load_physics

    root = reasoner.kb.root
    if args.render is not None:
        _snapshots(args.render)  # a directory that cannot be written is refused before anything runs
    record = calibrate(load_physics(root), root, progress=ProgressBar("calibration"))
    held = lambda value: "held" if value else "not held"
    lines = ["the thesis's calibration experiments in physics (the hand and materials of kb/sim/physics.yaml, "
             "fixed once and used unchanged everywhere else)",
             "section 4.10.2, four foam balls on the table (total surface area; diameter):"]
    lines.extend(f"  {row['area']:7g} in²  {row['diameter']:.2f} in   one hand {held(row['one_hand_held']):<9} two hands "
                 f"{held(row['two_hands_held']):<9} thesis: {row['thesis_hands']} hand{'s' if row['thesis_hands'] > 1 else ''}"
                 f"{'' if row['agrees'] else '   DIFFERS'}" for row in record["balls"])
    lines.append("section 4.10.2, hung flat at H's limits (H = {:g}-{:g} in): the least share of D inside H where the "
                 "press holds".format(*record["safe_range"]))
    for row in record["reach_limits"]:
        found = "-" if row["fraction_in_h"] is None else f"{100 * row['fraction_in_h']:.0f} %"
        lines.append(f"  {row['object'].replace('_', ' ')} (D {row['D']:g} in), H's {row['limit']}: {found}   thesis: "
                     f"{100 * row['thesis']:.0f} %{'' if row['agrees'] else '   DIFFERS'}")
    lines.append("  each trial: " + "; ".join(
        f"{row['object'].replace('_', ' ')} {row['grasp']} {row['limit']} {100 * row['fraction_in_h']:.0f} % "
        f"{held(row['held'])}" for row in record["reach"]))
    lines.append("section 4.10.1, Figure 4-20's box (S of the worst of three trials):")
    lines.extend(f"  {row['grasp'].replace('_', ' '):<13} S = {row['S']}   thesis: S = {row['thesis_S']}"
                 f"{'' if row['agrees'] else '   DIFFERS'}" for row in record["figure_4_20"])
    pictures = []
    if args.render is not None:
        from sim_check.params import load_calibration

        args.render.mkdir(parents=True, exist_ok=True)
        pictures = [args.render / "calibration-balls.png", args.render / "calibration-reach.png"]
        draw_balls(record["balls"], pictures[0])
        draw_reach(record["reach"], record["reach_limits"], load_calibration(root)["reach"]["fraction"], pictures[1])
        lines.append(f"pictures: {', '.join(str(p) for p in pictures)}")
    record["pictures"] = [str(p) for p in pictures]
    return {"text": "\n".join(lines), "json": record, "status": 0 if record["agrees"] else 1}


def _simcheck_summary(check) -> list[str]:
    outcome = check.outcome
    where = ", ".join(f"{v:.0f}" for v in outcome.position)
    physics = f"{outcome.final} - {outcome.detail}" + (f" (step {outcome.failed_step} failed)" if outcome.failed_step else "")
    agreement = ("agrees with the reasoner" if check.agrees else "DISAGREES with the reasoner") + \
        f" ({check.planned.symbolic}; physics {'delivered' if outcome.success else 'did not deliver'})"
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
    from sim_check.reliability import summary_words

    workers = _workers(reasoner, args, args.workers)
    if args.render is not None:
        _snapshots(args.render)  # a directory that cannot be written is refused before anything runs
    ids = scene_ids(args.scenes)
    store = open_store(args, reasoner)
    try:
        tables = network_tables(reasoner, store, stderr_progress)
        report = run_agreement(reasoner.kb, reasoner, args.set, store, tables, args.seed, args.noisy, ids, workers,
                               plan_progress=ProgressBar("planning the checks"),
                               progress=ProgressBar("checks"), render=args.render, manipulator=args.manipulator)
    finally:
        store.close()

    def share(checks) -> str:
        fraction = report.share(checks)
        return f"{sum(c.agrees for c in checks)} of {len(checks)} agree" + (f" ({100 * fraction:.1f} %)" if checks else "")

    who = "" if args.manipulator == "nexi" else f" ({args.manipulator})"
    lines = [f"{args.set}{who}: rank-1 strategies of {len(report.feasible)} feasible scenes: {share(report.feasible)}; "
             f"{len(report.rejected)} rejected values checked: {share(report.rejected)}; "
             f"{len(report.impossible_scenes)} impossible scenes; seed {args.seed}, "
             f"perception noise {'on' if args.noisy else 'off'}", "by label (rejected values):"]
    lines.extend(f"  {label:<40} {share(checks)}" for label, checks in report.by_label().items())
    for label, (count, why) in report.unjudged_labels().items():
        lines.append(f"  {label:<40} not judged by physics ({count} rejections): {why}")
    if report.unusable:
        lines.append(f"  {len(report.unusable)} rejected values no strategy can use (another step has no option)")
    lines.append("the ranking's probability of success against the rank-1 checks: " + summary_words(report.reliability().record()))
    disagreements = report.disagreements()
    if disagreements:
        lines.append("disagreements:")
    for check in disagreements:
        planned, outcome = check.planned, check.outcome
        which = (f"rank {planned.rank}" if planned.symbolic == "feasible" else
                 f"step {planned.changed_step} {planned.steps[planned.changed_step - 1]} ({', '.join(planned.reasons)})")
        failed = f" at step {outcome.failed_step}: {outcome.steps[outcome.failed_step - 1].detail}" \
            if outcome.failed_step and outcome.failed_step <= len(outcome.steps) else ""
        scene = planned.scene
        lines.append(f"  scene {planned.catalogue_id} ({scene.object}, {scene.orientation}, {scene.support}, {scene.receiver}), "
                     f"{which}: reasoner {planned.symbolic}, physics {outcome.final} - {outcome.detail}{failed}")
    rows = [{"id": c.planned.catalogue_id, "object": c.planned.scene.object, "orientation": c.planned.scene.orientation,
             "support": c.planned.scene.support, "receiver": c.planned.scene.receiver,
             "strategy": f"rank {c.planned.rank}" if c.planned.rank else f"step {c.planned.changed_step} rejected",
             "physics": c.outcome.final, "agrees": "yes" if c.agrees else "NO"} for c in report.feasible + report.rejected]
    lines.append(table(rows, ["id", "object", "orientation", "support", "receiver", "strategy", "physics", "agrees"]))
    return {"text": "\n".join(lines), "json": report.record(), "status": 1 if disagreements else 0}


def cmd_train(reasoner: Reasoner, args) -> dict:
    """Learn the networks from the catalogue; with --sim, first catalogue simulated trials."""
    if args.ship and not args.sim:
        raise KBError("--ship writes the trials of a self-exploration: give --sim too")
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
        return open_store(args, reasoner)
    if args.db is None or args.db.exists():
        raise KBError("--simulation-only makes a new catalogue: give --db with a path that does not exist yet"
                      + (f" ({args.db} exists)" if args.db else ""))
    return TrialStore(args.db)  # not seeded with the shipped training data


def _explore(reasoner: Reasoner, args, store: TrialStore) -> tuple[dict, list[str]]:
    """``--sim``: plan, run and catalogue the self-exploration trials: the pick-ups (steps 2-4)
    and the deliveries of each Appendix A scene to each receiver (steps 1, 5-8); with
    ``--ship``, also write them as the knowledge base's shipped simulated trials."""
    from sim_check.params import load_physics

    ids = scene_ids(args.scenes)
    count = args.workers if args.workers is not None else load_physics(reasoner.kb.root)["training"]["workers"]
    workers = _workers(reasoner, args, count)
    if args.ship and (ids is not None or args.simulation_only):
        raise KBError("--ship writes the whole self-exploration into the knowledge base: drop --scenes and --simulation-only")
    pick_up, pick_up_trials, pick_up_lines = _explore_pick_ups(reasoner, args, ids, workers)
    delivery, delivery_trials, delivery_lines = _explore_deliveries(reasoner, args, ids, workers)
    trials = pick_up_trials + delivery_trials
    added = store.record_all(trials)
    record = {**pick_up, "catalogued": added, "delivery": delivery, "shipped": None}
    lines = [*pick_up_lines, *delivery_lines, f"catalogued {added} trials (source simulation) in {store.path}"]
    if args.ship:
        from ..training import ship_simulated_trials

        path = ship_simulated_trials(reasoner.kb.root, trials, args.seed, count,
                                     {"pick_up_trials": len(pick_up_trials), "delivery_trials": len(delivery_trials)})
        record["shipped"] = str(path)
        lines.append(f"wrote the {len(trials)} simulated trials to {display_path(path)} (with the seed and the digest of "
                     "kb/sim/physics.yaml): new catalogues start with them")
    return record, lines


def _explore_pick_ups(reasoner: Reasoner, args, ids, workers) -> tuple[dict, list, list[str]]:
    """The pick-up trials of the self-exploration (steps 2-4, on the training scenes)."""
    from engine.progress import ProgressBar
    from sim_check.exploration import catalogue_trials, explore, plan_trials

    planned = plan_trials(reasoner, args.seed, ids)
    if not planned:
        raise KBError(f"--scenes {args.scenes}: no training scene has these ids")
    results = explore(reasoner.kb, planned, workers, progress=ProgressBar("self-exploration: pick-ups"))
    trials = catalogue_trials(results)
    labelled = [r for r in results if r.label.score is not None]
    by_score = {score: sum(1 for r in labelled if r.label.score == score) for score in (0, 1, 2)}
    agree = sum(1 for r in labelled if r.label.score == r.plan.authored)
    wall = sum(r.wall_seconds for r in results)
    simulated = sum(r.simulated_seconds for r in results)
    by_step = {}
    for step in sorted({r.plan.step for r in labelled}):
        mine = [r for r in labelled if r.plan.step == step]
        by_step[step] = {"trials": len(mine), "agree": sum(1 for r in mine if r.label.score == r.plan.authored)}
    by_rule: dict[str, dict] = {}
    for r in sorted(labelled, key=lambda r: r.plan.rule):
        counts = by_rule.setdefault(r.plan.rule, {"label_rules_S": r.plan.authored, "trials": 0, "agree": 0,
                                                  "physics_S": {"0": 0, "1": 0, "2": 0}})
        counts["trials"] += 1
        counts["agree"] += r.label.score == r.plan.authored
        counts["physics_S"][str(r.label.score)] += 1
    record = {"trials": len(results), "unstable": len(results) - len(labelled),
              "scenes": len({r.plan.scene_id for r in results}), "by_score": by_score, "agree_with_label_rules": agree,
              "by_step": by_step, "by_label_rule": by_rule, "workers": workers.processes, "cluster": workers.address, "seed": args.seed,
              "simulated_seconds": round(simulated, 1), "simulation_wall_seconds": round(wall, 1),
              "results": [{"scene": r.plan.scene_id, "step": r.plan.step, "value": str(r.plan.value), "trial": r.plan.number,
                           "steps": [str(v) for v in r.plan.steps], "score": r.label.score, "label_rules": r.plan.authored,
                           "label_rule": r.plan.rule,
                           "why": r.label.why, "seed": r.plan.seed} for r in results]}
    lines = [f"self-exploration, pick-ups: {len(results)} trials on {record['scenes']} training scenes (run {workers.describe()}, "
             f"seed {args.seed}, perception noise on); S = 0: {by_score[0]}, 1: {by_score[1]}, 2: {by_score[2]}"
             + (f"; {record['unstable']} unstable simulations left out" if record["unstable"] else ""),
             f"physics gives the label rules' S in {agree} of "
             f"{len(labelled)} trials (" + ", ".join(f"step {n}: {v['agree']}/{v['trials']}" for n, v in by_step.items()) + ")",
             "by label rule (the label rules' S: physics's S = 0/1/2, agreeing):",
             *(f"  {rule} (S = {c['label_rules_S']}): {c['physics_S']['0']}/{c['physics_S']['1']}/{c['physics_S']['2']}, "
               f"{c['agree']} of {c['trials']}" for rule, c in by_rule.items()),
             f"simulated {simulated:.0f} s of physics in {wall:.0f} s of the workers' time"]
    return record, trials, lines


def _explore_deliveries(reasoner: Reasoner, args, ids, workers) -> tuple[dict, list, list[str]]:
    """The delivery trials of the self-exploration: each Appendix A scene with each receiver,
    whole strategies ordered by the networks of the authored training data."""
    from engine.progress import ProgressBar
    from sim_check.exploration import DELIVERY_STEPS, delivery_trials, explore_deliveries, plan_deliveries

    from ..ranking import rank
    from ..training import authored_tables

    tables = authored_tables(reasoner)
    planned = plan_deliveries(reasoner, args.seed, ids, order=lambda plan: [r.strategy for r in rank(reasoner, plan, tables, {})])
    results = explore_deliveries(reasoner.kb, planned, workers,
                                 progress=ProgressBar("self-exploration: deliveries"))
    trials = delivery_trials(results)
    by_step = {step: {"0": 0, "2": 0} for step in DELIVERY_STEPS}
    for result in results:
        for step, label in result.labels().items():
            by_step[step][str(label.score)] += 1
    delivered = sum(1 for r in results if r.final == "delivered" and r.failed_step is None)
    unstable = sum(1 for r in results if r.final == "unstable")
    wall = sum(r.wall_seconds for r in results)
    record = {"executions": len(results), "strategies": len({(r.plan.scene_id, r.plan.scene.receiver, r.plan.steps) for r in results}),
              "scenes": len({(r.plan.scene_id, r.plan.scene.receiver) for r in results}), "delivered": delivered,
              "unstable": unstable, "trials": len(trials), "by_step": {str(k): v for k, v in by_step.items()},
              "simulation_wall_seconds": round(wall, 1),
              "results": [{"scene": r.plan.scene_id, "receiver": r.plan.scene.receiver, "trial": r.plan.number,
                           "steps": [str(v) for v in r.plan.steps], "final": r.final, "failed_step": r.failed_step,
                           "labels": {str(k): v.score for k, v in r.labels().items()}, "seed": r.plan.seed} for r in results]}
    lines = [f"self-exploration, deliveries: {len(results)} executions of {record['strategies']} whole strategies on "
             f"{record['scenes']} Appendix A scenes played with each receiver; {delivered} delivered"
             + (f", {unstable} unstable simulations left out" if unstable else ""),
             "S = 0/2 by step: " + ", ".join(f"step {n}: {v['0']}/{v['2']}" for n, v in by_step.items()),
             f"simulated in {wall:.0f} s of the workers' time"]
    return record, trials, lines


def _workers(reasoner: Reasoner, args, count: int):
    """Where this command's simulations run; each worker loads the knowledge base it was given."""
    from sim_check.workers import Loader

    rules = list(args.rules) + [pack_file(args.kb, name) for name in args.pack]
    return workers_from_args(args, Loader.of(reasoner.kb.root, args.descriptors, rules, args.cache_dir, args.allow_scripts,
                                              reasoner.kb.blocks), count)


def _compare(reasoner: Reasoner, tables) -> tuple[dict, list[str]]:
    """``--compare``: this catalogue's networks against those of the authored training data alone."""
    from ..comparison import compare_rankings
    from ..training import authored_tables

    reference = authored_tables(reasoner)
    compared = compare_rankings(reasoner, reference, tables)
    same = sum(1 for c in compared if c.same_rank_1)
    taus = [c.kendall_tau for c in compared if c.kendall_tau is not None]
    mean_tau = sum(taus) / len(taus) if taus else None
    lines = [f"rankings of the {len(compared)} feasible experiment scenes, these networks against the authored training "
             f"data's: rank-1 the same in {same}, mean Kendall tau "
             + (f"{mean_tau:.2f}" if mean_tau is not None else "-")]
    for c in compared:
        if not c.same_rank_1:
            changed = "; ".join(f"step {n} {a} -> {b}" for n, (a, b) in enumerate(zip(*c.rank_1), start=1) if a != b)
            lines.append(f"  scene {c.id} ({c.scene.object}, {c.scene.orientation}, {c.scene.support}, {c.scene.receiver}): "
                         f"rank 1 changes at {changed}")
    return {"scenes": len(compared), "same_rank_1": same, "mean_kendall_tau": None if mean_tau is None else round(mean_tau, 4),
            "per_scene": [c.record() for c in compared]}, lines


class Interrupted(KBError):
    """Ctrl-C or a kill during a run: what is stored stays, --resume continues."""

    exit_code = 130


def cmd_evaluate(reasoner: Reasoner, args) -> dict:
    """Run (or resume) the experiment in simulation, one run or ``--repeats K``, and write the report."""
    from engine.progress import ProgressBar
    from sim_check.evaluation import Batch, RunFolder, load_run, run_batches, stored_scenes
    from sim_check.params import load_evaluation
    from sim_check.report import COMPARISON_HEAD, build_report, comparison_rows, write_report
    from sim_check.reliability import summary_words

    from sim_check.workers import WorkerLost

    workers = _workers(reasoner, args, args.workers)
    folder = RunFolder(args.out)
    store = open_store(args, reasoner)
    try:
        run_ids = folder.resumable(store) if args.resume else _start_runs(reasoner, store, args, folder)
        what = f"run {run_ids[0]}" if len(run_ids) == 1 else f"{len(run_ids)} repeats"
        try:   # from the moment the run is recorded, an interrupt says how to resume it
            batches, stored = [], 0
            for run_id in run_ids:
                settings, tables, histories = load_run(store, run_id)
                entries = {e.id: e.scene for e in derive_catalogue(reasoner, settings.set).scenes}
                done = stored_scenes(store, run_id)
                stored += len(done)
                batches.append(Batch(settings, tables, histories, [(i, entries[i]) for i in settings.scenes if i not in done]))
            started = time.perf_counter()
            run_batches(reasoner.kb, reasoner, store, batches, workers,
                        progress=ProgressBar(what + (f" (resumed, {stored} scenes stored)" if stored else "")))
        except (KeyboardInterrupt, WorkerLost) as error:  # Ctrl-C, or a worker process killed
            kept = sum(len(stored_scenes(store, run_id)) for run_id in run_ids)
            why = "interrupted" if isinstance(error, KeyboardInterrupt) else "a worker process died"
            raise Interrupted(f"{why}: {what} has the attempts of {kept} scenes stored in {store.path}; "
                              f"`manip evaluate --resume --out {args.out}` continues it") from None
        scenes_seconds = time.perf_counter() - started
        folder.record(run_ids, store, complete=True)
        report = build_report(reasoner, store, run_ids, load_evaluation(reasoner.kb.root)["thesis"])
        paths = write_report(report, args.out)
    finally:
        store.close()
    record = report.record()
    overall = record["figures"]["overall"]
    thesis = report.thesis
    first = report.settings[0]
    noise = "off" if not first["noise"] else "on" + (f" (x{first['noise']:g})" if first["noise"] != 1 else "")
    runs = (f"run {first['run']}: {len(first['scenes'])} scenes" if len(run_ids) == 1 else
            f"{len(run_ids)} repeats (seeds {', '.join(str(s['seed']) for s in report.settings)}) of "
            f"{'/'.join(sorted({str(len(s['scenes'])) for s in report.settings}))} scenes")
    lines = [f"{runs} of the {first['set']} set, perception noise {noise}; {overall['attempts']} attempts "
             f"(the thesis: {thesis['trials']} trials)",
             table([dict(zip(COMPARISON_HEAD, row)) for row in comparison_rows(report)],
                   [c for c in COMPARISON_HEAD if len(run_ids) > 1 or c != "spread over the runs"])]
    rows = [{"repeat": r["repeat"], "id": r["id"], "object": r["object"], "orientation": r["orientation"],
             "support": r["support"], "receiver": r["receiver"], "attempts": ", ".join(r["outcomes"]) or "-",
             "result": r["result"]} for r in record["scenes"]]
    columns = ["id", "object", "orientation", "support", "receiver", "attempts", "result"]
    lines.append(table(rows, (["repeat"] if len(run_ids) > 1 else []) + columns))
    if report.moved:
        lines.append(f"{len(report.moved)} strategies changed rank with the attempts recorded (the report lists them)")
    lines.append("the ranking's probability of success against the attempts: " + summary_words(record["reliability"]))
    lines.append(f"report: {', '.join(str(p) for p in paths[:3])} and {len(paths) - 3} PNG plots")
    lines.append(f"the {overall['attempts']} attempts are recorded in {store.path}: the networks learn from them "
                 f"(`manip trials reset --db {store.path}` restores the shipped training data)")
    record["files"] = [str(p) for p in paths]
    record["db"] = str(store.path)
    record["timing"] = {"scenes_run": sum(len(b.scenes) for b in batches), "workers": workers.processes,
                        "cluster": args.cluster, "scenes_wall_seconds": round(scenes_seconds, 2)}
    return {"text": "\n".join(lines), "json": record}


def _start_runs(reasoner: Reasoner, store: TrialStore, args, folder) -> list[str]:
    """New runs of the chosen scenes — one, or ``--repeats K`` seeded repeats each drawing its own
    scenes — all started (networks and histories kept) before any executes, so that each ranks
    by the catalogue as it was at the start; refused over an unfinished run in the same --out."""
    from sim_check.evaluation import new_run
    from sim_check.params import load_evaluation

    folder.check_free()
    if args.noise_scale < 0:
        raise KBError(f"--noise-scale must be 0 or more, got {args.noise_scale:g}")
    if args.repeats < 1:
        raise KBError(f"--repeats must be 1 or more, got {args.repeats}")
    if args.repeats > 1 and args.scenes:
        raise KBError("--repeats draws each repeat's scenes at random (--random N): give no --scenes")
    per_experiment = load_evaluation(reasoner.kb.root)["protocol"]["scenes_per_experiment"]
    noise = 0.0 if args.no_noise else args.noise_scale
    run_ids = []
    for seed in range(args.seed, args.seed + args.repeats):
        entries = chosen_scenes(reasoner, args.set, args.random, seed, args.scenes,
                                default_random=per_experiment if args.repeats > 1 else None)
        settings = new_run(store, reasoner, args.set, [(e.id, e.scene) for e in entries], seed, noise, stderr_progress)
        run_ids.append(settings.run_id)
    folder.record(run_ids, store, complete=False)
    return run_ids
