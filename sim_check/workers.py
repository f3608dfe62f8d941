"""Independent simulation jobs, here or on a Dask.distributed cluster, results in job order.

Three places a run can go, chosen by :class:`Workers`:

- here, in this process (one worker, the default);
- a local Dask cluster of ``count`` worker processes, started for the run and closed after it;
- an existing Dask cluster, by its scheduler's ``address`` (``--cluster tcp://host:8786``).

A worker process loads the knowledge base once (and a reasoner, if its jobs plan) from the
:class:`Loader` each job carries, so a job carries only its own data and the loader. Results
come back in the order the jobs were given, and every job's randomness comes from its own seed,
so a run gives the same results wherever it runs (``tests/test_workers.py``). Why Dask and not
Ray: docs/decisions.md, "Distributed engine".
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import os
import socket
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Generator, Iterable, Iterator

from engine import forkserver
from engine.errors import KBError
from engine.interrupts import interrupts_held

#: Each worker process's loaded state, by the loader (and whether a reasoner was asked for).
_STATE: dict = {}
#: One job at a time per process: clingo and PyBullet sessions are not shared between threads,
#: so a cluster whose workers run several threads still runs this project's jobs one by one.
_LOCK = threading.Lock()
#: How long to wait for an existing cluster's scheduler before refusing ``--cluster``.
CONNECT_TIMEOUT_SECONDS = 10
CONNECT_TIMEOUT = f"{CONNECT_TIMEOUT_SECONDS}s"

#: Dask settings for this project's workers: no statistical profiler (it samples the working
#: thread every 10 ms and cost 8 % of a simcheck run here: docs/performance.md).
WORKER_CONFIG = {"distributed.worker.profile.enabled": False}


class WorkerLost(KBError):
    """A worker process died (killed, or out of memory) and its job could not be finished."""

    exit_code = 1


@dataclass(frozen=True)
class Loader:
    """How a worker loads the knowledge base the command was given (paths a remote worker
    must see at the same place: docs/scaling.md)."""

    root: Path
    descriptors: tuple = ()
    rules: tuple = ()
    cache_dir: Path | None = None
    allow_scripts: bool = False
    blocks: tuple = ()            # the command's --obstacle boxes (engine.navigation.Block)

    @classmethod
    def of(cls, root: Path, descriptors: Iterable = (), rules: Iterable = (), cache_dir: Path | None = None,
           allow_scripts: bool = False, blocks: Iterable = ()) -> "Loader":
        """The loader of the knowledge base at ``root`` with these extra files, every path made
        absolute (a worker's working directory is not the command's)."""
        def absolute(paths: Iterable) -> tuple:
            return tuple(Path(p).resolve() for p in paths)

        return cls(Path(root).resolve(), absolute(descriptors), absolute(rules),
                   None if cache_dir is None else Path(cache_dir).resolve(), allow_scripts, tuple(blocks))

    def state(self, with_reasoner: bool) -> dict:
        """This process's ``kb`` (and ``reasoner``), loaded on first use."""
        key = (self, with_reasoner)
        if key not in _STATE:
            from engine.kb import load_kb

            kb = load_kb(self.root, list(self.descriptors), list(self.rules), cache_dir=self.cache_dir)
            kb.blocks = list(self.blocks)
            state = {"kb": kb}
            if with_reasoner:
                from engine.reasoner import Reasoner

                state["reasoner"] = Reasoner(kb, allow_scripts=self.allow_scripts)
            _STATE[key] = state
        return _STATE[key]


@dataclass(frozen=True)
class Workers:
    """Where a command's simulations run: ``count`` local worker processes (1: here), or the
    Dask cluster at ``address``. Running elsewhere needs a ``loader``."""

    count: int = 1
    loader: Loader | None = None
    address: str | None = None

    @property
    def here(self) -> bool:
        return self.loader is None or (self.address is None and self.count <= 1)

    @property
    def processes(self) -> int:
        """How many worker processes run: a local cluster has one per core at most (an existing
        cluster's own count is its own)."""
        return self.count if self.address else min(self.count, os.cpu_count() or 1)

    def describe(self) -> str:
        if self.here:
            return "in this process"
        return f"on the Dask cluster at {self.address}" if self.address else f"on a local Dask cluster of {self.processes} processes"


#: Everything in this process.
HERE = Workers()


def once(state: dict, key: str, compute: Callable[[], object]):
    """``state[key]``, computed on first use: what a process reads once for all its jobs."""
    if key not in state:
        state[key] = compute()
    return state[key]


def _call(function: Callable, job, loader: Loader, with_reasoner: bool):
    with _LOCK:
        return function(loader.state(with_reasoner), job)


def run_jobs(function: Callable, jobs: list, state: dict, workers: Workers = HERE,
             on_result: Callable | None = None, with_reasoner: bool = False) -> list:
    """``function(state, job)`` for every job, in job order (:meth:`Pool.run`), on workers
    opened for these jobs and closed after them."""
    with Pool(workers) as pool:
        return pool.run(function, jobs, state, on_result, with_reasoner)


class Pool:
    """Workers opened once for several batches of jobs: this process, or a Dask client (and
    the local cluster it started, on first need). Closing it closes what it started."""

    def __init__(self, workers: Workers = HERE):
        self.workers = workers
        self._client = None
        self._cluster = None

    def __enter__(self) -> "Pool":
        return self

    def __exit__(self, kind, *_exc) -> None:
        self.close(abandon=kind is not None)

    def run(self, function: Callable, jobs: list, state: dict, on_result: Callable | None = None,
            with_reasoner: bool = False) -> list:
        """``function(state, job)`` for every job, in job order: here with ``state`` (``kb`` and
        ``reasoner``), or on the Dask workers, which load their own. ``on_result`` is told of each
        result, in job order. On Ctrl-C or a failure the jobs not yet done are cancelled and the
        exception goes on; a worker that dies raises :class:`WorkerLost`."""
        if self._runs_here(jobs):
            return _collect((function(state, job) for job in jobs), on_result)
        return _collect(self._results(self._connected().map(
            _call, [function] * len(jobs), jobs, loader=self.workers.loader, with_reasoner=with_reasoner, pure=False)),
            on_result)

    def map(self, function: Callable, jobs: list, on_result: Callable | None = None) -> list:
        """``function(job)`` for every job, as :meth:`run` but with no state: work that needs no
        knowledge base loaded (an object's geometry, before the knowledge base that holds it
        can load)."""
        if self._runs_here(jobs):
            return _collect((function(job) for job in jobs), on_result)
        return _collect(self._results(self._connected().map(function, jobs, pure=False)), on_result)

    def _runs_here(self, jobs: list) -> bool:
        """Here when there are no workers, or a single job and no cluster open or named."""
        return self.workers.here or (len(jobs) < 2 and self.workers.address is None and self._client is None)

    def _results(self, futures: list) -> Iterator:
        """The futures' results in order; the rest cancelled when the reader stops or fails."""
        from distributed import KilledWorker  # imported here: most commands never need it

        try:
            for future in futures:
                yield _result(future)
        except KilledWorker as error:
            raise WorkerLost(f"a worker process died {self.workers.describe()} and its job could not be finished: "
                             f"{error}") from None
        finally:
            with interrupts_held():
                self._client.cancel(futures)

    def _connected(self):
        if self._client is None:
            from distributed import Client, LocalCluster

            if self.workers.address:
                _reachable(self.workers.address)
                with interrupts_held():   # raised once the client is made, so that close() closes it
                    self._client = Client(self.workers.address, timeout=CONNECT_TIMEOUT, set_as_default=False)
            else:
                self._cluster = _local_cluster(LocalCluster, self.workers.processes)
                with interrupts_held():
                    self._client = Client(self._cluster, set_as_default=False)
        return self._client

    def close(self, abandon: bool = False) -> None:
        """Close the client and the local cluster this pool started. ``abandon`` (Ctrl-C or a
        failure: the jobs are given up) closes the local cluster's workers at once, killing the
        busy ones: what they compute is cancelled anyway, and a worker let finish its job (seconds
        of physics) held the command's exit up to the nanny's 5 s timeout."""
        with interrupts_held():   # a second Ctrl-C is raised once all is closed
            if self._client is not None:
                self._client.close()
            if self._cluster is not None:
                if abandon:
                    _close_workers_now(self._cluster)
                self._cluster.close()
        self._client = self._cluster = None


#: How long a wait for a result lasts before Ctrl-C is looked at: the interrupt is held while
#: Dask is called (engine/interrupts.py says why), so this is how late a Ctrl-C can be taken.
INTERRUPT_POLL_SECONDS = 0.1


def _wait_in_spells(over: Callable[[], bool]) -> None:
    """Call ``over()`` — a wait of at most INTERRUPT_POLL_SECONDS that says whether what it
    waits for has come — until it says so, Ctrl-C held in each call and raised between them."""
    while True:
        with interrupts_held():
            if over():
                return


def _result(future):
    """The future's result once it is done (:func:`_wait_in_spells`). The wait is on an event the
    future's done callback sets, not Dask's ``result(timeout=...)``: a result that arrives as
    that timeout expires is lost inside Dask's ``sync`` (its task ends cancelled, and ``sync``
    then fails with an UnboundLocalError; seen in a self-exploration run)."""
    done = threading.Event()
    future.add_done_callback(lambda _: done.set())
    _wait_in_spells(lambda: done.wait(INTERRUPT_POLL_SECONDS))
    with interrupts_held():
        return future.result()


def _workers_up(cluster, count: int) -> bool:
    """Whether ``count`` workers are up, waiting at most INTERRUPT_POLL_SECONDS for them (the
    timeout is the coroutine's own, not ``sync``'s, so nothing is lost when it expires)."""
    try:
        cluster.wait_for_workers(count, timeout=INTERRUPT_POLL_SECONDS)
        return True
    except TimeoutError:   # not all up yet (distributed's is the built-in one)
        return False


def _collect(results: Generator, on_result: Callable | None) -> list:
    """The results as a list, ``on_result`` told of each as it comes. If ``on_result`` raises,
    the generator is closed then (cancelling the jobs left while the client is still open),
    not whenever it is collected."""
    collected = []
    with contextlib.closing(results):
        for result in results:
            collected.append(result)
            if on_result:
                on_result(result)
    return collected


def _reachable(address: str) -> None:
    """Refuse a scheduler address that is malformed or, over TCP, that nothing answers at,
    before a client is made (a client that fails to connect complains again when collected)."""
    from distributed.comm import parse_address
    from distributed.comm.addressing import parse_host_port
    from distributed.comm.registry import backends

    try:
        scheme, location = parse_address(address, strict=True)
        host, port = parse_host_port(location)
        if scheme not in backends:
            raise ValueError(f"unknown scheme {scheme!r} (known: {', '.join(sorted(backends))})")
    except ValueError as error:
        raise KBError(f"--cluster {address}: not a Dask scheduler address (tcp://HOST:PORT): {error}") from None
    if scheme != "tcp":
        return
    try:
        socket.create_connection((host, port), timeout=CONNECT_TIMEOUT_SECONDS).close()
    except OSError as error:
        raise KBError(f"--cluster {address}: no Dask scheduler answers there: {error.strerror or error}") from None


#: The local cluster's own log level: a job's error reaches the command as its exception (a lost
#: worker as WorkerLost), so the processes' logs add only noise — such as a worker's heartbeat
#: failing, traceback and all, when the scheduler closes a moment before it at the end of a run.
SILENCED = logging.CRITICAL


#: What a local cluster's worker processes import before their first job: the fork server
#: they come from imports it once for all of them (engine/forkserver.py).
WORKER_PRELOAD = ("distributed", "sim_check.agreement", "sim_check.simulate", "engine.kb", "engine.reasoner",
                  "engine.geometry")


def _local_cluster(LocalCluster, count: int):
    """A cluster of ``count`` single-threaded worker processes on this machine, forked from the
    process's fork server (engine/forkserver.py): they ignore SIGINT, as it does. Ctrl-C reaches
    a terminal's whole process group, and the command, not its workers, answers it (it closes
    the cluster and says what is stored), also while they start up."""
    import dask

    # process-wide: a nanny that restarts a worker (one that died) takes it from the fork server too
    dask.config.set({"distributed.worker.multiprocessing-method": "forkserver"})
    forkserver.context(WORKER_PRELOAD)
    with dask.config.set(WORKER_CONFIG):
        # made empty, then scaled: a Ctrl-C while the workers start closes what was started
        # (LocalCluster's constructor cleans up after an Exception only, not a KeyboardInterrupt)
        cluster = None
        try:
            with interrupts_held():   # raised once the cluster is made, so that it is closed below
                cluster = LocalCluster(n_workers=0, threads_per_worker=1, processes=True, scheduler_port=0,
                                       dashboard_address=":0", silence_logs=SILENCED, env=_manip_environment())
                cluster.scale(count)
            _wait_in_spells(lambda: _workers_up(cluster, count))
        except BaseException:
            if cluster is not None:
                with interrupts_held():
                    cluster.close()
            raise
    return cluster


def _manip_environment() -> dict:
    """This process's MANIP_ variables (the cache and data folders), for workers forked from a
    fork server that may have started with others."""
    return {name: value for name, value in os.environ.items() if name.startswith("MANIP_")}


#: How long a local cluster's worker given up on may take to stop before it is killed: its job
#: is cancelled, and a worker let finish it (seconds of physics) held the command's exit.
GIVE_UP_SECONDS = 0.25


def _close_workers_now(cluster) -> None:
    """Close a local cluster's workers at once: each nanny stops its worker process, killing it
    after GIVE_UP_SECONDS (being closed, the nanny does not start another). A nanny that cannot
    join its killed process within that time either (a loaded machine) raises a timeout; it is
    closed all the same, and the command's own interruption or failure is what it reports."""
    async def close(nannies):
        await asyncio.gather(*(nanny.close(timeout=GIVE_UP_SECONDS, reason="jobs given up") for nanny in nannies),
                             return_exceptions=True)

    cluster.sync(close, list(cluster.workers.values()))
