"""Issue 19: the experiment report as a reviewer would accept it — intervals and tests on known
counts, the thesis's reconstructed counts, pies whose slices make up what their titles count,
runs grouped by their settings, repeated seeded runs, provenance, and one source for the
Markdown and the (valid, self-contained) HTML."""

from __future__ import annotations

import hashlib
import json
import math
import re
from html.parser import HTMLParser
from pathlib import Path

import pytest
import yaml

from conftest import KB
from sim_check.intervals import Comparison, Proportion, spread
from sim_check.report import FIGURES, Rates, run_groups

pytestmark = pytest.mark.xdist_group("report")   # one worker computes its two seeded repeats once (make test: --dist loadgroup)


def _wilson(count: int, total: int, z: float = 1.959963984540054) -> tuple[float, float]:
    """Wilson's score interval, from its formula."""
    share = count / total
    centre = (share + z * z / (2 * total)) / (1 + z * z / total)
    half = z * math.sqrt(share * (1 - share) / total + z * z / (4 * total * total)) / (1 + z * z / total)
    return centre - half, centre + half


def _fisher(a: int, n: int, b: int, m: int) -> float:
    """Fisher's exact two-sided p for a/n against b/m: the hypergeometric tables no likelier than the one seen."""
    successes = a + b
    def p(x):
        return math.comb(n, x) * math.comb(m, successes - x) / math.comb(n + m, successes)
    seen = p(a)
    return sum(p(x) for x in range(max(0, successes - m), min(n, successes) + 1) if p(x) <= seen * (1 + 1e-7))


@pytest.mark.parametrize("count, total", [(36, 82), (0, 5), (5, 5), (1, 2), (39, 44)])
def test_the_interval_is_wilsons(count, total):
    low, high = Proportion(count, total).interval()
    assert (low, high) == pytest.approx(_wilson(count, total), abs=1e-9)
    assert 0 <= low <= count / total <= high <= 1
    assert Proportion(0, 0).interval() is None and Proportion(0, 0).share is None


@pytest.mark.parametrize("ours, theirs", [((8, 10), (36, 82)), ((2, 12), (36, 82)), ((3, 3), (39, 44))])
def test_fishers_exact_test_and_the_overlap(ours, theirs):
    compared = Comparison(Proportion(*ours), Proportion(*theirs))
    assert compared.fisher_p == pytest.approx(_fisher(ours[0], ours[1], theirs[0], theirs[1]), rel=1e-9)
    (a, b), (c, d) = compared.simulation.interval(), compared.thesis.interval()
    assert compared.overlap == (a <= d and c <= b)
    assert Comparison(Proportion(0, 0), Proportion(*theirs)).fisher_p is None


def test_the_spread_over_runs_leaves_out_runs_with_nothing_to_divide():
    values = spread([Proportion(1, 2), Proportion(0, 0), Proportion(3, 4), Proportion(1, 4)])
    assert values.values == (0.5, 0.75, 0.25) and values.mean == pytest.approx(0.5) and values.sd == pytest.approx(0.25)
    record = values.record()
    assert record["runs"] == 3 and record["min"] == 0.25 and record["max"] == 0.75


def test_the_thesis_counts_round_to_its_printed_figures_and_make_up_their_totals():
    thesis = yaml.safe_load((KB / "sim" / "evaluation.yaml").read_text())["thesis"]
    counts = thesis["counts"]
    for name, (count, total) in counts.items():
        assert round(100 * count / total) == round(100 * thesis[name]), name
    assert counts["overall_success"][1] == counts["pick_up_success"][1] == thesis["trials"] == 82
    failures = thesis["trials"] - counts["overall_success"][0]
    assert counts["sensor_failures"][1] == failures and counts["sensor_failures"][0] + counts["strategy_failures"][0] == failures
    assert counts["delivery_success"][1] == counts["pick_up_success"][0]


def test_counts_that_do_not_round_to_the_printed_figure_are_refused(run, kb_copy):
    path = kb_copy / "sim" / "evaluation.yaml"
    data = yaml.safe_load(path.read_text())
    data["thesis"]["counts"]["overall_success"] = [40, 82]
    path.write_text(yaml.safe_dump(data))
    code, _, err = run("evaluate", "--kb", kb_copy, "--scenes", "10")
    assert code == 2 and "evaluation.yaml" in err and "thesis.counts.overall_success" in err and "44%" in err, err


def test_every_pie_is_sliced_into_what_its_title_counts():
    # two failures with no recorded mode: the failure-mode pie still adds up to its failures
    simulated = Rates(attempts=11, successes=7, picked_up=9, delivered_after_pick_up=7, sensor_errors=1, poor_strategies=1)
    thesis = yaml.safe_load((KB / "sim" / "evaluation.yaml").read_text())["thesis"]
    totals = {"figure_6_5_overall": (11, 82), "figure_6_6_failure_modes": (4, 46), "figure_6_7_pick_up": (11, 82),
              "figure_6_8_delivery": (9, 44)}
    for figure in FIGURES:
        ours, theirs = figure.slice_counts(simulated), figure.slice_counts(thesis)
        assert (sum(n for _, n in ours), sum(n for _, n in theirs)) == totals[figure.key], figure.key
        assert all(n >= 0 for _, n in ours + theirs)
    modes = dict((s.label, n) for s, n in FIGURES[1].slice_counts(simulated))
    assert modes == {"perception": 1, "poor strategy": 1, "no failure mode recorded": 2}


def test_runs_of_different_settings_are_never_one_group():
    def run(noise, scenes=12, seed=0):
        return {"settings": {"set": "experiment", "scenes": list(range(scenes)), "noise": noise, "max_attempts": 8, "seed": seed}}
    runs = [run(1.0), run(1.0, seed=1), run(6.0), run(1.0, seed=2), run(1.0, scenes=60)]
    assert list(run_groups(runs).values()) == [[0, 1, 3], [2], [4]]


class _Checked(HTMLParser):
    """Every tag closed in order (void elements aside); the images' sources; the text; the text
    of every table cell, in order."""

    VOID = {"meta", "img", "br", "hr", "link", "input"}

    def __init__(self):
        super().__init__()
        self.open, self.errors, self.images, self.text, self.cells = [], [], [], [], []
        self._cell = None

    def handle_starttag(self, tag, attrs):
        if tag == "img":
            self.images.append(dict(attrs)["src"])
        if tag in ("td", "th"):
            self._cell = []
        if tag not in self.VOID:
            self.open.append(tag)

    def handle_endtag(self, tag):
        if not self.open or self.open[-1] != tag:
            self.errors.append(f"</{tag}> closes {self.open[-1:] or 'nothing'}")
            return
        self.open.pop()
        if tag in ("td", "th"):
            self.cells.append("".join(self._cell).strip())
            self._cell = None

    def handle_data(self, data):
        self.text.append(data)
        if self._cell is not None:
            self._cell.append(data)


def _markdown_cells(markdown: str) -> list[str]:
    """The text of every table cell of a Markdown document, in order (code spans unmarked)."""
    cells = []
    for line in markdown.splitlines():
        if line.startswith("| "):
            row = re.split(r"(?<!\\)\|", line)[1:-1]
            cells += [cell.strip().replace("\\|", "|").replace("`", "") for cell in row]
    return cells


@pytest.fixture(scope="module")
def repeats(cache_dir, data_dir, catalogue_template, tmp_path_factory):
    """Two seeded repeats of two random scenes each, on a copy of the seeded catalogue."""
    from conftest import copy_catalogue, run_manip

    folder = tmp_path_factory.mktemp("repeats")
    db = copy_catalogue(catalogue_template, folder / "trials.sqlite3")   # its networks learned
    code, out, err = run_manip("evaluate", "--repeats", "2", "--random", "2", "--seed", "4", "--out", folder / "report",
                               "--db", db, "--json")
    assert code == 0, err
    return json.loads(out), db, folder / "report"


def test_repeats_are_seeded_experiments_started_from_the_same_catalogue(repeats):
    record, db, out = repeats
    assert [s["seed"] for s in record["runs"]] == [4, 5] and all(len(s["scenes"]) == 2 for s in record["runs"])
    assert record["run"] == record["runs"][0]
    from engine.trials import TrialStore

    store = TrialStore(db)
    try:
        networks = [store.run_parameters(s["run"])["networks"] for s in record["runs"]]
        attempts = [len(store.run_attempts(s["run"])) for s in record["runs"]]
    finally:
        store.close()
    assert networks[0] == networks[1]   # the second did not learn from the first's attempts
    assert [r["attempts"] for r in record["per_run"]] == attempts and sum(attempts) == record["figures"]["overall"]["attempts"]
    overall = record["comparison"]["figure_6_5_overall"]
    assert overall["simulation"]["count"] == record["figures"]["overall"]["successes"]
    assert overall["simulation"]["total"] == sum(attempts) and overall["thesis"]["count"] == 36
    assert overall["spread"]["runs"] == sum(1 for a in attempts if a)
    assert sorted({row["repeat"] for row in record["scenes"]}) == [1, 2]
    assert json.loads((out / "run.json").read_text())["runs"] == [s["run"] for s in record["runs"]]
    assert (out / "runs.png").exists()   # two runs of one setting: one line


def test_every_number_says_where_it_came_from(repeats):
    record, db, _ = repeats
    provenance = record["provenance"]
    assert provenance["seeds"] == [4, 5] and provenance["noise_scales"] == [1.0] and provenance["set"] == ["experiment"]
    assert provenance["physics_sha256"] == hashlib.sha256((KB / "sim" / "physics.yaml").read_bytes()).hexdigest()
    assert re.fullmatch(r"[0-9a-f]{64}", provenance["kb_sha256"]) and provenance["version"]
    from engine.trials import TrialStore

    store = TrialStore(db)
    try:
        assert provenance["catalogue"]["trials"] == store.count() == sum(provenance["catalogue"]["by_source"].values())
    finally:
        store.close()
    assert provenance["catalogue"]["by_source"]["experiment"] == record["figures"]["overall"]["attempts"]


def test_the_html_is_rendered_from_the_markdowns_source_valid_and_self_contained(repeats):
    record, _, out = repeats
    markdown, page = (out / "report.md").read_text(), (out / "report.html").read_text()
    checked = _Checked()
    checked.feed(page)
    checked.close()
    assert checked.errors == [] and checked.open == [], checked.errors[:5]
    assert page.startswith("<!DOCTYPE html>") and len(checked.images) == 7
    assert all(src.startswith("data:image/png;base64,") for src in checked.images)   # no file beside it needed
    assert "`" not in "".join(checked.text)   # Markdown's code spans are <code> in HTML, not backticks
    # one source: the HTML's table cells are the Markdown's, in the same order
    assert checked.cells == _markdown_cells(markdown) and len(checked.cells) > 50
    for figure in FIGURES:   # every picture captioned with what it counts
        assert f"{figure.name}: {figure.heading}, of the {figure.counted}" in markdown
