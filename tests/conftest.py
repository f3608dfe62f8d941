"""Shared fixtures: the shipped knowledge base, a session geometry cache and a CLI runner."""

from __future__ import annotations

import csv
import fcntl
import io
import json
import os
import shutil
import signal
from contextlib import contextmanager, redirect_stderr, redirect_stdout, suppress
from pathlib import Path

import pytest

import engine  # noqa: F401  (first of the project: engine.numerics holds numpy's loops at AVX2 before any test imports numpy)

ROOT = Path(__file__).resolve().parents[1]
KB = ROOT / "kb"
DATA = Path(__file__).resolve().parent / "data"


def pytest_configure(config):
    """Python's own Ctrl-C handler, as an interactive run has it. A suite started in the
    background by a shell (`make test &`) inherits SIGINT ignored, and Python then never installs
    the handler: the tests of Ctrl-C in this process failed, and the commands the tests start
    inherited the ignoring too."""
    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)


def _shared(tmp_path_factory, name: str) -> Path:
    """A folder of this test run that every pytest-xdist worker shares (beside the workers'
    own temporary folders)."""
    base = tmp_path_factory.getbasetemp()
    path = (base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base) / name
    path.mkdir(exist_ok=True)
    return path


@contextmanager
def _one_worker_at_a_time(folder: Path):
    """Hold ``folder``'s lock: what one worker makes there, the others wait for and take."""
    with open(folder / ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        yield


@pytest.fixture(scope="session", autouse=True)
def cache_dir(tmp_path_factory) -> Path:
    """One geometry cache for the whole run, shared by the workers (its entries are written
    whole, by rename), so meshes are computed once; set for every test (none writes the user's
    own cache)."""
    path = _shared(tmp_path_factory, "geometry-cache")
    os.environ["MANIP_CACHE_DIR"] = str(path)
    return path


@pytest.fixture(scope="session", autouse=True)
def data_dir(tmp_path_factory) -> Path:
    """One user data directory for the session: `manip` commands share its trial catalogue,
    seeded with the training data and its networks learned once; set for every test (none
    writes the user's own catalogue)."""
    path = tmp_path_factory.mktemp("data")
    os.environ["MANIP_DATA_DIR"] = str(path)
    return path


@pytest.fixture(scope="session")
def catalogue_template(tmp_path_factory, data_dir, reasoner) -> Path:
    """A seeded catalogue with its learned networks, to copy for tests that record trials
    (made by the first worker that asks; tests only read it)."""
    from engine.ranking import network_tables
    from engine.training import open_catalogue

    folder = _shared(tmp_path_factory, "template")
    path = folder / "trials.sqlite3"
    with _one_worker_at_a_time(folder):
        if not (folder / "made").exists():
            store = open_catalogue(KB, path)
            network_tables(reasoner, store)
            store.close()
            (folder / "made").touch()
    return path


def copy_catalogue(source: Path, target: Path) -> Path:
    """A copy of the catalogue ``source`` with its learned networks, at ``target``."""
    shutil.copy(source, target)
    shutil.copytree(source.parent / f"{source.name}.networks", target.parent / f"{target.name}.networks")
    return target


def command_answer(reasoner, *argv) -> dict:
    """A command's answer on a reasoner already loaded, as `manip` would print it: ``json``
    (through a JSON round trip, paths absolute when ``--json`` is given, as `manip` gives them),
    ``text`` (the text without ``--json``) and ``status``. What one run of a costly command
    gives the tests that read both its JSON and its text."""
    from engine.cli import answer
    from engine.kb import absolute_paths
    from engine.parser import shared_parser

    args = shared_parser().parse_args([str(word) for word in argv])
    absolute_paths(bool(args.json))
    try:
        output = answer(reasoner, args)
    finally:
        absolute_paths(False)
    return {**output, "json": json.loads(json.dumps(output["json"]))}


@pytest.fixture(scope="session")
def simcheck_scenes_10_44(reasoner, catalogue_template, tmp_path_factory) -> dict:
    """`manip simcheck --all --scenes 10,44` (two scenes' rank-1 checks and every rejected
    value's), serial, computed once for the tests that read it (tests/test_simcheck.py, and
    tests/test_workers.py against a cluster: both modules are in one xdist group): the
    command's answer (its JSON and its text), what it wrote on standard error, and the copy
    of the seeded catalogue it ran on."""
    db = copy_catalogue(catalogue_template, tmp_path_factory.mktemp("simcheck") / "trials.sqlite3")
    err = io.StringIO()
    with redirect_stderr(err):
        output = command_answer(reasoner, "simcheck", "--all", "--scenes", "10,44", "--db", db)
    return {"output": output, "stderr": err.getvalue(), "db": db}


@pytest.fixture
def catalogue(catalogue_template, tmp_path) -> Path:
    """A fresh copy of the seeded catalogue (networks already learned) for one test."""
    return copy_catalogue(catalogue_template, tmp_path / "trials.sqlite3")


@pytest.fixture(scope="session")
def kb(cache_dir):
    from engine import load_kb

    return load_kb(KB, cache_dir=cache_dir)


@pytest.fixture(scope="session")
def reasoner(kb):
    from engine import Reasoner

    return Reasoner(kb)


@pytest.fixture
def kb_copy(tmp_path) -> Path:
    """A writable copy of the shipped knowledge base."""
    target = tmp_path / "kb"
    shutil.copytree(KB, target)
    return target


def one_trial_each(kb_copy: Path) -> Path:
    """``kb_copy`` with self-exploration trying each step value once (``training.trials`` of
    kb/sim/physics.yaml, three as the thesis did): for the tests of what `manip train --sim`
    does with its trials, not of how many it runs."""
    physics = kb_copy / "sim" / "physics.yaml"
    text = physics.read_text()
    assert "\n  trials: 3 " in text
    physics.write_text(text.replace("\n  trials: 3 ", "\n  trials: 1 ", 1))
    return kb_copy


def run_manip(*args) -> tuple[int, str, str]:
    """Run ``manip`` in process: (exit status, stdout, stderr)."""
    from engine.cli import main

    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        try:
            code = main([str(a) for a in args])
        except SystemExit as exit_:  # argparse usage errors
            code = exit_.code
    return code, out.getvalue(), err.getvalue()


@pytest.fixture
def run(cache_dir, data_dir):
    """Run ``manip`` in process: returns (exit status, stdout, stderr)."""
    return run_manip


def forked_by_fork_server(pid: int) -> list:
    """The processes that process ``pid``'s fork server has forked (engine/forkserver.py):
    the workers of its local cluster, or its grounding child under the limits."""
    import psutil   # Dask's own dependency

    forked = []
    try:
        children = psutil.Process(pid).children()
    except psutil.Error:
        return []
    for child in children:
        with suppress(psutil.Error):
            if any("forkserver" in word for word in child.cmdline()):
                forked += child.children()
    return forked


def read_csv(name: str) -> list[dict]:
    """A reference table of tests/data as a list of rows."""
    with open(DATA / name, newline="", encoding="utf-8") as handle:
        return list(csv.DictReader(handle))


def rigid_object(name: str, *parts: str) -> str:
    """The descriptor of a rigid object of the given parts (YAML flow mappings)."""
    return "\n".join([f"kind: object\nname: {name}\nlabel: {name.replace('_', ' ')}\nset: intake\nparts:",
                      *(f"- {part}" for part in parts),
                      "properties: {is_rigid: true, is_flexible: false, is_solid: true, has_handles: false}\n"])


@pytest.fixture(scope="session")
def served(catalogue_template, cache_dir, tmp_path_factory):
    """`manip serve --json` in a process of its own, on a free port of the loopback address:
    where it says it serves, and a client of it (tests/test_service.py, tests/test_viewer.py).
    Its temporary files go in a folder of the run's, which is empty again once it has exited
    (its simulation-check jobs' snapshots removed with it)."""
    pytest.importorskip("fastapi")
    from engine.client import start_service

    temporary = tmp_path_factory.mktemp("served-tmp")
    process, client, where = start_service("--db", str(catalogue_template), "--cache-dir", str(cache_dir), cwd=ROOT,
                                           env={**os.environ, "PYTHONPATH": str(ROOT), "TMPDIR": str(temporary)})
    yield where, client
    process.terminate()
    process.wait(timeout=30)
    left = sorted(path.name for path in temporary.iterdir())
    assert not left, f"`manip serve` left {left} in its temporary folder"
