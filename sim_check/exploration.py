"""Self-exploration (section 7.2.1, issue 5): the training of section 4.10.1 done in simulation.

Every step value the shipped label rules try on an Appendix A scene (``training_label`` in
``kb/training/labels.lp``: the extensions, the grasps the approach allows, the retractions) is
tried here in PyBullet, ``training.trials`` times with seeded perception noise, and labelled
by physics alone with the thesis's rule: S = 0 when the pick-up fails, 1 when it is possible
but unstable (the held part slips or turns in the hand), 2 when it succeeds with little
instability. A trial executes the first four steps, so the trained value needs companions
for the other three; they are the scene's own values of those steps with the same number
of hands, those the reasoner does not reject first (the trained value itself may be one it
rejects: physics judges it anyway).

Trials are planned in one process (they need the reasoner), run in ``workers`` processes
(they need only the knowledge base), and come back in plan order, so the catalogue gets the
same trials whatever the number of workers.
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass
from datetime import datetime, timezone

from engine.answers import Approach, Retract, read_maneuver_hands, read_step_analysis, read_training_labels
from engine.catalogue import derive_catalogue
from engine.scenes import Scene
from engine.trials import UNTRIED, Trial

from .params import load_physics
from .workers import Loader, run_jobs

#: The steps a training trial executes: approach, extend, grasp, retract.
PICK_UP_STEPS = 4


@dataclass(frozen=True)
class PlannedTrial:
    """One trial to run: the scene, the trained step and value, the four executed values."""

    index: int
    scene_id: int                   # the Appendix A scene's number in the training catalogue
    scene: Scene                    # a training scene: an approach direction, no receiver
    step: int
    value: object                   # the trained step's (typed) value
    steps: tuple                    # the executed values: approach, extension, grasp, retraction
    number: int                     # 1 .. trials
    seed: int
    authored: int                   # the label rules' S for this value (for comparison only)
    rule: str = ""                  # the label rule that gives it (a ruled-out value: and the criterion)


@dataclass(frozen=True)
class Label:
    """Physics's label of one trial."""

    score: int | None               # None: the simulation became unstable (no label)
    why: str


@dataclass(frozen=True)
class ExploredTrial:
    """A planned trial, what physics did, and its label."""

    plan: PlannedTrial
    label: Label
    failed_step: int | None
    slip: float
    turn: float
    simulated_seconds: float
    wall_seconds: float

    def trial(self, when: str) -> Trial:
        """The catalogue's trial: only the trained step's value, as a training trial has it."""
        plan = self.plan
        steps = [UNTRIED] * 8
        steps[plan.step - 1] = str(plan.value)
        companions = ", ".join(str(v) for n, v in enumerate(plan.steps, start=1) if n != plan.step)
        return Trial(plan.scene, tuple(steps),
                     "score", "simulation", score=self.label.score, time=when,
                     note=f"simulation: {self.label.why}; with {companions}; Appendix A scene {plan.scene_id}; "
                          f"trial {plan.number}; seed {plan.seed}")


def _hands(value, hands_of: dict[str, int]) -> int:
    """How many hands a step value uses: an extension and a grasp say; a retraction's
    maneuver has its count in the observations."""
    if isinstance(value, Retract):
        return hands_of.get(value.maneuver, 0)
    return value.hands


def plan_trials(reasoner, seed: int = 0, scene_ids: set[int] | None = None) -> list[PlannedTrial]:
    """Every trial of the self-exploration, in catalogue order (scene, step, value, trial)."""
    physics = load_physics(reasoner.kb.root)
    catalogue = derive_catalogue(reasoner, "training")
    planned: list[PlannedTrial] = []
    for entry in catalogue.scenes:
        if scene_ids is not None and entry.id not in scene_ids:
            continue
        scene = entry.scene
        answer = reasoner.solve(scene.scope())
        labels = read_training_labels(answer)
        rejections = read_step_analysis(answer)[1]
        rejected = {(r.step, r.value) for r in rejections}
        rejected_by = {}
        for r in sorted(rejections, key=lambda r: r.reason.label):
            rejected_by.setdefault((r.step, r.value), r.reason.label)
        hands_of = read_maneuver_hands(answer)
        by_step: dict[int, list] = {}
        for training in labels:
            by_step.setdefault(training.step, []).append(training.value)

        def companion(step: int, hands: int):
            same = [v for v in by_step.get(step, []) if _hands(v, hands_of) == hands]
            same.sort(key=lambda v: ((step, v) in rejected, str(v)))
            return same[0] if same else None

        for training in labels:
            step, value = training.step, training.value
            hands = _hands(value, hands_of)
            steps = [Approach(scene.approach)]
            for other in range(2, PICK_UP_STEPS + 1):
                steps.append(value if other == step else companion(other, hands))
            if None in steps:
                continue  # no value of another step with this many hands: nothing to execute it with
            for number in range(1, physics["training"]["trials"] + 1):
                trial_seed = zlib.crc32(f"{seed}|{entry.id}|{step}|{value}|{number}".encode())
                rule = training.label + (f" by {rejected_by[(step, value)]}" if (step, value) in rejected_by
                                         and training.label == "training(ruled_out)" else "")
                planned.append(PlannedTrial(len(planned), entry.id, scene, step, value, tuple(steps), number, trial_seed,
                                            training.score, rule))
    return planned


def label(pick_up, training: dict) -> Label:
    """The thesis's S (section 4.10.1) from what physics did."""
    if pick_up.unstable:
        return Label(None, f"the simulation became unstable ({pick_up.unstable})")
    if pick_up.failed_step is not None:
        return Label(0, f"step {pick_up.failed_step} failed: {pick_up.steps[pick_up.failed_step - 1].detail}")
    if not pick_up.held:
        return Label(0, "the object was not held after the retraction")
    if pick_up.slip > training["slip_distance"] or pick_up.turn > training["slip_angle"]:
        return Label(1, f"held, but it moved {pick_up.slip:.2f} in and turned {pick_up.turn:.1f} deg in the hand")
    return Label(2, f"held steadily (moved {pick_up.slip:.2f} in, turned {pick_up.turn:.1f} deg in the hand)")


# --- running, in this process or in workers ---------------------------------------------------

def _run(state: dict, planned: PlannedTrial) -> ExploredTrial:
    from .simulate import simulate_pick_up

    kb = state["kb"]
    training = state.setdefault("training", load_physics(kb.root)["training"])  # read once per process
    outcome = simulate_pick_up(kb, planned.scene, planned.steps, seed=planned.seed, noisy=True)
    return ExploredTrial(planned, label(outcome, training), outcome.failed_step, outcome.slip, outcome.turn,
                         outcome.simulated_seconds, outcome.wall_seconds)


def explore(kb, planned: list[PlannedTrial], workers: int = 1, loader: Loader | None = None, progress=None) -> list[ExploredTrial]:
    """Run the planned trials, in ``workers`` processes when more than one (``loader``: how each
    worker loads the knowledge base); results in plan order. ``progress(done, total)`` is
    called as trials finish."""
    done = []

    def finished(result: ExploredTrial) -> None:
        done.append(result)
        if progress:
            progress(len(done), len(planned))

    return run_jobs(_run, planned, {"kb": kb}, workers, loader, finished, chunksize=4)


def catalogue_trials(results: list[ExploredTrial], when: str | None = None) -> list[Trial]:
    """The labelled trials for the catalogue (unstable simulations are not knowledge: left out)."""
    when = when or datetime.now(timezone.utc).isoformat(timespec="seconds")
    return [result.trial(when) for result in results if result.label.score is not None]
