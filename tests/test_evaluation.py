"""`manip evaluate` (issue 6): the experiment in simulation under the error-correction
protocol, the catalogue it writes, the report, interruption and --resume. (Serial against
distributed: tests/test_workers.py, on one cluster for every command; Ctrl-C below stops a run
on the local cluster of --workers 2.)"""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time

import pytest

from engine.protocol import run_protocol
from engine.ranking import rank_plan
from engine.strategies import plan, resolve_scene
from engine.trials import TrialStore

from conftest import ROOT, copy_catalogue, forked_by_fork_server, run_manip

pytestmark = pytest.mark.xdist_group("evaluation")   # one worker computes its serial run once (make test: --dist loadgroup)

# feasible scenes of three objects and receivers (the bin, the human, Xylo), one retried after a
# sensor error (35), and an impossible one (52)
SCENES = "10,35,52,54"


def _script(outcomes: list[str], ranked, max_attempts=None):
    tried = []

    def observe(current, retried):
        tried.append((current.rank, retried))
        return outcomes[len(tried) - 1]

    ended = run_protocol(ranked, observe, lambda *args: None, max_attempts)
    return ended, tried


@pytest.fixture(scope="module")
def ranked(reasoner, catalogue_template):
    store = TrialStore(catalogue_template)
    try:
        return rank_plan(reasoner, plan(reasoner, resolve_scene(reasoner, "box_with_handles", "flat", "table", "bin")), store)
    finally:
        store.close()


def test_the_protocol_retries_after_a_sensor_error_and_moves_on_after_a_poor_strategy(ranked):
    assert _script(["success"], ranked) == ("done", [(1, False)])
    assert _script(["sensor-error", "sensor-error"], ranked) == ("sensor_failure", [(1, False), (1, True)])
    assert _script(["sensor-error", "success"], ranked) == ("done", [(1, False), (1, True)])
    assert _script(["poor-strategy", "sensor-error", "success"], ranked) == ("done", [(1, False), (2, False), (2, True)])
    assert _script(["poor-strategy", "poor-strategy"], ranked, max_attempts=2) == ("gave_up", [(1, False), (2, False)])


def _evaluate(run, catalogue, out, *extra, scenes=SCENES):
    code, stdout, err = run("evaluate", "--scenes", scenes, "--seed", "0", "--out", out, "--db", catalogue, "--json", *extra)
    assert code == 0, err
    return json.loads(stdout)


@pytest.fixture(scope="module")
def serial(cache_dir, data_dir, catalogue_template, tmp_path_factory):
    """One serial run of SCENES on a copy of the seeded catalogue: its JSON and catalogue."""
    folder = tmp_path_factory.mktemp("serial")
    db = copy_catalogue(catalogue_template, folder / "trials.sqlite3")   # its networks learned
    return _evaluate(run_manip, db, folder / "report"), db, folder / "report"


def test_every_attempt_follows_the_protocol_and_is_catalogued(serial):
    record, db, _ = serial
    rows = {row["id"]: row for row in record["scenes"]}
    assert rows[52]["result"] == "impossible" and rows[52]["attempts"] == 0
    store = TrialStore(db)
    try:
        attempts = store.run_attempts(record["run"]["run"])
        experiment = [t for t in store.trials() if t.source == "experiment"]
    finally:
        store.close()
    assert len(attempts) == len(experiment) == sum(row["attempts"] for row in rows.values()) > len(rows) - 1
    by_scene: dict[int, list] = {}
    for scene, attempt in attempts:
        by_scene.setdefault(scene, []).append(attempt)
    for scene, tried in by_scene.items():
        assert [a.number for a in tried] == list(range(1, len(tried) + 1))
        for earlier, later in zip(tried, tried[1:]):
            if earlier.trial.failure_mode == "sensor_error":  # retried, recalibrated, the same strategy
                assert later.trial.steps == earlier.trial.steps and later.detail["recalibrated"] and later.rank == earlier.rank
            else:                                            # a poor strategy: a later rank
                assert earlier.trial.failure_mode == "poor_strategy" and later.rank > earlier.rank
        for attempt in tried:  # the failure mode is decided by the noise-free re-run, not assumed
            if attempt.trial.outcome == "failure":
                assert (attempt.trial.failure_mode == "sensor_error") == (attempt.detail["noise_free"] == "delivered")
            assert attempt.trial.outcome == ("success" if attempt.detail["delivered"] else "failure")
        assert rows[scene]["outcomes"] == [a.trial.outcome if a.trial.outcome == "success" else a.trial.failure_mode
                                           for a in tried]
    overall = record["figures"]["overall"]
    assert overall["attempts"] == len(attempts)
    assert overall["successes"] == sum(a.trial.outcome == "success" for _, a in attempts)
    assert record["thesis"]["overall_success"] == 0.44 and record["thesis"]["trials"] == 82


def test_the_report_scores_each_attempts_forecast_against_its_outcome(serial, reasoner):
    """Every attempt but a retry after recalibration, with the probability its strategy had when
    the run ranked it (the run's networks and the scene's history then), against whether it
    delivered: the Brier score recomputed from the catalogue's attempts."""
    from engine.ranking import rank, strategy_terms
    from sim_check.evaluation import load_run

    record, db, out = serial
    store = TrialStore(db)
    try:
        settings, tables, histories = load_run(store, record["run"]["run"])
        attempts = store.run_attempts(record["run"]["run"])
    finally:
        store.close()
    scenes = {row["id"]: (row["object"], row["orientation"], row["support"], row["receiver"]) for row in record["scenes"]}
    pairs = []
    for scene_id, attempt in attempts:
        if attempt.detail["recalibrated"]:
            continue
        ranked = rank(reasoner, plan(reasoner, resolve_scene(reasoner, *scenes[scene_id])), tables, histories.get(scene_id, {}))
        probability = next(r.probability for r in ranked if strategy_terms(r.strategy) == tuple(attempt.trial.steps))
        pairs.append((probability, attempt.detail["delivered"]))
    reliability = record["reliability"]
    forecast = [(p, d) for p, d in pairs if p is not None]
    assert reliability["executions"] == len(forecast) > 0 and reliability["unforecast"] == len(pairs) - len(forecast)
    assert reliability["brier"] == pytest.approx(sum((p - d) ** 2 for p, d in forecast) / len(forecast), abs=1e-4)
    assert sum(band["executions"] for band in reliability["bands"]) == len(forecast)
    won = [(p > q) + 0.5 * (p == q) for p, d in forecast if d for q, e in forecast if not e]
    assert reliability["auc"] == (pytest.approx(sum(won) / len(won), abs=1e-4) if won else None)
    assert "## The ranking's probability of success against the attempts" in (out / "report.md").read_text()


def test_the_report_files(serial):
    _, _, out = serial
    for name in ("report.md", "report.html", "report.json"):
        assert (out / name).stat().st_size > 500
    markdown = (out / "report.md").read_text()
    assert "| overall success (Figure 6-5) |" in markdown and "44 %" in markdown and "## Every scene" in markdown
    assert "<table>" in (out / "report.html").read_text()
    from PIL import Image

    pngs = sorted(out.glob("*.png"))
    assert [p.stem for p in pngs] == ["by_object", "by_receiver", "figure_6_5_overall", "figure_6_6_failure_modes",
                                      "figure_6_7_pick_up", "figure_6_8_delivery"]
    for png in pngs:
        with Image.open(png) as image:
            colours = image.convert("RGB").getcolors(maxcolors=1 << 16)
        assert colours is None or len(colours) > 20, png  # drawn on, not blank


def test_a_second_run_shows_what_the_first_one_changed(run, serial, tmp_path):
    """A second run on the same catalogue, of the scenes whose rank 1 failed as a poor strategy
    in the first (or, where none did, of the impossible scene alone: what it shows of the first
    run does not depend on its scenes)."""
    record, db, _ = serial
    failed = {r["id"]: r["rank_1"] for r in record["scenes"] if r["outcomes"][:1] == ["poor_strategy"]}
    again = _evaluate(run, db, tmp_path / "again", scenes=",".join(map(str, sorted(failed))) or "52")
    assert [r["run"] for r in again["earlier_runs"]][-1] == record["run"]["run"]
    assert (tmp_path / "again" / "runs.png").exists() and not (serial[2] / "runs.png").exists()  # the learning curve
    assert again["earlier_runs"][-1]["figures"] == record["figures"]["overall"]
    # the first run's rank-1 strategies that failed as poor strategies are not rank 1 any more
    for row in again["scenes"]:
        if row["id"] in failed:
            assert row["rank_1"] != failed[row["id"]]
    for moved in record["moved"]:
        assert moved["before"] != moved["after"] and "probability of success" in moved["why"]


def _stored_scenes(db) -> int:
    try:
        connection = sqlite3.connect(db, timeout=1)
        try:
            return connection.execute("SELECT count(DISTINCT scene) FROM attempts").fetchone()[0]
        finally:
            connection.close()
    except sqlite3.Error:
        return 0


def _a_scene_stored(db, out) -> bool:
    return _stored_scenes(db) >= 1


def _recorded(db, out) -> bool:
    """The run is recorded (its run.json written): from then on it can be resumed."""
    return (out / "run.json").exists()


def _interrupted(db, out, how, *extra, once=_a_scene_stored) -> subprocess.CompletedProcess:
    """Start a run in a process, stop it (``how``) ``once`` it has got that far (by default:
    some scene is stored, but not all)."""
    process = subprocess.Popen([sys.executable, "-m", "engine", "evaluate", "--scenes", SCENES, "--out", str(out),
                                "--db", str(db), *extra], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True, start_new_session=True)
    deadline = time.monotonic() + 240
    while not once(db, out) and process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    assert process.poll() is None, "the run ended before it could be interrupted"
    os.killpg(process.pid, how)  # the whole process group, as a terminal's Ctrl-C reaches it
    stdout, stderr = process.communicate(timeout=120)
    return subprocess.CompletedProcess(process.args, process.returncode, stdout, stderr)


def test_an_interrupted_run_loses_nothing_and_resumes_to_the_same_results(run, serial, catalogue, tmp_path):
    record, _, _ = serial
    out = tmp_path / "report"
    stopped = _interrupted(catalogue, out, signal.SIGKILL)
    assert stopped.returncode == -signal.SIGKILL
    # what the kill left: whole scenes only, the first ones of the run, each as the uninterrupted run has it
    run_id = json.loads((out / "run.json").read_text())["run"]
    store = TrialStore(catalogue)
    try:
        kept: dict[int, list] = {}
        for scene, attempt in store.run_attempts(run_id):
            kept.setdefault(scene, []).append(attempt.trial.outcome if attempt.trial.outcome == "success"
                                              else attempt.trial.failure_mode)
    finally:
        store.close()
    executed = [row for row in record["scenes"] if row["attempts"]]
    assert 1 <= len(kept) < len(executed), "the kill did not land part-way through the run"
    assert kept == {row["id"]: row["outcomes"] for row in executed[:len(kept)]}
    code, _, err = run("evaluate", "--out", out, "--db", catalogue)  # a new run over an unfinished one is refused
    assert code == 2 and "--resume continues it" in err
    resumed = json.loads(run("evaluate", "--resume", "--out", out, "--db", catalogue, "--json")[1])
    assert resumed["scenes"] == record["scenes"] and resumed["figures"] == record["figures"]
    store = TrialStore(catalogue)
    try:
        assert len(store.run_attempts(resumed["run"]["run"])) == record["figures"]["overall"]["attempts"]  # none twice
    finally:
        store.close()


@pytest.mark.parametrize("workers, once", [("1", _recorded), ("2", _a_scene_stored)])
def test_ctrl_c_stops_a_run_with_a_message_and_status_130(catalogue, tmp_path, workers, once):
    """Ctrl-C in one process once the run is recorded; with two workers, once the local cluster
    has stored a scene (while it starts: the test below)."""
    stopped = _interrupted(catalogue, tmp_path / "report", signal.SIGINT, "--workers", workers, once=once)
    assert stopped.returncode == 130, stopped.stderr
    assert "interrupted" in stopped.stderr and "--resume" in stopped.stderr and "Traceback" not in stopped.stderr


def test_ctrl_c_while_the_local_cluster_starts_is_not_lost(catalogue, tmp_path):
    """The workers, forked from a fork server started with SIGINT ignored, ignore it; the
    command does not (but for the moment it starts that server): a Ctrl-C just after the
    workers are forked, while they start up, stops the run."""
    process = subprocess.Popen([sys.executable, "-m", "engine", "evaluate", "--scenes", SCENES, "--out", str(tmp_path / "report"),
                                "--db", str(catalogue), "--workers", "2"], cwd=ROOT, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True, start_new_session=True)
    deadline = time.monotonic() + 120
    while len(forked_by_fork_server(process.pid)) < 2 and process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    assert process.poll() is None and not _a_scene_stored(catalogue, None), "the run got past the cluster's start"
    os.killpg(process.pid, signal.SIGINT)
    _, stderr = process.communicate(timeout=120)
    assert process.returncode == 130, stderr
    assert "interrupted" in stderr and "Traceback" not in stderr


def test_bad_input(run, catalogue, tmp_path):
    code, _, err = run("evaluate", "--resume", "--out", tmp_path / "none", "--db", catalogue)
    assert code == 2 and "no run to continue" in err
    code, _, err = run("evaluate", "--random", "0", "--out", tmp_path / "a", "--db", catalogue)
    assert code == 2 and "--random must be between 1 and 60" in err
    code, _, err = run("evaluate", "--workers", "0", "--out", tmp_path / "b", "--db", catalogue)
    assert code == 2 and "--workers must be at least 1" in err
    code, _, err = run("evaluate", "--noise-scale", "-1", "--out", tmp_path / "e", "--db", catalogue)
    assert code == 2 and "--noise-scale must be 0 or more" in err
    code, _, err = run("evaluate", "--scenes", "999", "--out", tmp_path / "c", "--db", catalogue)
    assert code == 2 and "no experiment scene has these ids" in err
    (tmp_path / "d").mkdir()
    (tmp_path / "d" / "run.json").write_text("not json")
    code, _, err = run("evaluate", "--resume", "--out", tmp_path / "d", "--db", catalogue)
    assert code == 2 and "not a run file" in err


def test_a_bad_evaluation_or_training_file_names_the_file_and_field(run, kb_copy, catalogue, tmp_path):
    evaluation = kb_copy / "sim" / "evaluation.yaml"
    evaluation.write_text(evaluation.read_text().replace("max_attempts: 8", "max_attempts: 0"))
    code, _, err = run("evaluate", "--kb", kb_copy, "--scenes", "10", "--out", tmp_path / "a", "--db", catalogue)
    assert code == 2 and "evaluation.yaml" in err and "protocol.max_attempts" in err and "Traceback" not in err
    evaluation.write_text(evaluation.read_text().replace("max_attempts: 0", "max_attempts: 8")
                          .replace("overall_success: 0.44", "overall_success: 44"))
    code, _, err = run("evaluate", "--kb", kb_copy, "--scenes", "10", "--out", tmp_path / "b", "--db", catalogue)
    assert code == 2 and "thesis.overall_success" in err and "is a share" in err
    physics = kb_copy / "sim" / "physics.yaml"
    physics.write_text(physics.read_text().replace("  slip_angle: 10 ", "  slip_angel: 10 "))
    code, _, err = run("train", "--kb", kb_copy, "--sim", "--scenes", "20", "--db", tmp_path / "t.sqlite3")
    assert code == 2 and "physics.yaml" in err and "slip_angel" in err
