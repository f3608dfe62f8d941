"""Benchmark of issue 18: `manip serve` on the loopback address, a bounded load generator that
stops by itself.

    .venv/bin/python bench/bench_service.py [--rounds 5] [--clients 20] [--workers 2]

- cold start: from `manip serve` to its first answer of POST /v1/plan (target: under 3 s);
- one client: POST /v1/plan over the 60 experiment scenes, --rounds times, latency p50 and p99
  (targets: 15 ms and 60 ms uncached), with the cache of answers off (every request answered
  afresh) and on;
- --clients concurrent clients on --workers processes, after an untimed concurrent pass: failed
  requests (target: none) and the throughput against one client's (target: at least 1.5x with 2
  workers). Both rates are measured on the same service in alternating passes (one client over
  the 60 scenes, then the clients together over them three times, --concurrent-rounds times, and
  one client once more), so that the shared machine's changes of speed from minute to minute fall
  on both alike. The ratio judged is the pooled one (all concurrent plans over their seconds,
  against the same of one client); each round's own ratio (against the mean of the one-client
  passes either side of it) is printed beside it, and, on Linux, the service's processor seconds
  per plan in each kind of pass: equal, they say the service scales and what is missing of 2x
  is the machine's (its second core giving less while both are busy).

The one-client latencies are those of engine.client.Client (its answers decoded). The rates are
those of a load generator in one asyncio thread, one kept-alive connection per client, each
sending its next request when its answer has arrived: cheap enough per request that with the
answers kept (cache on, under a millisecond each) it is the service that is measured, not 20
Python threads taking turns at the interpreter lock.

Figures go to docs/performance.md.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.parse
from pathlib import Path
from typing import NamedTuple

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


def _processor_seconds(root: int) -> float | None:
    """User and system seconds of process ``root`` and all its descendants (Linux /proc), or
    None where there is no /proc."""
    ticks, children = {}, {}
    try:
        entries = [entry for entry in os.listdir("/proc") if entry.isdigit()]
    except OSError:
        return None
    for entry in entries:
        try:
            fields = Path(f"/proc/{entry}/stat").read_text().rsplit(")", 1)[1].split()
        except OSError:   # it ended meanwhile
            continue
        ticks[int(entry)] = int(fields[11]) + int(fields[12])
        children.setdefault(int(fields[1]), []).append(int(entry))
    total, todo = 0, [root]
    while todo:
        pid = todo.pop()
        total += ticks.get(pid, 0)
        todo.extend(children.get(pid, []))
    return total / os.sysconf("SC_CLK_TCK")


class Pass(NamedTuple):
    """One pass of the load generator: plans answered and failed, its seconds, and the
    service's processor seconds over it (None without /proc)."""

    answered: int
    failed: int
    seconds: float
    processor: float | None

    @property
    def rate(self) -> float:
        return self.answered / self.seconds


def _pooled(passes: list[Pass]) -> tuple[float, float | None]:
    """Plans per second over all ``passes``, and the service's processor milliseconds per plan."""
    answered = sum(p.answered for p in passes)
    processor = None if any(p.processor is None for p in passes) else 1000 * sum(p.processor for p in passes) / answered
    return answered / sum(p.seconds for p in passes), processor


class LoadGenerator:
    """``clients`` connections to POST /v1/plan, kept alive across passes and opened one after
    another (each answered once before the next opens, so that the workers' accepts share them
    out), driven from one asyncio thread: each sends its next request when its answer is in."""

    def __init__(self, url: str, clients: int, warm_up: bytes):
        self.where = urllib.parse.urlsplit(url)
        self.loop = asyncio.new_event_loop()
        self.connections = []
        for _ in range(clients):
            self.connections.append(self.loop.run_until_complete(
                asyncio.open_connection(self.where.hostname, self.where.port)))
            self.loop.run_until_complete(self._ask(self.connections[-1], warm_up))

    async def _ask(self, connection, body: bytes) -> bool:
        reader, writer = connection
        writer.write(b"POST /v1/plan HTTP/1.1\r\nHost: %s\r\nContent-Type: application/json\r\n"
                     b"Content-Length: %d\r\n\r\n%s" % (self.where.netloc.encode(), len(body), body))
        head = await reader.readuntil(b"\r\n\r\n")
        await reader.readexactly(int(re.search(rb"(?i)content-length: *(\d+)", head).group(1)))
        return head.split(b" ", 2)[1] == b"200"

    def run(self, bodies: list[bytes], clients: int) -> tuple[int, int, float]:
        """The bodies asked over the first ``clients`` connections: (answered, failed, seconds)."""
        queue = iter(bodies)

        async def one(connection) -> list[bool]:
            return [await self._ask(connection, body) for body in queue]

        async def together() -> list[list[bool]]:
            return await asyncio.gather(*(one(c) for c in self.connections[:clients]))

        start = time.perf_counter()
        answers = [ok for oks in self.loop.run_until_complete(together()) for ok in oks]
        return sum(answers), len(answers) - sum(answers), time.perf_counter() - start

    def close(self) -> None:
        for _, writer in self.connections:
            writer.close()
        self.loop.close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5, help="one client's passes over the 60 scenes (default: 5)")
    parser.add_argument("--concurrent-rounds", type=int, default=10,
                        help="alternating passes of one client and of all the clients (default: 10)")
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
            bodies = [json.dumps({key: scene[key] for key in ("object", "orientation", "support", "receiver")}).encode()
                      for scene in scenes]
            passes: dict[str, list[Pass]] = {"alone": [], "together": []}
            try:
                load = LoadGenerator(client.base, args.clients, bodies[0])
                # warm-up, untimed: every worker reads each scene's networks (and, cache on, keeps
                # its answers: each worker process keeps its own)
                load.run(bodies * 3, args.clients)
                order = [("alone", 1, bodies), ("together", args.clients, bodies * 3)] * args.concurrent_rounds
                for name, clients, jobs in order + [("alone", 1, bodies)]:
                    before = _processor_seconds(process.pid)
                    answered, failures, seconds = load.run(jobs, clients)
                    after = _processor_seconds(process.pid)
                    passes[name].append(Pass(answered, failures, seconds, None if before is None else after - before))
                load.close()
            finally:
                process.terminate()
                process.wait(timeout=30)
            failed = sum(p.failed for kind in passes.values() for p in kind)
            (rate, together_ms), (one_rate, alone_ms) = _pooled(passes["together"]), _pooled(passes["alone"])
            cpu = {"alone": alone_ms, "together": together_ms}
            alone = passes["alone"]   # one more than the concurrent passes: one either side of each
            rounds = [p.rate / ((alone[i].rate + alone[i + 1].rate) / 2) for i, p in enumerate(passes["together"])]
            print(f"{words}: {args.clients} clients on {args.workers} workers, {sum(p.answered + p.failed for p in passes['together'])} plans: {failed} failed "
                  f"(target 0: {'meets' if not failed else 'MISSES'}); {rate:.1f} plans/s, {rate / one_rate:.2f}x one "
                  f"client's on the same service in the passes between ({one_rate:.1f} plans/s; target 1.5x: "
                  f"{'meets' if rate / one_rate >= 1.5 else 'MISSES'})")
            print(f"{words}: the {len(rounds)} rounds' own ratios: median {statistics.median(rounds):.2f}x, "
                  f"{min(rounds):.2f}-{max(rounds):.2f}x"
                  + ("" if None in cpu.values() else f"; the service's processor time per plan: one client "
                     f"{cpu['alone']:.1f} ms, {args.clients} clients {cpu['together']:.1f} ms"))
            figures[words] = {"cold_start_s": round(cold, 2), "p50_ms": round(p50, 1), "p99_ms": round(p99, 1),
                              "server_p50_ms": round(server_p50, 1), "one_client_per_s": round(single_rate, 1),
                              "concurrent_per_s": round(rate, 1), "alternating_one_client_per_s": round(one_rate, 1),
                              "ratio": round(rate / one_rate, 2), "round_ratios": [round(r, 2) for r in rounds],
                              "processor_ms_per_plan": {kind: None if ms is None else round(ms, 2) for kind, ms in cpu.items()},
                              "failed": failed}
        print(json.dumps(figures))

if __name__ == "__main__":
    main()
