"""Trials checked against a knowledge base: each names a scene and step values it knows.

The catalogue's schema (engine/trials.py) keeps a trial well-formed; whether its object,
orientation, support, receiver or approach and its step values mean anything is the knowledge
base's to say. A trial that does not is refused at import (every bad row named, nothing
written), listed by ``manip trials check`` and removed by ``manip trials remove``; a catalogue
that holds one is named, with what to do, where the ranking would read it.
"""

from __future__ import annotations

from dataclasses import dataclass

from .answers import parse_step
from .descriptors import orientations_of
from .errors import KBError
from .kb import KnowledgeBase, display_path
from .scenes import OBJECT_APPROACHES   # a training trial's scene has one instead of a receiver
from .trials import UNTRIED, Trial

#: The functor of each step's values (kb/strategies/steps.lp).
STEP_KINDS = ("approach", "extend", "grasp", "retract", "approach", "extend", "release", "retract")
#: At most this many problems are spelt out in one message.
SHOWN = 20


@dataclass(frozen=True)
class Problem:
    """What is wrong with one trial: where it is (``FILE:LINE`` or ``trial ID``), the field."""

    where: str
    field: str
    message: str

    def line(self) -> str:
        return f"{self.where}: field '{self.field}': {self.message}"

    def record(self) -> dict:
        return {"where": self.where, "field": self.field, "message": self.message}


class TrialChecker:
    """The names and step values a knowledge base knows, to check trials against."""

    def __init__(self, kb: KnowledgeBase):
        geometry = kb.parameters["geometry"]
        self.orientations = {e.name: set(orientations_of(e.data, geometry)) for e in kb.descriptors.objects}
        self.supports = {e.name for e in kb.descriptors.supports}
        self.receivers = {e.name for e in kb.descriptors.agents if "receiver" in e.get("roles", [])}

    def problems(self, trial: Trial, where: str) -> list[Problem]:
        """Every field of ``trial`` the knowledge base does not know."""
        scene, found = trial.scene, []

        def unknown(field: str, what: str, value: str, known) -> None:
            found.append(Problem(where, field, f"unknown {what} {value!r} (known: {', '.join(sorted(known))})"))

        if scene.object not in self.orientations:
            unknown("object", "object", scene.object, self.orientations)
        elif scene.orientation not in self.orientations[scene.object]:
            unknown("orientation", f"orientation of {scene.object}", scene.orientation, self.orientations[scene.object])
        if scene.support not in self.supports:
            unknown("support", "support", scene.support, self.supports)
        if scene.training and scene.approach not in OBJECT_APPROACHES:
            unknown("factor", "approach of a training scene", scene.approach, OBJECT_APPROACHES)
        elif not scene.training and scene.receiver not in self.receivers:
            unknown("factor", "receiver", scene.receiver, self.receivers)
        for number, (text, kind) in enumerate(zip(trial.steps, STEP_KINDS), start=1):
            if text == UNTRIED:
                continue
            try:
                parse_step(text)
            except KBError as error:
                found.append(Problem(where, f"step{number}", str(error)))
                continue
            if not text.startswith(kind + "("):
                found.append(Problem(where, f"step{number}", f"step {number} takes a {kind}(...) value, got {text!r}"))
        return found


def check_trials(kb: KnowledgeBase, trials: list[tuple[str, Trial]]) -> list[Problem]:
    """The problems of some trials, each given with where it is."""
    checker = TrialChecker(kb)
    return [problem for where, trial in trials for problem in checker.problems(trial, where)]


def problems_message(problems: list[Problem], heading: str) -> str:
    """One message: the heading, then the problems (the first :data:`SHOWN` of them)."""
    lines = [heading] + [f"  {p.line()}" for p in problems[:SHOWN]]
    if len(problems) > SHOWN:
        lines.append(f"  ... and {len(problems) - SHOWN} more")
    return "\n".join(lines)


def catalogue_problems(kb: KnowledgeBase, store) -> list[Problem]:
    """The problems of every trial of a catalogue, each where ``trial ID``."""
    return check_trials(kb, [(f"trial {i}", t) for i, t in store.trials_by_id().items()])


def check_catalogue(kb: KnowledgeBase, store) -> None:
    """Refuse a catalogue holding trials the knowledge base does not know, naming it, the first
    of them and what to do (the ranking would otherwise fail on them for good)."""
    problems = catalogue_problems(kb, store)
    if problems:
        db = display_path(store.path)
        raise KBError(f"{db}: {len(problems)} problems in the trial catalogue for this knowledge base, the first: "
                      f"{problems[0].line()}; `manip trials check --db {db}` lists them and `manip trials remove "
                      f"--id IDS --db {db}` removes trials")
