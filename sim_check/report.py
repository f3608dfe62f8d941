"""The evaluation's report (issue 6): the analogues of the thesis's Figures 6-5 to 6-8 beside
the thesis's own figures, broken down by object and receiver, every scene with its rank-1
strategy and outcome, and what the recorded attempts changed in the rankings.

Written as Markdown and HTML with PNG plots (matplotlib, Agg: no display). The figures are
computed from the run's stored attempts, so a resumed run reports every scene.
"""

from __future__ import annotations

import html
import json
from dataclasses import dataclass
from pathlib import Path

from engine.catalogue import derive_catalogue
from engine.ranking import network_tables, probability_text, rank, strategy_terms
from engine.strategies import plan as plan_scene
from engine.trials import Attempt

from .evaluation import SceneRun, load_run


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


def breakdown(runs: list[SceneRun], by: str) -> dict[str, Rates]:
    """The figures per object or per receiver (``by``: a scene field)."""
    keys = sorted({getattr(run.scene, by) for run in runs if run.attempts})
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
    """Everything the report shows."""

    settings: dict
    runs: list[SceneRun]
    thesis: dict
    moved: list[Moved]
    history: list[dict]               # earlier runs in the catalogue: id, started, figures

    def figures(self) -> dict:
        return {"overall": rates([a for run in self.runs for a in run.attempts]).record(),
                "by_object": {k: v.record() for k, v in breakdown(self.runs, "object").items()},
                "by_receiver": {k: v.record() for k, v in breakdown(self.runs, "receiver").items()}}

    def record(self) -> dict:
        """The report as JSON (``manip evaluate --json``)."""
        return {"run": self.settings, "figures": self.figures(), "thesis": self.thesis,
                "scenes": [scene_row(run) for run in self.runs],
                "moved": [{"scene": m.scene, "steps": list(m.steps), "before": m.before, "after": m.after, "why": m.why}
                          for m in self.moved],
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
        runs.append(SceneRun(scene_id, result.scene, len(result.strategies), ended, attempts, result))
    return runs


def moved_strategies(reasoner, store, before_tables: dict, histories: dict, runs: list[SceneRun]) -> list[Moved]:
    """The strategies of the run's scenes whose rank differs between the run's start (its
    networks and histories) and the catalogue as it is now (networks relearned, each scene's
    executions)."""
    after_tables = network_tables(reasoner, store)
    moved = []
    for run in runs:
        if not run.attempts:
            continue
        result = run.plan or plan_scene(reasoner, run.scene)
        executions = store.executions(run.scene)
        before = {strategy_terms(r.strategy): r for r in rank(reasoner, result, before_tables, histories.get(run.id, {}))}
        after = {strategy_terms(r.strategy): r for r in rank(reasoner, result, after_tables, executions)}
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


def build_report(reasoner, store, run_id: str, thesis: dict) -> Report:
    """The report of a stored run, with the catalogue's earlier runs for comparison."""
    settings, tables, histories = load_run(store, run_id)
    runs = scene_runs(reasoner, store, settings)
    history = []
    for other, started in store.runs():
        if other == run_id:
            break
        attempts = [a for _, a in store.run_attempts(other)]
        figures = rates(attempts).record()
        history.append({"run": other, "started": started, "scenes": len(store.run_parameters(other)["scenes"]),
                        "figures": figures})
    return Report(settings.record(), runs, thesis, moved_strategies(reasoner, store, tables, histories, runs), history)


# --- the files ----------------------------------------------------------------------------------

FIGURES = (("figure_6_5_overall", "Figure 6-5: overall success", "overall_success"),
           ("figure_6_6_failure_modes", "Figure 6-6: failure modes", None),
           ("figure_6_7_pick_up", "Figure 6-7: pick-up success", "pick_up_success"),
           ("figure_6_8_delivery", "Figure 6-8: delivery success", "delivery_success"))


def write_report(report: Report, out: Path) -> list[Path]:
    """Write report.md, report.html, report.json and the PNG plots to ``out``; the paths."""
    out.mkdir(parents=True, exist_ok=True)
    figures = report.figures()
    pictures = [_pie_pair(out / f"{name}.png", title, figures["overall"], report.thesis, key) for name, title, key in FIGURES]
    pictures.append(_bars(out / "by_object.png", "by object", figures["by_object"]))
    pictures.append(_bars(out / "by_receiver.png", "by receiver", figures["by_receiver"]))
    if report.history:
        pictures.append(_runs(out / "runs.png", [*report.history, {"run": report.settings["run"], "figures": figures["overall"]}]))
    (out / "report.json").write_text(json.dumps(report.record(), indent=2) + "\n")
    (out / "report.md").write_text(_markdown(report, figures, pictures))
    (out / "report.html").write_text(_html(report, figures, pictures))
    return [out / "report.md", out / "report.html", out / "report.json", *pictures]


def _percent(value) -> str:
    return "-" if value is None else f"{100 * value:.0f} %"


def _summary_rows(figures: dict, thesis: dict) -> list[tuple[str, str, str]]:
    overall = figures["overall"]
    return [("overall success (Figure 6-5)", _percent(overall["overall_success"]), _percent(thesis["overall_success"])),
            ("pick-up success (Figure 6-7)", _percent(overall["pick_up_success"]), _percent(thesis["pick_up_success"])),
            ("delivery success, of those picked up (Figure 6-8)", _percent(overall["delivery_success"]),
             _percent(thesis["delivery_success"])),
            ("failures from perception (Figure 6-6)", _percent(overall["sensor_failures"]), _percent(thesis["sensor_failures"])),
            ("failures from a poor strategy (Figure 6-6)", _percent(overall["strategy_failures"]),
             _percent(thesis["strategy_failures"])),
            ("attempts", str(overall["attempts"]), str(thesis["trials"]))]


def _breakdown_rows(table: dict) -> list[tuple]:
    return [(key, str(r["attempts"]), _percent(r["overall_success"]), _percent(r["pick_up_success"]),
             _percent(r["delivery_success"]), str(r["sensor_errors"]), str(r["poor_strategies"])) for key, r in table.items()]


BREAKDOWN_HEAD = ("", "attempts", "success", "pick-up", "delivery", "sensor errors", "poor strategies")
SCENE_HEAD = ("scene", "object", "orientation", "support", "receiver", "strategies", "rank-1 strategy", "attempts", "result", "final state")


def _scene_cells(run: SceneRun) -> tuple:
    row = scene_row(run)
    strategy = " | ".join(row["rank_1"]) if row["rank_1"] else "-"
    attempts = ", ".join(row["outcomes"]) if row["outcomes"] else "-"
    return (str(row["id"]), row["object"], row["orientation"], row["support"], row["receiver"], str(row["strategies"]),
            strategy, attempts, row["result"], row["final"] or "-")


def _intro(report: Report) -> str:
    s = report.settings
    return (f"Run {s['run']}: {len(s['scenes'])} scenes of the {s['set']} set, seed {s['seed']}, perception noise "
            f"{_noise_words(s['noise'])}, at most {s['max_attempts']} attempts per scene. The thesis's figures are "
            f"from {report.thesis['trials']} trials on the real Nexi over {report.thesis['experiments']} experiments.")


def _noise_words(noise: float) -> str:
    return "off" if not noise else "as kb/sim/physics.yaml gives it" if noise == 1 else f"{noise:g} times kb/sim/physics.yaml's"


def _markdown(report: Report, figures: dict, pictures: list[Path]) -> str:
    def table(head, rows) -> list[str]:
        return ["| " + " | ".join(head) + " |", "|" + "---|" * len(head),
                *("| " + " | ".join(cell.replace("|", "\\|") for cell in row) + " |" for row in rows)]

    lines = ["# The thesis's experiment in simulation", "", _intro(report), "",
             *table(("figure", "simulation", "thesis"), _summary_rows(figures, report.thesis)), ""]
    lines += [f"![{p.stem}]({p.name})" for p in pictures] + [""]
    lines += ["## By object", "", *table(BREAKDOWN_HEAD, _breakdown_rows(figures["by_object"])), "",
              "## By receiver", "", *table(BREAKDOWN_HEAD, _breakdown_rows(figures["by_receiver"])), "",
              "## Every scene", "", *table(SCENE_HEAD, [_scene_cells(run) for run in report.runs]), "",
              "## What the recorded attempts changed", "", *_moved_lines(report), ""]
    if report.history:
        lines += ["## Earlier runs in this catalogue", "",
                  *table(("run", "started", "scenes", "attempts", "success", "pick-up", "delivery"),
                         [(h["run"], h["started"], str(h["scenes"]), str(h["figures"]["attempts"]),
                           _percent(h["figures"]["overall_success"]), _percent(h["figures"]["pick_up_success"]),
                           _percent(h["figures"]["delivery_success"])) for h in report.history]), ""]
    return "\n".join(lines)


def _moved_lines(report: Report) -> list[str]:
    if not report.moved:
        return ["No strategy changed rank: the attempts recorded no poor strategy the networks or the scenes' "
                "histories did not already know."]
    return ["Ranked again with the catalogue as the run left it (networks relearned, each scene's executions):", "",
            *(f"- scene {m.scene}: `{' | '.join(m.steps)}` rank {m.before} → {m.after} ({m.why})" for m in report.moved)]


def _html(report: Report, figures: dict, pictures: list[Path]) -> str:
    def table(head, rows) -> str:
        cells = "".join(f"<th>{html.escape(h)}</th>" for h in head)
        body = "".join("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in row) + "</tr>" for row in rows)
        return f"<table><tr>{cells}</tr>{body}</table>"

    moved = "".join(f"<li>{html.escape(line[2:])}</li>" for line in _moved_lines(report) if line.startswith("- "))
    moved = f"<ul>{moved}</ul>" if moved else f"<p>{html.escape(_moved_lines(report)[0])}</p>"
    images = "".join(f'<img src="{p.name}" alt="{p.stem}">' for p in pictures)
    return ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>manip evaluate</title><style>"
            "body{font-family:sans-serif;margin:2em}table{border-collapse:collapse;margin:1em 0}"
            "td,th{border:1px solid #bbb;padding:3px 6px;font-size:90%}img{width:420px;margin:4px}</style></head><body>"
            f"<h1>The thesis's experiment in simulation</h1><p>{html.escape(_intro(report))}</p>"
            + table(("figure", "simulation", "thesis"), _summary_rows(figures, report.thesis)) + images
            + "<h2>By object</h2>" + table(BREAKDOWN_HEAD, _breakdown_rows(figures["by_object"]))
            + "<h2>By receiver</h2>" + table(BREAKDOWN_HEAD, _breakdown_rows(figures["by_receiver"]))
            + "<h2>Every scene</h2>" + table(SCENE_HEAD, [_scene_cells(run) for run in report.runs])
            + "<h2>What the recorded attempts changed</h2>" + moved + "</body></html>\n")


def _figure(width: float, height: float):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(figsize=(width, height), dpi=100)
    FigureCanvasAgg(figure)
    return figure


def _pie_pair(path: Path, title: str, overall: dict, thesis: dict, key: str | None) -> Path:
    """A figure's simulated and thesis values as two pies side by side."""
    figure = _figure(8, 4)
    figure.suptitle(title)
    sides = ((f"simulation ({overall['attempts']} attempts)", overall), (f"thesis: Nexi ({thesis['trials']} trials)", thesis))
    for index, (name, source) in enumerate(sides):
        axes = figure.add_subplot(1, 2, index + 1)
        if key is None:
            share = source["sensor_failures"]
            slices = [(share, "perception", "#e8a33d"), (None if share is None else 1 - share, "poor strategy", "#c0392b")]
        else:
            share = source[key]
            slices = [(share, "success", "#2e8b57"), (None if share is None else 1 - share, "failure", "#bbbbbb")]
        if share is None:
            axes.text(0.5, 0.5, "no failures" if key is None else "nothing to count", ha="center", va="center")
            axes.axis("off")
        else:
            shown = [(v, label, colour) for v, label, colour in slices if v > 0]  # no label on an empty slice
            axes.pie([v for v, _, _ in shown], labels=[label for _, label, _ in shown], colors=[c for _, _, c in shown],
                     autopct="%1.0f%%", startangle=90, counterclock=False)
        axes.set_title(name)
    figure.savefig(path)
    return path


def _bars(path: Path, title: str, table: dict) -> Path:
    """Success, pick-up and delivery per object or receiver, as grouped bars."""
    figure = _figure(8, 4)
    axes = figure.add_subplot(1, 1, 1)
    keys = list(table)
    for offset, (name, field, colour) in enumerate((("success", "overall_success", "#2e8b57"),
                                                    ("pick-up", "pick_up_success", "#3c78d8"),
                                                    ("delivery", "delivery_success", "#e8a33d"))):
        values = [100 * (table[k][field] or 0) for k in keys]
        axes.bar([i + (offset - 1) * 0.27 for i in range(len(keys))], values, width=0.27, label=name, color=colour)
    axes.set_xticks(range(len(keys)), [f"{k.replace('_', ' ')} ({table[k]['attempts']})" for k in keys])
    axes.set_ylim(0, 125)
    axes.set_yticks(range(0, 101, 20))
    axes.set_ylabel("% of attempts (delivery: of those picked up)")
    axes.set_title(f"Simulated experiment {title} (attempts)")
    axes.legend(loc="upper center", ncols=3, frameon=False)
    figure.tight_layout()
    figure.savefig(path)
    return path


def _runs(path: Path, runs: list[dict]) -> Path:
    """The four figures run after run in one catalogue: what the recorded attempts taught."""
    figure = _figure(8, 4)
    axes = figure.add_subplot(1, 1, 1)
    numbers = list(range(1, len(runs) + 1))
    for name, field, colour in (("success", "overall_success", "#2e8b57"), ("pick-up", "pick_up_success", "#3c78d8"),
                                ("delivery", "delivery_success", "#e8a33d")):
        axes.plot(numbers, [100 * (r["figures"][field] or 0) for r in runs], marker="o", label=name, color=colour)
    axes.set_xticks(numbers, [f"{n}\n{r['run'][:6]}" for n, r in zip(numbers, runs)])
    axes.set_ylim(0, 105)
    axes.set_xlabel("run in this catalogue (this one last)")
    axes.set_ylabel("%")
    axes.set_title("Runs in this catalogue")
    axes.legend(loc="best")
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
    figure.tight_layout()
    figure.savefig(path)
    return path
