"""The evaluation's report (issues 6 and 19): the analogues of the thesis's Figures 6-5 to 6-8
over one run or several seeded repeats, each figure as a count out of its total with a 95 %
interval and its spread over the repeats, beside the thesis's own (its counts reconstructed),
with Fisher's exact test; broken down by object and receiver; every scene with its rank-1
strategy and outcome; what the recorded attempts changed in the rankings; and where every
number came from (settings, catalogue, digests, version).

One source, two renderings: the report is a document (sections of text, tables, lists and
pictures) rendered by one Jinja2 template (``templates/report.j2``) in a Markdown dialect and an
HTML dialect (self-contained: the pictures embedded). The figures are computed from the runs'
stored attempts, so a resumed run reports every scene.
"""

from __future__ import annotations

import base64
import html
import json
import re
import subprocess
import warnings
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

from engine.catalogue import derive_catalogue
from engine.parser import version
from engine.ranking import kb_digest, network_tables, probability_text, rank, strategy_terms
from engine.strategies import plan as plan_scene
from engine.training import physics_digest
from engine.trials import Attempt

from .evaluation import SceneRun, load_run
from .intervals import Comparison, Proportion, Spread, p_words, percent, percent_interval, spread
from .reliability import BAND_HEAD, Reliability, band_rows, summary_words


@dataclass(frozen=True)
class Rates:
    """The thesis's four figures over a set of attempts (None where there is nothing to divide)."""

    attempts: int
    successes: int
    picked_up: int
    delivered_after_pick_up: int
    sensor_errors: int
    poor_strategies: int

    @property
    def overall(self) -> float | None:          # Figure 6-5
        return self.successes / self.attempts if self.attempts else None

    @property
    def pick_up(self) -> float | None:          # Figure 6-7
        return self.picked_up / self.attempts if self.attempts else None

    @property
    def delivery(self) -> float | None:         # Figure 6-8: of the objects picked up
        return self.delivered_after_pick_up / self.picked_up if self.picked_up else None

    @property
    def failures(self) -> int:
        return self.attempts - self.successes

    @property
    def sensor_share(self) -> float | None:     # Figure 6-6
        return self.sensor_errors / self.failures if self.failures else None

    @property
    def strategy_share(self) -> float | None:
        return self.poor_strategies / self.failures if self.failures else None

    def proportion(self, figure: "Figure") -> Proportion:
        """The figure's count out of its total over these attempts."""
        return Proportion(getattr(self, figure.count), getattr(self, figure.total))

    def record(self) -> dict:
        share = lambda v: None if v is None else round(v, 4)
        return {"attempts": self.attempts, "successes": self.successes, "picked_up": self.picked_up,
                "delivered_after_pick_up": self.delivered_after_pick_up, "sensor_errors": self.sensor_errors,
                "poor_strategies": self.poor_strategies, "overall_success": share(self.overall),
                "pick_up_success": share(self.pick_up), "delivery_success": share(self.delivery),
                "sensor_failures": share(self.sensor_share), "strategy_failures": share(self.strategy_share)}


def rates(attempts: list[Attempt]) -> Rates:
    """The figures over ``attempts``."""
    return Rates(len(attempts), sum(a.trial.outcome == "success" for a in attempts),
                 sum(bool(a.detail["picked_up"]) for a in attempts),
                 sum(bool(a.detail["picked_up"] and a.detail["delivered"]) for a in attempts),
                 sum(a.trial.failure_mode == "sensor_error" for a in attempts),
                 sum(a.trial.failure_mode == "poor_strategy" for a in attempts))


@dataclass(frozen=True)
class Slice:
    """A slice of a figure's pie: its label and colour, the :class:`Rates` field that counts it
    and the thesis's count for it (both None: the rest of the total)."""

    label: str
    colour: str
    field: str | None = None
    thesis: str | None = None


@dataclass(frozen=True)
class Figure:
    """One of the thesis's four figures: its name, the share it reports (the :class:`Rates`
    field ``count`` of ``total``, the total in ``counted`` words), the thesis's key for it, and
    its pie's slices, which together make up the total; ``heading`` names the figure as the
    thesis's caption does, ``title`` the share it reports."""

    key: str
    name: str
    heading: str
    title: str
    count: str
    total: str
    counted: str
    thesis: str
    slices: tuple[Slice, ...]

    def slice_counts(self, source: "Rates | dict") -> list[tuple[Slice, int]]:
        """Each slice with its count, the last the rest of the total; from :class:`Rates`, or
        from the thesis's counts (a dict)."""
        if isinstance(source, dict):
            counts = source["counts"]
            total = counts[self.thesis][1]
            named = [counts[s.thesis][0] for s in self.slices if s.thesis]
        else:
            total = getattr(source, self.total)
            named = [getattr(source, s.field) for s in self.slices if s.field]
        return list(zip(self.slices, [*named, total - sum(named)]))


FIGURES = (
    Figure("figure_6_5_overall", "Figure 6-5", "overall success", "overall success", "successes", "attempts", "attempts", "overall_success",
           (Slice("success", "#2e8b57", "successes", "overall_success"), Slice("failure", "#bbbbbb"))),
    Figure("figure_6_6_failure_modes", "Figure 6-6", "failure modes", "failures from perception", "sensor_errors", "failures", "failures",
           "sensor_failures", (Slice("perception", "#e8a33d", "sensor_errors", "sensor_failures"),
                               Slice("poor strategy", "#c0392b", "poor_strategies", "strategy_failures"),
                               Slice("no failure mode recorded", "#777777"))),
    Figure("figure_6_7_pick_up", "Figure 6-7", "pick-up success", "pick-up success", "picked_up", "attempts", "attempts", "pick_up_success",
           (Slice("picked up", "#3c78d8", "picked_up", "pick_up_success"), Slice("not picked up", "#bbbbbb"))),
    Figure("figure_6_8_delivery", "Figure 6-8", "delivery success", "delivery success", "delivered_after_pick_up", "picked_up",
           "attempts that picked the object up", "delivery_success",
           (Slice("delivered", "#2e8b57", "delivered_after_pick_up", "delivery_success"), Slice("not delivered", "#bbbbbb"))),
)


def breakdown(runs: list[SceneRun], by: str, keys: list[str] | None = None) -> dict[str, Rates]:
    """The figures per object or per receiver (``by``: a scene field), for every one of ``keys``
    (every object or receiver of the scene set: those with no attempt count nothing)."""
    keys = keys if keys is not None else sorted({getattr(run.scene, by) for run in runs if run.attempts})
    return {key: rates([a for run in runs if getattr(run.scene, by) == key for a in run.attempts]) for key in keys}


@dataclass
class Moved:
    """A strategy whose rank the run's recorded attempts changed."""

    scene: int
    steps: tuple[str, ...]
    before: int
    after: int
    why: str


@dataclass
class Report:
    """Everything the report shows: the runs' settings (one run, or the repeats), their scenes,
    the thesis's figures, what moved, the catalogue's earlier runs, and where it all came from."""

    settings: list[dict]
    runs: list[SceneRun]
    thesis: dict
    moved: list[Moved]
    history: list[dict]               # earlier runs in the catalogue: id, started, settings, figures
    provenance: dict = field(default_factory=dict)
    objects: list[str] = field(default_factory=list)     # every object and receiver of the scene set
    receivers: list[str] = field(default_factory=list)
    reliability: Reliability = field(default_factory=lambda: Reliability(()))   # the ranking's forecasts against the attempts

    def run_rates(self) -> list[Rates]:
        """Each run's figures, in run order."""
        return [rates([a for run in self.runs if run.run == s["run"] for a in run.attempts]) for s in self.settings]

    def pooled(self) -> Rates:
        return rates([a for run in self.runs for a in run.attempts])

    def compared(self) -> list[tuple["Figure", Comparison, Spread]]:
        """Per figure: the pooled proportion beside the thesis's (intervals, overlap, Fisher's
        exact test), and its spread over the runs."""
        pooled, per_run = self.pooled(), self.run_rates()
        return [(figure, Comparison(pooled.proportion(figure), Proportion(*self.thesis["counts"][figure.thesis])),
                 spread([r.proportion(figure) for r in per_run])) for figure in FIGURES]

    def comparisons(self) -> dict[str, dict]:
        """:meth:`compared` as JSON, by figure key."""
        return {figure.key: {**comparison.record(), "spread": values.record()} for figure, comparison, values in self.compared()}

    def scene_rows(self) -> list[dict]:
        """Every scene's row (:func:`scene_row`) with the repeat it belongs to."""
        repeat = {s["run"]: n for n, s in enumerate(self.settings, start=1)}
        return [{**scene_row(run), "repeat": repeat.get(run.run, 1)} for run in self.runs]

    def figures(self) -> dict:
        return {"overall": self.pooled().record(),
                "by_object": {k: v.record() for k, v in breakdown(self.runs, "object", self.objects or None).items()},
                "by_receiver": {k: v.record() for k, v in breakdown(self.runs, "receiver", self.receivers or None).items()}}

    def record(self) -> dict:
        """The report as JSON (``manip evaluate --json``): ``run`` is the first run's settings,
        ``runs`` every run's."""
        return {"run": self.settings[0], "runs": self.settings, "figures": self.figures(),
                "per_run": [r.record() for r in self.run_rates()], "comparison": self.comparisons(),
                "thesis": self.thesis, "provenance": self.provenance,
                "scenes": self.scene_rows(),
                "moved": [{"scene": m.scene, "steps": list(m.steps), "before": m.before, "after": m.after, "why": m.why}
                          for m in self.moved],
                "reliability": self.reliability.record(),
                "earlier_runs": self.history}


def scene_row(run: SceneRun) -> dict:
    """One scene of the table: its rank-1 strategy, attempts and how it ended."""
    first = run.attempts[0] if run.attempts else None
    last = run.attempts[-1] if run.attempts else None
    return {"id": run.id, "object": run.scene.object, "orientation": run.scene.orientation, "support": run.scene.support,
            "receiver": run.scene.receiver, "strategies": run.strategies, "result": run.result,
            "rank_1": list(first.trial.steps) if first else None, "attempts": len(run.attempts),
            "outcomes": [a.trial.outcome if a.trial.outcome == "success" else a.trial.failure_mode for a in run.attempts],
            "final": f"{last.detail['final']} - {last.detail['detail']}" if last else None}


def scene_runs(reasoner, store, settings) -> list[SceneRun]:
    """A run's scenes, in run order, with their plans and stored attempts; a scene with no
    attempt is impossible, or not run yet (an interrupted run)."""
    run_id = settings.run_id
    entries = {e.id: e.scene for e in derive_catalogue(reasoner, settings.set).scenes}
    stored: dict[int, list] = {}
    for scene_id, attempt in store.run_attempts(run_id):
        stored.setdefault(scene_id, []).append(attempt)
    runs = []
    for scene_id in settings.scenes:
        s = entries[scene_id]
        result = plan_scene(reasoner, s)
        attempts = stored.get(scene_id, [])
        if result.impossible:
            ended = "impossible"
        elif not attempts:
            ended = "not run"
        else:
            ended = attempts[-1].detail["next"]
            if ended in ("retry", "next_rank"):
                ended = "gave_up"
        runs.append(SceneRun(scene_id, result.scene, len(result.strategies), ended, attempts, result, run=run_id))
    return runs


def ranked_at_start(reasoner, tables: dict, histories: dict, runs: list[SceneRun]) -> dict[int, dict]:
    """Each executed scene's strategies (by their terms) ranked as the run ranked them when it
    started: with its networks and the scene's history then."""
    return {run.id: _ranked(reasoner, run, tables, histories.get(run.id, {})) for run in runs if run.attempts}


def _ranked(reasoner, run: SceneRun, tables: dict, executions: dict) -> dict:
    result = run.plan or plan_scene(reasoner, run.scene)
    return {strategy_terms(r.strategy): r for r in rank(reasoner, result, tables, executions)}


def forecasts(runs: list[SceneRun], started: dict[int, dict]) -> list[tuple[float | None, bool]]:
    """Each attempt's forecast and outcome (:mod:`sim_check.reliability`): the probability of
    success its strategy had when the run ranked it, and whether it delivered. A retry after a
    recalibration is left out: the same strategy, its placement bias cleared, is not the
    execution the forecast was made for."""
    return [(started[run.id][tuple(a.trial.steps)].probability, bool(a.detail["delivered"]))
            for run in runs for a in run.attempts if not a.detail.get("recalibrated")]


def moved_strategies(reasoner, store, started: dict[int, dict], runs: list[SceneRun]) -> list[Moved]:
    """The strategies of the run's scenes whose rank differs between the run's start
    (``started``: :func:`ranked_at_start`) and the catalogue as it is now (networks relearned,
    each scene's executions)."""
    after_tables = network_tables(reasoner, store)
    moved = []
    for run in runs:
        if not run.attempts:
            continue
        executions = store.executions(run.scene)
        before = started[run.id]
        after = _ranked(reasoner, run, after_tables, executions)
        watched = [tuple(a.trial.steps) for a in run.attempts]
        watched += [terms for terms in after if after[terms].rank == 1 or before[terms].rank == 1]
        for terms in dict.fromkeys(watched):
            then, now = before[terms], after[terms]
            if now.rank != then.rank:
                counts = executions.get(terms, {})
                tried = ", ".join(f"{counts[k]} {k.replace('_', ' ')}" for k in ("success", "poor_strategy", "sensor_error")
                                  if counts.get(k))
                why = f"probability of success {probability_text(then.probability)} → {probability_text(now.probability)}" \
                      + (f"; executed here: {tried}" if tried else "") + ("; unfit for the scene" if now.unfit else "")
                moved.append(Moved(run.id, terms, then.rank, now.rank, why))
    return moved


def provenance(reasoner, store, settings: list[dict]) -> dict:
    """Where the report's numbers came from: the runs' settings, the catalogue and its trials,
    the knowledge base's and the physics parameters' digests, the project's version and commit."""
    root = Path(reasoner.kb.root)
    return {"set": sorted({s["set"] for s in settings}), "seeds": [s["seed"] for s in settings],
            "noise_scales": sorted({s["noise"] for s in settings}), "max_attempts": sorted({s["max_attempts"] for s in settings}),
            "catalogue": {"path": str(store.path), "trials": store.count(),
                          "by_source": dict(sorted(Counter(t.source for t in store.trials()).items()))},
            "kb": str(root), "kb_sha256": kb_digest(reasoner), "physics_sha256": physics_digest(root),
            "version": version(), "git_commit": _git_commit(root)}


def _git_commit(root: Path) -> str | None:
    """The commit of the checkout ``root`` lies in (None outside one, or without git)."""
    try:
        done = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout.strip() if done.returncode == 0 and done.stdout.strip() else None


def settings_key(settings: dict) -> tuple:
    """What makes two runs comparable: the same scene set, number of scenes, noise and attempt limit."""
    return settings["set"], len(settings["scenes"]), settings["noise"], settings["max_attempts"]


def settings_words(settings: dict) -> str:
    """A run's settings in a few words (runs.png's legend, the provenance table)."""
    return (f"{settings['set']}, {len(settings['scenes'])} scenes, noise {_noise_words(settings['noise'])}, "
            f"at most {settings['max_attempts']} attempts")


def build_report(reasoner, store, run_ids: list[str] | str, thesis: dict) -> Report:
    """The report of one or more stored runs (the repeats of one ``manip evaluate``), with the
    catalogue's earlier runs for comparison."""
    run_ids = [run_ids] if isinstance(run_ids, str) else list(run_ids)
    runs, settings, moved, forecast = [], [], [], []
    for run_id in run_ids:
        run_settings, tables, histories = load_run(store, run_id)
        these = scene_runs(reasoner, store, run_settings)
        runs += these
        settings.append(run_settings.record())
        started = ranked_at_start(reasoner, tables, histories, these)
        moved += moved_strategies(reasoner, store, started, these)
        forecast += forecasts(these, started)
    history = []
    for other, started in store.runs():
        if other in run_ids:
            break
        attempts = [a for _, a in store.run_attempts(other)]
        parameters = store.run_parameters(other)
        history.append({"run": other, "started": started, "scenes": len(parameters["scenes"]),
                        "settings": {k: parameters[k] for k in ("set", "scenes", "seed", "noise", "max_attempts")},
                        "figures": rates(attempts).record()})
    sets = {s["set"] for s in settings}
    entries = [e.scene for name in sorted(sets) for e in derive_catalogue(reasoner, name).scenes]
    return Report(settings, runs, thesis, _unique(moved), history, provenance(reasoner, store, settings),
                  sorted({e.object for e in entries}), sorted({e.receiver for e in entries}), Reliability.of(forecast))


def _unique(moved: list[Moved]) -> list[Moved]:
    seen, kept = set(), []
    for m in moved:
        key = (m.scene, m.steps, m.before, m.after)
        if key not in seen:
            seen.add(key)
            kept.append(m)
    return kept


# --- the document -------------------------------------------------------------------------------

@dataclass
class Block:
    """A piece of the document: ``text`` (a paragraph; `code` spans in backticks), ``table``
    (``head`` and ``rows``), ``list`` (``items``) or ``image`` (``path`` and ``caption``)."""

    kind: str
    text: str = ""
    head: tuple = ()
    rows: list = field(default_factory=list)
    items: list = field(default_factory=list)
    path: Path | None = None
    caption: str = ""


@dataclass
class Section:
    title: str
    blocks: list[Block]
    level: int = 2


def write_report(report: Report, out: Path) -> list[Path]:
    """Write report.md, report.html, report.json and the PNG plots to ``out``; the paths."""
    out.mkdir(parents=True, exist_ok=True)
    figures = report.figures()
    pies = {figure.key: _pie_pair(out / f"{figure.key}.png", figure, report.pooled(), report.thesis) for figure in FIGURES}
    bars = {by: _bars(out / f"by_{by}.png", f"by {by}", figures[f"by_{by}"]) for by in ("object", "receiver")}
    runs_png = None
    every_run = [*report.history, *({"run": s["run"], "settings": s, "figures": r.record()}
                                    for s, r in zip(report.settings, report.run_rates()))]
    if len(every_run) > 1:
        runs_png = _runs(out / "runs.png", every_run)
    sections = document(report, figures, pies, bars, runs_png)
    (out / "report.json").write_text(json.dumps(report.record(), indent=2) + "\n")
    (out / "report.md").write_text(render(sections, "markdown"))
    (out / "report.html").write_text(render(sections, "html"))
    pictures = [*(path for path, _ in pies.values()), *(path for path, _ in bars.values())] + ([runs_png] if runs_png else [])
    return [out / "report.md", out / "report.html", out / "report.json", *pictures]


def _spread_words(spread_record: dict) -> str:
    if not spread_record["runs"]:
        return "-"
    if spread_record["runs"] == 1:
        return f"{percent(spread_record['mean'])} (one run)"
    return (f"mean {percent(spread_record['mean'])}, sd {percent(spread_record['sd'])}, "
            f"{percent(spread_record['min'])}-{percent(spread_record['max'])} over {spread_record['runs']} runs")


def comparison_rows(report: Report) -> list[tuple[str, ...]]:
    """The comparison table's rows (:data:`COMPARISON_HEAD`): per figure, the pooled share with
    its interval and counts, the spread over the runs, the thesis's, the overlap, Fisher's p."""
    rows = []
    for figure, comparison, values in report.compared():
        ours, theirs = comparison.simulation, comparison.thesis
        overlap = "-" if comparison.overlap is None else "yes" if comparison.overlap else "no"
        rows.append((f"{figure.title} ({figure.name})", f"{percent_interval(ours)}, {ours.count}/{ours.total} {figure.counted}",
                     _spread_words(values.record()), f"{percent_interval(theirs)}, {theirs.count}/{theirs.total}", overlap,
                     p_words(comparison.fisher_p)))
    return rows


BREAKDOWN_HEAD = ("", "attempts", "success", "pick-up", "delivery", "sensor errors", "poor strategies")
SCENE_HEAD = ("repeat", "scene", "object", "orientation", "support", "receiver", "strategies", "rank-1 strategy", "attempts",
              "result", "final state")
COMPARISON_HEAD = ("figure", "simulation, pooled (95 % interval)", "spread over the runs", "thesis (95 % interval)",
                   "intervals overlap", "Fisher's exact p")


def _breakdown_rows(table: dict) -> list[tuple]:
    return [(key, str(r["attempts"]) if r["attempts"] else "0 (no feasible scene drawn)", percent(r["overall_success"]),
             percent(r["pick_up_success"]), percent(r["delivery_success"]), str(r["sensor_errors"]),
             str(r["poor_strategies"])) for key, r in table.items()]


def _scene_cells(row: dict) -> tuple:
    strategy = " | ".join(row["rank_1"]) if row["rank_1"] else "-"
    attempts = ", ".join(row["outcomes"]) if row["outcomes"] else "-"
    return (str(row["repeat"]), str(row["id"]), row["object"], row["orientation"], row["support"], row["receiver"],
            str(row["strategies"]), strategy, attempts, row["result"], row["final"] or "-")


def _intro(report: Report) -> str:
    first, count = report.settings[0], len(report.settings)
    runs = (f"Run {first['run']}" if count == 1 else
            f"{count} seeded repeats (seeds {', '.join(str(s['seed']) for s in report.settings)}), each started from the same catalogue")
    scenes = sorted({len(s["scenes"]) for s in report.settings})
    return (f"{runs}: {'/'.join(map(str, scenes))} scenes of the {first['set']} set per run, perception noise "
            f"{_noise_words(first['noise'])}, at most {first['max_attempts']} attempts per scene. The thesis's figures are "
            f"from {report.thesis['trials']} trials on the real Nexi over {report.thesis['experiments']} experiments.")


def _noise_words(noise: float) -> str:
    return "off" if not noise else "as kb/sim/physics.yaml gives it" if noise == 1 else f"{noise:g} times kb/sim/physics.yaml's"


def _moved_block(report: Report) -> list[Block]:
    if not report.moved:
        return [Block("text", text="No strategy changed rank: the attempts recorded no poor strategy the networks or the "
                                   "scenes' histories did not already know.")]
    return [Block("text", text="Ranked again with the catalogue as the runs left it (networks relearned, each scene's executions):"),
            Block("list", items=[f"scene {m.scene}: `{' | '.join(m.steps)}` rank {m.before} → {m.after} ({m.why})"
                                 for m in report.moved])]


def _empty(counts: list[tuple[Slice, int]]) -> list[str]:
    return [s.label for s, n in counts if n == 0]


def document(report: Report, figures: dict, pies: dict, bars: dict, runs_png: Path | None) -> list[Section]:
    """The report's sections, rendered alike as Markdown and as HTML."""
    thesis, pooled = report.thesis, report.pooled()
    top = [Block("text", text=_intro(report)),
           Block("table", head=COMPARISON_HEAD, rows=comparison_rows(report)),
           Block("text", text="Each figure is a count out of its total: Figures 6-5 and 6-7 count attempts, Figure 6-6 the "
                              "failures, Figure 6-8 the attempts that picked the object up. The pooled share's interval is "
                              "Wilson's (95 %); the spread is over the runs that had a total; Fisher's exact test compares the "
                              "pooled counts with the thesis's. The thesis's counts are reconstructed from its printed "
                              "percentages (docs/decisions.md, \"The thesis's counts\"): 6-5 and 6-8 do not reconcile "
                              f"({thesis['counts']['overall_success'][0]} delivered overall, "
                              f"{thesis['counts']['delivery_success'][0]} delivered of those picked up).")]
    pictures = []
    for figure in FIGURES:
        path, empty = pies[figure.key]
        caption = (f"{figure.name}: {figure.heading}, of the {figure.counted} (simulation: "
                   f"{getattr(pooled, figure.total)}; thesis: {thesis['counts'][figure.thesis][1]})")
        if empty:
            caption += "; empty slices: " + "; ".join(empty)
        pictures.append(Block("image", path=path, caption=caption))
    sections = [Section("The thesis's experiment in simulation", top + pictures, level=1)]
    for by in ("object", "receiver"):
        table = figures[f"by_{by}"]
        path, missing = bars[by]
        caption = f"Success, pick-up and delivery by {by} (attempts in brackets)" + (
            f"; no feasible scene drawn: {', '.join(missing)}" if missing else "")
        sections.append(Section(f"By {by}", [Block("table", head=BREAKDOWN_HEAD, rows=_breakdown_rows(table)),
                                              Block("image", path=path, caption=caption)]))
    provenance_rows = [(str(n), s["run"], str(s["seed"]), settings_words(s)) for n, s in enumerate(report.settings, start=1)]
    p = report.provenance
    sections.append(Section("Where the numbers come from", [
        Block("table", head=("repeat", "run", "seed", "settings"), rows=provenance_rows),
        Block("list", items=[f"catalogue `{p['catalogue']['path']}`: {p['catalogue']['trials']} trials ("
                             + ", ".join(f"{n} {source}" for source, n in p["catalogue"]["by_source"].items()) + ")",
                             f"knowledge base `{p['kb']}`, digest `{p['kb_sha256'][:16]}`",
                             f"physics parameters `kb/sim/physics.yaml`, digest `{p['physics_sha256'][:16]}`",
                             f"manip {p['version']}" + (f", commit `{p['git_commit'][:12]}`" if p["git_commit"] else ""),
                             f"the thesis: {thesis['trials']} trials over {thesis['experiments']} experiments (chapter 6)"])]))
    sections.append(Section("Every scene", [Block("table", head=SCENE_HEAD,
                                                  rows=[_scene_cells(row) for row in report.scene_rows()])]))
    sections.append(Section("What the recorded attempts changed", _moved_block(report)))
    reliability = report.reliability.record()
    sections.append(Section("The ranking's probability of success against the attempts", [
        Block("text", text=summary_words(reliability) + ". Each attempt (a retry after recalibration left out) with the "
                           "probability of success its strategy had when the run ranked it (the networks' E[S]/2 over "
                           "the steps a trial informs): within each band of forecasts, the share physics delivered."),
        Block("table", head=BAND_HEAD, rows=band_rows(reliability))]))
    if runs_png is not None:
        blocks = [Block("image", path=runs_png, caption="The runs in this catalogue, one line per setting (runs of "
                                                        "different settings are never joined)")]
        if report.history:
            blocks.insert(0, Block("table", head=("run", "started", "settings", "attempts", "success", "pick-up", "delivery"),
                                   rows=[(h["run"], h["started"], settings_words(h["settings"]), str(h["figures"]["attempts"]),
                                          percent(h["figures"]["overall_success"]), percent(h["figures"]["pick_up_success"]),
                                          percent(h["figures"]["delivery_success"])) for h in report.history]))
        sections.append(Section("Earlier runs in this catalogue" if report.history else "The runs", blocks))
    return sections


# --- rendering: one template, two dialects -------------------------------------------------------

TEMPLATES = Path(__file__).parent / "templates"
_CODE = re.compile(r"`([^`]+)`")


def _inline_html(text: str) -> str:
    """Text as HTML: escaped, its `code` spans as <code>."""
    return _CODE.sub(lambda m: f"<code>{m[1]}</code>", html.escape(str(text)))


def _data_uri(path: Path) -> str:
    return "data:image/png;base64," + base64.b64encode(Path(path).read_bytes()).decode("ascii")


def render(sections: list[Section], dialect: str) -> str:
    """The document rendered by ``templates/report.j2`` in the ``markdown`` or ``html`` dialect."""
    from jinja2 import Environment, FileSystemLoader, StrictUndefined

    environment = Environment(loader=FileSystemLoader(TEMPLATES), undefined=StrictUndefined, keep_trailing_newline=True,
                              trim_blocks=True, lstrip_blocks=True, autoescape=False)
    environment.filters.update(inline_html=_inline_html, data_uri=_data_uri,
                               cell_md=lambda text: str(text).replace("|", "\\|"), name=lambda path: Path(path).name,
                               stem=lambda path: Path(path).stem)
    template = environment.get_template("report.j2")
    return template.render(sections=sections, dialect=f"{dialect}.j2", title="manip evaluate").lstrip("\n")


def _figure(width: float, height: float):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure as PlotFigure

    figure = PlotFigure(figsize=(width, height), dpi=100)
    FigureCanvasAgg(figure)
    return figure


def _pie_pair(path: Path, figure_spec: Figure, pooled: Rates, thesis: dict) -> tuple[Path, list[str]]:
    """A figure's simulated and thesis counts as two pies side by side, each titled with the total
    it divides and sliced into counts that make it up; the path, and the empty slices by side."""
    figure = _figure(8, 4)
    figure.suptitle(f"{figure_spec.name}: {figure_spec.heading}")
    sides = (("simulation", pooled), (f"thesis: Nexi", thesis))
    empty = []
    for index, (name, source) in enumerate(sides):
        axes = figure.add_subplot(1, 2, index + 1)
        counts = figure_spec.slice_counts(source)
        total = sum(n for _, n in counts)
        axes.set_title(f"{name}: {total} {figure_spec.counted}", fontsize=10)
        missing = [label for label in _empty(counts) if label != "no failure mode recorded"]
        if missing:
            empty.append(f"{name.split(':')[0]} 0 {', 0 '.join(missing)}")
        shown = [(s, n) for s, n in counts if n > 0]
        if not shown:
            axes.text(0.5, 0.5, f"no {figure_spec.counted}", ha="center", va="center")
            axes.axis("off")
            continue
        axes.pie([n for _, n in shown], labels=[f"{s.label} ({n})" for s, n in shown], colors=[s.colour for s, _ in shown],
                 autopct="%1.0f%%", startangle=90, counterclock=False)
    figure.savefig(path)
    return path, empty


def _bars(path: Path, title: str, table: dict) -> tuple[Path, list[str]]:
    """Success, pick-up and delivery per object or receiver, as grouped bars; every key of the
    table appears, one with no attempt marked "no feasible scene drawn". The path, and those keys."""
    figure = _figure(8, 4)
    axes = figure.add_subplot(1, 1, 1)
    keys = list(table)
    missing = [k for k in keys if not table[k]["attempts"]]
    for offset, (name, key, colour) in enumerate((("success", "overall_success", "#2e8b57"),
                                                  ("pick-up", "pick_up_success", "#3c78d8"),
                                                  ("delivery", "delivery_success", "#e8a33d"))):
        shown = [i for i, k in enumerate(keys) if table[k][key] is not None]
        axes.bar([i + (offset - 1) * 0.27 for i in shown], [100 * table[keys[i]][key] for i in shown], width=0.27,
                 label=name, color=colour)
    for i, k in enumerate(keys):
        if k in missing:
            axes.text(i, 4, "no feasible\nscene drawn", ha="center", va="bottom", fontsize=7, color="#666666")
    axes.set_xticks(range(len(keys)), [f"{k.replace('_', ' ')} ({table[k]['attempts']})" for k in keys], fontsize=8)
    axes.set_ylim(0, 125)
    axes.set_yticks(range(0, 101, 20))
    axes.set_ylabel("% of attempts (delivery: of those picked up)")
    axes.set_title(f"Simulated experiment {title} (attempts)")
    axes.legend(loc="upper center", ncols=3, frameon=False)
    figure.tight_layout()
    figure.savefig(path)
    return path, missing


def run_groups(runs: list[dict]) -> dict[tuple, list[int]]:
    """The runs (each with its ``settings``) grouped by :func:`settings_key`: the indices of each
    group's runs, oldest first, groups in the order their first run came."""
    groups: dict[tuple, list[int]] = {}
    for index, run in enumerate(runs):
        groups.setdefault(settings_key(run["settings"]), []).append(index)
    return groups


def _runs(path: Path, runs: list[dict]) -> Path:
    """The figures run after run in one catalogue, one line per setting: runs of different
    settings are never joined into one trend."""
    figure = _figure(9, 4.5)
    axes = figure.add_subplot(1, 1, 1)
    groups = run_groups(runs)
    styles = ("-", "--", ":", "-.")
    markers = ("o", "s", "^", "D", "v")
    for number, (key, members) in enumerate(groups.items()):
        words = settings_words(runs[members[0]]["settings"])
        for name, field_name, colour in (("success", "overall_success", "#2e8b57"), ("pick-up", "pick_up_success", "#3c78d8"),
                                         ("delivery", "delivery_success", "#e8a33d")):
            points = [(i + 1, runs[i]["figures"][field_name]) for i in members if runs[i]["figures"][field_name] is not None]
            axes.plot([x for x, _ in points], [100 * y for _, y in points], linestyle=styles[number % len(styles)],
                      marker=markers[number % len(markers)], color=colour, label=f"{name}: {words}")
    axes.set_xticks(range(1, len(runs) + 1), [f"{n}\n{r['run'][:6]}" for n, r in enumerate(runs, start=1)], fontsize=7)
    axes.set_ylim(0, 105)
    axes.set_xlabel("run in this catalogue, oldest first")
    axes.set_ylabel("%")
    axes.set_title("Runs in this catalogue, one line per setting")
    axes.legend(loc="best", fontsize=6)
    figure.tight_layout()
    figure.savefig(path)
    return path


def plot_generalisation(summary: dict, path: Path) -> Path:
    """The generalisation benchmark's agreement (``manip generalise`` summary) as three panels
    — rank 1, rejections, whole scenes — of bars for each source and family, each labelled with
    its counts, and the target as a dashed line."""
    rows = [(name, entry) for name, entry in summary["by_source"].items()] + list(summary["by_family"].items())
    colours = {"procedural": "#3c78d8", "intake": "#e8a33d"}
    figure = _figure(12, 4.5)
    figure.suptitle(f"Reasoner against physics: {summary['objects']} objects, {summary['scenes']} scenes "
                    f"(seed {summary['seed']})")
    for index, (key, title) in enumerate((("rank1", "rank-1 strategy delivers"), ("rejections", "rejected candidate fails"),
                                          ("scenes", "whole scene: impossible ⇔ none delivers"))):
        axes = figure.add_subplot(1, 3, index + 1)
        shown = [(name, entry[key]) for name, entry in rows if entry[key]["checked"]]
        values = [100 * cell["share"] for _, cell in shown]
        axes.bar(range(len(shown)), values, color=[colours[dict(rows)[name].get("source", name)] for name, _ in shown],
                 alpha=1.0)
        for position, (_, cell) in enumerate(shown):
            axes.text(position, 100 * cell["share"] + 2, f"{cell['agree']}/{cell['checked']}", ha="center", fontsize=7)
        axes.axvline(len(summary["by_source"]) - 0.5, color="#666666", linestyle=":", linewidth=1)  # sources | families
        if key in summary["targets"]:
            target = summary["targets"][key]["target"]
            axes.axhline(100 * target, color="#c0392b", linestyle="--", linewidth=1)
            axes.text(len(shown) - 0.5, 100 * target + 1, f"target {100 * target:.0f} %", color="#c0392b", ha="right", fontsize=8)
        axes.set_xticks(range(len(shown)), [name.replace("_", " ") for name, _ in shown], rotation=45, ha="right", fontsize=8)
        axes.set_ylim(0, 112)
        axes.set_yticks(range(0, 101, 20))
        axes.set_title(title, fontsize=10)
        if index == 0:
            axes.set_ylabel("% agreement (blue: procedural, orange: intake)")
    with warnings.catch_warnings():   # a panel of few or no bars (a small sample) leaves margins it cannot tighten: drawn as is
        warnings.filterwarnings("ignore", message="Tight layout not applied", category=UserWarning)
        figure.tight_layout()
    figure.savefig(path)
    return path
