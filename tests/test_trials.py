"""The SQLite trial catalogue: one transaction per write, concurrent writers, schema checks."""

from __future__ import annotations

import hashlib
import io
import json
import sqlite3
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from engine.errors import KBError
from engine.scenes import Scene
from engine.trials import UNTRIED, Trial, TrialStore, kept_open, read_csv, trains_without_receiver, write_csv

ROOT = Path(__file__).resolve().parents[1]
STEPS = ("approach(front)", "extend(forward,2)", "grasp(bimanual_power_grab,lateral(front),2)",
         "retract(bimanual_retract_upward)", "approach(any)", "extend(upward,2)", "release(open_fingers,into_receptacle)",
         "retract(bimanual_outward_retract)")


#: What a training scene's trial tries: the pick-up (its approach is the scene's; no receiver).
PICK_UP = (UNTRIED, *STEPS[1:4], *(UNTRIED,) * 4)


def _trial(score: int | None = 2, factor: str = "front", **changes) -> Trial:
    fields = dict(steps=PICK_UP if changes.get("outcome", "score") == "score" else STEPS, outcome="score",
                  source="training", score=score, time="2011-06-01T10:00:00")
    fields.update(changes)
    return Trial(Scene.keyed("box", "flat", "floor", factor, training=trains_without_receiver(fields["outcome"], fields["steps"])),
                 **fields)


def test_record_and_read_back(tmp_path):
    store = TrialStore(tmp_path / "t.sqlite3")
    store.record(_trial(0))
    store.record(_trial(2))
    store.record(_trial(None, outcome="failure", failure_mode="sensor_error", source="experiment", factor="bin"))
    trials = store.trials()
    assert [t.score for t in trials] == [0, 2, None] and trials[2].failure_mode == "sensor_error"
    # one scene row per scene, one strategy row per strategy of a scene
    db = sqlite3.connect(store.path)
    assert db.execute("SELECT count(*) FROM scenes").fetchone()[0] == 2
    assert db.execute("SELECT count(*) FROM strategies").fetchone()[0] == 2


def test_invalid_trials_are_refused_and_imports_are_all_or_nothing(tmp_path):
    store = TrialStore(tmp_path / "t.sqlite3")
    with pytest.raises(KBError, match="not a valid trial"):
        store.record(_trial(None))  # a training score without S
    with pytest.raises(KBError, match="not a valid trial"):
        store.record(_trial(None, outcome="failure", failure_mode="bad_luck"))
    with pytest.raises(KBError):
        store.record_all([_trial(1), _trial(2), _trial(None, source="rumour")])
    assert store.count() == 0


def test_csv_round_trip_and_bad_rows(tmp_path, run):
    delivery = (UNTRIED,) * 5 + (STEPS[5], UNTRIED, UNTRIED)     # a scored delivery step: played with a receiver
    trials = [_trial(0), _trial(None, outcome="success", source="simulation", factor="human", note="simulated"),
              _trial(2, factor="bin", steps=delivery, source="simulation")]
    assert [t.scene.training for t in trials] == [True, False, False]
    buffer = io.StringIO()
    write_csv(trials, buffer)
    path = tmp_path / "trials.csv"
    path.write_text(buffer.getvalue())
    assert read_csv(path) == trials
    db = tmp_path / "t.sqlite3"
    TrialStore(db).close()  # an empty catalogue (a new one from the CLI starts with the training data)
    code, out, err = run("trials", "import", path, "--db", db)
    assert code == 0 and "imported 3 trials" in out, err
    code, out, _ = run("trials", "export", "--db", db)
    assert out == buffer.getvalue()
    bad = tmp_path / "bad.csv"
    bad.write_text(buffer.getvalue().replace(",0,,training,", ",7,,training,"))
    code, _, err = run("trials", "import", bad, "--db", db)
    assert code == 2 and f"{bad}:2: field 'score'" in err
    worded = tmp_path / "worded.csv"
    worded.write_text(buffer.getvalue().replace("grasp(bimanual_power_grab,lateral(front),2)", "Bimanual Smash", 2))
    code, _, err = run("trials", "import", worded, "--db", db)
    assert code == 2 and f"{worded}:2: field 'step3': a step value is a term" in err
    assert TrialStore(db).count() == 3


def test_a_csv_the_catalogue_cannot_take_is_refused_by_line_and_field_and_nothing_written(tmp_path, run):
    buffer = io.StringIO()
    write_csv([_trial(0), _trial(1)], buffer)
    good = buffer.getvalue()
    header, first, second = good.splitlines()
    db = tmp_path / "t.sqlite3"
    TrialStore(db).close()
    before = TrialStore(db).count()
    cases = {
        "short": (f"{header}\n{first}\n{second.rsplit(',', 3)[0]}\n", ":3: the row has fewer fields than the header's 18"),
        "long": (f"{header}\n{first},extra\n", ":2: the row has more fields than the header's 18"),
        "source": (good.replace(",training,", ",moon,", 1), ":2: field 'source': must be one of training, experiment"),
        "outcome": (f"{header}\n{first.replace(',score,', ',won,', 1)}\n", ":2: field 'outcome': must be one of score, success, failure"),
        "unscored": (f"{header}\n{first.replace(',score,0,', ',score,,', 1)}\n", ":2: field 'score': a trial of outcome score has one"),
        "huge": (f"{header}\n{first[:-1]}{'x' * 140_000}\n", ":2: not a CSV row manip reads: field larger than field limit"),
    }
    for name, (text, message) in cases.items():
        path = tmp_path / f"{name}.csv"
        path.write_text(text)
        code, _, err = run("trials", "import", path, "--db", db)
        assert code == 2 and f"{path}{message}" in err and "Traceback" not in err, (name, err)
    latin = tmp_path / "latin.csv"
    latin.write_bytes(good.encode() + b"\xff,\n")
    code, _, err = run("trials", "import", latin, "--db", db)
    assert code == 2 and f"{latin}: not UTF-8 text (byte 0xff" in err and "Traceback" not in err
    assert TrialStore(db).count() == before  # all or nothing: no row of any bad file landed


def test_a_trial_whose_steps_do_not_fit_its_scene_is_refused(tmp_path):
    store = TrialStore(tmp_path / "t.sqlite3")
    training = Scene("box", "flat", "floor", approach="front")
    with pytest.raises(KBError, match=r"a training scene \(an approach, no receiver\) tries only the pick-up steps"):
        store.record(Trial(training, STEPS, "score", "training", score=2))      # a delivery step without a receiver
    with pytest.raises(KBError, match="a scene with a receiver is executed, or scored on step 1 or 5-8"):
        store.record(Trial(Scene("box", "flat", "floor", receiver="bin"), PICK_UP, "score", "simulation", score=2))
    assert store.count() == 0


def _python(code: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-c", textwrap.dedent(code)], cwd=ROOT)


def test_a_process_killed_mid_write_leaves_no_partial_trial(tmp_path):
    db = tmp_path / "t.sqlite3"
    TrialStore(db).record(_trial(1))
    process = _python(f"""
        import os, signal
        from engine.trials import Trial, TrialStore
        store = TrialStore({str(db)!r})
        with store.transaction() as db:
            scene = ("cylinder", "upright", "floor", "front")
            db.execute("INSERT INTO scenes (object, orientation, support, factor) VALUES (?, ?, ?, ?)", scene)
            db.execute("INSERT INTO strategies (scene_id, step1, step2, step3, step4, step5, step6, step7, step8) "
                       "VALUES (last_insert_rowid(), 'a', 'b', 'c', 'd', 'e', 'f', 'g', 'h')")
            os.kill(os.getpid(), signal.SIGKILL)   # killed before the trial row and the commit
    """)
    assert process.wait(timeout=60) != 0
    store = TrialStore(db)
    assert store.count() == 1
    check = sqlite3.connect(db)
    assert check.execute("SELECT count(*) FROM scenes").fetchone()[0] == 1  # the killed write left nothing
    assert check.execute("SELECT count(*) FROM strategies").fetchone()[0] == 1
    store.record(_trial(2))  # and the catalogue is still writable
    assert store.count() == 2


def test_two_processes_recording_at_once_both_land(tmp_path):
    db = tmp_path / "t.sqlite3"
    TrialStore(db).close()
    writer = """
        from engine.scenes import Scene
        from engine.trials import Trial, TrialStore
        store = TrialStore({db!r})
        steps = ("-", "step2", "step3", "step4", "-", "-", "-", "-")   # a training trial: the pick-up
        for index in range(40):
            store.record(Trial(Scene("box", "flat", "floor", approach="{who}"), steps, "score", "training", score=index % 3))
    """
    processes = [_python(writer.format(db=str(db), who=who)) for who in ("front", "side")]
    assert [p.wait(timeout=120) for p in processes] == [0, 0]
    assert TrialStore(db).count() == 80


def test_a_newer_or_unknown_schema_is_refused_and_not_altered(tmp_path, run):
    newer = tmp_path / "newer.sqlite3"
    TrialStore(newer).close()
    connection = sqlite3.connect(newer)
    connection.execute("PRAGMA user_version = 99")
    connection.close()
    before = hashlib.sha256(newer.read_bytes()).hexdigest()
    with pytest.raises(KBError, match="a newer database schema .* refused"):
        TrialStore(newer)
    code, _, err = run("trials", "count", "--db", newer)
    assert code == 2 and "refused" in err
    assert hashlib.sha256(newer.read_bytes()).hexdigest() == before
    unknown = tmp_path / "other.sqlite3"
    connection = sqlite3.connect(unknown)
    connection.execute("CREATE TABLE recipes (name TEXT)")
    connection.close()
    with pytest.raises(KBError, match="an unknown database schema"):
        TrialStore(unknown)


def test_a_file_that_is_no_catalogue_is_refused_by_name_and_left_as_it_is(tmp_path, run):
    """A text file, a folder, a truncated catalogue, a path below a file, a version-2 file whose
    tables have other columns: one message naming the file, status 2, the file unchanged."""
    text = tmp_path / "notes.txt"
    text.write_text("not a database\n")
    good = tmp_path / "good.sqlite3"
    TrialStore(good).close()
    truncated = tmp_path / "truncated.sqlite3"
    truncated.write_bytes(good.read_bytes()[:3000])
    other_columns = tmp_path / "other_columns.sqlite3"
    connection = sqlite3.connect(other_columns)
    for table in ("scenes", "strategies", "trials", "runs", "attempts"):
        connection.execute(f"CREATE TABLE {table} (name TEXT)")
    connection.execute("PRAGMA user_version = 2")
    connection.close()
    cases = [(text, "file is not a database"), (tmp_path, "unable to open database file"),
             (truncated, "malformed"), (text / "trials.sqlite3", "notes.txt is not a folder"),
             (other_columns, "its table attempts has the columns name, where this manip expects")]
    for path, why in cases:
        before = path.read_bytes() if path.is_file() else None
        code, out, err = run("trials", "count", "--db", path)
        assert code == 2 and str(path) in err and why in err and "Traceback" not in err, err
        assert (path.read_bytes() if path.is_file() else None) == before
    scene = ["--object", "box", "--orientation", "flat", "--support", "table", "--receiver", "human"]
    code, _, err = run("plan", *scene, "--db", text)
    assert code == 2 and "not a trial catalogue this manip can open" in err


@pytest.mark.skipif(hasattr(__import__("os"), "geteuid") and __import__("os").geteuid() == 0,
                    reason="root writes read-only files: the read-only catalogue cannot be made here")
def test_a_read_only_catalogue_is_refused_by_name_when_written(tmp_path, run):
    path = tmp_path / "ro.sqlite3"
    TrialStore(path).close()
    path.chmod(0o444)
    before = path.read_bytes()
    code, _, err = run("trials", "import", ROOT / "kb" / "training" / "appendix_a_trials.csv", "--db", path)
    assert code == 2 and str(path) in err and "Traceback" not in err
    assert path.read_bytes() == before


def test_a_version_1_catalogue_is_migrated_and_keeps_its_trials(tmp_path):
    from engine import trials as module

    old = tmp_path / "v1.sqlite3"
    connection = sqlite3.connect(old)
    for statement in module._SCHEMA.split(";"):
        if statement.strip():
            connection.execute(statement)
    connection.execute("INSERT INTO scenes (object, orientation, support, factor) VALUES ('box', 'flat', 'floor', 'bin')")
    connection.execute("INSERT INTO strategies (scene_id, step1, step2, step3, step4, step5, step6, step7, step8) "
                       "VALUES (1, 'a', 'b', 'c', 'd', 'e', 'f', 'g', 'h')")
    connection.execute("INSERT INTO trials (strategy_id, outcome, source, time) VALUES (1, 'success', 'user', 'now')")
    connection.execute("PRAGMA user_version = 1")
    connection.commit()
    connection.close()
    store = TrialStore(old)
    try:
        store.start_run("r1", {"scenes": [1]})
        assert store.count() == 1 and store.run_parameters("r1") == {"scenes": [1]} and store.runs()[0][0] == "r1"
    finally:
        store.close()
    assert sqlite3.connect(old).execute("PRAGMA user_version").fetchone()[0] == module.SCHEMA_VERSION == 2


def test_feedback_names_its_catalogue_and_reset_restores_the_shipped_data(tmp_path, run):
    import json

    db = tmp_path / "mine.sqlite3"
    scene = ["--object", "box_with_handles", "--orientation", "flat", "--support", "table", "--receiver", "human"]
    code, out, err = run("feedback", *scene, "--outcome", "poor-strategy", "--db", db)
    assert code == 0, err
    assert f"in the catalogue {db}" in out
    recorded = json.loads(run("feedback", *scene, "--outcome", "success", "--db", db, "--json")[1])
    assert recorded["db"] == str(db)
    shipped = run("trials", "export", "--db", tmp_path / "fresh.sqlite3")[1]
    assert run("trials", "export", "--db", db)[1] != shipped
    code, out, err = run("trials", "reset", "--db", db, "--json")
    assert code == 0, err
    result = json.loads(out)
    assert result["before"] == result["total"] + 2 and result["backup"] == f"{db}.bak"
    assert run("trials", "export", "--db", db)[1] == shipped           # the shipped state, exactly
    kept = TrialStore(Path(result["backup"]))
    try:
        assert kept.count() == result["before"]                         # what was there is kept
    finally:
        kept.close()
    plans = [run("plan", *scene, "--db", path, "--json")[1] for path in (db, tmp_path / "fresh.sqlite3")]
    assert plans[0] == plans[1]                                         # it ranks as a new catalogue does


def test_ctrl_c_while_the_networks_are_learned_is_one_message_status_130_and_nothing_lost(tmp_path):
    """Ctrl-C (SIGINT to the process group, as a terminal sends it) on a command learning a new
    catalogue's networks: "manip: interrupted", status 130, no traceback; the catalogue is whole
    and the next command learns the networks and plans."""
    import json
    import os
    import signal
    import time

    db, errors = tmp_path / "trials.sqlite3", tmp_path / "stderr.txt"
    command = [sys.executable, "-m", "engine", "plan", "--all", "--set", "experiment", "--db", str(db)]
    with open(errors, "w", encoding="utf-8") as err:
        process = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=err, start_new_session=True)
        deadline = time.monotonic() + 60
        while "learning the eight networks" not in errors.read_text() and time.monotonic() < deadline:
            time.sleep(0.05)
        assert process.poll() is None, "the command ended before it could be interrupted"
        os.killpg(process.pid, signal.SIGINT)
        process.wait(timeout=60)
    said = errors.read_text()
    assert process.returncode == 130 and said.rstrip().endswith("manip: interrupted") and "Traceback" not in said
    scene = ["--object", "cylinder", "--orientation", "upright", "--support", "floor", "--receiver", "bin"]
    done = subprocess.run([sys.executable, "-m", "engine", "plan", *scene, "--db", str(db), "--json"], cwd=ROOT,
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "learning the eight networks" in done.stderr and json.loads(done.stdout)[0]["rank"] == 1  # learned, then planned


def test_export_and_author_to_a_path_that_cannot_be_written_are_refused(tmp_path, run):
    db = tmp_path / "t.sqlite3"
    TrialStore(db).close()
    blocker = tmp_path / "notes.txt"
    blocker.write_text("a file\n")
    for command, target, words in (("export", tmp_path, "is a folder: name a file to write"),
                                   ("export", blocker / "out.csv", f"{blocker} is not a folder; nothing was written"),
                                   ("author", tmp_path, "is a folder: name a file to write")):
        code, _, err = run("trials", command, target, "--db", db)
        assert code == 2 and str(target) in err and words in err and "Traceback" not in err, err
    assert blocker.read_text() == "a file\n" and sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt", "t.sqlite3"]


def test_a_csv_over_the_size_limit_is_refused_unread_and_nothing_written(tmp_path, run):
    from engine.trials import MAX_CSV_BYTES

    huge = tmp_path / "huge.csv"
    with open(huge, "wb") as handle:   # sparse: nothing is written but its size
        handle.truncate(MAX_CSV_BYTES + 1)
    db = tmp_path / "t.sqlite3"
    TrialStore(db).close()
    before = TrialStore(db).count()
    code, out, err = run("trials", "import", huge, "--db", db)
    assert code == 2 and "huge.csv" in err and f"at most {MAX_CSV_BYTES:,}" in err and "Traceback" not in err
    assert TrialStore(db).count() == before


def _bad_rows_csv(tmp_path) -> Path:
    buffer = io.StringIO()
    write_csv([_trial(0), _trial(1)], buffer)
    header, first, second = buffer.getvalue().splitlines()
    bad = first.replace("box,flat,floor", "teapot,sideways,moon", 1)
    path = tmp_path / "bad.csv"
    path.write_text(f"{header}\n{bad}\n{second.replace('box,flat,floor', 'box,sideways,floor', 1)}\n")
    return path


def test_an_import_is_checked_against_the_knowledge_base_every_bad_row_named_and_nothing_written(tmp_path, run):
    db = tmp_path / "t.sqlite3"
    TrialStore(db).close()
    before = TrialStore(db).count()
    code, out, err = run("trials", "import", _bad_rows_csv(tmp_path), "--db", db)
    assert code == 2 and "Traceback" not in err and "nothing was imported" in err
    assert "bad.csv:2: field 'object': unknown object 'teapot'" in err and "bad.csv:2: field 'support': unknown support 'moon'" in err
    assert "bad.csv:3: field 'orientation': unknown orientation of box 'sideways'" in err
    assert TrialStore(db).count() == before


def test_imports_are_idempotent_and_keep_a_files_repeats(tmp_path, run):
    db, csv_file = tmp_path / "t.sqlite3", tmp_path / "mine.csv"
    with open(csv_file, "w", newline="", encoding="utf-8") as handle:
        write_csv([_trial(0), _trial(0), _trial(1)], handle)   # one trial twice: two trials
    assert run("trials", "import", csv_file, "--db", db)[0] == 0
    total = TrialStore(db).count()
    code, out, _ = run("trials", "import", csv_file, "--db", db, "--json")
    assert code == 0 and json.loads(out) | {"db": None} == {"imported": 0, "already_present": 3, "total": total, "db": None}
    # exported and imported into a new catalogue, the shipped trials are not doubled
    exported, fresh = tmp_path / "all.csv", tmp_path / "fresh.sqlite3"
    assert run("trials", "export", exported, "--db", db)[0] == 0
    code, out, _ = run("trials", "import", exported, "--db", fresh, "--json")
    assert code == 0 and json.loads(out)["total"] == total


def test_check_lists_what_the_knowledge_base_does_not_know_and_remove_repairs_it(tmp_path, run):
    db = tmp_path / "t.sqlite3"
    store = TrialStore(db)
    poisoned = store.record(Trial(Scene("teapot", "sideways", "moon", receiver="bin"), STEPS, "success", "user"))
    store.close()
    code, out, err = run("plan", "--object", "cylinder", "--orientation", "flat", "--support", "table",
                         "--receiver", "human", "--db", db)
    assert code == 2 and "t.sqlite3" in err and "manip trials check" in err and f"trial {poisoned}" in err
    code, out, _ = run("trials", "check", "--db", db, "--json")
    record = json.loads(out)
    assert code == 1 and {p["field"] for p in record["problems"]} == {"object", "support"}
    assert {p["where"] for p in record["problems"]} == {f"trial {poisoned}"}
    code, out, _ = run("trials", "remove", "--id", poisoned, "--db", db)
    assert code == 0 and "removed 1 trials" in out
    assert run("trials", "check", "--db", db)[0] == 0
    code, out, err = run("plan", "--object", "cylinder", "--orientation", "flat", "--support", "table",
                         "--receiver", "human", "--db", db)
    assert code == 0, err


def test_remove_by_source_and_scene_and_refusals(tmp_path, run):
    db = tmp_path / "t.sqlite3"
    store = TrialStore(db)
    store.record(Trial(Scene("box", "flat", "floor", receiver="bin"), STEPS, "success", "user"))
    store.record(Trial(Scene("box", "flat", "floor", receiver="bin"), STEPS, "success", "experiment"))
    store.close()
    total = TrialStore(db).count()
    code, out, _ = run("trials", "remove", "--scene", "box,flat,floor,bin", "--source", "user", "--db", db)
    assert code == 2
    code, out, _ = run("trials", "remove", "--source", "user", "--db", db, "--json")
    assert code == 0 and json.loads(out)["removed"] == 1 and json.loads(out)["total"] == total - 1
    code, _, err = run("trials", "remove", "--id", "999999", "--db", db)
    assert code == 2 and "no trial 999999" in err and TrialStore(db).count() == total - 1
    code, out, _ = run("trials", "remove", "--scene", "box,flat,floor,bin", "--db", db, "--json")
    assert code == 0 and json.loads(out)["removed"] == 1 and json.loads(out)["total"] == total - 2


def test_the_shipped_trials_are_all_known_to_the_shipped_knowledge_base(tmp_path, run):
    code, out, err = run("trials", "check", "--db", tmp_path / "seeded.sqlite3", "--json")
    assert code == 0 and json.loads(out)["problems"] == [] and json.loads(out)["trials"] > 3000, err


def test_a_catalogue_kept_open_sees_every_change_and_a_changed_or_replaced_file_is_checked_anew(tmp_path):
    """A service keeps its catalogue open between requests (kept_open): what the networks are
    keyed by still changes with a trial recorded through it or by another process, a schema
    changed meanwhile is refused as on a first opening, and a file replaced is opened afresh."""
    path = tmp_path / "t.sqlite3"
    TrialStore(path).close()
    with kept_open():
        store = TrialStore(path)
        empty = store.fingerprint()
        kept = store._db
        store.close()
        store = TrialStore(path)
        assert store._db is kept and store.fingerprint() == empty      # the same connection, nothing changed
        store.record(_trial(2))
        mine = store.fingerprint()
        assert mine != empty
        store.close()
        subprocess.run([sys.executable, "-c", "import sys; from engine.trials import TrialStore; "
                        "from test_trials import _trial; s = TrialStore(sys.argv[1]); s.record(_trial(0)); s.close()",
                        str(path)], check=True, cwd=ROOT, env={"PYTHONPATH": f"{ROOT}:{ROOT / 'tests'}"})
        store = TrialStore(path)
        assert store._db is kept and store.fingerprint() not in (empty, mine) and store.count() == 2
        store.close()
        connection = sqlite3.connect(path)
        connection.execute("PRAGMA user_version = 99")
        connection.close()
        with pytest.raises(KBError, match="a newer database schema"):
            TrialStore(path)
        path.rename(tmp_path / "old.sqlite3")
        path.write_text("not a catalogue")
        with pytest.raises(KBError, match="not a trial catalogue"):
            TrialStore(path)
    other = TrialStore(tmp_path / "t2.sqlite3")   # outside the block: closed, not kept
    other.close()
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.startswith("t2")) == ["t2.sqlite3"]   # no log left
