"""Conventions users expect of a command line (issue 16 item 7): --version, a closed pipe."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from conftest import rigid_object

ROOT = Path(__file__).resolve().parents[1]


def test_version(run):
    code, out, _ = run("--version")
    assert code == 0 and out.startswith("manip 0.") and out.strip() != "manip unknown"


def test_a_closed_pipe_ends_quietly_with_the_sigpipe_status(cache_dir):
    """`manip ... --json | head -c 10`: the reader goes away after 10 bytes of a 100 KB answer."""
    process = subprocess.Popen([sys.executable, "-m", "engine", "scenes", "--set", "training", "--explain", "--json"],
                               cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert process.stdout.read(10).startswith(b"{")
    process.stdout.close()
    err = process.stderr.read().decode()
    assert process.wait(timeout=120) == 141, err
    assert "Traceback" not in err and "BrokenPipe" not in err and "Exception ignored" not in err, err


def test_numbers_that_are_not_finite_are_refused_by_option(run):
    code, _, err = run("evaluate", "--noise-scale", "nan")
    assert code == 2 and "argument --noise-scale: must be a finite number, got 'nan'" in err
    code, _, err = run("intake", "mesh.obj", "--scale", "inf")
    assert code == 2 and "argument --scale: must be a finite number, got 'inf'" in err


def test_more_workers_than_cores_run_as_many_as_there_are_cores_and_say_so(capsys):
    import argparse

    from engine.cli.common import workers_from_args

    workers = workers_from_args(argparse.Namespace(cluster=None), None, 1000)
    cores = os.cpu_count() or 1
    assert workers.processes == cores and f"--workers 1000: this machine has {cores} cores" in capsys.readouterr().err
    assert workers_from_args(argparse.Namespace(cluster="tcp://head:8786"), None, 1000).processes == 1000


def test_quiet_silences_progress_and_notices_but_not_warnings(run, tmp_path):
    rule = tmp_path / "typo.lp"
    rule.write_text("heavy(O) :- objct(O).\n")
    # an object whose geometry is in no cache yet, another for the quiet run
    for name, size in (("loud_block", "[3, 2, 1]"), ("quiet_block", "[3, 2, 1.5]")):
        (tmp_path / f"{name}.yaml").write_text(rigid_object(name, f"{{name: body, shape: box, size: {size}}}"))
    code, _, loud = run("query", "object(O)", "--descriptors", tmp_path / "loud_block.yaml", "--rules", rule)
    assert code == 0 and "manip: computing the geometry of loud_block ..." in loud and "manip: warning:" in loud
    code, _, quiet = run("query", "object(O)", "--descriptors", tmp_path / "quiet_block.yaml", "--rules", rule, "--quiet")
    assert code == 0 and "computing the geometry" not in quiet and "manip: warning:" in quiet


def test_the_progress_bar_is_tqdms_on_a_terminal_and_lines_in_a_log():
    import io

    from engine.progress import ProgressBar, set_quiet

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    terminal, log = Terminal(), io.StringIO()
    for stream in (terminal, log):
        bar = ProgressBar("checks", stream=stream)
        for done in range(1, 21):
            bar(done, 20, f"scene {done}")
    assert "checks" in terminal.getvalue() and "20/20" in terminal.getvalue() and "\r" in terminal.getvalue()
    lines = log.getvalue().splitlines()
    assert len(lines) == 11 and lines[-1].startswith("checks [") and "20/20" in lines[-1]  # the first, then each tenth
    # the time left comes from the rate since the first report, not from the first job alone
    assert "time left not known yet" in lines[0] and "s left" in lines[1] and lines[-1].endswith("s, done - scene 20")
    set_quiet(True)
    try:
        silent = io.StringIO()
        ProgressBar("checks", stream=silent)(1, 1)
        assert silent.getvalue() == ""
    finally:
        set_quiet(False)


def _commands():
    from engine.parser import get_parser

    commands = next(a for a in get_parser()._actions if a.dest == "command")
    return commands.choices


def test_every_command_has_a_summary_and_an_example_in_its_help(run):
    from engine.parser import EXAMPLES

    assert set(EXAMPLES) == set(_commands())
    for name in _commands():
        code, out, _ = run(name, "--help")
        assert code == 0
        lines = out.splitlines()
        summary = lines[lines.index("") + 1]   # after the usage lines
        assert summary[0].isupper() and summary.endswith("."), (name, summary)
        assert lines[-2:] == ["example:", f"  {EXAMPLES[name]}"], (name, lines[-2:])


def test_every_example_is_a_valid_command_line_and_the_quick_ones_run(run, catalogue):
    import shlex

    from engine.parser import EXAMPLES, get_parser

    for example in EXAMPLES.values():
        words = shlex.split(example)
        assert words[0] == "manip"
        get_parser().parse_args(words[1:])   # exits 2 on a bad one
    for name in ("scenes", "repertoire", "affordances", "plan", "explain", "query", "bn"):
        words = shlex.split(EXAMPLES[name])[1:]
        extra = ["--db", catalogue] if name in ("plan", "explain", "bn") and "--db" in _commands()[name].format_help() else []
        code, out, err = run(*words, *extra)
        assert code == 0 and out, (name, err)


def test_json_paths_are_absolute_from_every_folder_and_text_paths_relative(run, catalogue, tmp_path, monkeypatch):
    from conftest import KB

    scene = ["explain", "--object", "box_with_handles", "--orientation", "flat", "--support", "hang", "--receiver", "xylo"]
    monkeypatch.chdir(KB.parent)
    here = json.loads(run(*scene, "--json")[1])["summary"]["no_option"]
    text = run(*scene)[1]
    monkeypatch.chdir(tmp_path)
    elsewhere = json.loads(run(*scene, "--json")[1])["summary"]["no_option"]
    assert here and here == elsewhere   # Scenario D: impossible at step 7
    assert all(Path(r["location"].rsplit(":", 1)[0]).is_absolute() for r in here)
    assert "(kb/constraints/" in text   # text for people: relative to the folder it is read in


def test_ctrl_c_while_the_answer_is_printed_is_status_130_and_one_line(run, monkeypatch):
    import engine.cli as cli

    def interrupted(output, args):
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, "_print", interrupted)
    code, out, err = run("repertoire", "--agent", "nexi")
    assert code == 130 and err.strip().splitlines()[-1] == "manip: interrupted" and "Traceback" not in err


def test_an_interrupt_caught_after_it_passed_through_exec_does_not_end_python_m_engine_by_sigint(tmp_path):
    """CPython marks a KeyboardInterrupt that leaves an ``exec`` of a string (a dataclass being
    made while Ctrl-C lands in an import) as unhandled, even once caught; under ``python -m``
    the interpreter then kills itself by SIGINT at exit (seen as status -2 after "manip:
    interrupted", 1 run in 5). ``python -m engine`` clears the mark: its status is its own."""
    (tmp_path / "interrupted_then_manip.py").write_text(
        "import runpy\n"
        "import engine.cli\n"
        "command = engine.cli.main\n"
        "def main(argv=None):\n"   # the command, then a Ctrl-C through an exec, caught, as the last such exec
        "    status = command(argv)\n"
        "    try:\n"
        "        exec('raise KeyboardInterrupt')\n"
        "    except KeyboardInterrupt:\n"
        "        pass\n"
        "    return status\n"
        "engine.cli.main = main\n"
        "runpy.run_module('engine', run_name='__main__', alter_sys=True)\n")
    command = ["trials", "count", "--db", str(tmp_path / "trials.sqlite3")]   # one that returns its status
    plain = subprocess.run([sys.executable, "-m", "engine", *command], cwd=ROOT, capture_output=True, text=True,
                           timeout=60)
    result = subprocess.run([sys.executable, "-m", "interrupted_then_manip", *command], cwd=tmp_path,
                            env={**os.environ, "PYTHONPATH": str(ROOT)}, capture_output=True, text=True, timeout=60)
    assert plain.returncode >= 0 and result.returncode == plain.returncode, (result.returncode, result.stderr)
