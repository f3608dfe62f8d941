"""`manip query`: atom patterns with variables over the knowledge base, optionally one scene."""

from __future__ import annotations

import json

import pytest

from engine.errors import KBError
from engine.pattern import find, parse_pattern


def test_pattern_parsing_and_matching(reasoner):
    pattern = parse_pattern("affords(O,roll_when_tapped)")
    objects = {str(b["O"]) for _, b in find(pattern, reasoner.solve().atoms)}
    # rule 9 over the meshes: objects that rest on a round side somewhere; rule 29 keeps the rest out
    assert objects == {"cylinder", "foam_ball", "inflatable_ball", "balls_on_rope"}
    same_var = parse_pattern("desc_same_orientation(O,X,X)")
    assert find(same_var, reasoner.solve().atoms) == []
    nested = parse_pattern("drop(experiment,scene(O,upright,floor,bin),L,_)")
    assert {str(b["O"]) for _, b in find(nested, reasoner.solve().atoms)} >= {"box_with_handles", "balls_on_rope"}


@pytest.mark.parametrize("text, column", [("affords(O", 10), ("affords(O,,)", 11), ("X", 1), ("affords(O) extra", 12), ("a(#)", 3)])
def test_bad_patterns_name_the_column(text, column):
    with pytest.raises(KBError, match=f"query pattern:1:{column}:"):
        parse_pattern(text)


def test_query_cli_with_and_without_a_scene(run):
    code, out, err = run("query", "affords(O,roll_when_tapped)")
    assert code == 0, err
    assert "affords(cylinder,roll_when_tapped)" in out.splitlines()
    code, out, _ = run("query", "affords(O,A)", "--scene", "experiment:52", "--json")
    records = json.loads(out)  # scene 52: inflatable ball, floor, flat, bin
    assert records and {r["bindings"]["O"] for r in records} == {"inflatable_ball"}
    assert "affords(inflatable_ball,roll_when_tapped)" in {r["atom"] for r in records}
    code, out, _ = run("query", "affords(O,A)", "--object", "box", "--orientation", "upright", "--support", "floor")
    assert code == 0 and "cylinder" not in out
    code, _, err = run("query", "affords(O", "--object", "box")
    assert code == 2 and "query pattern:1:10:" in err
    code, _, err = run("query", "object(O)", "--scene", "experiment:99")
    assert code == 2 and "scenes 1 to 60" in err


def test_reading_a_predicate_the_knowledge_base_never_defines_is_an_error(reasoner):
    from engine.answers import read_step_names

    answer = reasoner.solve({"object": "cylinder"})
    assert read_step_names(answer)[3] and answer.rows("affords", 2)   # defined: read as usual
    assert answer.rows("desc_part_role", 3) == []                    # #defined input, no such facts: empty
    with pytest.raises(KBError, match="never defines affordz/2"):
        answer.rows("affordz", 2)                                     # a misspelt predicate is not an empty answer
    shown = reasoner.solve({"object": "cylinder"}, shown_only=True)
    with pytest.raises(KBError, match=r"never shows \(kb/show.lp\) affords/2"):
        shown.rows("affords", 2)                                      # defined, but not in an answer of shown atoms


def test_a_rule_file_that_no_longer_defines_what_the_engine_reads_is_one_message(run, kb_copy):
    steps = kb_copy / "strategies" / "vocabulary.lp"
    text = steps.read_text()
    assert "step_name(" in text
    steps.write_text(text.replace("step_name(", "step_title("))
    code, _, err = run("plan", "--kb", str(kb_copy), "--object", "cylinder", "--orientation", "upright",
                       "--support", "floor", "--receiver", "bin", "--no-rank")
    assert code == 2 and "never defines step_name/2" in err and "Traceback" not in err, err


def test_an_answer_of_some_predicates_holds_exactly_their_atoms(reasoner):
    scope = {"object": "ring_on_rope", "orientation": "flat", "support": "table", "receiver": "human"}
    full = reasoner.solve(scope)
    asked = frozenset({("bn_factor", 2), ("bn_target", 2)})
    some = reasoner.solve(scope, reading=asked)
    for name, arity in asked:
        assert sorted(map(str, some.rows(name, arity))) == sorted(map(str, full.rows(name, arity))) != []
    assert len(some.atoms) < len(full.atoms) / 10                   # the candidates, not the model
    with pytest.raises(ValueError, match="holds only"):
        some.rows("affords", 2)                                       # defined, but not asked for
    with pytest.raises(KBError, match="never defines affordz/2"):
        reasoner.solve(scope, reading=frozenset({("affordz", 2)})).rows("affordz", 2)


def test_the_grounded_controls_kept_are_the_most_recently_used(kb, monkeypatch):
    from engine import Reasoner

    reasoner = Reasoner(kb)
    monkeypatch.setattr(reasoner, "CACHED_CONTROLS", 2)
    grounded = []
    control = reasoner._control
    monkeypatch.setattr(reasoner, "_control", lambda facts: grounded.append(1) or control(facts))
    for obj in ("box", "cylinder", "box", "flat_plate", "box", "cylinder"):
        reasoner.solve({"object": obj})
    # box stays (used again before each new object); cylinder is dropped for flat_plate, then back
    assert len(grounded) == 4
