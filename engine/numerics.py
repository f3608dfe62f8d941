"""The same floating-point results on every x86-64 machine: numpy's loops held at AVX2.

numpy chooses, when it is imported, the instruction set its loops run with (AVX-512 where the
CPU has it), and a sum or a norm taken with AVX-512 can differ in its last bit from the AVX2 one.
The simulation's marginal outcomes (a grasp that just holds, an object that just clears a rod)
flip on such bits. Measured on 2026-12-24 (docs/sim-check.md, "The same physics on every
machine"): on an AVX-512 machine the shipped commit lost Scenario B's rank 1 in physics and gave
other simulated trials for the ring on rope (95 of the 2,527 shipped ones) than the AVX2 machine
that wrote them; with numpy's AVX-512 targets disabled the same machine delivered Scenario B and
reproduced those trials exactly. So they are disabled, before numpy is first imported: this
module is the first thing :mod:`engine` imports, :mod:`sim_check` imports :mod:`engine` first,
and child processes (the Dask workers) inherit the setting. A value the user has set is kept.
Both spellings of the targets are listed (numpy 2.4's X86_V4 group, and the single features of
earlier releases); names a numpy does not know are ignored by it.
"""

import os

#: numpy's dispatch targets that use AVX-512 (``NPY_DISABLE_CPU_FEATURES``).
AVX512_TARGETS = ("X86_V4 AVX512F AVX512CD AVX512_KNL AVX512_KNM AVX512_SKX AVX512_CLX AVX512_CNL "
                  "AVX512_ICL AVX512_SPR")

os.environ.setdefault("NPY_DISABLE_CPU_FEATURES", AVX512_TARGETS)


def avx512_loops() -> list[str]:
    """numpy's dispatch targets with AVX-512 that its loops run with in this process (what
    ``numpy.show_runtime()`` calls "found"): none once the setting above came before numpy."""
    import numpy as np

    core = getattr(np, "_core", None) or np.core   # numpy 2 and 1.26
    found = core._multiarray_umath
    return sorted(t for t in found.__cpu_dispatch__ if found.__cpu_features__.get(t) and ("AVX512" in t or t == "X86_V4"))
