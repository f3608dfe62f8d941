"""The experimenter's console (section 4.10.4, Figure 4-22): a seeded random scene, its rank-1
strategy, the inspector's verdict, the error-correction protocol, every attempt catalogued.

The two failure buttons of Figure 4-22 become the choices ``e`` (sensor error) and ``p``
(poor strategy); ``s`` is a success and ``q`` ends the session. Prompts and the protocol's
messages go to ``output``; verdicts are read from ``input`` a line at a time, so a test (or a
script) can drive the console through standard input.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TextIO


from .protocol import attempt_trial, run_protocol
from .ranking import network_tables, rank_plan, strategy_terms
from .reasoner import Reasoner
from .render import plan_table
from .scenes import Scene
from .strategies import plan, step_names
from .trials import TrialStore

CHOICES = {"s": "success", "success": "success", "e": "sensor-error", "sensor-error": "sensor-error",
           "p": "poor-strategy", "poor-strategy": "poor-strategy", "q": "quit", "quit": "quit"}


@dataclass
class SceneRecord:
    """What happened in one scene of a console session."""

    scene: Scene
    catalogue_id: int
    attempts: list[dict] = field(default_factory=list)
    result: str = "not tried"


def run_console(reasoner: Reasoner, store: TrialStore, set_name: str, entries: list,
                input: TextIO, output: TextIO, source: str = "experiment") -> list[SceneRecord]:
    """Run a console session over some scenes (catalogue entries) of the set ``set_name``."""
    records: list[SceneRecord] = []

    def say(text: str) -> None:
        print(text, file=output, flush=True)

    for entry in entries:
        s = entry.scene
        scene = s
        record = SceneRecord(scene, entry.id)
        records.append(record)
        say(f"\nscene {entry.id} of the {set_name} set: {s.object.replace('_', ' ')}, {s.orientation}, "
            f"on the {s.support.replace('_', ' ')}, to {s.factor}")
        result = plan(reasoner, scene)
        if result.impossible:
            record.result = "impossible"
            say("  impossible: no strategy to try (manip explain says why)")
            continue
        ranked = rank_plan(reasoner, result, store, network_tables(reasoner, store))
        names = step_names(reasoner, scene)
        def observe(current, retried) -> str:
            say(f"  try rank {current.rank}" + (" again after recalibration" if retried else "") + ":")
            for line in plan_table(current.strategy, names):
                say("  " + line)
            return _ask(input, output)

        def on_attempt(current, verdict, retried, move) -> None:
            store.record(attempt_trial(scene, current, verdict, source, note=f"console; {set_name} scene {entry.id}"))
            record.attempts.append({"rank": current.rank, "outcome": verdict, "steps": list(strategy_terms(current.strategy))})
            say(f"  recorded: {verdict}. {move.message}")

        ended = run_protocol(ranked, observe, on_attempt)
        if ended == "quit":
            record.result = record.result if record.attempts else "not tried"
            return records
        record.result = ended
    return records


def _ask(input: TextIO, output: TextIO) -> str:
    """The inspector's verdict; ``quit`` at the end of the input."""
    while True:
        print("  outcome? [s]uccess, [e] sensor error, [p] poor strategy, [q]uit: ", end="", file=output, flush=True)
        line = input.readline()
        if not input.isatty():  # a script's verdicts: echo them so the transcript reads right
            print(line.strip(), file=output)
        if not line:
            return "quit"
        choice = CHOICES.get(line.strip().lower())
        if choice:
            return choice
        print(f"  not a choice: {line.strip()!r}", file=output)
