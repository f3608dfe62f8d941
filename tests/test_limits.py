"""Issue 16, item 3: a user rule file whose grounding blows up ends with a message naming it,
within the limits of kb/parameters.yaml, not after minutes of swapping."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from conftest import ROOT, forked_by_fork_server

BLOW_UP = "n(1..100000000).\n"   # a hundred million atoms: gigabytes and minutes


def _limited(kb_copy, seconds: float, megabytes: float):
    path = kb_copy / "parameters.yaml"
    text = path.read_text()
    for key, value in (("grounding_seconds", seconds), ("grounding_memory_mb", megabytes)):
        old = next(line for line in text.splitlines() if line.strip().startswith(f"{key}:"))
        text = text.replace(old, f"  {key}: {value:g}")
    path.write_text(text)


@pytest.mark.parametrize("seconds, megabytes, words", [(600, 300, "needs more than 300 MB"),
                                                       (2, 100000, "took longer than 2 s")])
def test_a_grounding_blow_up_stops_at_the_limit_naming_the_rule_file(run, kb_copy, tmp_path, seconds, megabytes, words):
    _limited(kb_copy, seconds, megabytes)
    rules = tmp_path / "huge.lp"
    rules.write_text(BLOW_UP)
    start = time.monotonic()
    code, out, err = run("query", "p(X)", "--kb", kb_copy, "--rules", rules)
    assert code == 2 and not out and "Traceback" not in err
    assert "huge.lp" in err and words in err and "kb/parameters.yaml" in err
    assert time.monotonic() - start < 60


def test_ctrl_c_while_rules_are_grounded_under_the_limits_stops_the_child_too(kb_copy, tmp_path):
    """The grounding child ignores SIGINT, as the fork server it comes from does: on Ctrl-C the
    command stops it (within limits of ten minutes and 100 GB it would ground for minutes), says
    it was interrupted and exits 130."""
    _limited(kb_copy, 600, 100000)
    rules = tmp_path / "huge.lp"
    rules.write_text(BLOW_UP)
    process = subprocess.Popen([sys.executable, "-m", "engine", "query", "p(X)", "--kb", str(kb_copy), "--rules", str(rules)],
                               cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, start_new_session=True)
    deadline = time.monotonic() + 60
    while not forked_by_fork_server(process.pid) and process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    assert process.poll() is None, "the command ended before its grounding child started"
    os.killpg(process.pid, signal.SIGINT)
    _, err = process.communicate(timeout=60)   # a child left grounding would hold the command for minutes
    assert process.returncode == 130 and err.rstrip().endswith("manip: interrupted") and "Traceback" not in err, err


def test_rule_files_within_the_limits_run_as_before(run, tmp_path):
    rules = tmp_path / "small.lp"
    rules.write_text("p(X) :- object(X).\n")
    code, out, err = run("query", "p(X)", "--rules", rules)
    assert code == 0 and "p(cylinder)" in out, err


def test_a_rule_file_that_does_not_parse_keeps_its_own_message(run, tmp_path):
    rules = tmp_path / "broken.lp"
    rules.write_text("p(X :- q.\n")
    code, out, err = run("query", "p(X)", "--rules", rules)
    assert code == 2 and "broken.lp:1:" in err and "limit" not in err
