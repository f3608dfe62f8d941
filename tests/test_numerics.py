"""numpy's loops run without AVX-512 wherever the project runs (engine/numerics.py), so the
simulation computes the same bits on an AVX-512 machine as on an AVX2 one."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np

from engine.numerics import AVX512_TARGETS


#: the dispatch targets numpy's loops run with here (what ``numpy.show_runtime()`` calls "found")
ACTIVE_TARGETS = ("import numpy as np; core = getattr(np, '_core', None) or np.core; m = core._multiarray_umath; "
                  "print(sorted(t for t in m.__cpu_dispatch__ if m.__cpu_features__.get(t) and ('AVX512' in t or t == 'X86_V4')))")


def test_numpy_dispatches_no_avx512_loops_in_this_process():
    assert os.environ["NPY_DISABLE_CPU_FEATURES"] == AVX512_TARGETS
    core = getattr(np, "_core", None) or np.core
    m = core._multiarray_umath
    active = [t for t in m.__cpu_dispatch__ if m.__cpu_features__.get(t) and ("AVX512" in t or t == "X86_V4")]
    assert not active, active   # on an AVX-512 machine these are on unless engine came first


def test_a_fresh_process_that_imports_the_simulation_is_held_at_avx2_too():
    """``import sim_check`` (or any engine module) before numpy, as the CLI and the Dask workers
    do; the child is started without the setting in its environment. (Without engine first, this
    machine's numpy runs X86_V4 and AVX512_ICL loops: checked below.)"""
    env = {k: v for k, v in os.environ.items() if k != "NPY_DISABLE_CPU_FEATURES"}
    code = "import sim_check; " + ACTIVE_TARGETS
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]", out


def test_without_engine_first_an_avx512_machine_would_run_avx512_loops():
    """The check above can fail: a plain ``import numpy`` in a fresh process, without the
    setting, runs AVX-512 loops on a machine that has them (an AVX2 machine has none to run)."""
    env = {k: v for k, v in os.environ.items() if k != "NPY_DISABLE_CPU_FEATURES"}
    out = subprocess.run([sys.executable, "-c", ACTIVE_TARGETS], env=env, capture_output=True, text=True, check=True).stdout
    core = getattr(np, "_core", None) or np.core
    has_avx512 = bool(core._multiarray_umath.__cpu_features__.get("AVX512F"))
    assert (out.strip() != "[]") == has_avx512, out
