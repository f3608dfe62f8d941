"""The commands of the trial catalogue and the networks: bn, trials, feedback and console."""

from __future__ import annotations

import io
import itertools
import sys
from pathlib import Path

from ..errors import KBError
from ..kb import display_path, kb_root, stderr_progress
from ..reasoner import Reasoner
from ..ranking import network_tables, rank_plan, strategy_terms
from ..render import scene_words
from ..strategies import plan as plan_scene
from ..training import author_trials, dataset_path, shipped_trials
from ..trial_check import catalogue_problems, check_trials, problems_message
from ..trials import read_csv_lines, write_csv as write_trials_csv, write_csv_file
from .common import chosen_scenes, open_store, scene_from_args


def cmd_bn(reasoner: Reasoner, args) -> dict:
    from ..networks import factor_domains, learn, load_structure, training_rows

    spec = load_structure(reasoner.kb.root)[args.step - 1]
    store = open_store(args, reasoner)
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


def cmd_trials(args, reasoner: Reasoner | None = None) -> dict:
    if args.action == "author":
        return _author(reasoner, args)
    store = open_store(args)
    try:
        if args.action == "reset":
            before = store.count()
            backup = store.reset(lambda: shipped_trials(kb_root(args.kb)))
            return {"text": f"reset {store.path}: {before} trials replaced by the {store.count()} shipped training trials "
                            f"(the catalogue as it was: {backup})",
                    "json": {"db": str(store.path), "before": before, "total": store.count(), "backup": str(backup)}}
        if args.action == "import":
            return _import(reasoner, store, args)
        if args.action == "check":
            problems = catalogue_problems(reasoner.kb, store)
            db = display_path(store.path)
            text = (problems_message(problems, f"{db}: {len(problems)} problems for this knowledge base "
                                               f"(`manip trials remove --id IDS --db {db}` removes trials):")
                    if problems else f"{db}: all {store.count()} trials are of scenes and step values the knowledge base knows")
            return {"text": text, "status": 1 if problems else 0,
                    "json": {"db": db, "trials": store.count(), "problems": [p.record() for p in problems]}}
        if args.action == "remove":
            return _remove(store, args)
        if args.action == "export":
            trials = store.trials()
            if args.file:
                write_csv_file(Path(args.file), trials)  # whole or not at all; a folder or an unwritable path is refused
                return {"text": f"exported {len(trials)} trials to {args.file}",
                        "json": {"exported": len(trials), "file": str(args.file)}}
            buffer = io.StringIO()
            write_trials_csv(trials, buffer)
            return {"text": buffer.getvalue(), "json": [t.__dict__ | {"steps": list(t.steps)} for t in trials]}
        return {"text": f"{store.count()} trials in {store.path}", "json": {"total": store.count(), "db": str(store.path)}}
    finally:
        store.close()


def _import(reasoner: Reasoner, store, args) -> dict:
    """``manip trials import FILE``: every row checked against the schema and the knowledge base
    first (all or none, each bad row named), then the trials not already present added."""
    if not args.file:
        raise KBError("manip trials import needs a CSV file")
    rows = read_csv_lines(Path(args.file))
    problems = check_trials(reasoner.kb, [(f"{display_path(args.file)}:{line}", trial) for line, trial in rows])
    if problems:
        raise KBError(problems_message(problems, f"{display_path(args.file)}: {len(problems)} problems for this knowledge "
                                                 "base; nothing was imported:"))
    added, present = store.import_new(trial for _, trial in rows)
    already = f"; {present} already in it" if present else ""
    return {"text": f"imported {added} trials into {store.path} ({store.count()} in all{already})",
            "json": {"imported": added, "already_present": present, "total": store.count(), "db": str(store.path)}}


def _remove(store, args) -> dict:
    """``manip trials remove``: the trials of ``--id``, ``--source`` or ``--scene`` deleted."""
    chosen = [name for name in ("id", "source", "scene") if getattr(args, name)]
    if len(chosen) != 1:
        raise KBError("manip trials remove needs one of --id IDS, --source SOURCE or --scene O,OR,S,F")
    trials = store.trials_by_id()
    if args.id:
        try:
            wanted = {int(part) for part in args.id.split(",")}
        except ValueError:
            raise KBError(f"--id must be trial ids separated by commas, e.g. 3196,3197, got {args.id!r}") from None
        missing = sorted(wanted - set(trials))
        if missing:
            raise KBError(f"--id: no trial {', '.join(map(str, missing))} in {display_path(store.path)}; nothing was removed")
        ids = wanted
    elif args.source:
        ids = {i for i, t in trials.items() if t.source == args.source}
    else:
        key = tuple(args.scene.split(","))
        if len(key) != 4:
            raise KBError(f"--scene must be object,orientation,support,factor, got {args.scene!r}")
        ids = {i for i, t in trials.items() if t.scene.where() == key}
    removed = store.remove(ids)
    return {"text": f"removed {removed} trials from {store.path} ({store.count()} left)",
            "json": {"removed": removed, "total": store.count(), "db": str(store.path)}}


def _author(reasoner: Reasoner, args) -> dict:
    """Write the training dataset the label rules give (``manip trials author``)."""
    trials = author_trials(reasoner)
    path = args.file or dataset_path(reasoner.kb.root)
    write_csv_file(path, trials)
    by_score = {score: sum(1 for t in trials if t.score == score) for score in (0, 1, 2)}
    scenes = len({t.scene for t in trials})
    return {"text": f"wrote {len(trials)} training trials ({scenes} scenes; S = 0: {by_score[0]}, 1: {by_score[1]}, "
                    f"2: {by_score[2]}) to {path}",
            "json": {"trials": len(trials), "scenes": scenes, "by_score": by_score, "file": str(path)}}


def cmd_feedback(reasoner: Reasoner, args) -> dict:
    from ..protocol import after, attempt_trial, retry_pending

    scene = scene_from_args(reasoner, args)
    plan = plan_scene(reasoner, scene)
    if plan.impossible:
        raise KBError(f"{scene_words(plan)} is impossible: there is no strategy to give feedback on")
    store = open_store(args, reasoner)
    try:
        ranked = rank_plan(reasoner, plan, store, network_tables(reasoner, store, stderr_progress))
        if not 1 <= args.rank <= len(ranked):
            raise KBError(f"--rank: the scene has strategies ranked 1 to {len(ranked)}, not {args.rank}")
        tried = ranked[args.rank - 1]
        terms = strategy_terms(tried.strategy)
        retried = retry_pending(store.scene_executions(scene), terms)
        trial_id = store.record(attempt_trial(scene, tried, args.outcome, "user", note="manip feedback"
                                              + ("; retry after a sensor error" if retried else "")))
        unfit = {strategy_terms(r.strategy) for r in ranked if r.unfit}  # never suggested again
        move = after(args.outcome, tried, ranked, retried, unfit)
        total, where = store.count(), store.path
    finally:
        store.close()
    lines = [f"{scene_words(plan)}: recorded {args.outcome} of the rank-{tried.rank} strategy (trial {trial_id}; {total} in the catalogue {where})",
             f"next: {move.message}"]
    if move.strategy is not None:
        lines.extend(f"  {step.step}) {step.text}" for step in move.strategy.strategy.steps)
    payload = {"scene": scene.scope(), "db": str(where), "recorded": {"trial": trial_id, "rank": tried.rank, "outcome": args.outcome,
                                                     "steps": list(terms), "retry": retried},
               "next": {"action": move.action, "message": move.message,
                        "rank": move.strategy.rank if move.strategy else None,
                        "steps": list(strategy_terms(move.strategy.strategy)) if move.strategy else None}}
    return {"text": "\n".join(lines), "json": payload}


def cmd_console(reasoner: Reasoner, args) -> dict:
    from ..console import run_console

    store = open_store(args, reasoner)
    where = store.path
    try:
        print(f"every attempt is recorded in {where}", file=sys.stderr if args.json else sys.stdout)
        entries = chosen_scenes(reasoner, args.set, args.random, args.seed, args.scenes, default_random=12)
        records = run_console(reasoner, store, args.set, entries, sys.stdin, sys.stderr if args.json else sys.stdout)
    finally:
        store.close()
    rows = [{"id": r.catalogue_id, **r.scene.scope(), "attempts": r.attempts, "result": r.result} for r in records]
    summary = ", ".join(f"{sum(1 for r in rows if r['result'] == k)} {k}" for k in sorted({r["result"] for r in rows}))
    return {"text": f"\nsession over: {len(rows)} scenes ({summary}); every attempt is in {where}", "json": rows}
