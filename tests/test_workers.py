"""Simulations on Dask.distributed: an existing cluster (``--cluster``) and a local one
(``--workers``) give exactly the serial results; a worker that dies is replaced; bad
addresses are refused."""

from __future__ import annotations

import json
import logging
import os
import socket
import sys
import time
from pathlib import Path

import cloudpickle
import pytest

from conftest import KB, copy_catalogue, one_trial_each
from sim_check.workers import HERE, Loader, Pool, WorkerLost, Workers, run_jobs

# one worker starts the cluster once, and runs the serial simcheck that tests/test_simcheck.py reads too (make test: --dist loadgroup)
pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("simcheck")]

# This module's job functions travel to the workers by value: tests/ is not importable there.
cloudpickle.register_pickle_by_value(sys.modules[__name__])


@pytest.fixture(scope="module")
def cluster():
    """An existing cluster, as a user's would be: two single-threaded worker processes."""
    from distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, scheduler_port=0, dashboard_address=":0",
                      silence_logs=logging.ERROR) as local:
        yield local.scheduler_address


def _checks(out: str) -> list:
    """Each check's verdicts and every number physics gave, but its wall-clock time."""
    checks = json.loads(out)["checks"]
    for check in checks:
        check["physics"].pop("wall_seconds")
    return checks


def test_simcheck_on_an_existing_cluster_gives_the_serial_results(run, catalogue, cluster, simcheck_scenes_10_44):
    serial = json.dumps(simcheck_scenes_10_44["output"]["json"])   # the serial run tests/test_simcheck.py reads too
    code, distributed, err = run("simcheck", "--all", "--scenes", "10,44", "--db", catalogue, "--json", "--cluster", cluster)
    assert code == 0, err
    assert _checks(distributed) == _checks(serial) and len(_checks(serial)) >= 8


def test_evaluate_and_train_on_an_existing_cluster_give_the_serial_results(run, catalogue, cluster, tmp_path, kb_copy):
    """Evaluation's workers plan as well as simulate (a reasoner on each worker); self-exploration
    runs seeded noisy pick-ups: both identical to the serial run."""
    def evaluated(*extra):
        db = copy_catalogue(catalogue, tmp_path / f"e{len(extra)}.sqlite3")   # the same start, networks learned
        code, out, err = run("evaluate", "--scenes", "10,31", "--seed", "3", "--out", tmp_path / f"r{len(extra)}",
                             "--db", db, "--json", *extra)
        assert code == 0, err
        record = json.loads(out)
        return record["scenes"], record["figures"]

    assert evaluated("--cluster", cluster) == evaluated()

    once = one_trial_each(kb_copy)   # the workers load this knowledge base too

    def explored(*extra):
        code, out, err = run("train", "--sim", "--kb", once, "--scenes", "1", "--db", tmp_path / f"t{len(extra)}.sqlite3",
                             "--json", *extra)
        assert code == 0, err
        return json.loads(out)["simulation"]["results"]

    serial = explored("--workers", "1")
    assert serial and explored("--cluster", cluster) == serial


# --- a worker that dies ------------------------------------------------------------------------

def _die_once(state: dict, job: tuple):
    """Kill this worker process the first time a job of ``marker`` runs; answer otherwise."""
    number, marker = job
    if number == 3 and not os.path.exists(marker):
        open(marker, "w").close()
        os._exit(1)
    return number * number, state["kb"].root.name


def _always_die(state: dict, job):
    os._exit(1)


def test_a_worker_that_dies_is_replaced_and_the_results_are_unchanged(tmp_path):
    jobs = [(n, str(tmp_path / "died")) for n in range(6)]
    serial = [(n * n, "kb") for n in range(6)]
    assert run_jobs(_die_once, jobs, {}, Workers(2, Loader(KB))) == serial
    assert (tmp_path / "died").exists()  # the job did kill its worker once


def test_a_job_that_kills_every_worker_is_reported_not_retried_for_ever():
    with pytest.raises(WorkerLost, match="a worker process died on a local Dask cluster of 2 processes"):
        run_jobs(_always_die, [1, 2], {}, Workers(2, Loader(KB)))


def _slow_or_quick(job):
    """The slow job marks that it started, then (unless killed) that it ran to its end; the
    quick one returns once the slow one has started."""
    kind, folder = job
    folder = Path(folder)
    if kind == "slow":
        (folder / "started").touch()
        time.sleep(SLOW_JOB_SECONDS)
        (folder / "finished").touch()
    else:
        while not (folder / "started").exists():
            time.sleep(0.01)
    return kind


SLOW_JOB_SECONDS = 1.5   # well past the 0.25 s a given-up worker has (GIVE_UP_SECONDS), well short of the nanny's own 4 s


def test_jobs_given_up_are_not_let_run_on_in_the_local_clusters_workers(tmp_path):
    """Ctrl-C (here, raised as the first result comes in) gives the jobs up: the local
    cluster's worker processes are killed, not let finish the job they are in before the
    command can exit."""
    def interrupt(result):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt), Pool(Workers(2, Loader(KB))) as pool:
        pool.map(_slow_or_quick, [("quick", str(tmp_path)), ("slow", str(tmp_path))], on_result=interrupt)
    assert (tmp_path / "started").exists()
    time.sleep(SLOW_JOB_SECONDS + 0.5)   # time enough for a worker that was spared to finish its job
    assert not (tmp_path / "finished").exists()


def test_a_nanny_that_cannot_join_its_killed_worker_in_time_does_not_hide_the_interruption():
    """On a loaded machine a nanny may not join its killed worker within the 0.25 s it has and
    raise a timeout: the other nannies are closed all the same and nothing is raised, so the
    command reports its Ctrl-C or failure, not the timeout."""
    import asyncio

    from sim_check.workers import _close_workers_now

    closed = []

    class SlowNanny:
        async def close(self, timeout, reason):
            closed.append(self)
            raise asyncio.TimeoutError

    class Cluster:
        workers = {"a": SlowNanny(), "b": SlowNanny()}

        def sync(self, function, *args):
            return asyncio.run(function(*args))

    _close_workers_now(Cluster())
    assert len(closed) == 2


def test_one_worker_runs_here_without_a_cluster(kb):
    assert HERE.here and Workers(4).here and not Workers(1, Loader(KB), "tcp://x:1").here
    assert run_jobs(lambda state, job: (job, state["kb"].root.name), [1, 2], {"kb": kb}) == [(1, "kb"), (2, "kb")]


# --- bad input ---------------------------------------------------------------------------------

def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


@pytest.mark.parametrize("address, message", [
    ("nonsense", "not a Dask scheduler address"),
    ("foo://host:1", "unknown scheme 'foo'"),
    ("tcp://127.0.0.1", "missing port"),
    (None, "no Dask scheduler answers there"),
])
def test_a_bad_cluster_address_is_refused_with_exit_2(run, catalogue, address, message):
    address = address or f"tcp://127.0.0.1:{_free_port()}"
    code, _, err = run("simcheck", "--all", "--scenes", "10", "--db", catalogue, "--cluster", address)
    assert code == 2 and f"--cluster {address}:" in err and message in err and "Traceback" not in err


def test_a_bad_worker_count_is_refused_before_anything_runs(run, tmp_path):
    code, _, err = run("generalise", "--workers", "0", "--db", tmp_path / "g.sqlite3")
    assert code == 2 and "--workers must be at least 1, got 0" in err


def _slow(job):
    """Marks that it started, then sleeps."""
    (Path(job) / "started").touch()
    time.sleep(SLOW_JOB_SECONDS)
    return job


def test_ctrl_c_while_a_result_is_waited_for_is_raised_outside_dask(tmp_path):
    """A KeyboardInterrupt raised inside Dask's wait can leave a lock its event loop needs held
    (engine/interrupts.py), and the client then hung in close() until its 60 s timeout: Ctrl-C
    is held while Dask waits and raised in this project's code, between waits."""
    import signal
    import threading
    import traceback

    def interrupt_once_started():
        while not (tmp_path / "started").exists():
            time.sleep(0.01)
        time.sleep(0.2)   # the command is well into its wait for the slow job's result
        os.kill(os.getpid(), signal.SIGINT)

    sender = threading.Thread(target=interrupt_once_started, daemon=True)
    with pytest.raises(KeyboardInterrupt) as raised, Pool(Workers(2, Loader(KB))) as pool:
        sender.start()
        pool.map(_slow, [str(tmp_path), str(tmp_path)])
    sender.join()
    innermost = traceback.extract_tb(raised.value.__traceback__)[-1].filename
    assert "/distributed/" not in innermost and "threading" not in innermost and "asyncio" not in innermost, innermost
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_the_fork_server_starts_under_a_temporary_folder_too_long_for_its_socket(tmp_path):
    """multiprocessing puts the fork server's socket under $TMPDIR, and an AF_UNIX path holds
    107 bytes: under a longer folder the server failed to start ("AF_UNIX path too long", a
    traceback from `manip simcheck --all --workers 2` and a 500 from the service). Its socket
    goes under /tmp then, and a child forks from it."""
    import subprocess

    from engine.forkserver import LONGEST_SOCKET_FOLDER

    long_folder = tmp_path / ("t" * (LONGEST_SOCKET_FOLDER + 10 - len(str(tmp_path))))
    long_folder.mkdir()
    assert len(str(long_folder)) > LONGEST_SOCKET_FOLDER
    code = ("import engine, os\n"
            "from engine.forkserver import context\n"
            "child = context([]).Process(target=os.getpid)\n"
            "child.start(); child.join(); print('child', child.exitcode)\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120,
                          env={**os.environ, "TMPDIR": str(long_folder)})
    assert done.returncode == 0 and done.stdout.strip() == "child 0", done.stderr[-2000:]
