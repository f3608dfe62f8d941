"""numpy's loops run without AVX-512 wherever the project runs (engine/numerics.py), so the
simulation computes the same bits on an AVX-512 machine as on an AVX2 one."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np

from engine.numerics import AVX512_TARGETS, avx512_loops


def _in_a_fresh_process(code: str) -> str:
    """What ``code`` prints in a new Python started without the setting in its environment."""
    env = {k: v for k, v in os.environ.items() if k != "NPY_DISABLE_CPU_FEATURES"}
    return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout.strip()


def test_numpy_dispatches_no_avx512_loops_in_this_process():
    assert os.environ["NPY_DISABLE_CPU_FEATURES"] == AVX512_TARGETS
    assert avx512_loops() == []   # on an AVX-512 machine these are on unless engine came first


def test_a_fresh_process_that_imports_the_simulation_is_held_at_avx2_too():
    """``import sim_check`` (or any engine module) before numpy, as the CLI and the Dask workers
    do. (Without engine first, this machine's numpy runs X86_V4 and AVX512_ICL loops: below.)"""
    assert _in_a_fresh_process("import sim_check; from engine.numerics import avx512_loops; print(avx512_loops())") == "[]"


def test_without_engine_first_an_avx512_machine_would_run_avx512_loops():
    """The check above can fail: numpy imported before engine, without the setting, runs
    AVX-512 loops on a machine that has them (an AVX2 machine has none to run)."""
    out = _in_a_fresh_process("import numpy; from engine.numerics import avx512_loops; print(avx512_loops())")
    core = getattr(np, "_core", None) or np.core
    assert (out != "[]") == bool(core._multiarray_umath.__cpu_features__.get("AVX512F")), out
