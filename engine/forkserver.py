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
import os
import signal
import tempfile
import threading
from typing import Iterable, Iterator

#: The longest temporary folder the fork server's socket fits under: an AF_UNIX path holds 107
#: bytes (Linux), and multiprocessing puts the socket at FOLDER/pymp-XXXXXXXX/listener-XXXXXXXX.
LONGEST_SOCKET_FOLDER = 107 - len("/pymp-12345678/listener-12345678")
#: Where the fork server's socket goes when $TMPDIR is longer than that.
SHORT_FOLDER = "/tmp"


def context(preload: Iterable[str]):
    """The fork server's multiprocessing context, started here (importing ``preload``, with
    SIGINT ignored) unless it runs already; where the platform has no fork server (Windows),
    spawned children instead, which import what they need and take SIGINT as the command does."""
    if "forkserver" not in multiprocessing.get_all_start_methods():
        return multiprocessing.get_context("spawn")
    forkserver = multiprocessing.get_context("forkserver")
    forkserver.set_forkserver_preload(list(preload))   # taken only by the call that starts the server
    with sigint_ignored(), socket_folder():
        multiprocessing.forkserver.ensure_running()    # spawns the server; its imports run in it
    return forkserver


@contextlib.contextmanager
def socket_folder() -> Iterator[None]:
    """The temporary folder multiprocessing makes its own folder in (once per process: the
    fork server's socket goes there) moved to SHORT_FOLDER while the server starts, where
    $TMPDIR is too long for an AF_UNIX path (a long TMPDIR gave "AF_UNIX path too long")."""
    folder = tempfile.gettempdir()
    fits = len(os.fsencode(folder)) <= LONGEST_SOCKET_FOLDER or not os.access(SHORT_FOLDER, os.W_OK | os.X_OK)
    if fits:
        yield
        return
    previous, tempfile.tempdir = tempfile.tempdir, SHORT_FOLDER
    try:
        yield
    finally:
        tempfile.tempdir = previous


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
