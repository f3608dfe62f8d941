"""Benchmarks of issue 5: one 8-step check in simulation (wall time, and simulated seconds per
wall second), over every experiment scene's rank-1 strategy.

    .venv/bin/python bench/bench_sim.py [--runs N]

Figures go to docs/performance.md. Targets (issue 12): at least 20x real time, judged on the
median check as the issue says; under 2 s of wall time, judged on every check (the slowest).
A throw-away catalogue (the shipped training data) ranks the strategies; the world is built
anew for each check, as ``manip simcheck`` does.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from engine import Reasoner, derive_catalogue, load_kb  # noqa: E402
from engine.ranking import network_tables, rank_plan  # noqa: E402
from engine.scenes import Scene  # noqa: E402
from engine.strategies import plan  # noqa: E402
from engine.training import open_catalogue  # noqa: E402
from sim_check.simulate import simulate  # noqa: E402

from machine_speed import speed_index  # noqa: E402  (bench/, beside this script)


def rank_one_strategies(reasoner: Reasoner, store) -> list[tuple[int, Scene, tuple]]:
    """Every feasible experiment scene with its rank-1 strategy (its typed step values)."""
    tables = network_tables(reasoner, store)
    found = []
    for entry in derive_catalogue(reasoner, "experiment").scenes:
        s = entry.scene
        result = plan(reasoner, s)
        if not result.impossible:
            best = rank_plan(reasoner, result, store, tables)[0]
            found.append((entry.id, result.scene, best.strategy.values()))
    return found


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=1, help="checks per scene (default: 1)")
    args = parser.parse_args()
    kb = load_kb(None)
    reasoner = Reasoner(kb)
    with tempfile.TemporaryDirectory() as folder:
        store = open_catalogue(kb.root, Path(folder) / "trials.sqlite3")
        scenes = rank_one_strategies(reasoner, store)
        store.close()
    walls, speeds, simulated = [], [], []
    index_before = speed_index()
    for _, scene, terms in scenes:
        for _ in range(args.runs):
            start = time.perf_counter()
            outcome = simulate(kb, scene, terms)  # building the world included
            wall = time.perf_counter() - start
            walls.append(wall)
            simulated.append(outcome.simulated_seconds)
            speeds.append(outcome.simulated_seconds / wall)
    print(f"{len(walls)} checks of the rank-1 strategies of {len(scenes)} experiment scenes "
          f"(world built, 8 steps executed, settled):")
    print(f"  wall time per check: median {statistics.median(walls):.2f} s, max {max(walls):.2f} s; "
          f"target 2 s: {'meets' if max(walls) < 2 else 'MISSES'}")
    print(f"  simulated seconds per check: median {statistics.median(simulated):.1f} s")
    print(f"  speed: median {statistics.median(speeds):.0f}x real time, min {min(speeds):.0f}x; "
          f"target 20x (median): {'meets' if statistics.median(speeds) >= 20 else 'MISSES'}")
    print(f"  all {len(walls)} checks: {sum(walls):.1f} s; machine speed index {index_before}-{speed_index()} s "
          "(bench/machine_speed.py: higher is slower)")


if __name__ == "__main__":
    main()
