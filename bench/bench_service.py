"""Benchmark of issue 18: `manip serve` on the loopback address, a bounded load generator that
stops by itself.

    .venv/bin/python bench/bench_service.py [--rounds 3] [--clients 20] [--workers 2]

- cold start: from `manip serve` to its first answer of POST /v1/plan (target: under 3 s);
- one client: POST /v1/plan over the 60 experiment scenes, --rounds times, latency p50 and p99
  (targets: 15 ms and 60 ms uncached), with the cache of answers off (every request answered
  afresh) and on;
- --clients concurrent clients on --workers processes, after an untimed concurrent pass: failed
  requests (target: none) and the throughput against one client's (target: at least 1.5x with 2
  workers).

Figures go to docs/performance.md.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from engine.client import Client, start_service  # noqa: E402


def _serve(db: Path, workers: int, cache: bool) -> tuple[subprocess.Popen, Client, float]:
    """`manip serve` started; the client, and the seconds until its first plan was answered."""
    started = time.perf_counter()
    process, client, _ = start_service("--db", str(db), "--workers", str(workers), *([] if cache else ["--no-cache"]),
                                       cwd=ROOT)
    client.timeout = 120
    client.plan("box_with_handles", "flat", "table", "human", top=1)
    return process, client, time.perf_counter() - started


def _timed(client: Client, scene: dict) -> tuple[float, bool, float]:
    """One POST /v1/plan: the round trip's seconds, whether it was answered, and the seconds
    the service says it took (its Server-Timing header)."""
    body = json.dumps({key: scene[key] for key in ("object", "orientation", "support", "receiver")}).encode()
    start = time.perf_counter()
    try:
        answer = client.exchange("POST", "/plan", body)
        json.loads(answer.body)
        ok = answer.status == 200
        server = float(answer.headers["server-timing"].split("dur=")[1]) / 1000 if ok else 0.0
    except OSError:
        ok, server = False, 0.0
    return time.perf_counter() - start, ok, server


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3, help="passes over the 60 scenes (default: 3)")
    parser.add_argument("--clients", type=int, default=20, help="concurrent clients (default: 20)")
    parser.add_argument("--workers", type=int, default=2, help="server processes for the concurrent run (default: 2)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        db = Path(folder) / "trials.sqlite3"   # the shipped training data, networks learned once
        subprocess.run([sys.executable, "-m", "engine", "train", "--db", str(db)], cwd=ROOT, check=True, capture_output=True)
        figures = {}
        for cache in (False, True):
            words = "cache on" if cache else "cache off"
            process, client, cold = _serve(db, 1, cache)
            try:
                scenes = client.scenes()
                for scene in scenes:   # one warm-up pass: the first answer of each scene reads its networks
                    _timed(client, scene)
                one = [_timed(client, scene) for _ in range(args.rounds) for scene in scenes]
            finally:
                process.terminate()
                process.wait(timeout=30)
            latencies = sorted(seconds for seconds, _, _ in one)
            server_p50 = statistics.median(server for _, _, server in one) * 1000
            p50 = statistics.median(latencies) * 1000
            p99 = latencies[min(len(latencies) - 1, int(0.99 * len(latencies)))] * 1000
            single_rate = len(one) / sum(latencies)
            print(f"{words}: cold start to the first plan {cold:.2f} s (target 3 s: {'meets' if cold < 3 else 'MISSES'})")
            print(f"{words}: one client, {len(one)} plans of the {len(scenes)} experiment scenes: p50 {p50:.1f} ms "
                  f"(target 15: {'meets' if p50 < 15 else 'MISSES'}), p99 {p99:.1f} ms "
                  f"(target 60: {'meets' if p99 < 60 else 'MISSES'}); {single_rate:.1f} plans/s; "
                  f"the service's own time (Server-Timing) p50 {server_p50:.1f} ms")
            process, client, _ = _serve(db, args.workers, cache)
            try:
                jobs = [scene for _ in range(args.rounds) for scene in scenes]
                with ThreadPoolExecutor(max_workers=args.clients) as pool:
                    # warm-up, untimed: every worker reads each scene's networks (and, cache on, keeps
                    # its answers: each worker process keeps its own)
                    list(pool.map(lambda scene: _timed(client, scene), jobs))
                    start = time.perf_counter()
                    together = list(pool.map(lambda scene: _timed(client, scene), jobs))
                wall = time.perf_counter() - start
            finally:
                process.terminate()
                process.wait(timeout=30)
            failed = sum(1 for _, ok, _ in together if not ok)
            rate = len(together) / wall
            print(f"{words}: {args.clients} clients on {args.workers} workers, {len(together)} plans: {failed} failed "
                  f"(target 0: {'meets' if not failed else 'MISSES'}); {rate:.1f} plans/s, {rate / single_rate:.2f}x one "
                  f"client's (target 1.5x: {'meets' if rate / single_rate >= 1.5 else 'MISSES'})")
            figures[words] = {"cold_start_s": round(cold, 2), "p50_ms": round(p50, 1), "p99_ms": round(p99, 1),
                              "server_p50_ms": round(server_p50, 1),
                              "one_client_per_s": round(single_rate, 1), "concurrent_per_s": round(rate, 1), "failed": failed}
        print(json.dumps(figures))

if __name__ == "__main__":
    main()
