"""The machine's speed now, for benchmarks whose figures drift with it.

This machine's speed drifts by up to a third within an hour, and every CPU-bound figure moves
with it, so the benchmarks print a speed index beside their timings: the seconds a plain Python
loop of 20 million additions takes at a script's top level (``SPEED_LOOP``), the least of three
runs as timeit takes it. About 1.4-1.6 s is this machine's usual speed; higher is slower.
"""

from __future__ import annotations

import time

#: The index's loop, run at a module's top level (its names global), as a plain script would
#: run it: ``python3 -c`` of these lines gives the same figure.
SPEED_LOOP = "total = 0\nfor number in range(20_000_000):\n    total += number\n"


def speed_index(repeats: int = 3) -> float:
    """Seconds SPEED_LOOP takes here now, the least of ``repeats`` runs."""
    code = compile(SPEED_LOOP, "<speed index>", "exec")
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        exec(code, {})
        times.append(time.perf_counter() - start)
    return round(min(times), 2)
