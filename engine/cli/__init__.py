"""The ``manip`` commands: each loads the knowledge base, asks the reasoner and prints the
answer as text (default) or JSON (``--json``). Bad input exits with status 2 and one message.

One module per kind of command: reasoning (scenes ... explain), simulation (navigate ...
evaluate), trials (bn, trials, feedback, console), intake (a mesh to a descriptor); common has
what they share."""

from __future__ import annotations

import json
import sys

from ..errors import KBError
from ..kb import absolute_paths, load_kb, pack_file, stderr_progress
from ..limits import ground_within_limits
from ..parser import shared_parser
from ..progress import set_quiet
from ..reasoner import Reasoner
from .reasoning import cmd_scenes, cmd_repertoire, cmd_affordances, cmd_query, cmd_plan, cmd_explain
from .simulation import cmd_navigate, cmd_simcheck, cmd_train, cmd_evaluate
from .trials import cmd_bn, cmd_trials, cmd_feedback, cmd_console
from .intake import cmd_generalise, cmd_intake


def main(argv: list[str] | None = None) -> int:
    """Run ``manip``; returns the exit status."""
    try:
        args = shared_parser().parse_args(argv)
        set_quiet(getattr(args, "quiet", False))
        absolute_paths(bool(getattr(args, "json", False)))
        try:
            return _run(args)
        finally:
            absolute_paths(False)
            set_quiet(False)  # --quiet is this command's: a process that runs more (tests, a service) is not silenced
    except KeyboardInterrupt:  # Ctrl-C while the options are read or the answer is printed
        print("manip: interrupted", file=sys.stderr)
        return 130


def reasoner_for(args, ground_first: bool = True) -> Reasoner:
    """The reasoner of a command's knowledge-base options (``--kb``, ``--descriptors``,
    ``--rules``, ``--pack``, ``--obstacle``); with user rule files, grounded first in a child
    process within the limits (``ground_first``: the caller may already be such a child)."""
    rules = list(args.rules) + [pack_file(args.kb, name) for name in args.pack]
    kb = load_kb(args.kb, args.descriptors, rules, cache_dir=args.cache_dir, progress=stderr_progress)
    kb.blocks = list(getattr(args, "obstacle", []))
    if ground_first:
        ground_within_limits(kb, args.allow_scripts)   # a user rule file's blow-up stopped in a child process
    return Reasoner(kb, allow_scripts=args.allow_scripts)


def answer(reasoner: Reasoner, args) -> dict:
    """The command's output (``{"json", "text"}``); an answer set a user rule file made
    unreadable is bad input, said as such."""
    try:
        return COMMANDS[args.command](reasoner, args)
    except (ValueError, TypeError) as error:
        user_files = reasoner.kb.user_rule_files()
        if not user_files:
            raise  # the shipped knowledge base and the engine disagree: a bug, not bad input
        from ..diagnosis import unreadable_answer_error

        raise unreadable_answer_error(reasoner.statements, user_files, error) from None


def _run(args) -> int:
    """The command of ``args``, its output printed; bad input is one message and its status."""
    try:
        if args.command == "trials" and args.action in ("export", "count", "remove", "reset"):  # no knowledge base needed
            output = cmd_trials(args)
            return _print(output, args)
        if args.command == "intake":  # writes a descriptor, then loads the knowledge base with it
            return _print(cmd_intake(args), args)
        if args.command == "generalise":  # generates its objects, then loads the knowledge base with them
            return _print(cmd_generalise(args), args)
        if args.command == "serve":  # each of its processes loads the knowledge base itself
            from .serve import cmd_serve

            return cmd_serve(args)
        reasoner = reasoner_for(args)
        try:
            output = answer(reasoner, args)
        finally:
            for warning in reasoner.warnings:  # a user rule file that is probably wrong: said, not refused
                print(f"manip: warning: {warning}", file=sys.stderr)
    except KBError as error:
        print(f"manip: error: {error}", file=sys.stderr)
        return error.exit_code
    except KeyboardInterrupt:  # Ctrl-C anywhere else: what is stored was written whole (transactions)
        print("manip: interrupted", file=sys.stderr)
        return 130
    return _print(output, args)


#: The exit status of a command whose reader closed the pipe (``manip plan --json | head``): as
#: a process ended by SIGPIPE, 128 + 13, and no message.
CLOSED_PIPE = 141


def _print(output: dict, args) -> int:
    try:
        if args.json or getattr(args, "format", None) == "json":
            json.dump(output["json"], sys.stdout, indent=2)
            sys.stdout.write("\n")
        else:
            sys.stdout.write(output["text"].rstrip("\n") + "\n")
        sys.stdout.flush()
    except BrokenPipeError:
        _quiet_stdout()
        return CLOSED_PIPE
    return output.get("status", 0)  # e.g. simcheck: 1 when physics disagrees with the reasoner


def _quiet_stdout() -> None:
    """After a closed pipe, point standard output at /dev/null so the interpreter's own flush
    at exit does not raise again."""
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):  # not a real file descriptor (tests capture stdout)
        pass


COMMANDS = {"scenes": cmd_scenes, "repertoire": cmd_repertoire, "affordances": cmd_affordances, "query": cmd_query,
            "plan": cmd_plan, "explain": cmd_explain, "bn": cmd_bn, "feedback": cmd_feedback, "console": cmd_console,
            "navigate": cmd_navigate, "simcheck": cmd_simcheck, "train": cmd_train, "evaluate": cmd_evaluate,
            "trials": lambda reasoner, args: cmd_trials(args, reasoner)}
