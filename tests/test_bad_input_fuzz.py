"""Bad input never gives a traceback: seeded random mutations of descriptors and rule files
end with exit status 0 or 2 and, for 2, one message."""

from __future__ import annotations

import random

import pytest
import yaml

from conftest import KB

REPLACEMENTS = [None, -1, 0, "zero", True, [], {}, [1, 2], {"x": 1}, 1e9, "", "Upper Case"]


def _mutations(seed: int, count: int):
    rng = random.Random(seed)
    files = sorted((KB / "descriptors").rglob("*.yaml"))
    for _ in range(count):
        path = rng.choice(files)
        data = yaml.safe_load(path.read_text())
        # pick a random leaf (following mappings and lists) and replace it
        node, key = data, None
        for _ in range(6):
            keys = list(node) if isinstance(node, dict) else list(range(len(node))) if isinstance(node, list) else []
            if not keys:
                break
            key = rng.choice(keys)
            if isinstance(node[key], (dict, list)) and node[key] and rng.random() < 0.7:
                node = node[key]
                continue
            break
        if key is None:
            continue
        node[key] = rng.choice(REPLACEMENTS)
        yield path.relative_to(KB), yaml.safe_dump(data)


@pytest.mark.parametrize("seed", range(6))
def test_mutated_descriptors_are_accepted_or_refused_cleanly(run, kb_copy, seed):
    for relative, text in _mutations(seed, 8):
        target = kb_copy / relative
        original = target.read_text()
        target.write_text(text)
        code, out, err = run("scenes", "--kb", kb_copy)
        assert code in (0, 2), (relative, err)
        assert "Traceback" not in err, (relative, text, err)
        if code == 2:
            assert len([line for line in err.splitlines() if line.startswith("manip: error:")]) == 1, err
        target.write_text(original)


@pytest.mark.parametrize("text", ["p(X) :- q(X", "p :- not not not.", "#const n = .", "p(1..).", ":- #count { X : q(X) } > .",
                                  "#include \"missing.lp\".", "p(\"unterminated).", "#show 1 +."])
def test_broken_rule_files_are_refused_cleanly(run, tmp_path, text):
    rule = tmp_path / "broken.lp"
    rule.write_text(text + "\n")
    code, out, err = run("query", "object(O)", "--rules", rule)
    assert code == 2 and "Traceback" not in err
    assert str(rule) in err or "missing.lp" in err


def test_a_rule_file_that_is_not_utf8_names_the_line_and_column(run, tmp_path):
    """clingo cannot report a token holding such a byte (its logger aborts): refused before parsing."""
    rule = tmp_path / "latin1.lp"
    rule.write_bytes(b"p(1).\nq(\xff) :- p(1).\n")
    code, out, err = run("query", "p(X)", "--rules", rule)
    assert code == 2 and f"{rule}:2:3: not UTF-8 text (byte 0xff)" in err and "Traceback" not in err
