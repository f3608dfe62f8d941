"""Limits on grounding a knowledge base that has user rule files (issue 16, item 3).

A rule file can make clingo's grounder run for minutes and take all the memory
(``n(1..100000000).``), and no alarm in this process can interrupt the grounder. So before the
command grounds it, the knowledge base with its user rule files (``--rules``, ``--pack``) is
grounded once in a child process, under an address-space limit and a timeout — ``limits`` in
kb/parameters.yaml, which a knowledge base of one's own can change. A child that runs out of
either is stopped, and the command ends with a message naming the user rule files; one that
grounds within them leaves the rest (parse errors included) to the command itself. With
``--allow-scripts`` nothing is grounded first: the child would run the scripts' side effects a
second time, and code allowed to run is trusted with its own limits.

:func:`call_within_limits` is the one way work runs under the limits: the grounding above, and
the service's requests that bring files of their own (engine/service.py), answered whole in
such a child.

The children come from the process's fork server (engine/forkserver.py): one fresh,
single-threaded process per ``manip`` process that imports, once, the modules its first child
needs; each child is forked from it. A child so costs a fork, not a new interpreter's imports
(1.5 s of a service request that brings files), and still copies no other thread's held locks,
as a fork of this process would. It is given this process's environment and folder, which the
fork server may no longer share; it ignores SIGINT, as the server does, and is killed when
this process is interrupted while it waits.
"""

from __future__ import annotations

import os
import resource

from . import forkserver
from .errors import KBError
from .kb import KnowledgeBase, display_path
from .interrupts import interrupts_held

#: The child's exit status when it ran out of memory.
OUT_OF_MEMORY = 3


class LimitExceeded(KBError):
    """Work stopped at a limit of ``limits`` in kb/parameters.yaml: ``kind`` is ``time`` or
    ``memory``. The service answers it with 503; the CLI, like any bad input, with status 2."""

    def __init__(self, message: str, kind: str):
        super().__init__(message)
        self.kind = kind
        self.args = (message, kind)   # so that it crosses a process boundary whole


def limits_of(kb_parameters: dict) -> tuple[float, float]:
    """The seconds and megabytes of ``limits`` in a knowledge base's parameters."""
    limits = kb_parameters.get("limits") or {}
    return float(limits.get("grounding_seconds", 120)), float(limits.get("grounding_memory_mb", 4096))


def ground_within_limits(kb: KnowledgeBase, allow_scripts: bool = False) -> None:
    """Ground ``kb`` in a child process within its ``limits``; a :class:`LimitExceeded` naming
    the user rule files if it runs out of time or memory. Nothing happens without user rule
    files, or when their scripts may run. Bad input the child meets is left to the command,
    which reports it with its own message."""
    files = kb.user_rule_files()
    if not files or allow_scripts:   # the child would run the scripts' side effects a second time
        return
    names = ", ".join(display_path(p) for p in files)
    try:
        call_within_limits(_solve_once, (kb,), *limits_of(kb.parameters),
                           doing=f"grounding the knowledge base with the user rule files {names}", preload=("engine.reasoner",))
    except LimitExceeded:
        raise
    except Exception:   # noqa: BLE001 - the command meets it again and says it in its own words
        pass


def call_within_limits(function, arguments: tuple, seconds: float, megabytes: float, doing: str,
                       preload: tuple[str, ...] = ()):
    """``function(*arguments)`` in a child process (engine/forkserver.py) whose address space may
    grow by ``megabytes``, stopped after ``seconds``: its return value, or the exception it
    raised raised again here; a :class:`LimitExceeded` saying ``doing`` took too long or too
    much memory. ``preload`` names modules the fork server imports for its children, beside
    ``function``'s own, if this call starts it."""
    context = forkserver.context([function.__module__, *preload])
    receiving, sending = context.Pipe(duplex=False)
    child = context.Process(target=_call, args=(sending, function, arguments, megabytes, dict(os.environ), os.getcwd()),
                            daemon=True)
    try:
        # a Ctrl-C while the fork server forks the child is held until the child is known, and
        # then stops it below: raised inside the start, it left an unknown child grounding for
        # minutes, holding the command's standard error open (3 of 60 interrupted runs, measured)
        with interrupts_held():
            child.start()
        sending.close()
        if not receiving.poll(seconds):
            child.kill()
            raise LimitExceeded(f"{doing} took longer than {seconds:g} s "
                                "(limits.grounding_seconds in kb/parameters.yaml): a rule that makes too many atoms?", "time")
        try:
            outcome, value = receiving.recv()
        except EOFError:   # it died without a word: the kernel or the allocator stopped it
            outcome, value = "died", None
    except BaseException:  # Ctrl-C while it works: it ignores SIGINT (engine/forkserver.py), so it is stopped here
        if child.pid is not None:
            child.kill()
        raise
    finally:
        if child.pid is not None:
            child.join()
        receiving.close()
    if outcome == "value":
        return value
    if outcome == "raised":
        raise value
    if child.exitcode in (OUT_OF_MEMORY, -9):
        raise LimitExceeded(f"{doing} needs more than {megabytes:g} MB "
                            "(limits.grounding_memory_mb in kb/parameters.yaml): a rule that makes too many atoms?", "memory")
    raise RuntimeError(f"{doing}: the child process ended with status {child.exitcode}")


def _call(sending, function, arguments: tuple, megabytes: float, environment: dict, folder: str) -> None:
    """In the child: the caller's environment and folder taken, the memory limit set,
    ``function`` called, what came of it sent back."""
    os.environ.clear()
    os.environ.update(environment)
    os.chdir(folder)
    _limit_memory(megabytes)
    try:
        sending.send(("value", function(*arguments)))
    except MemoryError:
        os._exit(OUT_OF_MEMORY)
    except RuntimeError as error:   # clingo's std::bad_alloc
        if "alloc" in str(error):
            os._exit(OUT_OF_MEMORY)
        _send_raised(sending, error)
    except Exception as error:      # noqa: BLE001 - bad input: the parent raises it again
        _send_raised(sending, error)
    sending.close()
    os._exit(0)


def _send_raised(sending, error: Exception) -> None:
    try:
        sending.send(("raised", error))
    except Exception:   # noqa: BLE001 - an exception that does not pickle: its words suffice
        sending.send(("raised", RuntimeError(f"{type(error).__name__}: {error}")))


def _solve_once(kb: KnowledgeBase) -> None:
    """The whole world grounded and solved once (scripts are never allowed here)."""
    from .reasoner import Reasoner

    Reasoner(kb).solve()


def _limit_memory(megabytes: float) -> None:
    """Let the process's address space grow by ``megabytes`` beyond what it has now."""
    with open("/proc/self/status", encoding="ascii") as status:
        size_kb = next(int(line.split()[1]) for line in status if line.startswith("VmSize:"))
    _, hard = resource.getrlimit(resource.RLIMIT_AS)
    soft = size_kb * 1024 + int(megabytes * 1024 * 1024)
    if hard != resource.RLIM_INFINITY:
        soft = min(soft, hard)
    resource.setrlimit(resource.RLIMIT_AS, (soft, hard))
