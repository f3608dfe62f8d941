"""Limits on grounding a knowledge base that has user rule files (issue 16, item 3).

A rule file can make clingo's grounder run for minutes and take all the memory
(``n(1..100000000).``), and no alarm in this process can interrupt the grounder. So before the
command grounds it, the knowledge base with its user rule files (``--rules``, ``--pack``) is
grounded once in a child process (spawned, not forked: a fork would copy another thread's
held locks), under an address-space limit and a timeout — ``limits`` in
kb/parameters.yaml, which a knowledge base of one's own can change. A child that runs out of
either is stopped, and the command ends with a message naming the user rule files; one that
grounds within them leaves the rest (parse errors included) to the command itself. With
``--allow-scripts`` nothing is grounded first: the child would run the scripts' side effects a
second time, and code allowed to run is trusted with its own limits.
"""

from __future__ import annotations

import multiprocessing
import os
import resource

from .errors import KBError
from .kb import KnowledgeBase, display_path

#: The child's exit status when it ran out of memory.
OUT_OF_MEMORY = 3


def ground_within_limits(kb: KnowledgeBase, allow_scripts: bool = False) -> None:
    """Ground ``kb`` in a child process within its ``limits``; a :class:`KBError` naming the user
    rule files if it runs out of time or memory. Nothing happens without user rule files, or
    when their scripts may run."""
    files = kb.user_rule_files()
    if not files or allow_scripts:   # the child would run the scripts' side effects a second time
        return
    limits = kb.parameters.get("limits") or {}
    seconds, megabytes = float(limits.get("grounding_seconds", 120)), float(limits.get("grounding_memory_mb", 4096))
    names = ", ".join(display_path(p) for p in files)
    child = multiprocessing.get_context("spawn").Process(target=_ground, args=(kb, allow_scripts, megabytes), daemon=True)
    child.start()
    child.join(seconds)
    if child.is_alive():
        child.kill()
        child.join()
        raise KBError(f"grounding the knowledge base with the user rule files {names} took longer than {seconds:g} s "
                      "(limits.grounding_seconds in kb/parameters.yaml): a rule that makes too many atoms?")
    if child.exitcode in (OUT_OF_MEMORY, -9):
        raise KBError(f"grounding the knowledge base with the user rule files {names} needs more than {megabytes:g} MB "
                      "(limits.grounding_memory_mb in kb/parameters.yaml): a rule that makes too many atoms?")


def _ground(kb: KnowledgeBase, allow_scripts: bool, megabytes: float) -> None:
    """In the child: the memory limit set, the whole world grounded and solved once."""
    _limit_memory(megabytes)
    try:
        from .reasoner import Reasoner

        Reasoner(kb, allow_scripts=allow_scripts).solve()
    except MemoryError:
        os._exit(OUT_OF_MEMORY)
    except RuntimeError as error:   # clingo's std::bad_alloc
        os._exit(OUT_OF_MEMORY if "alloc" in str(error) else 0)
    except BaseException:           # bad input the command itself reports, with its message
        os._exit(0)
    os._exit(0)


def _limit_memory(megabytes: float) -> None:
    """Let the process's address space grow by ``megabytes`` beyond what it has now."""
    with open("/proc/self/status", encoding="ascii") as status:
        size_kb = next(int(line.split()[1]) for line in status if line.startswith("VmSize:"))
    _, hard = resource.getrlimit(resource.RLIMIT_AS)
    soft = size_kb * 1024 + int(megabytes * 1024 * 1024)
    if hard != resource.RLIM_INFINITY:
        soft = min(soft, hard)
    resource.setrlimit(resource.RLIMIT_AS, (soft, hard))
