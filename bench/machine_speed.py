"""The machine's speed now, for benchmarks whose figures drift with it.

This machine's speed drifts by up to a third within an hour, and every CPU-bound figure moves
with it, so the benchmarks print a speed index beside their timings: the seconds a plain Python
loop of 20 million additions takes at a script's top level (``SPEED_LOOP``), run on every core
at once (the test suite and a local cluster use them all, and one core can be slow while the
other is not), the slowest core's time, the least of three rounds as timeit takes it. About 1.5
s is this machine's usual speed; higher is slower.
"""

from __future__ import annotations

import multiprocessing
import os
import time

#: The index's loop, run at a module's top level (its names global), as a plain script would
#: run it: ``python3 -c`` of these lines gives the same figure on one core.
SPEED_LOOP = "total = 0\nfor number in range(20_000_000):\n    total += number\n"


def _loop_seconds(_round: int) -> float:
    code = compile(SPEED_LOOP, "<speed index>", "exec")
    start = time.perf_counter()
    exec(code, {})
    return time.perf_counter() - start


def speed_index(rounds: int = 3) -> float:
    """Seconds SPEED_LOOP takes on the slowest core, all cores running it at once; the least of
    ``rounds`` rounds."""
    cores = os.cpu_count() or 1
    with multiprocessing.get_context("spawn").Pool(cores) as pool:
        return round(min(max(pool.map(_loop_seconds, [n] * cores)) for n in range(rounds)), 2)
