"""Shared fixtures: the shipped knowledge base, a session geometry cache and a CLI runner."""

from __future__ import annotations

import csv
import io
import os
import shutil
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
KB = ROOT / "kb"
DATA = Path(__file__).resolve().parent / "data"


@pytest.fixture(scope="session")
def cache_dir(tmp_path_factory) -> Path:
    """One geometry cache for the whole session, so meshes are computed once."""
    path = tmp_path_factory.mktemp("geometry-cache")
    os.environ["MANIP_CACHE_DIR"] = str(path)
    return path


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


@pytest.fixture
def run(cache_dir):
    """Run ``manip`` in process: returns (exit status, stdout, stderr)."""
    from engine.cli import main

    def runner(*args: str) -> tuple[int, str, str]:
        out, err = io.StringIO(), io.StringIO()
        with redirect_stdout(out), redirect_stderr(err):
            try:
                code = main([str(a) for a in args])
            except SystemExit as exit_:  # argparse usage errors
                code = exit_.code
        return code, out.getvalue(), err.getvalue()

    return runner


def read_csv(name: str) -> list[dict]:
    """A reference table of tests/data as a list of rows."""
    with open(DATA / name, newline="", encoding="utf-8") as handle:
        return list(csv.DictReader(handle))
