"""Benchmark of issue 14, item 4: the same simulations serially, on a local Dask cluster, and
on an existing one; their wall times, the speed-up, and whether the results are identical.

    .venv/bin/python bench/bench_workers.py [--scenes IDS] [--workers N] [--cluster]

Runs ``manip simcheck --all`` (the agreement check: every scene planned, every check run) on
``--scenes`` (default: all 60 experiment scenes) with one worker, with ``--workers N`` (a local
cluster started by the command), and with ``--cluster`` also on a cluster this script starts
beforehand (so its start-up is not timed). Figures go to docs/performance.md and
docs/scaling.md.
"""

from __future__ import annotations

import argparse
import json
import logging
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _checks(stdout: str) -> list:
    checks = json.loads(stdout)["checks"]
    for check in checks:
        check["physics"].pop("wall_seconds")
    return checks


def _timed(extra: list[str], scenes: str | None) -> tuple[float, list]:
    with tempfile.TemporaryDirectory() as folder:
        command = [sys.executable, "-m", "engine", "simcheck", "--all", "--db", str(Path(folder) / "trials.sqlite3"),
                   "--json", *extra] + (["--scenes", scenes] if scenes else [])
        start = time.perf_counter()
        done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True)
        wall = time.perf_counter() - start
    if done.returncode not in (0, 1):  # 1: physics disagrees somewhere, a result like any other
        sys.exit(f"manip simcheck failed: {done.stderr.strip().splitlines()[-1]}")
    return wall, _checks(done.stdout)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", help="catalogue ids (default: every experiment scene)")
    parser.add_argument("--workers", type=int, default=2, help="the local cluster's processes (default: 2)")
    parser.add_argument("--cluster", action="store_true", help="also time an existing cluster of --workers processes")
    args = parser.parse_args()
    serial_wall, serial = _timed(["--workers", "1"], args.scenes)
    print(f"serial: {len(serial)} checks in {serial_wall:.1f} s")
    local_wall, local = _timed(["--workers", str(args.workers)], args.scenes)
    print(f"local Dask cluster of {args.workers}: {local_wall:.1f} s, {serial_wall / local_wall:.2f}x, "
          f"results {'identical' if local == serial else 'DIFFERENT'}")
    if args.cluster:
        import dask
        from distributed import LocalCluster

        sys.path.insert(0, str(ROOT))
        from sim_check.workers import WORKER_CONFIG  # the profiler off, as docs/scaling.md says to

        with dask.config.set(WORKER_CONFIG), LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, scheduler_port=0,
                          dashboard_address=":0", silence_logs=logging.ERROR) as cluster:
            cluster_wall, on_cluster = _timed(["--cluster", cluster.scheduler_address], args.scenes)
        print(f"existing cluster of {args.workers}: {cluster_wall:.1f} s, {serial_wall / cluster_wall:.2f}x, "
              f"results {'identical' if on_cluster == serial else 'DIFFERENT'}")


if __name__ == "__main__":
    main()
