"""The ``manip`` command line: options and sub-commands (``get_parser``)."""

from __future__ import annotations

import argparse
import functools
from pathlib import Path


def _common(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("knowledge base")
    group.add_argument("--kb", type=Path, metavar="DIR", help="knowledge-base folder (default: the shipped kb/)")
    group.add_argument("--rules", type=Path, action="append", default=[], metavar="FILE",
                       help="an extra .lp rule file (repeatable)")
    group.add_argument("--descriptors", type=Path, action="append", default=[], metavar="FILE",
                       help="an extra YAML descriptor file (repeatable)")
    group.add_argument("--pack", action="append", default=[], metavar="NAME",
                       help="load a rule pack of kb/packs/ (repeatable), e.g. japan_gifts")
    group.add_argument("--allow-scripts", action="store_true", help="let #script blocks in rule files run")
    group.add_argument("--cache-dir", type=Path, metavar="DIR", help="geometry cache (default: ~/.cache/manip)")
    parser.add_argument("--json", action="store_true", help="machine-readable output")
    parser.add_argument("--quiet", action="store_true", help="no progress and no notices on standard error "
                                                                "(warnings and errors still)")


def _scene_options(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("scene")
    group.add_argument("--object", help="object, e.g. box_with_handles")
    group.add_argument("--orientation", help="flat, upright or upside_down")
    group.add_argument("--support", help="floor, table, post or hang (the hanging support that suits the object)")
    group.add_argument("--receiver", help="xylo, human or bin; or a robot that takes it with its own grasp: nexi, maddox (section 7.3.2)")
    group.add_argument("--manipulator", default="nexi", help="manipulator agent (default: nexi)")
    group.add_argument("--human-attentive", choices=("yes", "no"), default="yes",
                       help="whether the human receiver's face is seen (default: yes)")
    group.add_argument("--obstacle", type=obstacle, action="append", default=[], metavar="BOX",
                       help="a box in the room's way besides the room's own obstacles (repeatable): "
                            "NAME:WIDTHxDEPTHxHEIGHT@X,Y[,FACING][+BASE] in inches and degrees, e.g. crate:30x12x30@62,106")


def obstacle(text: str):
    """An ``--obstacle`` value: a box in the room's way (:func:`engine.navigation.parse_block`)."""
    from .navigation import parse_block

    try:
        return parse_block(text)
    except ValueError as error:
        raise argparse.ArgumentTypeError(str(error)) from None


def _db(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--db", type=Path, metavar="PATH",
                        help="trial catalogue (default: ~/.local/share/manip/trials.sqlite3, or $MANIP_DATA_DIR); "
                             "a new one starts with the shipped training data")


def _cluster(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--cluster", metavar="ADDRESS",
                        help="run the simulations on the existing Dask cluster whose scheduler is ADDRESS "
                             "(e.g. tcp://head:8786; --workers is then the cluster's own): docs/scaling.md")


def finite_number(text: str) -> float:
    """A float option's value: a finite number (``nan`` and ``inf`` are refused)."""
    import math

    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be a finite number, got {text!r}")
    return value


def version() -> str:
    """The installed distribution's version (a source checkout without metadata: the pyproject's)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("manip")
    except PackageNotFoundError:
        import re

        pyproject = Path(__file__).resolve().parents[1] / "pyproject.toml"
        found = re.search(r'^version = "([^"]+)"', pyproject.read_text(), re.M) if pyproject.is_file() else None
        return f"{found[1]} (source)" if found else "unknown"


#: One example per command, shown at the end of its ``--help`` (tests/test_cli_conventions.py
#: parses each, and runs the quick ones).
EXAMPLES = {
    "scenes": "manip scenes --set experiment",
    "repertoire": "manip repertoire --agent nexi --explain",
    "affordances": "manip affordances ring_on_rope --orientation upright",
    "plan": "manip plan --object box_with_handles --orientation flat --support table --receiver human",
    "explain": "manip explain --object ring_on_rope --orientation upright --support hang --receiver xylo",
    "navigate": "manip navigate --object cylinder --orientation flat --support table --receiver bin --png route.png",
    "simcheck": "manip simcheck --object box_with_handles --orientation flat --support table --receiver human --render shots",
    "train": "manip train --sim --workers 2",
    "evaluate": "manip evaluate --random 6 --seed 1 --workers 2",
    "trials": "manip trials export trials.csv",
    "feedback": "manip feedback --object cylinder --orientation flat --support table --receiver bin --outcome success",
    "console": "manip console --random 3 --seed 1",
    "bn": "manip bn show 3",
    "intake": "manip intake mug.obj --units m --material foam --out kb/descriptors/objects/mug.yaml",
    "generalise": "manip generalise --limit 20 --seed 7 --workers 2",
    "query": "manip query 'affords(O,roll_when_tapped)'",
    "serve": "manip serve --port 8765 --workers 2",
}


def _described(commands) -> None:
    """Each command's ``--help``: its one-line summary on top and its example at the end."""
    for action in commands._choices_actions:
        command = commands.choices[action.dest]
        command.description = action.help[0].upper() + action.help[1:] + "."
        command.epilog = f"example:\n  {EXAMPLES[action.dest]}"
        command.formatter_class = argparse.RawDescriptionHelpFormatter


@functools.cache
def shared_parser() -> argparse.ArgumentParser:
    """``manip``'s parser, built once per process (16 ms): a process that runs several commands
    (the console, the tests) parses each with the same one."""
    return get_parser()


def get_parser() -> argparse.ArgumentParser:
    """The argument parser of ``manip`` (a new one: :func:`shared_parser` is built once)."""
    parser = argparse.ArgumentParser(
        prog="manip",
        description="Physics-, social- and capability-based reasoning for robotic manipulation.",
    )
    parser.add_argument("--version", action="version", version=f"manip {version()}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    scenes = commands.add_parser("scenes", help="derive a scene catalogue (Appendices A and E)")
    _common(scenes)
    scenes.add_argument("--set", default="experiment", help="scene set: experiment or training (default: experiment)")
    scenes.add_argument("--explain", action="store_true", help="list every dropped combination with its reason")
    scenes.add_argument("--random", type=int, metavar="N", help="draw N scenes at random")
    scenes.add_argument("--seed", type=int, default=0, help="seed of --random (default: 0)")

    repertoire = commands.add_parser("repertoire", help="derive a manipulator's repertoire (Figure 4-5, Table 4.2)")
    _common(repertoire)
    repertoire.add_argument("--agent", default="nexi", help="manipulator agent (default: nexi)")
    repertoire.add_argument("--explain", action="store_true", help="also list every dropped human maneuver and why")

    affordances = commands.add_parser("affordances", help="an object's derived affordances")
    _common(affordances)
    affordances.add_argument("object", help="object name, e.g. cylinder")
    affordances.add_argument("--orientation", help="only this orientation")
    affordances.add_argument("--support", help="only this support (hang: either hanging support)")

    plan = commands.add_parser("plan", help="every feasible 8-step strategy for a scene (section 4.2)")
    _common(plan)
    _scene_options(plan)
    plan.add_argument("--all", action="store_true", help="plan every scene of a catalogue: one row per scene")
    plan.add_argument("--compact", action="store_true", help="one line per strategy with its 8 steps' wording")
    plan.add_argument("--detail", action="store_true",
                      help="each ranked strategy's 8 steps as Table 4.1 prints them (the default is a short table)")
    plan.add_argument("--set", default="experiment", help="catalogue for --all (default: experiment)")
    plan.add_argument("--top", type=int, metavar="N", help="show only the N best-ranked strategies, with their 8 steps")
    plan.add_argument("--no-rank", action="store_true", help="list the strategies unranked (no trial catalogue needed)")
    _db(plan)

    explain = commands.add_parser("explain", help="why step values are rejected and scenes impossible")
    _common(explain)
    _scene_options(explain)
    explain.add_argument("--step", type=int, choices=range(1, 9), metavar="N", help="only step N (1-8)")
    explain.add_argument("--value", help="only rejected values whose wording contains this text")
    explain.add_argument("--strategy", metavar="'STEP1 | ... | STEP8'",
                         help="check one strategy: its 8 step values (wording or term) separated by '|'")
    explain.add_argument("--why", metavar="ATOM",
                         help="why an atom holds, e.g. 'affords(cylinder,roll,upright,floor)' (variables and _ allowed), "
                              "in the scene the scene options give (the whole world without them)")
    explain.add_argument("--why-not", metavar="ATOM",
                         help="why an atom does not hold: each rule that could give it, and its first failing condition")
    explain.add_argument("--full", action="store_true",
                         help="after the summary, each rejection's derivation tree (scaffolding folded)")
    explain.add_argument("--unfold", action="store_true",
                         help="with --full: every atom of the trees, the scene's and the repertoire's included")
    explain.add_argument("--format", choices=("text", "json", "dot"), default="text", help="output format (default: text)")
    explain.add_argument("--png", type=Path, metavar="FILE", help="with --format dot: render to FILE with Graphviz")
    _db(explain)

    navigate = commands.add_parser("navigate", help="Nexi's A* route to the object, then to the receiver (section 4.7)")
    _common(navigate)
    _scene_options(navigate)
    navigate.add_argument("--approach-object", choices=("front", "side", "any"),
                          help="approach direction to the object (default: step 1 of the scene's first strategy)")
    navigate.add_argument("--approach-receiver", choices=("front", "any"),
                          help="approach direction to the receiver (default: step 5 of the scene's first strategy); "
                               "a human is always approached from the front")
    navigate.add_argument("--room", metavar="NAME", help="the room descriptor (default: the knowledge base's only room)")
    navigate.add_argument("--png", type=Path, metavar="FILE", help="also draw a top view of the route to FILE (PNG)")

    simcheck = commands.add_parser("simcheck", help="execute strategies in PyBullet and compare physics with the reasoner")
    _common(simcheck)
    _scene_options(simcheck)
    simcheck.add_argument("--strategy", type=int, default=1, metavar="R", help="the rank-R strategy of `manip plan` (default: 1)")
    simcheck.add_argument("--steps", metavar="'STEP1 | ... | STEP8'",
                          help="execute these 8 step values (terms) instead; the reasoner's verdict on them is shown")
    simcheck.add_argument("--all", action="store_true",
                          help="every scene of --set: its rank-1 strategy and, for every step value the reasoner "
                               "rejects there, the best strategy that uses it (exit status 1 if physics disagrees)")
    simcheck.add_argument("--calibrate", action="store_true",
                          help="the thesis's calibration experiments in physics beside its findings (section 4.10.2's "
                               "balls and adjustable hanging support, Figure 4-20's box); --render DIR draws them")
    simcheck.add_argument("--tap", action="store_true",
                          help="tap every surface configuration (of --object) and compare with rules 9 and 30 (Figure 4-7)")
    simcheck.add_argument("--set", default="experiment", help="catalogue for --all (default: experiment)")
    simcheck.add_argument("--scenes", metavar="IDS", help="with --all: only these catalogue ids, e.g. 4,10,31")
    simcheck.add_argument("--workers", type=int, default=1, metavar="N",
                          help="with --all: the checks run on a local Dask cluster of N processes (default: 1, here)")
    _cluster(simcheck)
    simcheck.add_argument("--seed", type=int, default=0, help="seed of the perception noise (default: 0)")
    simcheck.add_argument("--noisy", action="store_true", help="perception noise on (kb/sim/physics.yaml noise)")
    simcheck.add_argument("--render", type=Path, metavar="DIR", help="save PNG snapshots of the run's key moments to DIR")
    _db(simcheck)

    train = commands.add_parser("train", help="learn the ranking networks from the catalogue; --sim first explores the "
                                              "training scenes in PyBullet (section 7.2.1)")
    _common(train)
    train.add_argument("--sim", action="store_true",
                       help="self-exploration: try every step value the label rules try on each Appendix A scene in "
                            "PyBullet, and whole strategies on each Appendix A scene with each receiver (every value "
                            "of steps 1 and 5-8 once), kb/sim/physics.yaml training.trials noisy trials each; label "
                            "S by physics and catalogue the trials (source simulation)")
    train.add_argument("--ship", action="store_true",
                       help="with --sim: also write the simulated trials into the knowledge base "
                            "(kb/training/simulated_trials.csv and .yaml: seed, digest of kb/sim/physics.yaml), "
                            "which new catalogues start with")
    train.add_argument("--scenes", metavar="IDS", help="with --sim: only these training scene ids, e.g. 1,20,28")
    train.add_argument("--seed", type=int, default=0, help="seed of the trials' perception noise (default: 0)")
    train.add_argument("--workers", type=int, metavar="N",
                       help="--sim runs on a local Dask cluster of N processes (default: training.workers)")
    _cluster(train)
    train.add_argument("--simulation-only", action="store_true",
                       help="the catalogue (--db, which must not exist yet) starts empty, not with the shipped "
                            "training data: the networks learn from the simulated trials alone")
    train.add_argument("--compare", action="store_true",
                       help="compare the experiment scenes' rankings learned from this catalogue with those learned "
                            "from the authored training data alone (the label rules)")
    _db(train)

    evaluate = commands.add_parser("evaluate", help="the thesis's experiment in simulation: plan, rank, execute with "
                                                    "perception noise, correct errors (section 4.10.4); a report")
    _common(evaluate)
    evaluate.add_argument("--set", default="experiment", help="scene set (default: experiment, the 60 of Appendix E)")
    evaluate.add_argument("--random", type=int, metavar="N", help="N scenes drawn at random (the thesis drew 12 per experiment)")
    evaluate.add_argument("--scenes", metavar="IDS", help="only these catalogue ids, e.g. 4,10,31")
    evaluate.add_argument("--seed", type=int, default=0, help="seed of the draw and of the perception noise (default: 0)")
    evaluate.add_argument("--repeats", type=int, default=1, metavar="K",
                          help="K seeded experiments (seeds S, S+1, ...), each drawing its own --random N scenes "
                               "(default N: 12, as each of the thesis's experiments did), all started from the same "
                               "catalogue; the report pools them with 95 %% intervals (default: 1)")
    evaluate.add_argument("--no-noise", action="store_true", help="perception noise off (every failure is then the strategy's)")
    evaluate.add_argument("--noise-scale", type=finite_number, default=1.0, metavar="X",
                          help="perception noise X times kb/sim/physics.yaml's (default: 1)")
    evaluate.add_argument("--out", type=Path, default=Path("report"), metavar="DIR",
                          help="where the report goes, and the run's state for --resume (default: ./report)")
    evaluate.add_argument("--workers", type=int, default=1, metavar="N",
                          help="scenes run on a local Dask cluster of N processes (default: 1, here); "
                               "the results are the same for any N")
    _cluster(evaluate)
    evaluate.add_argument("--resume", action="store_true", help="continue the interrupted run of --out")
    _db(evaluate)

    trials = commands.add_parser("trials", help="the trial catalogue: import, export, count, check, remove, reset (SQLite); "
                                                "author the training data")
    _common(trials)
    trials.add_argument("action", choices=("import", "export", "count", "check", "remove", "reset", "author"),
                        help="what to do (import: the rows the knowledge base knows, all or none, each trial once; "
                             "check: list the trials the knowledge base does not know; remove: delete trials by --id, "
                             "--source or --scene; reset: back the catalogue up as <db>.bak and restore the shipped "
                             "training data; author: write the training dataset from kb/training/labels.lp)")
    trials.add_argument("file", nargs="?", type=Path,
                        help="CSV file to import, or to export or author to (default: standard output; author: the kb's dataset)")
    trials.add_argument("--id", metavar="IDS", help="remove: these trial ids, e.g. 3196,3197 (as `trials check` lists them)")
    trials.add_argument("--source", choices=("training", "experiment", "simulation", "user"), help="remove: every trial of this source")
    trials.add_argument("--scene", metavar="O,OR,S,F", help="remove: every trial of this scene (object, orientation, "
                                                           "support, receiver or approach), e.g. teapot,sideways,moon,front")
    _db(trials)

    feedback = commands.add_parser("feedback", help="record how an executed strategy fared (section 4.10.4)")
    _common(feedback)
    _scene_options(feedback)
    feedback.add_argument("--rank", type=int, default=1, metavar="R", help="the strategy's rank in `manip plan` (default: 1)")
    feedback.add_argument("--outcome", required=True, choices=("success", "sensor-error", "poor-strategy"),
                          help="what the observer saw")
    _db(feedback)

    console = commands.add_parser("console", help="the experimenter's console: random scenes, verdicts from standard input")
    _common(console)
    console.add_argument("--set", default="experiment", help="scene set (default: experiment)")
    console.add_argument("--random", type=int, metavar="N", help="N scenes drawn at random (default: 12, as per experiment)")
    console.add_argument("--scenes", metavar="IDS", help="only these catalogue ids, e.g. 4,10,31")
    console.add_argument("--seed", type=int, default=0, help="seed of the draw (default: 0)")
    _db(console)

    bn = commands.add_parser("bn", help="the Bayesian networks of the ranking (section 4.5)")
    _common(bn)
    bn.add_argument("action", choices=("show",), help="what to do")
    bn.add_argument("step", type=int, choices=range(1, 9), metavar="STEP", help="the strategy step (1-8)")
    _db(bn)
    bn.add_argument("--format", choices=("text", "json", "dot"), default="text", help="output format (default: text)")

    serve = commands.add_parser("serve", help="the reasoner as an HTTP JSON service on 127.0.0.1 (docs/service.md): "
                                              "what manip plan, explain, scenes ... --json print, under /v1/")
    serve.add_argument("--host", default="127.0.0.1", help="address to listen on (default: 127.0.0.1, this machine only)")
    serve.add_argument("--port", type=int, default=8765, help="port (default: 8765)")
    serve.add_argument("--workers", type=int, default=1, metavar="N",
                       help="N processes, each with the knowledge base loaded once (default: 1)")
    serve.add_argument("--kb", type=Path, metavar="DIR", help="knowledge-base folder (default: the shipped kb/)")
    serve.add_argument("--cache-dir", type=Path, metavar="DIR", help="geometry cache (default: ~/.cache/manip)")
    serve.add_argument("--no-cache", action="store_true",
                       help="answer every request afresh (default: keep answers, keyed by the request and the catalogue's state)")
    serve.add_argument("--allow-user-rules", action="store_true",
                       help="let requests bring rule files, descriptors and meshes of their own, each request "
                            "grounded afresh in a child process within kb/parameters.yaml's limits (default: refused)")
    serve.add_argument("--json", action="store_true", help="say where it serves as JSON, on standard output")
    _db(serve)

    intake = commands.add_parser("intake", help="an object descriptor derived from a mesh (.obj, .stl, .ply, .glb, or a .urdf)")
    _common(intake)
    intake.add_argument("mesh", type=Path, metavar="MESH", help="the mesh file, or a URDF whose mesh and scale are read")
    intake.add_argument("--name", help="the object's name (default: from the file name)")
    intake.add_argument("--units", help="the mesh's unit: m, cm, mm, in or ft (.obj, .stl and .ply have none; "
                                        "URDF and glTF are metres)")
    intake.add_argument("--scale", type=finite_number, help="inches per mesh unit, times --units if both are given")
    intake.add_argument("--material", help="the material of every part (kb/sim/physics.yaml materials); a mesh cannot tell")
    intake.add_argument("--flexible", action="append", default=[], metavar="PART",
                        help="a part (or role) that is flexible (repeatable); a mesh cannot tell, so all are rigid otherwise")
    intake.add_argument("--out", type=Path, metavar="FILE",
                        help="the descriptor YAML to write, its part meshes beside it (default: ./NAME.yaml)")

    generalise = commands.add_parser("generalise", help="the generalisation benchmark: reasoner against physics on objects "
                                                        "that are not the thesis's (kb/generalise/families.yaml)")
    _common(generalise)
    generalise.add_argument("--limit", type=int, metavar="N", help="a seeded sample of N objects (default: all)")
    generalise.add_argument("--scenes-per-object", type=int, metavar="N",
                            help="a seeded sample of N scenes of each object, the same in a shard as in the whole run "
                                 "(default: all)")
    generalise.add_argument("--seed", type=int, default=0, help="seed of the sample and of the rejected candidates (default: 0)")
    generalise.add_argument("--workers", type=int, default=1, metavar="N",
                            help="the checks run on a local Dask cluster of N processes (default: 1, here)")
    generalise.add_argument("--shard", metavar="K/N",
                            help="only the K-th of N shares of the objects (every N-th, from the K-th): run the "
                                 "shares apart, then --merge their --json reports")
    generalise.add_argument("--merge", type=Path, nargs="+", metavar="REPORT",
                            help="add up the --json reports of shards (or of any runs of disjoint objects) "
                                 "instead of running anything")
    generalise.add_argument("--plot", type=Path, metavar="FILE",
                            help="also draw the agreement, by source and family against the targets, as a PNG")
    _cluster(generalise)
    _db(generalise)

    query = commands.add_parser("query", help="atoms of the knowledge base matching a pattern")
    _common(query)
    query.add_argument("pattern", help="an atom pattern, e.g. 'affords(O,roll_when_tapped)'")
    query.add_argument("--object", help="restrict the world to this object")
    query.add_argument("--orientation", help="restrict the world to this orientation")
    query.add_argument("--support", help="restrict the world to this support")
    query.add_argument("--scene", metavar="SET:ID", help="restrict the world to catalogue scene ID of SET, e.g. experiment:12")
    _described(commands)
    return parser
