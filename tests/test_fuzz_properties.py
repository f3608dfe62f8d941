"""Property-based fuzzing of what users hand manip (issue 16, item 5): hypothesis generates
command lines, CSV rows, rule files and descriptor fields, valid and invalid, and the oracle is
the same for all — the command ends with its status (0, 2 for bad input, 1 where a check
disagrees), never with an exception, and a catalogue an import refused is left as it was.

Seeded and bounded: ``derandomize=True`` draws the same examples on every run, and each property
tries a fixed number of them (``EXAMPLES``)."""

from __future__ import annotations

import csv
import shutil

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import KB
from engine.trials import CSV_COLUMNS, TrialStore

EXAMPLES = 12
FUZZ = settings(max_examples=EXAMPLES, derandomize=True, deadline=None, database=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])

#: Words a user might type: names the knowledge base knows, near misses, numbers and junk.
WORDS = ["cylinder", "box_with_handles", "ring_on_rope", "teapot", "flat", "upright", "sideways", "table", "hang",
         "floor", "moon", "human", "xylo", "bin", "nexi", "maddox", "-1", "0", "3", "99999999999", "nan", "inf", "",
         "x" * 300, "é", "affords(O,X)", "config(", "crate:30x12x30@58,106", "crate:0x1@", "Crate:1x1x1@1,1"]
OPTIONS = ["--object", "--orientation", "--support", "--receiver", "--manipulator", "--top", "--step", "--value",
           "--set", "--agent", "--obstacle", "--human-attentive", "--json", "--quiet", "--compact", "--detail",
           "--approach-object", "--approach-receiver", "--format", "--why", "--why-not"]
#: Commands quick enough to run many times (no simulation of a whole scene set).
COMMANDS = ["plan", "explain", "affordances", "query", "scenes", "repertoire", "navigate", "bn"]


def _finished(code) -> None:
    assert code in (0, 1, 2), code


@FUZZ
@given(command=st.sampled_from(COMMANDS), words=st.lists(st.sampled_from(OPTIONS + WORDS), max_size=8))
def test_any_command_line_ends_with_a_status_never_an_exception(run, catalogue, command, words):
    code, out, err = run(command, *words, "--db", catalogue)
    _finished(code)
    assert "Traceback" not in err
    if code == 2:
        assert "error" in err and not out


CELL = st.one_of(st.sampled_from(WORDS + ["score", "success", "failure", "training", "user", "sensor_error", "2",
                                          "-", "approach(front)", "extend(forward,2)", "grasp(x,y", "2026-12-12"]),
                 st.text(alphabet="ab(),- \"\n\x00é", max_size=12))


@FUZZ
@given(rows=st.lists(st.lists(CELL, min_size=len(CSV_COLUMNS) - 2, max_size=len(CSV_COLUMNS) + 1), min_size=1, max_size=4))
def test_any_csv_import_ends_with_a_status_and_a_refused_one_changes_nothing(run, catalogue, tmp_path, rows):
    path = tmp_path / "rows.csv"
    with open(path, "w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(CSV_COLUMNS)
        writer.writerows(rows)
    before = _contents(catalogue)
    code, out, err = run("trials", "import", path, "--db", catalogue)
    _finished(code)
    assert "Traceback" not in err
    if code == 2:
        assert _contents(catalogue) == before
    else:
        assert len(_contents(catalogue)) <= len(before) + len(rows)


def _contents(catalogue) -> list:
    store = TrialStore(catalogue)
    try:
        return store.trials()
    finally:
        store.close()


FRAGMENTS = ["p(X) :- object(X).", "q :- not p(cylinder).", "rejected(3, V, user(fuzz), ()) :- candidate(3, V).",
             "p(", ":- .", "#script (python) import os #end.", "n(1..5).", "catalogue(a, b).", "rank_key(x, y, z).",
             "objct(O) :- object(O).", "%@ user(fuzz): a rule", "#show p/1.", "\u00e9t\u00e9(a).", "X :- Y."]


@FUZZ
@given(fragments=st.lists(st.sampled_from(FRAGMENTS), min_size=1, max_size=5), latin1=st.booleans())
def test_any_rule_file_ends_with_a_status_never_an_exception(run, tmp_path, fragments, latin1):
    path = tmp_path / "user.lp"
    path.write_bytes("\n".join(fragments).encode("latin-1" if latin1 else "utf-8"))
    code, out, err = run("query", "p(X)", "--rules", path)
    _finished(code)
    assert "Traceback" not in err


VALUES = st.recursive(st.one_of(st.none(), st.booleans(), st.integers(-10, 10**6), st.floats(allow_nan=True),
                                st.sampled_from(WORDS)),
                      lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.sampled_from(WORDS[:8]), inner, max_size=3),
                      max_leaves=6)


@FUZZ
@given(field=st.sampled_from(["parts", "properties", "orientations", "name", "label", "kind", "set", "material"]),
       value=VALUES)
def test_any_descriptor_field_ends_with_a_status_never_an_exception(run, tmp_path, field, value):
    kb = tmp_path / "kb"
    if not kb.exists():
        shutil.copytree(KB, kb)
    path = kb / "descriptors" / "objects" / "foam_ball.yaml"
    data = yaml.safe_load((KB / "descriptors" / "objects" / "foam_ball.yaml").read_text())
    data[field] = value
    path.write_text(yaml.safe_dump(data))
    code, out, err = run("affordances", "foam_ball", "--kb", kb)
    _finished(code)
    assert "Traceback" not in err
