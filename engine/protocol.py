"""The error-correction protocol of section 4.10.4, shared by ``manip feedback``,
``manip console`` and the evaluation.

An observer labels each attempt. A sensor error means the robot recalibrates and retries the
same strategy; a second sensor error in a row is recorded as a sensor failure and no
alternative is tried. A poor strategy means the scene is reset and the strategy of the next
rank is tried; every failed strategy is recorded as unfit for the scene. Every attempt is a
trial in the catalogue.
"""

from __future__ import annotations

from dataclasses import dataclass

from .ranking import RankedStrategy, strategy_terms
from .scenes import Scene
from .trials import Trial

#: What an observer can report, as typed on the command line.
OUTCOMES = ("success", "sensor-error", "poor-strategy")


@dataclass(frozen=True)
class Next:
    """What the protocol does after an attempt."""

    action: str                      # "done", "retry", "next_rank", "sensor_failure", "exhausted"
    message: str
    strategy: RankedStrategy | None = None   # the one to try next (retry or next rank)


def attempt_trial(scene: Scene, strategy: RankedStrategy, outcome: str, source: str, note: str | None = None) -> Trial:
    """The catalogue record of one attempt."""
    if outcome not in OUTCOMES:
        raise ValueError(f"outcome must be one of {', '.join(OUTCOMES)}, got {outcome!r}")
    failure = None if outcome == "success" else outcome.replace("-", "_")
    return Trial(scene.catalogued(), strategy_terms(strategy.strategy),
                 "success" if outcome == "success" else "failure", source, failure_mode=failure, note=note)


def after(outcome: str, tried: RankedStrategy, ranked: list[RankedStrategy], retried: bool,
          failed: set[tuple[str, ...]]) -> Next:
    """The protocol's next move after ``tried`` ended with ``outcome``.

    ``retried``: this attempt was already the retry after a sensor error. ``failed``: the
    strategies that already failed as poor strategies in this run (never tried again)."""
    if outcome == "success":
        return Next("done", f"success with the rank-{tried.rank} strategy")
    if outcome == "sensor-error":
        if retried:
            return Next("sensor_failure", "a second sensor error: recorded as a sensor failure; no alternative is tried")
        return Next("retry", f"sensor error: recalibrate and retry the same strategy (rank {tried.rank})", tried)
    failed = failed | {strategy_terms(tried.strategy)}
    remaining = [r for r in ranked if r.rank > tried.rank and strategy_terms(r.strategy) not in failed]
    if not remaining:
        return Next("exhausted", f"poor strategy: no strategy is left to try after rank {tried.rank}")
    return Next("next_rank", f"poor strategy: reset the scene and try rank {remaining[0].rank}", remaining[0])


def run_protocol(ranked: list[RankedStrategy], observe, on_attempt, max_attempts: int | None = None) -> str:
    """Run the protocol in one scene from its rank-1 strategy. ``observe(strategy, retried)``
    gives each attempt's outcome (or ``"quit"``); ``on_attempt(strategy, outcome, retried,
    move)`` is told of each. Returns how the scene ended: ``done``, ``sensor_failure``,
    ``exhausted``, ``gave_up`` (``max_attempts`` reached) or ``quit``."""
    current, retried, failed, attempts = ranked[0], False, set(), 0
    while True:
        outcome = observe(current, retried)
        if outcome == "quit":
            return "quit"
        attempts += 1
        move = after(outcome, current, ranked, retried, failed)
        on_attempt(current, outcome, retried, move)
        if move.action == "next_rank":
            failed.add(strategy_terms(current.strategy))
        if move.strategy is None:
            return move.action
        if max_attempts is not None and attempts >= max_attempts:
            return "gave_up"
        retried = move.action == "retry"
        current = move.strategy


def retry_pending(executions: list[tuple[tuple[str, ...], str]], terms: tuple[str, ...]) -> bool:
    """Whether the latest attempts in a scene leave a sensor-error retry of ``terms`` open: the
    last attempt was an odd-numbered run of sensor errors of that strategy."""
    run = 0
    for steps, what in reversed(executions):
        if steps != terms or what != "sensor_error":
            break
        run += 1
    return run % 2 == 1
