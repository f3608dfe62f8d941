"""Physics against the symbolic verdict: one strategy checked in simulation, or every scene of
a catalogue — its rank-1 strategy and, for every step value the reasoner rejects there, the
best-ranked strategy that uses that value with its rejection lifted (every other step
consistent with it); for an impossible scene, the rejected values of the impossible step.

A check *agrees* when physics delivers what the reasoner calls feasible, and does not deliver
what it rejects. The verdict always comes from the simulation (:func:`sim_check.execute.verdict`).
Rejections physics cannot judge — social criteria and the thesis's wording conventions,
``agreement.unjudged`` of kb/sim/physics.yaml — are listed with their reason, not executed.
"""

from __future__ import annotations

import random
from collections import defaultdict
from contextlib import nullcontext
from dataclasses import dataclass, field, replace

from engine.catalogue import derive_catalogue
from engine.ranking import rank, rank_plan
from engine.scenes import Scene
from engine.strategies import Plan, lifted_plan, plan as plan_scene, terms

from .execute import Outcome
from .params import load_physics
from .reliability import Reliability
from .simulate import simulate
from .workers import HERE, Pool, Workers, once


@dataclass(frozen=True)
class PlannedCheck:
    """A strategy to execute and what the reasoner says of it."""

    catalogue_id: int | None
    scene: Scene
    steps: tuple                      # the 8 typed step values
    symbolic: str                     # "feasible" or "rejected"
    rank: int | None = None           # a feasible strategy's rank
    reasons: tuple[str, ...] = ()     # a rejected one's labels (the lifted value's, and any clash)
    changed_step: int | None = None   # a rejected one: the step whose rejected value it uses
    probability: float | None = None  # a feasible one's probability of success as ranked (None: no trial informs it)


@dataclass
class SimCheck:
    """One strategy executed in simulation, and whether physics agrees with the reasoner."""

    planned: PlannedCheck
    outcome: Outcome

    @property
    def agrees(self) -> bool:
        return self.outcome.success == (self.planned.symbolic == "feasible")

    def record(self) -> dict:
        """The check as JSON (the stable shape of ``manip simcheck --json``)."""
        outcome, planned = self.outcome, self.planned
        return {"id": planned.catalogue_id, "scene": planned.scene.scope(), "steps": [str(v) for v in planned.steps],
                "symbolic": planned.symbolic, "rank": planned.rank, "reasons": list(planned.reasons),
                "changed_step": planned.changed_step, "probability": planned.probability,
                "physics": {"verdict": outcome.final, "detail": outcome.detail, "expected": outcome.expected,
                            "delivered": outcome.success, "failed_step": outcome.failed_step,
                            "position": outcome.position,
                            "steps": [{"step": s.step, "value": s.value, "ok": s.ok, "detail": s.detail} for s in outcome.steps],
                            "simulated_seconds": outcome.simulated_seconds, "wall_seconds": outcome.wall_seconds},
                "agrees": self.agrees}


@dataclass(frozen=True)
class NotChecked:
    """A rejected value no check executes: unjudged (with why) or no strategy can use it."""

    catalogue_id: int
    scene: Scene
    step: int
    value: str
    labels: tuple[str, ...]
    why: str

    def record(self) -> dict:
        return {"id": self.catalogue_id, "scene": self.scene.scope(), "step": self.step, "value": self.value,
                "labels": list(self.labels), "why": self.why}


@dataclass
class AgreementReport:
    """Every check of a catalogue run, the rejections left unchecked, and the shares that agree."""

    set_name: str
    seed: int
    noisy: bool
    feasible: list[SimCheck] = field(default_factory=list)
    rejected: list[SimCheck] = field(default_factory=list)
    impossible_scenes: list[int] = field(default_factory=list)
    unjudged: list[NotChecked] = field(default_factory=list)
    unusable: list[NotChecked] = field(default_factory=list)

    @staticmethod
    def share(checks: list[SimCheck]) -> float | None:
        return sum(c.agrees for c in checks) / len(checks) if checks else None

    def disagreements(self) -> list[SimCheck]:
        return [c for c in self.feasible + self.rejected if not c.agrees]

    def by_label(self) -> dict[str, list[SimCheck]]:
        """The rejected checks of each label (a check counts for every label it tests)."""
        labels: dict[str, list[SimCheck]] = defaultdict(list)
        for check in self.rejected:
            for label in check.planned.reasons:
                labels[label].append(check)
        return dict(sorted(labels.items()))

    def reliability(self) -> Reliability:
        """The ranking's probability of success of each rank-1 strategy against whether physics
        delivered it (:mod:`sim_check.reliability`)."""
        return Reliability.of((c.planned.probability, c.outcome.success) for c in self.feasible)

    def unjudged_labels(self) -> dict[str, tuple[int, str]]:
        """Each unjudged label: how many rejections it left unchecked, and why."""
        counts: dict[str, list] = {}
        for item in self.unjudged:
            for label in item.labels:
                entry = counts.setdefault(label, [0, item.why])
                entry[0] += 1
        return {label: (count, why) for label, (count, why) in sorted(counts.items())}

    def record(self) -> dict:
        def summary(checks):
            return {"checked": len(checks), "agree": sum(c.agrees for c in checks), "share": self.share(checks)}

        return {"set": self.set_name, "seed": self.seed, "noisy": self.noisy,
                "feasible": summary(self.feasible), "rejected": summary(self.rejected),
                "by_label": {label: summary(checks) for label, checks in self.by_label().items()},
                "unjudged": {label: {"rejections": count, "why": why} for label, (count, why) in self.unjudged_labels().items()},
                "reliability": self.reliability().record(),
                "impossible_scenes": self.impossible_scenes,
                "not_checked": [item.record() for item in self.unjudged + self.unusable],
                "checks": [c.record() for c in self.feasible + self.rejected]}


def check_ranked(kb, reasoner, scene: Scene, store, tables, rank_number: int = 1, seed: int = 0, noisy: bool = False,
                 snapshots=None, plan=None) -> SimCheck:
    """Execute the scene's rank-``rank_number`` strategy in simulation."""
    plan = plan or plan_scene(reasoner, scene)
    chosen = rank_plan(reasoner, plan, store, tables)[rank_number - 1]
    planned = PlannedCheck(None, plan.scene, chosen.strategy.values(), "feasible", chosen.rank, probability=chosen.probability)
    return SimCheck(planned, simulate(kb, plan.scene, planned.steps, seed=seed, noisy=noisy, snapshots=snapshots))


def check_given(kb, scene: Scene, steps: tuple, feasible: bool, reasons: list[str],
                seed: int = 0, noisy: bool = False, snapshots=None) -> SimCheck:
    """Execute any 8 (typed) step values whose symbolic verdict is already known."""
    planned = PlannedCheck(None, scene, tuple(steps), "feasible" if feasible else "rejected", None, tuple(reasons))
    return SimCheck(planned, simulate(kb, scene, planned.steps, seed=seed, noisy=noisy, snapshots=snapshots))


def unjudged_reason(physics: dict, support_type: str, label: str, detail: tuple) -> str | None:
    """Why physics does not judge a rejection (``agreement.unjudged``), or None when it does.
    An entry may name a term the rejection's detail must hold and the support type it is for."""
    for entry in physics["agreement"]["unjudged"]:
        if entry["label"] != label or entry.get("support_type") not in (None, support_type):
            continue
        if entry.get("detail") and entry["detail"] not in {str(d) for d in detail}:
            continue
        return entry["why"]
    return None


def rejected_values(plan: Plan) -> dict[tuple[int, object], list]:
    """Each rejected (step, value) of a scene and its rejections; for an impossible scene,
    those of its impossible steps only (no other value can make it possible)."""
    found: dict[tuple[int, object], list] = {}
    for rejection in plan.rejections:
        if plan.impossible and rejection.step not in plan.impossible_steps:
            continue
        found.setdefault((rejection.step, rejection.value), []).append(rejection)
    return found


def plan_checks(kb, reasoner, set_name: str, store, tables, scene_ids: set[int] | None = None,
                progress=None, max_rejected: int | None = None, sample_seed: int = 0,
                pool: Pool | None = None, manipulator: str = "nexi") -> tuple[list[PlannedCheck], AgreementReport]:
    """Every check of the catalogue ``set_name`` (or of the scenes ``scene_ids``), in catalogue
    order, and the report they will fill (its impossible scenes and unchecked rejections
    already in); the scenes are planned here or in ``pool``, for ``manipulator``.
    ``progress(done, total, what)`` is told of each scene. With ``max_rejected``, each scene's
    rejected candidates are a seeded sample of at most that many."""
    catalogue = derive_catalogue(reasoner, set_name)
    report = AgreementReport(set_name, 0, False)
    entries = [e for e in catalogue.scenes if scene_ids is None or e.id in scene_ids]
    jobs = [(e.id, replace(e.scene, manipulator=manipulator), tables, store.executions(e.scene) if store is not None else {}, max_rejected, sample_seed)
            for e in entries]
    planned: list[PlannedCheck] = []
    done = [0]

    def finished(scene: _ScenePlan) -> None:
        planned.extend(scene.checks)
        report.unjudged.extend(scene.unjudged)
        report.unusable.extend(scene.unusable)
        if scene.impossible:
            report.impossible_scenes.append(scene.catalogue_id)
        done[0] += 1
        if progress:
            progress(done[0], len(entries), f"scene {scene.catalogue_id}: {'impossible' if scene.impossible else 'planned'}")

    (pool or Pool()).run(_plan_job, jobs, {"kb": kb, "reasoner": reasoner}, finished, with_reasoner=True)
    return planned, report


@dataclass(frozen=True)
class _ScenePlan:
    """One scene's checks and the rejections it leaves unchecked."""

    catalogue_id: int
    impossible: bool
    checks: tuple[PlannedCheck, ...]
    unjudged: tuple[NotChecked, ...]
    unusable: tuple[NotChecked, ...]


def _plan_job(state: dict, job: tuple) -> _ScenePlan:
    kb, reasoner = state["kb"], state["reasoner"]
    catalogue_id, scene, tables, executions, max_rejected, sample_seed = job
    physics = once(state, "physics", lambda: load_physics(kb.root))
    support = once(state, "support_types", lambda: {e.name: e.get("type") for e in kb.descriptors.supports}).get(scene.support)
    plan = plan_scene(reasoner, scene)
    checks: list[PlannedCheck] = []
    unjudged: list[NotChecked] = []
    unusable: list[NotChecked] = []
    if not plan.impossible:
        best = rank(reasoner, plan, tables, executions)[0]
        checks.append(PlannedCheck(catalogue_id, scene, best.strategy.values(), "feasible", best.rank, probability=best.probability))
    for (step, value), rejections in rejected_values(plan).items():
        labels = tuple(dict.fromkeys(r.reason.label for r in rejections))
        judged = [r.reason.label for r in rejections
                  if unjudged_reason(physics, support, r.reason.label, r.reason.detail) is None]
        if not judged:
            why = unjudged_reason(physics, support, labels[0], rejections[0].reason.detail)
            unjudged.append(NotChecked(catalogue_id, scene, step, str(value), labels, why))
            continue
        lifted, clashes = lifted_plan(reasoner, scene, step, value)
        if not lifted.strategies:
            unusable.append(NotChecked(catalogue_id, scene, step, str(value), labels,
                                       "no strategy can use it: another step has no option"))
            continue
        best = rank(reasoner, lifted, tables, executions)[0]
        reasons = tuple(dict.fromkeys(judged + [str(label) for label, _ in clashes[terms(best.strategy)]]))
        checks.append(PlannedCheck(catalogue_id, scene, best.strategy.values(), "rejected", None, reasons, step))
    rejected = [i for i, c in enumerate(checks) if c.symbolic == "rejected"]
    if max_rejected is not None and len(rejected) > max_rejected:
        # keyed by the scene itself, not its catalogue id: the same scene gets the same sample in
        # any catalogue it is part of (a shard of the benchmark, a family added to it)
        keep = set(random.Random(f"{sample_seed}:{sorted(scene.scope().items())}").sample(rejected, max_rejected))
        checks = [c for i, c in enumerate(checks) if c.symbolic == "feasible" or i in keep]
    return _ScenePlan(catalogue_id, plan.impossible, tuple(checks), tuple(unjudged), tuple(unusable))


def _execute(state: dict, job: tuple) -> SimCheck:
    planned, seed, noisy, render = job
    snapshots = None
    if render is not None:
        from .render import Snapshots

        what = "rank-1" if planned.symbolic == "feasible" else f"step-{planned.changed_step}-rejected-{_slug(planned.steps[planned.changed_step - 1])}"
        snapshots = Snapshots(render / f"scene-{planned.catalogue_id:02d}-{what}")
    return SimCheck(planned, simulate(state["kb"], planned.scene, planned.steps, seed=seed, noisy=noisy, snapshots=snapshots))


def _slug(value) -> str:
    return "".join(c if c.isalnum() else "-" for c in str(value)).strip("-")


def run_agreement(kb, reasoner, set_name: str, store, tables, seed: int = 0, noisy: bool = False,
                  scene_ids: set[int] | None = None, workers: Workers = HERE,
                  plan_progress=None, progress=None, render=None, max_rejected: int | None = None,
                  pool: Pool | None = None, manipulator: str = "nexi") -> AgreementReport:
    """Every check of the catalogue ``set_name`` (or of ``scene_ids``) planned and executed,
    here or on ``workers`` (or in ``pool``, an open :class:`Pool`); ``progress(done, total,
    what)`` is told of each check; ``render`` (a directory) gives each check a folder of
    pictures; ``max_rejected``: a seeded sample (``seed``) of at most that many rejected
    candidates per scene; ``manipulator``: who executes every scene."""
    with (nullcontext(pool) if pool is not None else Pool(workers)) as pool:  # one cluster plans and runs the checks
        planned, report = plan_checks(kb, reasoner, set_name, store, tables, scene_ids, plan_progress, max_rejected,
                                      seed, pool, manipulator)
        _run_checks(pool, kb, planned, report, seed, noisy, progress, render)
    return report


def _run_checks(pool: Pool, kb, planned: list[PlannedCheck], report: AgreementReport, seed: int, noisy: bool,
                progress, render) -> None:
    report.seed, report.noisy = seed, noisy
    done = []

    def finished(check: SimCheck) -> None:
        done.append(check)
        planned_check = check.planned
        (report.feasible if planned_check.symbolic == "feasible" else report.rejected).append(check)
        if progress:
            which = "rank 1" if planned_check.symbolic == "feasible" else f"step {planned_check.changed_step} rejected"
            progress(len(done), len(planned), f"scene {planned_check.catalogue_id}, {which}: {check.outcome.final}")

    pool.run(_execute, [(p, seed, noisy, render) for p in planned], {"kb": kb}, finished)
