"""Planning a scene: every feasible 8-step strategy (section 4.2), and the analysis of each
step's options that explains the rejected ones and the impossible scenes."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import clingo

from .answers import (STEP_NAMES, SUITS, Approach, Extend, Grasp, HandOver, Rejection, Release, Strategy, is_planning_scene, read_clashes, read_handoff, read_variants,
                      read_step_analysis, read_step_names, read_strategy, read_suited_supports, read_wordings, step_value,
                      to_python)
from .errors import KBError
from .reasoner import Reasoner
from .scenes import Scene


@dataclass
class Plan:
    """The feasible strategies of a scene, and why the other step values were rejected."""

    scene: Scene
    strategies: list[Strategy]
    options: dict[int, list]
    rejections: list[Rejection]
    impossible_steps: list[int] = field(default_factory=list)
    handoff: list[str] = field(default_factory=list)

    @property
    def impossible(self) -> bool:
        """No strategy can be executed (Scenario D)."""
        return not self.strategies


def resolve_scene(reasoner: Reasoner, obj: str, orientation: str, support: str, receiver: str,
                  manipulator: str = "nexi", human_attentive: bool = True) -> Scene:
    """A scene from command-line words: ``hang`` is the hanging support that suits the object."""
    if support == "hang":
        # read from the grounding the scene is planned in (its object and manipulator), not one of its own
        suited = read_suited_supports(reasoner.solve({"object": obj, "manipulator": manipulator}, reading=SUITS), obj)
        if not suited:
            raise KBError(f"no hanging support suits {obj!r}")
        support = suited[0]
    return Scene(obj, orientation, support, receiver=receiver, manipulator=manipulator, human_attentive=human_attentive)


def step_names(reasoner: Reasoner, scene: Scene) -> dict[int, str]:
    """The thesis's names of the 8 steps, from the scene's grounding (already there once it is planned)."""
    return read_step_names(reasoner.solve(scene.scope(), reading=STEP_NAMES))


def analyse(reasoner: Reasoner, scene: Scene):
    """Options, rejections, impossible steps and the social hand-off of a scene (one
    deterministic solve, the generator off)."""
    answer = reasoner.solve(scene.scope(), shown_only=True)
    if not is_planning_scene(answer):
        raise KBError(
            f"not a scene to plan: {scene.object} {scene.orientation} on {scene.support} to {scene.receiver} "
            f"by {scene.manipulator} (is the manipulator a manipulator and the receiver a receiver?)"
        )
    return (*read_step_analysis(answer), read_handoff(answer), read_variants(answer))


def plan(reasoner: Reasoner, scene: Scene) -> Plan:
    """Every feasible strategy of the scene, with the analysis of its step options."""
    options, rejections, impossible, handoff, variants = analyse(reasoner, scene)
    models = reasoner.enumerate(scene.scope()) if not impossible else []
    strategies = sorted((read_strategy(m) for m in models), key=_strategy_key)
    return Plan(scene, _with_variants(strategies, variants), options, rejections, impossible, handoff)


def terms(strategy: Strategy) -> tuple[str, ...]:
    """A strategy's 8 step values as terms (text)."""
    return tuple(str(value) for value in strategy.values())


def _with_variants(strategies: list[Strategy], variants: dict[tuple[int, str], Any]) -> list[Strategy]:
    """One strategy per group of strategies that differ only by known symmetries: the one with
    the canonical values, carrying the others as its variants. A strategy whose canonical
    counterpart is not feasible stays on its own."""
    def canonical(strategy: Strategy) -> tuple[str, ...]:
        return tuple(str(variants.get((step, term), term)) for step, term in enumerate(terms(strategy), start=1))

    feasible = {terms(s) for s in strategies}
    variant = {id(s): canonical(s) for s in strategies if canonical(s) != terms(s) and canonical(s) in feasible}
    of: dict[tuple[str, ...], list[Strategy]] = {}
    for strategy in strategies:
        if id(strategy) in variant:
            of.setdefault(variant[id(strategy)], []).append(strategy)
    return [replace(s, variants=tuple(of.get(terms(s), ()))) for s in strategies if id(s) not in variant]


def _strategy_key(strategy: Strategy) -> tuple:
    return tuple(step.text + str(step.value) for step in strategy.steps)


def step_record(step) -> dict:
    """A step of a strategy as JSON: ``step``, ``value`` (the thesis's wording) and details."""
    record = {"step": step.step, "value": step.text, "term": str(step.value)}
    value = step.value
    if isinstance(value, Grasp):
        record.update({"maneuver": value.maneuver, "grasp_target": str(value.target), "hands": value.hands})
    elif isinstance(value, Extend):
        record.update({"direction": value.direction, "hands": value.hands})
    elif isinstance(value, Release):
        record.update({"maneuver": value.maneuver, "release_mode": str(value.mode)})
        if isinstance(value.mode, HandOver):
            record["receiver_grasp"] = str(value.mode.grasp)
    elif isinstance(value, Approach):
        record.update({"direction": value.direction})
    return record


def strategy_record(strategy: Strategy) -> dict:
    """A strategy as JSON: its steps (the canonical values) and its variants' steps."""
    return {"steps": [step_record(step) for step in strategy.steps],
            "variants": [{"steps": [step_record(step) for step in variant.steps]} for variant in strategy.variants]}


@dataclass
class StrategyCheck:
    """How a strategy given by its steps fares in a scene (``manip explain --strategy``)."""

    steps: list[tuple[int, str, list, list[Rejection]]]  # step, words given, (typed) values meant, their rejections
    unknown: list[tuple[int, str]]                        # steps whose words name no candidate value
    feasible: bool
    clashes: list                                         # (label, detail) of the cross-step criteria broken


def check_strategy(reasoner: Reasoner, scene: Scene, given: list[str], option: str = "--strategy") -> StrategyCheck:
    """Check a strategy given as 8 step values (each the thesis's wording, e.g. ``Bimanual
    Smash``, or a term such as ``grasp(bimanual_power_grab,lateral(side),2)``); ``option`` names
    the command-line option they came from, for the message when they are not 8."""
    if len(given) != 8:
        raise KBError(f"{option} needs the 8 step values separated by '|', got {len(given)}")
    answer = reasoner.solve(scene.scope(), shown_only=True)
    options, rejections, _ = read_step_analysis(answer)
    candidates = read_wordings(answer)
    symbols = {(step, str(value)): value for step, worded in candidates.items() for values in worded.values() for value in values}
    steps, unknown, chosen = [], [], {}
    for number, words in enumerate(given, start=1):
        words = words.strip()
        meant = candidates.get(number, {}).get(words) or [v for (n, t), v in symbols.items() if n == number and t == words.replace(" ", "")]
        if not meant:
            unknown.append((number, words))
            continue
        chosen[number] = meant
        meant_text = {str(v) for v in meant}
        steps.append((number, words, [step_value(to_python(v)) for v in meant],
                      [r for r in rejections if r.step == number and str(r.value) in meant_text]))
    feasible, clashes = False, []
    all_rejected = any(len({str(r.value) for r in rs}) == len(vs) for _, _, vs, rs in steps)
    if not unknown and not all_rejected:
        live = {n: [v for v in vs if str(v) in {str(o) for o in options.get(n, [])}] for n, vs in chosen.items()}
        models = reasoner.check(scene.scope(), live)
        for model in models:
            found = read_clashes(model)
            if not found:
                feasible, clashes = True, []
                break
            if not clashes or len(found) < len(clashes):
                clashes = sorted(set(found), key=str)
    return StrategyCheck(steps, unknown, feasible, clashes)


def fewest_clashes(reasoner: Reasoner, scene: Scene) -> list:
    """For a scene with an option at every step and no strategy: the cross-step criteria that
    the combinations breaking the fewest of them break, each (label, detail) once."""
    models = reasoner.enumerate(scene.scope(), fewest_clashes=True)
    return sorted({clash for model in models for clash in read_clashes(model)}, key=str)


def lifted_plan(reasoner: Reasoner, scene: Scene, step: int, value) -> tuple[Plan, dict[tuple[str, ...], list]]:
    """The strategies of a scene that use ``value`` at ``step`` with its rejection lifted (and
    no other): what physics checks a rejection by. Every other step is consistent with it
    where it can be; where no strategy is, all those with the fewest clashes, and by each
    strategy's terms the clashes it has (none where the others fit)."""
    options, rejections, impossible, handoff, _ = analyse(reasoner, scene)
    lifted = (step, clingo.parse_term(str(value)))
    models = reasoner.enumerate(scene.scope(), lifted=lifted) or reasoner.enumerate(scene.scope(), lifted=lifted,
                                                                                    fewest_clashes=True)
    clashes: dict[tuple[str, ...], list] = {}
    strategies = []
    for model in models:
        strategy = read_strategy(model)
        strategies.append(strategy)
        clashes[terms(strategy)] = sorted(set(read_clashes(model)), key=str)
    strategies.sort(key=_strategy_key)
    return Plan(scene, strategies, options, rejections, impossible, handoff), clashes
