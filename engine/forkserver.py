"""The fork server of a ``manip`` process: children that cost a fork, not a new interpreter.

multiprocessing keeps one fork server per process. It is started on first use, imports then
the modules it is told to preload, and forks every later child from itself; what it imported
cannot be changed afterwards. Two kinds of children come from it: the children that ground a
user's rules under limits (engine/limits.py) and the worker processes of a local Dask cluster
(sim_check/workers.py). A worker so costs a fork, not an interpreter's imports (about 1.9 s
of CPU each here), and a process that starts several clusters, such as the service or the
test suite, imports them once.

The server is started with SIGINT ignored, and a fork inherits that. Ctrl-C reaches a
terminal's whole process group; the command, not its children, answers it, and it stops the
children it started. A fork server's children also get its environment and working folder from
when it started, not the caller's current ones: a caller that needs its own passes them on.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import multiprocessing.forkserver
import signal
import threading
from typing import Iterable, Iterator


def context(preload: Iterable[str]):
    """The fork server's multiprocessing context, started here (importing ``preload``, with
    SIGINT ignored) unless it runs already; where the platform has no fork server (Windows),
    spawned children instead, which import what they need and take SIGINT as the command does."""
    if "forkserver" not in multiprocessing.get_all_start_methods():
        return multiprocessing.get_context("spawn")
    forkserver = multiprocessing.get_context("forkserver")
    forkserver.set_forkserver_preload(list(preload))   # taken only by the call that starts the server
    with sigint_ignored():
        multiprocessing.forkserver.ensure_running()    # spawns the server; its imports run in it
    return forkserver


@contextlib.contextmanager
def sigint_ignored() -> Iterator[None]:
    """SIGINT ignored (in the main thread, where signals are set; elsewhere nothing changes)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, signal.default_int_handler if previous is None else previous)
