"""Benchmark of issues 5 and 13: ``manip train --sim`` over all 34 Appendix A training scenes
(the pick-ups, 1,296 trials, and the deliveries to each receiver, in PyBullet, then the
networks learned), from a cold CLI into a throw-away catalogue.

    .venv/bin/python bench/bench_train.py [--workers 2 1]

Figures go to docs/performance.md. Target: under 30 minutes with 2 workers on this 2-core
machine (issue 13: all 8 steps).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, nargs="+", default=[2], help="worker counts to time (default: 2)")
    args = parser.parse_args()
    for workers in args.workers:
        with tempfile.TemporaryDirectory() as folder:
            db = Path(folder) / "trials.sqlite3"
            start = time.perf_counter()
            done = subprocess.run([sys.executable, "-m", "engine", "train", "--sim", "--simulation-only", "--db", str(db),
                                   "--workers", str(workers), "--json"], cwd=ROOT, capture_output=True, text=True)
            wall = time.perf_counter() - start
        if done.returncode != 0:
            sys.exit(f"manip train --sim failed: {done.stderr.strip().splitlines()[-1]}")
        sim = json.loads(done.stdout)["simulation"]
        runs = sim["trials"] + sim["delivery"]["executions"]
        print(f"manip train --sim, {workers} worker(s): {sim['trials']} pick-ups on {sim['scenes']} scenes and "
              f"{sim['delivery']['executions']} deliveries on {sim['delivery']['scenes']} scene-receiver pairs in {wall:.0f} s "
              f"({wall / runs:.2f} s per simulation; pick-ups {sim['simulation_wall_seconds']:.0f} s and deliveries "
              f"{sim['delivery']['simulation_wall_seconds']:.0f} s of the workers' time); "
              f"target 1800 s: {'meets' if wall < 1800 else 'MISSES'}")


if __name__ == "__main__":
    main()
