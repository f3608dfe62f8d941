"""Benchmark of issues 6 and 19: ``manip evaluate`` over all 60 experiment scenes (plan, rank,
execute with perception noise, error correction, the report), serial and with 2 workers, from a
cold CLI into a throw-away copy of the shipped training catalogue; or, with ``--repeats K``, the
K seeded experiments of 12 random scenes each that the report pools.

    .venv/bin/python bench/bench_evaluate.py [--workers 1 2] [--noise-scale X] [--repeats K]

Figures go to docs/performance.md. Targets: the 60 scenes under 10 minutes serial, near 2x
faster with 2 workers; ``--repeats 8`` with 2 workers under 5 minutes.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2], help="worker counts to time (default: 1 2)")
    parser.add_argument("--noise-scale", default="1", help="perception noise scale of the runs (default: 1)")
    parser.add_argument("--repeats", type=int, metavar="K", help="K seeded experiments of 12 random scenes (issue 19)")
    args = parser.parse_args()
    repeats = ["--repeats", str(args.repeats)] if args.repeats else []
    target = 300 if args.repeats else 600
    walls, scenes = {}, {}
    with tempfile.TemporaryDirectory() as folder:
        seeded = Path(folder) / "seeded.sqlite3"  # the shipped training data, networks learned once
        subprocess.run([sys.executable, "-m", "engine", "train", "--db", str(seeded)], cwd=ROOT, check=True,
                       capture_output=True)
        for workers in args.workers:
            db = Path(folder) / f"w{workers}.sqlite3"
            shutil.copy(seeded, db)  # with its learned networks, as a catalogue in use has them
            shutil.copytree(Path(f"{seeded}.networks"), Path(f"{db}.networks"))
            start = time.perf_counter()
            done = subprocess.run([sys.executable, "-m", "engine", "evaluate", "--out", str(Path(folder) / f"report{workers}"),
                                   "--db", str(db), "--workers", str(workers), "--noise-scale", args.noise_scale, *repeats, "--json"],
                                  cwd=ROOT, capture_output=True, text=True)
            walls[workers] = time.perf_counter() - start
            if done.returncode != 0:
                sys.exit(f"manip evaluate failed: {done.stderr.strip().splitlines()[-1]}")
            record = json.loads(done.stdout)
            scenes[workers] = record["timing"]["scenes_wall_seconds"]
            runs = f"{args.repeats} repeats of " if args.repeats else ""
            print(f"manip evaluate, {workers} worker(s): {runs}{len(record['scenes'])} scenes, "
                  f"{record['figures']['overall']['attempts']} attempts in {walls[workers]:.1f} s, of which the scenes "
                  f"{scenes[workers]:.1f} s; target {target} s: {'meets' if walls[workers] < target else 'MISSES'}")
    if 1 in walls and 2 in walls:
        print(f"  2 workers: {walls[1] / walls[2]:.2f}x faster than 1 in all, {scenes[1] / scenes[2]:.2f}x on the scenes")


if __name__ == "__main__":
    main()
