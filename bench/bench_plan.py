"""Benchmarks of issue 3: planning every experiment scene, explaining one, and scaling.

    .venv/bin/python bench/bench_plan.py [--runs N] [--sizes 10 100 1000]

Figures go to docs/performance.md. The scaling run adds N variants of the experiment objects
(renamed copies: same descriptors and, so that the benchmark measures the reasoning and not the
mesh computations, the same cached geometry) and measures grounding the knowledge base,
deriving the experiment catalogue and planning one scene per object.
"""

from __future__ import annotations

import argparse
import copy
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from engine import Reasoner, derive_catalogue, load_kb  # noqa: E402
from engine.descriptors import Entry  # noqa: E402
from engine.scenes import Scene  # noqa: E402
from engine.explanation import SceneExplainer  # noqa: E402
from engine.strategies import plan  # noqa: E402


def median_ms(times: list[float]) -> str:
    return f"median {statistics.median(times) * 1000:.0f} ms (min {min(times) * 1000:.0f}, max {max(times) * 1000:.0f}, {len(times)} runs)"


def plan_all(reasoner: Reasoner) -> int:
    catalogue = derive_catalogue(reasoner, "experiment")
    return sum(len(plan(reasoner, s).strategies)
               for s in (e.scene for e in catalogue.scenes))


def with_variants(kb, count: int):
    """A copy of the KB with ``count`` renamed copies of the experiment objects added."""
    kb = copy.copy(kb)
    kb.descriptors = copy.copy(kb.descriptors)
    kb.descriptors.objects = list(kb.descriptors.objects)
    kb.metrics = dict(kb.metrics)
    originals = [e for e in kb.descriptors.objects if e.get("set") == "experiment"]
    for index in range(count):
        base = originals[index % len(originals)]
        name = f"{base.name}_v{index}"
        data = {**base.data, "name": name, "hybrid_of": []}
        kb.descriptors.objects.append(Entry("object", name, base.path, data))
        kb.metrics[name] = {**kb.metrics[base.name], "object": name}
    return kb


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--sizes", type=int, nargs="*", default=[10, 100, 1000])
    args = parser.parse_args()
    kb = load_kb()

    times = []
    for _ in range(args.runs):
        reasoner = Reasoner(kb)
        reasoner.solve()  # ground once, as a long-lived process does
        start = time.perf_counter()
        strategies = plan_all(reasoner)
        times.append(time.perf_counter() - start)
    print(f"plan all 60 experiment scenes in process ({strategies} strategies): {median_ms(times)}; target 1000 ms")

    scene = Scene("box_with_handles", "flat", "hang_small", receiver="xylo")
    times = []
    for _ in range(args.runs * 4):
        reasoner = Reasoner(kb)  # a fresh process's work, the KB already loaded
        start = time.perf_counter()
        result = plan(reasoner, scene)
        explainer = SceneExplainer(reasoner, scene.scope())
        [explainer.rejection(r) for r in result.rejections]
        times.append(time.perf_counter() - start)
    print(f"explain one scene (Scenario D: ground, analyse, enumerate, derive {len(result.rejections)} "
          f"rejections' trees): {median_ms(times)}; target 200 ms")

    print("scaling with the number of objects (experiment variants added):")
    print("  objects  ground KB (ms)  catalogue scenes  derive catalogue (ms)  plan one scene per object (ms)  per object (ms)")
    for count in args.sizes:
        big = with_variants(kb, count)
        start = time.perf_counter()
        reasoner = Reasoner(big)
        reasoner.solve({"object": "box"})
        grounded = time.perf_counter() - start
        start = time.perf_counter()
        catalogue = derive_catalogue(reasoner, "experiment")
        derived = time.perf_counter() - start
        firsts = {}
        for entry in catalogue.scenes:
            firsts.setdefault(entry.scene.object, entry.scene)
        start = time.perf_counter()
        for s in firsts.values():
            plan(reasoner, s)
        planned = time.perf_counter() - start
        objects = len(big.descriptors.objects)
        print(f"  {objects:>7}  {grounded * 1000:>14.0f}  {len(catalogue.scenes):>16}  {derived * 1000:>21.0f}"
              f"  {planned * 1000:>30.0f}  {planned * 1000 / len(firsts):>15.1f}")


if __name__ == "__main__":
    main()
