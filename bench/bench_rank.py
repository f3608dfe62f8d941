"""Benchmarks of issues 4 and 13: ranking every experiment scene, a ranked plan from a cold CLI, and
learning the networks.

    .venv/bin/python bench/bench_rank.py [--runs N]

Figures go to docs/performance.md. A throw-away catalogue (the shipped training data) is made
in a temporary folder; its networks are learned once (timed), then read from the cache.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bench_cli import _manip, report  # noqa: E402
from engine import Reasoner, derive_catalogue, load_kb  # noqa: E402
from engine.ranking import network_tables, rank_plan  # noqa: E402
from engine.strategies import plan  # noqa: E402
from engine.training import open_catalogue  # noqa: E402


def rank_all(reasoner: Reasoner, store) -> int:
    """Plan and rank every experiment scene; the number of strategies ranked."""
    tables = network_tables(reasoner, store)
    ranked = 0
    for entry in derive_catalogue(reasoner, "experiment").scenes:
        s = entry.scene
        result = plan(reasoner, s)
        if not result.impossible:
            ranked += len(rank_plan(reasoner, result, store, tables))
    return ranked


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    folder = Path(tempfile.mkdtemp(prefix="manip-bench-"))
    db = folder / "trials.sqlite3"

    # learning: a fresh interpreter, so pgmpy's import is counted
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import sys; sys.path.insert(0, '.'); from engine import Reasoner, load_kb; "
                    "from engine.ranking import network_tables; from engine.training import open_catalogue; "
                    f"r = Reasoner(load_kb()); network_tables(r, open_catalogue(r.kb.root, {str(db)!r}))"],
                   check=True, cwd=ROOT)
    print(f"seed the catalogue and learn the eight networks (fresh process, pgmpy imported): "
          f"{time.perf_counter() - start:.2f} s")

    reasoner = Reasoner(load_kb())
    store = open_catalogue(reasoner.kb.root, db)
    rank_all(reasoner, store)  # ground every object once
    times, count = [], 0
    for _ in range(args.runs):
        begin = time.perf_counter()
        count = rank_all(reasoner, store)
        times.append(time.perf_counter() - begin)
    report(f"plan and rank all 60 experiment scenes in process ({count} strategies, tables cached)", times, 1.0)

    plan_args = ["plan", "--object", "box_with_handles", "--orientation", "flat", "--support", "table",
                 "--receiver", "human", "--db", str(db), "--top", "1"]
    cold = []
    for _ in range(args.runs):
        begin = time.perf_counter()
        subprocess.run(_manip() + plan_args, check=True, stdout=subprocess.DEVNULL, cwd=ROOT)
        cold.append(time.perf_counter() - begin)
    report("one ranked `manip plan` from a cold CLI (tables cached)", cold, 0.5)
    print(f"(catalogue and cache in {folder}; median of {statistics.median(cold):.2f} s)")


if __name__ == "__main__":
    main()
