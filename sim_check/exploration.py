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

Delivery trials (issue 13) play each Appendix A scene with each receiver: the configuration
and its approach with a receiver, as an experiment scene has one. Of the scene's feasible
strategies that approach from the training scene's direction, the fewest are executed, whole,
that try every value of the approach (step 1) and of the four delivery steps (5-8) at least
once, best-ranked first (so the pick-up they carry is the one the networks trust most). Each
executed strategy labels every one of those steps it reached: S = 2 for a step physics let
happen, 0 for the step it failed at (an object not delivered after the eighth step failed at
the release, step 7), and nothing for the steps after it.

Trials are planned in one process (they need the reasoner), run in ``workers`` processes
(they need only the knowledge base), and come back in plan order, so the catalogue gets the
same trials whatever the number of workers.
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass
from datetime import datetime, timezone

from engine.answers import Approach, Retract, read_maneuver_hands, read_step_analysis, read_training_labels
from engine.strategies import plan as plan_scene
from engine.catalogue import derive_catalogue
from engine.scenes import Scene
from engine.trials import UNTRIED, Trial

from .params import load_physics
from .workers import HERE, Workers, once, run_jobs

#: The steps a training trial executes: approach, extend, grasp, retract.
PICK_UP_STEPS = 4
#: The steps a delivery trial labels: the approach to the object and the delivery (the pick-up
#: trials label the extension, grasp and retraction).
DELIVERY_STEPS = (1, 5, 6, 7, 8)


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
        return _scored_step(plan.scene, plan.steps, plan.step, self.label, when, "simulation",
                            f"Appendix A scene {plan.scene_id}; trial {plan.number}; seed {plan.seed}")


def _scored_step(scene: Scene, values: tuple, step: int, label: Label, when: str, kind: str, where: str) -> Trial:
    """A simulated trial of one step: its value tried, the values it ran with in the note."""
    steps = [UNTRIED] * 8
    steps[step - 1] = str(values[step - 1])
    companions = ", ".join(str(v) for n, v in enumerate(values, start=1) if n != step)
    return Trial(scene, tuple(steps), "score", "simulation", score=label.score, time=when,
                 note=f"{kind}: {label.why}; with {companions}; {where}")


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
    training = once(state, "training", lambda: load_physics(kb.root)["training"])
    outcome = simulate_pick_up(kb, planned.scene, planned.steps, seed=planned.seed, noisy=True)
    return ExploredTrial(planned, label(outcome, training), outcome.failed_step, outcome.slip, outcome.turn,
                         outcome.simulated_seconds, outcome.wall_seconds)


def explore(kb, planned: list[PlannedTrial], workers: Workers = HERE, progress=None) -> list[ExploredTrial]:
    """Run the planned trials, here or on ``workers``; results in plan order.
    ``progress(done, total)`` is called as trials finish."""
    return _run_all(_run, kb, planned, workers, progress)


def _run_all(function, kb, planned: list, workers: Workers, progress) -> list:
    done = [0]

    def finished(_result) -> None:
        done[0] += 1
        if progress:
            progress(done[0], len(planned))

    return run_jobs(function, planned, {"kb": kb}, workers, finished)


def catalogue_trials(results: list[ExploredTrial], when: str | None = None) -> list[Trial]:
    """The labelled trials for the catalogue (unstable simulations are not knowledge: left out)."""
    when = when or datetime.now(timezone.utc).isoformat(timespec="seconds")
    return [result.trial(when) for result in results if result.label.score is not None]


# --- delivery: the whole strategy, with each receiver ------------------------------------------

@dataclass(frozen=True)
class PlannedDelivery:
    """One whole strategy to execute on an Appendix A scene played with a receiver."""

    index: int
    scene_id: int                   # the Appendix A scene: its configuration and approach
    scene: Scene                    # that configuration with the receiver
    steps: tuple                    # the 8 (typed) values
    number: int                     # 1 .. trials
    seed: int


@dataclass(frozen=True)
class ExploredDelivery:
    """A planned delivery and what physics did with it."""

    plan: PlannedDelivery
    final: str                      # sim_check.execute.verdict's outcome
    detail: str
    failed_step: int | None
    step_details: tuple[str, ...]
    simulated_seconds: float
    wall_seconds: float

    def labels(self) -> dict[int, Label]:
        """S of each delivery step the execution reached (none when the simulation became unstable)."""
        if self.final == "unstable":
            return {}
        labels = {}
        for step in DELIVERY_STEPS:
            if self.failed_step is not None and step > self.failed_step:
                break
            if step == self.failed_step:
                why = self.step_details[step - 1] if step <= len(self.step_details) else self.detail
                labels[step] = Label(0, f"step {step} failed: {why}")
            else:
                labels[step] = Label(2, f"step {step} done; the object {self.final} ({self.detail})")
        return labels

    def trials(self, when: str) -> list[Trial]:
        """One catalogued trial per labelled step, as a training trial has it (the other values
        are in the note)."""
        plan = self.plan
        where = f"Appendix A scene {plan.scene_id} to {plan.scene.receiver}; trial {plan.number}; seed {plan.seed}"
        return [_scored_step(plan.scene, plan.steps, step, label, when, "simulation, delivery", where)
                for step, label in self.labels().items()]


def covering_strategies(strategies: list) -> list:
    """The fewest strategies, taken in the order given, that between them try every value of the
    delivery steps at least once (greedy: a strategy is kept when it brings a value not yet tried)."""
    tried: set[tuple[int, str]] = set()
    kept = []
    for strategy in strategies:
        values = {(n, str(strategy.value(n).value)) for n in DELIVERY_STEPS}
        if values - tried:
            kept.append(strategy)
            tried |= values
    return kept


def plan_deliveries(reasoner, seed: int = 0, scene_ids: set[int] | None = None, order=None) -> list[PlannedDelivery]:
    """Every delivery trial, in catalogue order (Appendix A scene, receiver, strategy, trial).
    ``order(plan)`` gives the plan's strategies best first (default: the plan's own order)."""
    physics = load_physics(reasoner.kb.root)
    receivers = sorted({entry.scene.receiver for entry in derive_catalogue(reasoner, "experiment").scenes})
    planned: list[PlannedDelivery] = []
    for entry in derive_catalogue(reasoner, "training").scenes:
        if scene_ids is not None and entry.id not in scene_ids:
            continue
        for receiver in receivers:
            scene = Scene(entry.scene.object, entry.scene.orientation, entry.scene.support, receiver=receiver)
            result = plan_scene(reasoner, scene)
            strategies = order(result) if order else result.strategies
            approached = ([s for s in strategies if s.value(1).value == Approach(entry.scene.approach)]
                          # an object that looks the same from every side is approached from any direction
                          or [s for s in strategies if s.value(1).value == Approach("any")])
            for strategy in covering_strategies(approached):
                values = tuple(step.value for step in strategy.steps)
                terms = "|".join(map(str, values))
                for number in range(1, physics["training"]["trials"] + 1):
                    trial_seed = zlib.crc32(f"{seed}|delivery|{entry.id}|{receiver}|{terms}|{number}".encode())
                    planned.append(PlannedDelivery(len(planned), entry.id, scene, values, number, trial_seed))
    return planned


def _run_delivery(state: dict, planned: PlannedDelivery) -> ExploredDelivery:
    from .simulate import simulate

    outcome = simulate(state["kb"], planned.scene, planned.steps, seed=planned.seed, noisy=True)
    return ExploredDelivery(planned, outcome.final, outcome.detail, outcome.failed_step,
                            tuple(step.detail for step in outcome.steps), outcome.simulated_seconds, outcome.wall_seconds)


def explore_deliveries(kb, planned: list[PlannedDelivery], workers: Workers = HERE,
                       progress=None) -> list[ExploredDelivery]:
    """Run the planned deliveries (as :func:`explore` runs pick-ups); results in plan order."""
    return _run_all(_run_delivery, kb, planned, workers, progress)


def delivery_trials(results: list[ExploredDelivery], when: str | None = None) -> list[Trial]:
    """The labelled delivery trials for the catalogue."""
    when = when or datetime.now(timezone.utc).isoformat(timespec="seconds")
    return [trial for result in results for trial in result.trials(when)]
