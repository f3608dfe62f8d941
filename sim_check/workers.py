"""Independent simulation jobs in this process or in worker processes, results in job order.

A worker loads the knowledge base once (and a reasoner, if its jobs plan), so a job carries
only its own data; results come back in the order the jobs were given, so a run gives the same
results whatever the number of workers.
"""

from __future__ import annotations

import os
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterable

#: What a worker process works with: ``kb`` and, when asked for, ``reasoner``.
_STATE: dict = {}


@dataclass(frozen=True)
class Loader:
    """How a worker loads the knowledge base the command was given."""

    root: Path
    descriptors: tuple = ()
    rules: tuple = ()
    cache_dir: Path | None = None
    allow_scripts: bool = False

    @classmethod
    def of(cls, kb, descriptors: Iterable = (), rules: Iterable = (), cache_dir: Path | None = None,
           allow_scripts: bool = False) -> "Loader":
        return cls(kb.root, tuple(descriptors), tuple(rules), cache_dir, allow_scripts)


def _start(loader: Loader, with_reasoner: bool) -> None:
    from engine.kb import load_kb

    kb = load_kb(loader.root, list(loader.descriptors), list(loader.rules), cache_dir=loader.cache_dir)
    _STATE.update(kb=kb)
    if with_reasoner:
        from engine.reasoner import Reasoner

        _STATE.update(reasoner=Reasoner(kb, allow_scripts=loader.allow_scripts))


def _call(task: tuple):
    function, job = task
    return function(_STATE, job)


def run_jobs(function: Callable, jobs: list, state: dict, workers: int = 1, loader: Loader | None = None,
             on_result: Callable | None = None, with_reasoner: bool = False, chunksize: int = 1) -> list:
    """``function(state, job)`` for every job, in job order: here with ``state`` (``kb`` and
    ``reasoner``), or in ``workers`` processes that load their own with ``loader``.
    ``on_result(result)`` is told of each as it comes. On Ctrl-C or a failure the jobs not yet
    started are dropped at once and the exception goes on."""
    results = []

    def finished(result) -> None:
        results.append(result)
        if on_result:
            on_result(result)

    if workers <= 1 or len(jobs) < 2 or loader is None:
        for job in jobs:
            finished(function(state, job))
        return results
    pool = ProcessPoolExecutor(max_workers=min(workers, os.cpu_count() or 1, len(jobs)), initializer=_start,
                               initargs=(loader, with_reasoner))
    try:
        for result in pool.map(_call, [(function, job) for job in jobs], chunksize=chunksize):
            finished(result)
    except BaseException:
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown()
    return results
