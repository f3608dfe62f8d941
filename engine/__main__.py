"""``python -m engine`` runs the ``manip`` command line."""

from .cli import main

status = main()
# A Ctrl-C whose KeyboardInterrupt passed through an ``exec`` or ``eval`` of a string (a dataclass
# or named tuple being made while a module is imported) leaves CPython's "KeyboardInterrupt
# unhandled" flag set even though main() caught it; under ``python -m`` (and not in the installed
# ``manip`` script, which runs as a file) the interpreter then ends itself by SIGINT at exit,
# after the message: status -2, not 130 (bpo-1054041's exit_sigint). Evaluating any string
# clears the flag; a real unhandled interrupt never gets here.
eval("None")
raise SystemExit(status)
