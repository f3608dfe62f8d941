"""Benchmarks of issue 17: explaining one scene for a person, and why-not questions.

    .venv/bin/python bench/bench_explain.py [--runs N]

Figures go to docs/performance.md. Each measure starts from a fresh `Reasoner` on a loaded
knowledge base (geometry cached), as one `manip explain` does after loading: the default
text (the summary: plan the scene, group its rejections), the full explanation (also every
rejection's derivation tree, folded, each negated condition explained why not), and one
`--why-not ATOM` (solve the scene, then explain the absence) for every negated condition of
Scenario D's trees and Figure 4-18(a)'s atom.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from engine import Reasoner, load_kb  # noqa: E402
from engine.explanation import SceneExplainer, fold, summary  # noqa: E402
from engine.scenes import Scene  # noqa: E402
from engine.strategies import plan, step_names  # noqa: E402

SCENARIO_D = Scene("box_with_handles", "flat", "hang_small", receiver="xylo")
FIGURE_4_18A = Scene("cylinder", "upright", "floor", receiver="xylo")


def median_ms(times: list[float]) -> str:
    return (f"median {statistics.median(times) * 1000:.0f} ms (min {min(times) * 1000:.0f}, "
            f"max {max(times) * 1000:.0f}, {len(times)} runs)")


def default_text(kb) -> int:
    reasoner = Reasoner(kb)
    result = plan(reasoner, SCENARIO_D)
    brief = summary(kb, result, result.rejections, "Scenario D", step_names(reasoner, result.scene))
    return len(brief.lines())


def full_text(kb) -> list[str]:
    """The full explanation; returns the negated atoms its trees explain why not."""
    reasoner = Reasoner(kb)
    result = plan(reasoner, SCENARIO_D)
    explainer = SceneExplainer(reasoner, SCENARIO_D.scope())
    absent = []
    for rejection in result.rejections:
        tree = explainer.rejection(rejection)
        fold(tree, kb, explainer.why_not)
        stack = [tree]
        while stack:
            node = stack.pop()
            absent.extend(a for a in node.absent if a)
            stack.extend(node.children)
    return sorted(set(absent))


def why_not(kb, scene: Scene, atom: str) -> None:
    SceneExplainer(Reasoner(kb), scene.scope()).why_not(atom)


def timed(function, runs: int) -> tuple[list[float], object]:
    """The times of ``runs`` calls of ``function`` and its last result."""
    times, result = [], None
    for _ in range(runs):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return times, result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=10)
    args = parser.parse_args()
    kb = load_kb()
    times, lines = timed(lambda: default_text(kb), args.runs)
    print(f"default explanation of Scenario D ({lines} lines of summary): {median_ms(times)}; target 200 ms")
    times, absent = timed(lambda: full_text(kb), args.runs)
    print(f"--full explanation of Scenario D (9 folded trees, {len(absent)} why-nots): {median_ms(times)}")
    questions = [(SCENARIO_D, atom) for atom in absent] + [(FIGURE_4_18A, "affords(cylinder,lay_across(xylo),upright,floor)")]
    worst = []
    for scene, atom in questions:
        times, _ = timed(lambda: why_not(kb, scene, atom), args.runs)
        worst.append((statistics.median(times), atom))
        print(f"  --why-not {atom}: {median_ms(times)}")
    slowest = max(worst)
    print(f"--why-not, {len(questions)} atoms: slowest median {slowest[0] * 1000:.0f} ms ({slowest[1]}); target 500 ms")


if __name__ == "__main__":
    main()
