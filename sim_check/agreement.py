"""Physics against the symbolic verdict: one strategy checked in simulation, or every scene of
a catalogue (its rank-1 strategy and a sample of the candidates the reasoner rejects).

A check *agrees* when physics delivers what the reasoner calls feasible, and does not deliver
what it rejects. The verdict always comes from the simulation (:mod:`sim_check.execute`).
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field

from engine.catalogue import derive_catalogue
from engine.ranking import rank_plan
from engine.scenes import Scene
from engine.strategies import plan as plan_scene

from .execute import Outcome
from .params import load_physics
from .simulate import simulate


@dataclass
class SimCheck:
    """One strategy executed in simulation, and whether physics agrees with the reasoner."""

    scene: Scene
    steps: tuple                      # the 8 typed step values executed
    symbolic: str                     # "feasible" (with its rank) or "rejected"
    rank: int | None
    reasons: list[str]                # for a rejected candidate: the labels that reject it
    outcome: Outcome
    catalogue_id: int | None = None
    changed_step: int | None = None   # a rejected candidate: the step whose value was swapped in

    @property
    def agrees(self) -> bool:
        return self.outcome.success == (self.symbolic == "feasible")

    def record(self) -> dict:
        """The check as JSON (the stable shape of ``manip simcheck --json``)."""
        outcome = self.outcome
        return {"id": self.catalogue_id, "scene": self.scene.scope(), "steps": [str(value) for value in self.steps], "symbolic": self.symbolic,
                "rank": self.rank, "reasons": self.reasons, "changed_step": self.changed_step,
                "physics": {"verdict": outcome.final, "detail": outcome.detail, "expected": outcome.expected,
                            "delivered": outcome.success, "failed_step": outcome.failed_step,
                            "position": outcome.position,
                            "steps": [{"step": s.step, "value": s.value, "ok": s.ok, "detail": s.detail} for s in outcome.steps],
                            "simulated_seconds": outcome.simulated_seconds, "wall_seconds": outcome.wall_seconds},
                "agrees": self.agrees}


@dataclass
class AgreementReport:
    """Every check of a catalogue run, and the share that agrees."""

    set_name: str
    seed: int
    noisy: bool
    feasible: list[SimCheck] = field(default_factory=list)
    rejected: list[SimCheck] = field(default_factory=list)
    impossible_scenes: list[int] = field(default_factory=list)

    @staticmethod
    def share(checks: list[SimCheck]) -> float | None:
        return sum(c.agrees for c in checks) / len(checks) if checks else None

    def disagreements(self) -> list[SimCheck]:
        return [c for c in self.feasible + self.rejected if not c.agrees]

    def record(self) -> dict:
        return {"set": self.set_name, "seed": self.seed, "noisy": self.noisy,
                "feasible": {"checked": len(self.feasible), "agree": sum(c.agrees for c in self.feasible),
                             "share": self.share(self.feasible)},
                "rejected": {"checked": len(self.rejected), "agree": sum(c.agrees for c in self.rejected),
                             "share": self.share(self.rejected)},
                "impossible_scenes": self.impossible_scenes,
                "checks": [c.record() for c in self.feasible + self.rejected]}


def check_ranked(kb, reasoner, scene: Scene, store, tables, rank: int = 1, seed: int = 0, noisy: bool = False,
                 snapshots=None, plan=None) -> SimCheck:
    """Execute the scene's rank-``rank`` strategy in simulation."""
    plan = plan or plan_scene(reasoner, scene)
    ranked = rank_plan(reasoner, plan, store, tables)
    chosen = ranked[rank - 1]
    steps = chosen.strategy.values()
    outcome = simulate(kb, plan.scene, steps, seed=seed, noisy=noisy, snapshots=snapshots)
    return SimCheck(plan.scene, steps, "feasible", chosen.rank, [], outcome)


def check_given(kb, scene: Scene, steps: tuple, feasible: bool, reasons: list[str],
                seed: int = 0, noisy: bool = False, snapshots=None) -> SimCheck:
    """Execute any 8 (typed) step values whose symbolic verdict is already known."""
    outcome = simulate(kb, scene, steps, seed=seed, noisy=noisy, snapshots=snapshots)
    return SimCheck(scene, tuple(steps), "feasible" if feasible else "rejected", None, reasons, outcome)


def unjudged_labels(kb, physics: dict, support: str) -> set[str]:
    """The labels whose rejections physics cannot judge on this support
    (``agreement.unjudged`` of kb/sim/physics.yaml)."""
    kind = next(e.get("type") for e in kb.descriptors.supports if e.name == support)
    return {entry["label"] for entry in physics["agreement"]["unjudged"] if entry.get("support_type") in (None, kind)}


def rejected_candidates(plan, best: tuple, unjudged: set[str]) -> list[tuple[int, object, str]]:
    """Strategies the reasoner rejects, one step away from the rank-1 one: (step, the rejected
    value swapped in, the label that rejects it). Left out: approaches (physics does not judge
    a direction the reasoner forbids for social reasons, humans from the front) and the
    ``unjudged`` labels."""
    seen, candidates = set(), []
    for rejection in plan.rejections:
        value = rejection.value
        if (rejection.step in (1, 5) or rejection.reason.label in unjudged or value == best[rejection.step - 1]
                or (rejection.step, value) in seen):
            continue
        seen.add((rejection.step, value))
        candidates.append((rejection.step, value, rejection.reason.label))
    return candidates


def run_agreement(kb, reasoner, set_name: str, store, tables, rejected_sample: int = 12, seed: int = 0,
                  noisy: bool = False, scene_ids: set[int] | None = None, progress=None,
                  rejected_progress=None, snapshots_for=None) -> AgreementReport:
    """Every scene of the catalogue ``set_name`` (or those of ``scene_ids``): its rank-1
    strategy in simulation, and a seeded sample of ``rejected_sample`` rejected candidates drawn
    over all scenes. ``progress(done, total, what)`` and ``rejected_progress`` are told of each
    check; ``snapshots_for(name)`` gives each check its Snapshots (or None)."""
    pictures = snapshots_for or (lambda name: None)
    physics = load_physics(kb.root)
    catalogue = derive_catalogue(reasoner, set_name)
    report = AgreementReport(set_name, seed, noisy)
    entries = [e for e in catalogue.scenes if scene_ids is None or e.id in scene_ids]
    pool = []
    for index, entry in enumerate(entries, start=1):
        s = entry.scene
        scene = s
        plan = plan_scene(reasoner, scene)
        if plan.impossible:
            report.impossible_scenes.append(entry.id)
            if progress:
                progress(index, len(entries), f"scene {entry.id}: impossible")
            continue
        check = check_ranked(kb, reasoner, scene, store, tables, seed=seed, noisy=noisy, plan=plan,
                             snapshots=pictures(f"scene-{entry.id:02d}-rank-1"))
        check.catalogue_id = entry.id
        report.feasible.append(check)
        if progress:
            progress(index, len(entries), f"scene {entry.id}: {check.outcome.final}")
        unjudged = unjudged_labels(kb, physics, plan.scene.support)
        pool.extend((entry.id, plan.scene, check.steps, candidate) for candidate in rejected_candidates(plan, check.steps, unjudged))
    sample = random.Random(seed).sample(pool, min(rejected_sample, len(pool)))
    for index, (catalogue_id, scene, best, (step, value, label)) in enumerate(sample, start=1):
        steps = best[:step - 1] + (value,) + best[step:]
        check = check_given(kb, scene, steps, False, [label], seed=seed, noisy=noisy,
                            snapshots=pictures(f"scene-{catalogue_id:02d}-step-{step}-rejected"))
        check.catalogue_id, check.changed_step = catalogue_id, step
        report.rejected.append(check)
        if rejected_progress:
            rejected_progress(index, len(sample), f"scene {catalogue_id}, step {step}: {check.outcome.final}")
    return report
