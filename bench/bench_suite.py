"""Benchmark of issue 16, item 5: the test suite's wall time, as `make test` runs it, beside the
machine's speed at the time.

    .venv/bin/python bench/bench_suite.py [--runs N] [--json]

Runs the suite (`pytest -q -rs -n auto --dist loadgroup --durations=0`, bytecode written, as the
Makefile's `test` target) ``--runs`` times and prints for each run its wall time, the tests'
summed time (what the workers share), the modules that took longest, and a speed index taken
just before and after (bench/machine_speed.py: every test slows alike when the machine does,
so a wall time means little without it). Target: under 210 s. Figures go to
docs/performance.md.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

from machine_speed import speed_index

ROOT = Path(__file__).resolve().parents[1]
TARGET_SECONDS = 210.0
#: One line of pytest's --durations report: "12.34s call     tests/test_x.py::test_y".
DURATION = re.compile(r"^([\d.]+)s (?:call|setup|teardown)\s+(\S+?)::")


def run_suite() -> dict:
    """One run of the suite: its wall time, exit status, last line, and seconds by module."""
    command = [sys.executable, "-m", "pytest", "-q", "-rs", "-n", "auto", "--dist", "loadgroup", "--durations=0"]
    before = speed_index()
    start = time.monotonic()
    done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, env={**os.environ, "PYTHONDONTWRITEBYTECODE": ""})
    wall = time.monotonic() - start
    by_module: Counter = Counter()
    for line in done.stdout.splitlines():
        found = DURATION.match(line)
        if found:
            by_module[found.group(2)] += float(found.group(1))
    lines = done.stdout.strip().splitlines()
    return {"wall_seconds": round(wall, 1), "status": done.returncode, "summary": lines[-1] if lines else "",
            "summed_seconds": round(sum(by_module.values()), 1),
            "slowest_modules": [[name, round(seconds, 1)] for name, seconds in by_module.most_common(8)],
            "speed_index": [before, speed_index()], "under_target": wall < TARGET_SECONDS}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=1, help="how many runs, one after another (default 1)")
    parser.add_argument("--json", action="store_true", help="print the runs as JSON")
    args = parser.parse_args()
    runs = []
    for number in range(1, args.runs + 1):
        print(f"run {number} of {args.runs} ...", file=sys.stderr, flush=True)
        runs.append(run_suite())
    if args.json:
        print(json.dumps({"target_seconds": TARGET_SECONDS, "runs": runs}, indent=2))
    else:
        for number, run in enumerate(runs, 1):
            verdict = "under" if run["under_target"] else "OVER"
            print(f"run {number}: {run['wall_seconds']} s ({verdict} the {TARGET_SECONDS:g} s target), "
                  f"{run['summed_seconds']} s of tests summed, speed index {run['speed_index'][0]}-{run['speed_index'][1]} s; "
                  f"{run['summary']}")
            print("  slowest modules: " + ", ".join(f"{name} {seconds} s" for name, seconds in run["slowest_modules"]))
    return 0 if all(run["status"] == 0 for run in runs) else 1


if __name__ == "__main__":
    sys.exit(main())
