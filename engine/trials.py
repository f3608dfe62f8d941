"""The trial catalogue (section 4.10, issue 4): scenes, strategies and trials in SQLite.

An embedded SQLite file (by default under the user's data directory) keeps every catalogued
trial: training trials scored S = 0, 1 or 2 (section 4.10.1) and executions that succeeded or
failed by a sensor error or a poor strategy (section 4.10.4), each with its source (training,
experiment, simulation, user) and time.

Every write is one transaction (``BEGIN IMMEDIATE`` ... ``COMMIT``): a process killed in the
middle leaves no partial trial, and writers from several processes wait for each other
(write-ahead log, busy timeout) instead of failing. A database whose schema is newer or not
this catalogue's is refused and left untouched.
"""

from __future__ import annotations

import csv
import io
import json
import os
import sqlite3
import threading
from collections import Counter
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import datetime, timezone
from functools import lru_cache
from pathlib import Path
from typing import Callable, Iterable, Iterator


from .answers import parse_step
from .errors import KBError
from .scenes import Scene

#: Version of the schema below, kept in SQLite's ``user_version``.
SCHEMA_VERSION = 2

_SCHEMA = """
CREATE TABLE scenes (
    id INTEGER PRIMARY KEY,
    object TEXT NOT NULL, orientation TEXT NOT NULL, support TEXT NOT NULL,
    factor TEXT NOT NULL,               -- the receiver (experiment) or the approach (training)
    UNIQUE (object, orientation, support, factor)
);
CREATE TABLE strategies (
    id INTEGER PRIMARY KEY,
    scene_id INTEGER NOT NULL REFERENCES scenes(id),
    step1 TEXT NOT NULL, step2 TEXT NOT NULL, step3 TEXT NOT NULL, step4 TEXT NOT NULL,
    step5 TEXT NOT NULL, step6 TEXT NOT NULL, step7 TEXT NOT NULL, step8 TEXT NOT NULL,
    UNIQUE (scene_id, step1, step2, step3, step4, step5, step6, step7, step8)
);
CREATE TABLE trials (
    id INTEGER PRIMARY KEY,
    strategy_id INTEGER NOT NULL REFERENCES strategies(id),
    outcome TEXT NOT NULL CHECK (outcome IN ('score', 'success', 'failure')),
    score INTEGER CHECK (score IN (0, 1, 2)),                                  -- training: S
    failure_mode TEXT CHECK (failure_mode IN ('sensor_error', 'poor_strategy')),  -- executions
    source TEXT NOT NULL CHECK (source IN ('training', 'experiment', 'simulation', 'user')),
    time TEXT NOT NULL,
    note TEXT,
    CHECK ((outcome = 'score') = (score IS NOT NULL)),
    CHECK ((outcome = 'failure') = (failure_mode IS NOT NULL))
);
"""
#: Version 2 adds the evaluation runs (``manip evaluate``) and what each attempt of one saw;
#: a version 1 catalogue is migrated in one transaction when opened.
_SCHEMA_2 = """
CREATE TABLE runs (
    id TEXT PRIMARY KEY,
    started TEXT NOT NULL,
    parameters TEXT NOT NULL            -- JSON: the run's scenes, seed, noise, networks
);
CREATE TABLE attempts (
    trial_id INTEGER PRIMARY KEY REFERENCES trials(id),
    run_id TEXT NOT NULL REFERENCES runs(id),
    scene INTEGER NOT NULL,             -- the scene's catalogue id
    attempt INTEGER NOT NULL,           -- 1, 2, ... within the scene
    rank INTEGER NOT NULL,              -- the strategy's rank when it was tried
    detail TEXT NOT NULL,               -- JSON: what the simulation saw
    UNIQUE (run_id, scene, attempt)
);
"""
_TABLES_1 = {"scenes", "strategies", "trials"}
_TABLES = _TABLES_1 | {"runs", "attempts"}

#: A step value a trial did not try (a training trial tries one step).
UNTRIED = "-"

#: Columns of the CSV form (``manip trials import`` / ``export``).
CSV_COLUMNS = ["object", "orientation", "support", "factor", *(f"step{n}" for n in range(1, 9)),
               "outcome", "score", "failure_mode", "source", "time", "note"]


@dataclass(frozen=True)
class Trial:
    """One catalogued trial: the scene, the strategy's 8 step values (as the catalogue stores
    them: terms, ``-`` for a step not tried) and what happened. A scored trial of the pick-up
    steps is a training trial, whose scene has an approach direction; a scored trial of the
    approach or the delivery, and an execution, have a receiver (:func:`trains_without_receiver`)."""

    scene: Scene
    steps: tuple[str, ...]
    outcome: str                   # "score" (training, with score), "success" or "failure"
    source: str
    score: int | None = None
    failure_mode: str | None = None
    time: str | None = None
    note: str | None = None


@dataclass(frozen=True)
class Attempt:
    """One attempt of an evaluation run: the catalogued trial, its number in the scene, the
    strategy's rank when tried, and what the simulation saw (JSON-able)."""

    trial: Trial
    number: int
    rank: int
    detail: dict


@lru_cache(maxsize=1)
def _expected_columns() -> dict[str, list[str]]:
    """Each table's columns as this version's schema creates them."""
    db = sqlite3.connect(":memory:")
    try:
        for statement in (_SCHEMA + _SCHEMA_2).split(";"):
            if statement.strip():
                db.execute(statement)
        return {table: [row[1] for row in db.execute(f"PRAGMA table_info({table})")] for table in sorted(_TABLES)}
    finally:
        db.close()


def default_path() -> Path:
    """``$MANIP_DATA_DIR``, else ``$XDG_DATA_HOME/manip``, else ``~/.local/share/manip``."""
    base = os.environ.get("MANIP_DATA_DIR") or (
        Path(os.environ["XDG_DATA_HOME"]) / "manip" if os.environ.get("XDG_DATA_HOME") else Path.home() / ".local/share/manip")
    return Path(base) / "trials.sqlite3"


#: Each thread's catalogues kept open (:func:`kept_open`): whether it keeps them now, and
#: by path, (connection, the file's identity, memo).
_kept = threading.local()


@contextmanager
def kept_open() -> Iterator[None]:
    """Within it, a catalogue this thread closes stays open for the thread's next opening of
    the same file, inside such a block too (the same path, device, inode and mode; a connection
    serves one thread only, as SQLite wants): what a service answering many requests a second
    wants. Opening costs SQLite a read of the schema and this module a check of it, and the
    networks' key a count over the trials, about 2 ms; a kept connection learns whether
    anything changed from ``PRAGMA data_version`` and its own count of changes, and checks the
    schema again only then."""
    was = getattr(_kept, "on", False)
    _kept.on = True
    try:
        yield
    finally:
        _kept.on = was


def _identity(path: Path) -> tuple[int, int, int] | None:
    try:
        found = path.stat()
    except OSError:
        return None
    return found.st_dev, found.st_ino, found.st_mode


class TrialStore:
    """The catalogue in one SQLite file."""

    def __init__(self, path: Path | None = None, seed: Callable[[], Iterable[Trial]] | None = None):
        """Open (or create) the catalogue; a new one gets ``seed()``'s trials in the transaction
        that creates it, so it is never seen half made."""
        self.path = Path(path or default_path())
        self.created = False
        self._db = None
        self._memo: dict = {}   # answers kept while the catalogue does not change (_changes)
        try:
            if self._reopened():   # a kept connection's file changed into one it cannot read: the same message
                return
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._db = sqlite3.connect(self.path, isolation_level=None, timeout=30)
            self._db.execute("PRAGMA busy_timeout = 30000")
            self._open(seed)
            self._check()
        except (sqlite3.Error, OSError) as error:  # a text file, a folder, a truncated or unwritable file
            if self._db is not None:
                self._db.close()
            reason = os_reason(self.path, error) if isinstance(error, OSError) else str(error)
            raise KBError(f"{self.path}: not a trial catalogue this manip can open ({reason}); it is left as it is: "
                          "name another --db, or move it away to start a new catalogue") from None

    def _open(self, seed) -> None:
        version, tables = self._schema()
        if version == 0 and not tables:
            with self.transaction() as db:
                if not self._schema()[1]:  # another process may have created it meanwhile
                    self._execute_all(db, _SCHEMA + _SCHEMA_2)
                    db.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")
                    for trial in (seed() if seed else ()):
                        self._insert(db, trial)
                    self.created = True
            version, tables = self._schema()
        if version == 1 and tables == _TABLES_1:
            with self.transaction() as db:
                if self._schema()[0] == 1:  # not migrated by another process meanwhile
                    self._execute_all(db, _SCHEMA_2)
                    db.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")

    def _check(self) -> None:
        """Refuse (closed, the file left as it is) a schema this manip does not read."""
        version, tables = self._schema()
        if version != SCHEMA_VERSION or not _TABLES <= tables:
            self._db.close()
            kind = "a newer" if version > SCHEMA_VERSION else "an unknown"
            raise KBError(f"{self.path}: {kind} database schema (version {version}, tables {', '.join(sorted(tables)) or 'none'}); "
                          f"this manip reads version {SCHEMA_VERSION}: refused, the file is left as it is")
        for table, columns in _expected_columns().items():
            found = [row[1] for row in self._db.execute(f"PRAGMA table_info({table})")]
            if found != columns:
                self._db.close()
                raise KBError(f"{self.path}: its table {table} has the columns {', '.join(found)}, where this manip "
                              f"expects {', '.join(columns)}: refused, the file is left as it is")
        self._db.execute("PRAGMA journal_mode = WAL")
        self._db.execute("PRAGMA foreign_keys = ON")
        self._memo["checked"] = self._changes()

    @staticmethod
    def _execute_all(db: sqlite3.Connection, script: str) -> None:
        for statement in script.split(";"):
            if statement.strip():
                db.execute(statement)

    def _schema(self) -> tuple[int, set[str]]:
        version = self._db.execute("PRAGMA user_version").fetchone()[0]
        return version, {row[0] for row in self._db.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}

    def _reopened(self) -> bool:
        """Take this thread's kept connection to the same file, if there is one (kept_open);
        its schema checked again if the file changed since."""
        kept = getattr(_kept, "stores", None) if getattr(_kept, "on", False) else None
        entry = kept.pop(str(self.path), None) if kept else None
        if entry is None:
            return False
        db, identity, memo = entry
        if identity != _identity(self.path):   # replaced, removed or made read-only since: opened and checked anew
            db.close()
            return False
        self._db, self._memo = db, memo
        if memo.get("checked") != self._changes():
            self._check()
        return True

    def close(self) -> None:
        """Close the database (or keep it open for this thread's next use: kept_open)."""
        if not getattr(_kept, "on", False) or self._db.in_transaction:
            self._db.close()
            return
        kept = _kept.__dict__.setdefault("stores", {})
        other = kept.pop(str(self.path), None)
        if other is not None:   # two opened at once in this thread: one is kept
            other[0].close()
        kept[str(self.path)] = (self._db, _identity(self.path), self._memo)

    def _changes(self) -> tuple[int, int]:
        """Changes whenever the catalogue does: a commit by another connection (SQLite's
        data_version) or by this one (its total changes)."""
        return self._db.execute("PRAGMA data_version").fetchone()[0], self._db.total_changes

    @contextmanager
    def transaction(self) -> Iterator[sqlite3.Connection]:
        """One write transaction: all of it lands, or none of it. A file SQLite cannot write
        (read-only, a full disk) is bad input naming the file, nothing written."""
        try:
            self._db.execute("BEGIN IMMEDIATE")
        except sqlite3.OperationalError as error:
            raise KBError(f"{self.path}: cannot write the trial catalogue ({error}); nothing was written") from None
        try:
            yield self._db
        except sqlite3.OperationalError as error:
            self._db.execute("ROLLBACK")
            raise KBError(f"{self.path}: cannot write the trial catalogue ({error}); nothing was written") from None
        except BaseException:
            self._db.execute("ROLLBACK")
            raise
        try:
            self._db.execute("COMMIT")
        except sqlite3.OperationalError as error:
            self._db.execute("ROLLBACK")
            raise KBError(f"{self.path}: cannot write the trial catalogue ({error}); nothing was written") from None

    def _strategy_id(self, db: sqlite3.Connection, trial: Trial) -> int:
        scene = trial.scene.where()
        db.execute("INSERT OR IGNORE INTO scenes (object, orientation, support, factor) VALUES (?, ?, ?, ?)", scene)
        scene_id = db.execute("SELECT id FROM scenes WHERE object = ? AND orientation = ? AND support = ? AND factor = ?",
                              scene).fetchone()[0]
        steps = tuple(trial.steps)
        if len(steps) != 8:
            raise KBError(f"a strategy has 8 steps, got {len(steps)}")
        db.execute("INSERT OR IGNORE INTO strategies (scene_id, step1, step2, step3, step4, step5, step6, step7, step8) "
                   "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)", (scene_id, *steps))
        return db.execute("SELECT id FROM strategies WHERE scene_id = ? AND step1 = ? AND step2 = ? AND step3 = ? AND "
                          "step4 = ? AND step5 = ? AND step6 = ? AND step7 = ? AND step8 = ?", (scene_id, *steps)).fetchone()[0]

    def _insert(self, db: sqlite3.Connection, trial: Trial) -> int:
        if trial.scene.training != trains_without_receiver(trial.outcome, trial.steps):
            rule = ("a training scene (an approach, no receiver) tries only the pick-up steps 2-4 and is scored"
                    if trial.scene.training else "a scene with a receiver is executed, or scored on step 1 or 5-8")
            raise KBError(f"not a valid trial: {rule}; got outcome {trial.outcome!r} and steps {list(trial.steps)}")
        strategy_id = self._strategy_id(db, trial)
        when = trial.time or datetime.now(timezone.utc).isoformat(timespec="seconds")
        try:
            cursor = db.execute(
                "INSERT INTO trials (strategy_id, outcome, score, failure_mode, source, time, note) VALUES (?, ?, ?, ?, ?, ?, ?)",
                (strategy_id, trial.outcome, trial.score, trial.failure_mode, trial.source, when, trial.note))
        except sqlite3.IntegrityError as error:
            raise KBError(f"not a valid trial ({error}): outcome {trial.outcome!r}, score {trial.score!r}, "
                          f"failure mode {trial.failure_mode!r}, source {trial.source!r}") from None
        return cursor.lastrowid

    def record(self, trial: Trial) -> int:
        """Store one trial (and its scene and strategy if new) in one transaction; its id."""
        with self.transaction() as db:
            return self._insert(db, trial)

    def record_all(self, trials: Iterable[Trial]) -> int:
        """Store many trials in one transaction: all or none. How many."""
        with self.transaction() as db:
            return sum(1 for trial in trials if self._insert(db, trial))

    def import_new(self, trials: Iterable[Trial]) -> tuple[int, int]:
        """Store the trials not already in the catalogue, in one transaction: (added, already
        present). Idempotent: a trial equal in every field (its time included) to one stored is
        not added again, and a file that holds a trial k times adds it until the catalogue does."""
        trials = list(trials)
        with self.transaction() as db:
            present = Counter(self._trials(db).values())
            seen: Counter = Counter()
            added = 0
            for trial in trials:
                seen[trial] += 1
                if seen[trial] > present[trial]:
                    added += bool(self._insert(db, trial))
        return added, len(trials) - added

    def trials(self) -> list[Trial]:
        """Every trial, oldest first."""
        return list(self._trials(self._db).values())

    def trials_by_id(self) -> dict[int, Trial]:
        """Every trial by its id, oldest first."""
        return self._trials(self._db)

    @staticmethod
    def _trials(db: sqlite3.Connection) -> dict[int, Trial]:
        rows = db.execute(
            f"SELECT t.id, {_TRIAL_COLUMNS}"
            " FROM trials t JOIN strategies g ON t.strategy_id = g.id JOIN scenes s ON g.scene_id = s.id ORDER BY t.id")
        return {r[0]: _trial(r[1:]) for r in rows}

    def remove(self, ids: Iterable[int]) -> int:
        """Delete these trials (and what an evaluation run saw of them) in one transaction, then
        the strategies and scenes no trial is left in; how many trials went."""
        ids = sorted(set(ids))
        with self.transaction() as db:
            removed = 0
            for start in range(0, len(ids), 500):   # SQLite's limit on bound parameters
                chunk = ids[start:start + 500]
                marks = ",".join("?" * len(chunk))
                db.execute(f"DELETE FROM attempts WHERE trial_id IN ({marks})", chunk)
                removed += db.execute(f"DELETE FROM trials WHERE id IN ({marks})", chunk).rowcount
            db.execute("DELETE FROM strategies WHERE id NOT IN (SELECT strategy_id FROM trials)")
            db.execute("DELETE FROM scenes WHERE id NOT IN (SELECT scene_id FROM strategies)")
        return removed

    def fingerprint(self) -> str:
        """Changes whenever a trial the networks learn from is added (not a sensor error, which
        says nothing about the strategy): what learned networks are cached by."""
        changes = self._changes()
        if self._memo.get("fingerprint", (None,))[0] == changes:
            return self._memo["fingerprint"][1]
        count, last = self._db.execute("SELECT count(*), coalesce(max(id), 0) FROM trials"
                                       " WHERE failure_mode IS NULL OR failure_mode != 'sensor_error'").fetchone()
        self._memo["fingerprint"] = changes, f"{count}:{last}"
        return f"{count}:{last}"

    def scene_executions(self, scene: Scene) -> list[tuple[tuple[str, ...], str]]:
        """The executions recorded in a scene, oldest first: the strategy's steps and what
        happened (``success``, ``sensor_error`` or ``poor_strategy``)."""
        rows = self._db.execute(
            "SELECT g.step1, g.step2, g.step3, g.step4, g.step5, g.step6, g.step7, g.step8, t.failure_mode"
            " FROM trials t JOIN strategies g ON t.strategy_id = g.id JOIN scenes s ON g.scene_id = s.id"
            " WHERE s.object = ? AND s.orientation = ? AND s.support = ? AND s.factor = ? AND t.outcome != 'score'"
            " ORDER BY t.id", scene.where())
        return [(tuple(row[:8]), row[8] or "success") for row in rows]

    def executions(self, scene: Scene) -> dict[tuple[str, ...], dict[str, int]]:
        """How often each strategy succeeded or failed (by mode) when executed in a scene."""
        result: dict[tuple[str, ...], dict[str, int]] = {}
        for steps, what in self.scene_executions(scene):
            result.setdefault(steps, {"success": 0, "poor_strategy": 0, "sensor_error": 0})[what] += 1
        return result

    # --- evaluation runs (manip evaluate) -----------------------------------------------------
    def start_run(self, run_id: str, parameters: dict) -> None:
        """Record a new evaluation run and its parameters (JSON)."""
        with self.transaction() as db:
            db.execute("INSERT INTO runs (id, started, parameters) VALUES (?, ?, ?)",
                       (run_id, datetime.now(timezone.utc).isoformat(timespec="seconds"), json.dumps(parameters)))

    def run_parameters(self, run_id: str) -> dict | None:
        """The parameters a run was started with (None: no such run)."""
        row = self._db.execute("SELECT parameters FROM runs WHERE id = ?", (run_id,)).fetchone()
        return json.loads(row[0]) if row else None

    def runs(self) -> list[tuple[str, str]]:
        """Every evaluation run: its id and when it started, oldest first."""
        return [tuple(row) for row in self._db.execute("SELECT id, started FROM runs ORDER BY started, rowid")]

    def record_attempts(self, run_id: str, scene: int, attempts: Iterable[Attempt]) -> None:
        """Store a scene's attempts (each a trial and what the simulation saw) in one
        transaction: a run interrupted in a scene has all of its attempts or none."""
        with self.transaction() as db:
            for attempt in attempts:
                trial_id = self._insert(db, attempt.trial)
                db.execute("INSERT INTO attempts (trial_id, run_id, scene, attempt, rank, detail) VALUES (?, ?, ?, ?, ?, ?)",
                           (trial_id, run_id, scene, attempt.number, attempt.rank, json.dumps(attempt.detail)))

    def run_attempts(self, run_id: str) -> list[tuple[int, Attempt]]:
        """A run's attempts with their scenes, in scene and attempt order."""
        rows = self._db.execute(
            f"SELECT a.scene, a.attempt, a.rank, a.detail, {_TRIAL_COLUMNS}"
            " FROM attempts a JOIN trials t ON a.trial_id = t.id JOIN strategies g ON t.strategy_id = g.id"
            " JOIN scenes s ON g.scene_id = s.id WHERE a.run_id = ? ORDER BY a.scene, a.attempt", (run_id,))
        return [(r[0], Attempt(_trial(r[4:]), r[1], r[2], json.loads(r[3]))) for r in rows]

    def reset(self, seed: Callable[[], Iterable[Trial]]) -> Path:
        """Back the catalogue up beside itself (``<name>.bak``, the whole file) and put back what
        a new one holds: ``seed()``'s trials, no runs. One transaction: all of it, or none."""
        backup = self.path.with_name(self.path.name + ".bak")
        target = sqlite3.connect(backup)
        try:
            self._db.backup(target)
        finally:
            target.close()
        trials = list(seed())
        with self.transaction() as db:
            for table in ("attempts", "runs", "trials", "strategies", "scenes"):   # children first
                db.execute(f"DELETE FROM {table}")
            for trial in trials:
                self._insert(db, trial)
        return backup

    def count(self) -> int:
        """How many trials are stored."""
        return self._db.execute("SELECT count(*) FROM trials").fetchone()[0]


#: The columns :func:`_trial` reads, in order (after the table prefixes s, g and t).
_TRIAL_COLUMNS = ("s.object, s.orientation, s.support, s.factor, g.step1, g.step2, g.step3, g.step4, g.step5, g.step6,"
                  " g.step7, g.step8, t.outcome, t.score, t.failure_mode, t.source, t.time, t.note")


def _trial(row) -> Trial:
    """A trial from a row of :data:`_TRIAL_COLUMNS`."""
    obj, orientation, support, factor, *rest = row
    steps, (outcome, score, failure_mode, source, when, note) = tuple(rest[:8]), rest[8:]
    return Trial(Scene.keyed(obj, orientation, support, factor, training=trains_without_receiver(outcome, steps)), steps,
                 outcome, source, score, failure_mode, when, note)


#: The steps a training scene (an approach, no receiver) can try: the pick-up's extension,
#: grasp and retraction. Its approach is the scene's; the delivery needs a receiver.
PICK_UP_TRAINING_STEPS = (2, 3, 4)


def trains_without_receiver(outcome: str, steps: tuple[str, ...]) -> bool:
    """Whether a trial's scene is a training scene (its factor an approach): a scored trial that
    tries only pick-up steps. A scored trial of the approach or a delivery step (the
    self-exploration's deliveries) was played with a receiver, as executions are."""
    return outcome == "score" and all(value == UNTRIED for n, value in enumerate(steps, start=1)
                                      if n not in PICK_UP_TRAINING_STEPS)


#: The values the catalogue's columns take (its schema's CHECKs), for a CSV row's message.
OUTCOMES = ("score", "success", "failure")
SOURCES = ("training", "experiment", "simulation", "user")
FAILURE_MODES = ("sensor_error", "poor_strategy")


#: The largest CSV file imported (about a million trials; the shipped ones are 1.1 MB): a bigger
#: one is refused before it is read. A field may hold at most 128 KiB (the csv module's limit).
MAX_CSV_BYTES = 256 * 1024 * 1024


def read_csv(path: Path) -> list[Trial]:
    """Trials from a CSV file with :data:`CSV_COLUMNS`; a bad row names its line and field."""
    return [trial for _, trial in read_csv_lines(path)]


def read_csv_lines(path: Path) -> list[tuple[int, Trial]]:
    """:func:`read_csv`'s trials, each with the line of the file it was read from."""
    try:
        size = path.stat().st_size
        if size > MAX_CSV_BYTES:
            raise KBError(f"{path}: {size:,} bytes; a trial CSV file may have at most {MAX_CSV_BYTES:,}")
        handle = open(path, newline="", encoding="utf-8")
    except OSError as error:
        raise KBError(f"{path}: cannot read: {error.strerror}") from None
    reader = csv.DictReader(handle)
    try:
        with handle:
            return _read_rows(path, reader)
    except UnicodeDecodeError as error:
        raise KBError(f"{path}: not UTF-8 text (byte 0x{error.object[error.start]:02x} at offset {error.start})") from None
    except csv.Error as error:  # a field over the csv module's limit (128 KiB), a NUL byte, ...
        raise KBError(f"{path}:{reader.line_num + 1}: not a CSV row manip reads: {error}") from None


def _read_rows(path: Path, reader: csv.DictReader) -> list[tuple[int, Trial]]:
    missing = [c for c in CSV_COLUMNS if c not in (reader.fieldnames or []) and c not in ("note", "time", "score", "failure_mode")]
    if missing:
        raise KBError(f"{path}:1: missing columns: {', '.join(missing)}")
    trials = []
    for row in reader:
        line = reader.line_num
        if None in row or None in row.values():  # csv.DictReader's marks of a long or a short row
            more = "more" if None in row else "fewer"
            raise KBError(f"{path}:{line}: the row has {more} fields than the header's {len(reader.fieldnames)}")
        score = row.get("score") or None
        if score is not None:
            if score not in ("0", "1", "2"):
                raise KBError(f"{path}:{line}: field 'score': must be 0, 1 or 2, got {score!r}")
            score = int(score)
        for field, allowed in (("outcome", OUTCOMES), ("source", SOURCES), ("failure_mode", FAILURE_MODES)):
            value = row.get(field) or None
            if value is not None and value not in allowed:
                raise KBError(f"{path}:{line}: field '{field}': must be one of {', '.join(allowed)}, got {value!r}")
        outcome, failure_mode = row["outcome"], row.get("failure_mode") or None
        if (outcome == "score") != (score is not None):
            raise KBError(f"{path}:{line}: field 'score': a trial of outcome score has one (0, 1 or 2), any other none; "
                          f"got outcome {outcome!r} and score {row.get('score')!r}")
        if (outcome == "failure") != (failure_mode is not None):
            raise KBError(f"{path}:{line}: field 'failure_mode': a trial of outcome failure has one "
                          f"({', '.join(FAILURE_MODES)}), any other none; got outcome {outcome!r} and {failure_mode!r}")
        for n in range(1, 9):
            if not _is_term(row[f"step{n}"]):
                raise KBError(f"{path}:{line}: field 'step{n}': a step value is a term such as "
                              f"grasp(unimanual_power_grab,part(rope),1) or {UNTRIED} (not tried), got {row[f'step{n}']!r}")
        steps = tuple(row[f"step{n}"] for n in range(1, 9))
        scene = Scene.keyed(row["object"], row["orientation"], row["support"], row["factor"],
                            training=trains_without_receiver(row["outcome"], steps))
        trials.append((line, Trial(scene, steps, row["outcome"], row["source"], score,
                                   row.get("failure_mode") or None, row.get("time") or None, row.get("note") or None)))
    return trials


def _is_term(text: str) -> bool:
    if text == UNTRIED:
        return True
    try:
        parse_step(text)
    except KBError:
        return False
    return True


def write_csv(trials: list[Trial], handle) -> None:
    """Trials as CSV with :data:`CSV_COLUMNS`."""
    writer = csv.writer(handle)
    writer.writerow(CSV_COLUMNS)
    for t in trials:
        writer.writerow([*t.scene.where(), *t.steps, t.outcome,
                         "" if t.score is None else t.score, t.failure_mode or "", t.source, t.time or "", t.note or ""])


def write_csv_file(path: Path, trials: list[Trial]) -> None:
    """Trials as a CSV file, replacing ``path`` whole (a reader sees the old file or the new)."""
    buffer = io.StringIO()
    write_csv(trials, buffer)
    replace_text(Path(path), buffer.getvalue())


def replace_text(path: Path, text: str) -> None:
    """Write ``text`` to a temporary file beside ``path``, then rename it over ``path``; a path
    that cannot be written (a folder, below a file, unwritable) is bad input, nothing written."""
    if path.is_dir():
        raise KBError(f"{path}: is a folder: name a file to write")
    temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(temporary, "w", newline="", encoding="utf-8") as handle:
            handle.write(text)
        os.replace(temporary, path)
    except OSError as error:
        raise KBError(f"{path}: cannot write: {os_reason(path, error)}; nothing was written") from None
    finally:
        try:
            temporary.unlink(missing_ok=True)
        except OSError:  # its folder is not one: nothing was made there
            pass


def os_reason(path: Path, error: OSError) -> str:
    """Why the system refused a path, in words: a folder on the way that is a file is named."""
    if isinstance(error, (FileExistsError, NotADirectoryError)):
        blocking = next((p for p in Path(path).parents if p.exists()), None)
        if blocking is not None and not blocking.is_dir():
            return f"{blocking} is not a folder"
    return error.strerror or str(error)
