"""The thesis's experiment in simulation (chapter 6, issue 6): plan, rank, execute with
perception noise, and the error-correction protocol of section 4.10.4.

Each scene starts from its rank-1 strategy. An attempt that fails is run again without noise:
if the noise-free run delivers, the failure came from perception (a sensor error: the hands
are recalibrated — their placement bias cleared — and the same strategy is retried); if not,
the strategy is poor and the next rank is tried. Every attempt is a trial in the catalogue
(source ``experiment``) with what the simulation saw.

A run ranks every scene with the networks learned from the catalogue as it was when the run
started (kept with the run) and each scene's own execution history, so scenes are
independent: they run in any number of worker processes with the same results, and a scene's
attempts are stored in one transaction, so an interrupted run loses no recorded attempt and
``--resume`` runs only the scenes it has not stored.
"""

from __future__ import annotations

import json
import uuid
import zlib
from dataclasses import dataclass, field
from pathlib import Path

from engine.errors import KBError
from engine.protocol import attempt_trial, run_protocol
from engine.ranking import network_tables, rank, tables_from_json, tables_to_json
from engine.scenes import Scene
from engine.strategies import Plan, plan as plan_scene
from engine.trials import Attempt, TrialStore

from .params import load_evaluation
from .workers import HERE, Workers, run_jobs


@dataclass(frozen=True)
class RunSettings:
    """What a run does: its scenes (catalogue ids, in order), seed, perception noise (a scale of
    kb/sim/physics.yaml's: 0 off, 1 as given) and attempt limit."""

    run_id: str
    set: str
    scenes: tuple[int, ...]
    seed: int
    noise: float
    max_attempts: int

    def record(self) -> dict:
        return {"run": self.run_id, "set": self.set, "scenes": list(self.scenes), "seed": self.seed,
                "noise": self.noise, "max_attempts": self.max_attempts}


@dataclass
class SceneRun:
    """One scene of a run: how it ended and its attempts."""

    id: int
    scene: Scene
    strategies: int                   # feasible strategies; 0: impossible
    result: str                       # done, sensor_failure, exhausted, gave_up, impossible
    attempts: list[Attempt] = field(default_factory=list)
    plan: Plan | None = None          # the scene's plan, where the report has it at hand
    run: str = ""                     # the run it belongs to


class RunFolder:
    """``--out DIR``: where the report goes, and ``run.json``, which names the runs the folder
    holds (one, or the repeats of ``--repeats``: ``runs``; ``run``, the first), their catalogue,
    and whether they finished (what ``--resume`` reads)."""

    def __init__(self, out: Path):
        self.out = Path(out)
        self.file = self.out / "run.json"

    def _state(self) -> dict | None:
        if not self.file.exists():
            return None
        try:
            state = json.loads(self.file.read_text())
        except (OSError, ValueError) as error:
            raise KBError(f"{self.file}: not a run file of manip evaluate ({error})") from None
        if not isinstance(state, dict) or not isinstance(state.get("run"), str):
            raise KBError(f"{self.file}: not a run file of manip evaluate")
        return state

    def check_free(self) -> None:
        """Refuse to start a new run over an unfinished one."""
        state = self._state()
        if state is not None and not state.get("complete"):
            raise KBError(f"{self.out} holds the unfinished run {state['run']}: --resume continues it, or give another --out")

    def resumable(self, store: TrialStore) -> list[str]:
        """The ids of the unfinished (or finished) runs to continue, checked against ``store``."""
        state = self._state()
        if state is None:
            raise KBError(f"--resume: {self.file} does not exist: there is no run to continue there")
        if Path(state.get("db", "")).resolve() != store.path.resolve():
            raise KBError(f"--resume: run {state['run']} is stored in {state.get('db')}: give --db {state.get('db')}")
        runs = state.get("runs") or [state["run"]]
        missing = [run for run in runs if store.run_parameters(run) is None]
        if missing:
            raise KBError(f"--resume: {store.path} has no run {missing[0]!r}")
        return runs

    def record(self, run_ids: list[str], store: TrialStore, complete: bool) -> None:
        """Name the folder's runs, atomically (a kill leaves the old file or the new one)."""
        try:
            self.out.mkdir(parents=True, exist_ok=True)
            partial = self.file.with_name(self.file.name + ".partial")
            state = {"run": run_ids[0], "runs": list(run_ids), "db": str(store.path.resolve()), "complete": complete}
            partial.write_text(json.dumps(state, indent=2) + "\n")
            partial.replace(self.file)
        except OSError as error:
            raise KBError(f"--out: cannot write {self.file}: {error.strerror or error}") from None


def new_run(store: TrialStore, reasoner, set_name: str, scenes: list[tuple[int, Scene]], seed: int,
            noise: float = 1.0, progress=None) -> RunSettings:
    """Start a run: its settings, the networks as the catalogue has them now and each scene's
    execution history, stored with the run so a resumed run ranks as the first sitting did."""
    settings = RunSettings(uuid.uuid4().hex[:12], set_name, tuple(i for i, _ in scenes), seed, noise,
                           load_evaluation(reasoner.kb.root)["protocol"]["max_attempts"])
    tables = network_tables(reasoner, store, progress)
    histories = {str(i): [[list(terms), counts] for terms, counts in store.executions(scene).items()]
                 for i, scene in scenes}
    store.start_run(settings.run_id, {**settings.record(), "networks": tables_to_json(tables), "histories": histories})
    return settings


def load_run(store: TrialStore, run_id: str) -> tuple[RunSettings, dict, dict] | None:
    """A stored run's settings, networks and histories (None if the catalogue has no such run)."""
    data = store.run_parameters(run_id)
    if data is None:
        return None
    settings = RunSettings(data["run"], data["set"], tuple(data["scenes"]), data["seed"], data["noise"], data["max_attempts"])
    histories = {int(i): {tuple(terms): counts for terms, counts in rows} for i, rows in data["histories"].items()}
    return settings, tables_from_json(data["networks"]), histories


def attempt_seed(seed: int, scene_id: int, attempt: int) -> int:
    """The perception noise of one attempt: fixed by the run's seed, the scene and the attempt."""
    return zlib.crc32(f"{seed}|{scene_id}|{attempt}".encode())


def run_scene(kb, reasoner, settings: RunSettings, scene_id: int, scene: Scene, tables: dict, history: dict) -> SceneRun:
    """Plan, rank and execute one scene under the error-correction protocol."""
    from .simulate import simulate

    result = plan_scene(reasoner, scene)
    if result.impossible:
        return SceneRun(scene_id, result.scene, 0, "impossible", run=settings.run_id)
    ranked = rank(reasoner, result, tables, history)
    run = SceneRun(scene_id, result.scene, len(ranked), "", run=settings.run_id)
    noise_free: dict[tuple, object] = {}
    seen: list[tuple] = []

    def observe(current, retried) -> str:
        steps = current.strategy.values()
        seed = attempt_seed(settings.seed, scene_id, len(run.attempts) + 1)
        outcome = simulate(kb, result.scene, steps, seed=seed, noisy=settings.noise, recalibrated=retried)
        clean = None  # the same strategy without noise: did the failure come from perception?
        if not outcome.success:
            if settings.noise and steps not in noise_free:
                noise_free[steps] = simulate(kb, result.scene, steps)
            clean = noise_free[steps] if settings.noise else outcome
        verdict = "success" if outcome.success else "sensor-error" if clean.success else "poor-strategy"
        seen.append((outcome, clean, seed))
        return verdict

    def on_attempt(current, verdict, retried, move) -> None:
        outcome, clean, seed = seen[-1]
        number = len(run.attempts) + 1
        picked_up = len(outcome.steps) >= 4 and all(step.ok for step in outcome.steps[:4])
        detail = {"picked_up": picked_up, "delivered": outcome.success, "final": outcome.final, "detail": outcome.detail,
                  "failed_step": outcome.failed_step, "noise_free": None if clean is None else clean.final,
                  "recalibrated": retried, "seed": seed, "next": move.action,
                  "simulated_seconds": outcome.simulated_seconds}
        trial = attempt_trial(result.scene, current, verdict, "experiment",
                              note=f"manip evaluate run {settings.run_id}; {settings.set} scene {scene_id}; attempt {number}"
                                   + ("; retry after recalibration" if retried else ""))
        run.attempts.append(Attempt(trial, number, current.rank, detail))

    run.result = run_protocol(ranked, observe, on_attempt, settings.max_attempts)
    return run


# --- running the scenes, here or in worker processes -----------------------------------------

def _run_job(state: dict, job: tuple) -> SceneRun:
    return run_scene(state["kb"], state["reasoner"], *job)


@dataclass(frozen=True)
class Batch:
    """One run's scenes still to execute, and the networks and histories it ranks them by."""

    settings: RunSettings
    tables: dict
    histories: dict
    scenes: list[tuple[int, Scene]]


def run_batches(kb, reasoner, store: TrialStore, batches: list[Batch], workers: Workers = HERE,
                progress=None) -> list[SceneRun]:
    """Run the scenes of one or more runs (here or on ``workers``) and store each scene's attempts
    with its run as it finishes; ``progress(done, total, what)`` is told of each."""
    jobs = [(b.settings, i, scene, b.tables, b.histories.get(i, {})) for b in batches for i, scene in b.scenes]
    done: list[SceneRun] = []

    def finished(run: SceneRun) -> None:
        if run.attempts:
            store.record_attempts(run.run, run.id, run.attempts)
        done.append(run)
        if progress:
            progress(len(done), len(jobs), f"scene {run.id}: {run.result}")

    return run_jobs(_run_job, jobs, {"kb": kb, "reasoner": reasoner}, workers, finished, with_reasoner=True)


def stored_scenes(store: TrialStore, run_id: str) -> set[int]:
    """The scenes of a run whose attempts are stored (a scene's attempts land together)."""
    return {scene for scene, _ in store.run_attempts(run_id)}
