"""The ``manip`` command line: options and sub-commands (``get_parser``)."""

from __future__ import annotations

import argparse
from pathlib import Path


def _common(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("knowledge base")
    group.add_argument("--kb", type=Path, metavar="DIR", help="knowledge-base folder (default: the shipped kb/)")
    group.add_argument("--rules", type=Path, action="append", default=[], metavar="FILE",
                       help="an extra .lp rule file (repeatable)")
    group.add_argument("--descriptors", type=Path, action="append", default=[], metavar="FILE",
                       help="an extra YAML descriptor file (repeatable)")
    group.add_argument("--allow-scripts", action="store_true", help="let #script blocks in rule files run")
    group.add_argument("--cache-dir", type=Path, metavar="DIR", help="geometry cache (default: ~/.cache/manip)")
    parser.add_argument("--json", action="store_true", help="machine-readable output")


def get_parser() -> argparse.ArgumentParser:
    """The argument parser of ``manip``."""
    parser = argparse.ArgumentParser(
        prog="manip",
        description="Physics-, social- and capability-based reasoning for robotic manipulation.",
    )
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

    query = commands.add_parser("query", help="atoms of the knowledge base matching a pattern")
    _common(query)
    query.add_argument("pattern", help="an atom pattern, e.g. 'affords(O,roll_when_tapped)'")
    query.add_argument("--object", help="restrict the world to this object")
    query.add_argument("--orientation", help="restrict the world to this orientation")
    query.add_argument("--support", help="restrict the world to this support")
    query.add_argument("--scene", metavar="SET:ID", help="restrict the world to catalogue scene ID of SET, e.g. experiment:12")
    return parser
