"""Benchmarks of issue 2: the cold CLI and one scene in process.

    .venv/bin/python bench/bench_cli.py [--runs N]

Prints the figures recorded in docs/performance.md. The geometry cache is warmed first, so the
figures are for the cached case the targets name. Wall-clock times on a shared machine are
noisy: the median of N runs is reported, with the minimum and maximum.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def _manip() -> list[str]:
    script = Path(sys.executable).with_name("manip")
    return [str(script)] if script.exists() else [sys.executable, "-m", "engine"]


def time_command(args: list[str], runs: int) -> list[float]:
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        subprocess.run(_manip() + args, check=True, stdout=subprocess.DEVNULL, cwd=ROOT)
        times.append(time.perf_counter() - start)
    return times


def report(name: str, times: list[float], target: float) -> None:
    median = statistics.median(times)
    verdict = "meets" if median < target else "MISSES"
    print(f"{name}: median {median * 1000:.1f} ms (min {min(times) * 1000:.1f}, max {max(times) * 1000:.1f}, "
          f"{len(times)} runs); target {target * 1000:.0f} ms: {verdict}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=15)
    args = parser.parse_args()

    subprocess.run(_manip() + ["scenes", "--set", "experiment"], check=True, stdout=subprocess.DEVNULL, cwd=ROOT)
    report("cold CLI `manip scenes --set experiment`", time_command(["scenes", "--set", "experiment"], args.runs), 1.0)

    from engine import Reasoner, load_kb

    times = []
    for _ in range(args.runs):
        start = time.perf_counter()
        reasoner = Reasoner(load_kb())
        reasoner.solve({"object": "box_with_handles", "orientation": "flat", "support": "table"})
        times.append(time.perf_counter() - start)
    report("in process: load the KB (cached geometry), parse, ground and solve one scene", times, 0.100)

    kb = load_kb()
    times = []
    for _ in range(args.runs * 2):
        start = time.perf_counter()
        Reasoner(kb).solve({"object": "box_with_handles", "orientation": "flat", "support": "table"})
        times.append(time.perf_counter() - start)
    report("in process: parse the rules, ground and solve one scene (KB loaded)", times, 0.020)

    reasoner = Reasoner(kb)
    times = []
    for _ in range(args.runs * 2):
        reasoner._controls.clear()  # force a fresh grounding for the object
        start = time.perf_counter()
        reasoner.solve({"object": "box_with_handles", "orientation": "flat", "support": "table"})
        times.append(time.perf_counter() - start)
    report("in process: ground and solve one scene (KB loaded, rules parsed)", times, 0.020)

    reasoner.solve({"object": "box_with_handles"})
    times = []
    for _ in range(args.runs * 4):
        start = time.perf_counter()
        reasoner.solve({"object": "box_with_handles", "orientation": "flat", "support": "table"})
        times.append(time.perf_counter() - start)
    report("in process: solve one more scene of an object already grounded", times, 0.020)

    times = []
    for _ in range(args.runs):
        start = time.perf_counter()
        reasoner.solve()
        times.append(time.perf_counter() - start)
    report("in process: ground and solve the whole world (all 9 objects x 3 orientations x 5 supports)", times, 0.1)


if __name__ == "__main__":
    os.environ.setdefault("PYTHONHASHSEED", "0")
    main()
