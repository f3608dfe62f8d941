"""Ctrl-C held back where a KeyboardInterrupt must not be raised, and raised once the held
block has returned.

Python raises a KeyboardInterrupt wherever the main thread happens to be when SIGINT arrives.
Three places cannot take one:

- inside one of clingo's callbacks into Python (its logger, the parser's callback): the
  exception crosses C++ and aborts the whole process ("exception in nothrow scope");
- while a numerical library is first imported: pgmpy's imports run for seconds, and a bare
  ``except`` there can swallow the interrupt, so the command carried on and ended 0;
- inside a Dask client's wait for its event-loop thread (``sim_check/workers.py``): raised
  between a lock's acquire and the ``with`` block that releases it, the interrupt leaves the
  lock held (CPython's bpo-29988), the event loop blocks on it when it next sets that wait's
  event, and every later call on the client hangs until its timeout (a Ctrl-C test saw
  ``client.close()`` time out after 60 s).
"""

from __future__ import annotations

import signal
import threading
from contextlib import contextmanager
from typing import Iterator


@contextmanager
def interrupts_held() -> Iterator[None]:
    """SIGINT recorded, not raised, while the block runs; a KeyboardInterrupt raised once it has
    returned (also where it returned a value, or was left by ``continue``). Nested uses, threads
    other than the main one and a process that ignores SIGINT leave the handler alone."""
    if threading.current_thread() is not threading.main_thread() or signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        yield
        return
    received = []
    signal.signal(signal.SIGINT, lambda number, frame: received.append(number))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, signal.default_int_handler)
    if received:
        raise KeyboardInterrupt
