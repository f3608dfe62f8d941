"""Explanations a person reads in seconds (issue 17): the cause first, the scaffolding folded,
why-not for what is absent, contrastive questions, numbers in their units."""

from __future__ import annotations

import json
import shutil

import clingo
import pytest

from engine.quantities import Quantity, literal

SCENARIO_D = ["--object", "box_with_handles", "--orientation", "flat", "--support", "hang", "--receiver", "xylo"]
UPRIGHT_CYLINDER_TO_XYLO = ["--object", "cylinder", "--orientation", "upright", "--support", "floor", "--receiver", "xylo"]
#: Atoms that only restate the scene or the vocabulary (kb/explain/presentation.yaml).
SCAFFOLDING = ("scope(", "in_scope(", "config(", "planning_scene(", "sc(", "manipulator(", "desc_role(", "candidate(")


def test_scenario_d_says_the_cause_first_in_at_most_15_lines(run):
    code, out, err = run("explain", *SCENARIO_D)
    assert code == 0, err
    lines = out.splitlines()
    assert len(lines) <= 15, out
    assert lines[0].endswith("impossible: step 7 (IK release maneuver) has no option left")
    # each of step 7's values next, a line each: value, label in words, file:line, the triggering values in inches
    assert lines[1].startswith("  Hang: Constraint 2, may not rotate the object about an axis on its body "
                               "(kb/constraints/table_3_3.lp:")
    assert lines[1].endswith("needs regrasp; ring not over center of mass")
    assert lines[2].startswith("  Open Fingers: criterion(xylo_lay_across), L at least Xylo's arm gap plus a margin (kb/rules.lp:")
    assert lines[2].endswith("largest horizontal dimension 14 in; needs 23 in")
    assert lines[3] == "rejected at other steps:" and lines[4].startswith("  step 3: Push and Collect")
    assert "palm area 16.92 in²; grasped area 712 in²" in out
    assert not any(line.lstrip().startswith(SCAFFOLDING) for line in lines)


def test_the_json_puts_the_summary_before_the_details(run):
    code, out, err = run("explain", *SCENARIO_D, "--json")
    assert code == 0, err
    payload = json.loads(out)
    assert list(payload)[0] == "summary"
    summary = payload["summary"]
    assert summary["impossible_steps"] == [7] and summary["feasible"] == 0
    assert [(r["value"], r["label"]) for r in summary["no_option"]] == [
        ("Hang", "constraint(2)"), ("Open Fingers", "criterion(xylo_lay_across)")]
    assert summary["no_option"][1]["detail"] == "largest horizontal dimension 14 in; needs 23 in"
    assert summary["other_rejections"] and all(r["step"] != 7 for r in summary["other_rejections"])
    # the three grasps of one maneuver rejected for one reason are one line, naming their targets
    grab = [r for r in summary["other_rejections"] if r["value"] == "Unimanual Power Grab"]
    assert sorted(len(r["terms"]) for r in grab) == [1, 2]
    assert len(payload["rejected"]) == sum(len(r["terms"]) for r in summary["no_option"] + summary["other_rejections"])


def test_full_trees_fold_the_scaffolding_and_say_where_facts_come_from(run):
    code, out, err = run("explain", *SCENARIO_D, "--step", "7", "--value", "Open Fingers", "--full")
    assert code == 0, err
    tree = out[out.index("rejected by criterion(xylo_lay_across)"):].splitlines()[1:]
    assert tree[0].startswith("  (the scene: box with handles, flat, on the hang small, to xylo (nexi): ")
    assert not any(line.lstrip().startswith(SCAFFOLDING) for line in tree), out
    assert "  desc_receiving(xylo,arm_gap,22 in)   (kb/descriptors/agents/xylo.yaml: receiving.arm_gap)" in out
    assert "param(xylo_lay_margin,1 in)   (kb/parameters.yaml: reasoning.xylo_lay_margin)" in out
    assert "if 14 in < 22 in+1 in [14 in < 23 in]" in out


def test_what_counts_as_scaffolding_is_declared_in_the_knowledge_base(run, kb_copy):
    presentation = kb_copy / "explain" / "presentation.yaml"
    presentation.write_text(presentation.read_text().replace("planning_scene/5, sc/5,", "planning_scene/5,"))
    code, out, err = run("explain", "--kb", kb_copy, *SCENARIO_D, "--step", "7", "--value", "Open Fingers", "--full")
    assert code == 0, err
    assert "  sc(box_with_handles,flat,hang_small,xylo,nexi)   [" in out and "planning_scene(" not in out


def test_a_negated_condition_is_explained_why_not(run):
    """Push and Collect is rejected because the box does not slide when pushed: rule 6 needs a
    surface support, and the small hanging support is not one."""
    code, out, err = run("explain", *SCENARIO_D, "--step", "3", "--value", "Push and Collect", "--full")
    assert code == 0, err
    assert "if not affords(box_with_handles,slide_when_pushed,flat,hang_small)" in out
    assert "affords(box_with_handles,slide_when_pushed,flat,hang_small) does not hold" in out
    assert "[rule(6) kb/rules.lp:26] fails at: surface(hang_small)" in out
    assert ("given: desc_support_type(hang_small,hanging) (kb/descriptors/supports/hang_small.yaml: type)") in out
    code, out, _ = run("explain", *SCENARIO_D, "--step", "3", "--value", "Push and Collect", "--json")
    root = json.loads(out)["rejected"][0]["explanation"]["tree"]
    why = root["why_not"][root["conditions"].index("not affords(box_with_handles,slide_when_pushed,flat,hang_small)")]
    affordance = why["attempts"][0]["missing"]
    assert [a["label"] for a in affordance["attempts"]] == ["rule(6)", "rule(6)"]
    assert affordance["attempts"][0]["failed"] == "surface(hang_small)" and affordance["attempts"][0]["kind"] == "missing"


def test_why_not_through_two_levels_down_to_a_comparison(run):
    """Figure 4-18(a): the upright cylinder is not laid across Xylo's arms: affords/4 needs an
    affordance/5, whose rule fails at L >= gap + margin, 6 in against 23 in."""
    code, out, err = run("explain", *UPRIGHT_CYLINDER_TO_XYLO, "--why-not", "affords(cylinder, lay_across(xylo), upright, floor)")
    assert code == 0, err
    assert "affords(cylinder, lay_across(xylo), upright, floor) does not hold in the scene cylinder, upright, on the floor" in out
    assert "[criterion(xylo_lay_across) kb/rules.lp:136] fails at: 6 in >= 22 in+1 in [6 in >= 23 in]   (false)" in out
    code, out, _ = run("explain", *UPRIGHT_CYLINDER_TO_XYLO, "--why-not", "affords(cylinder, lay_across(xylo), upright, floor)",
                       "--json")
    payload = json.loads(out)
    assert payload["holds"] is False
    deeper = payload["why_not"]["attempts"][0]["missing"]["attempts"][0]
    assert deeper["kind"] == "comparison" and deeper["label"] == "criterion(xylo_lay_across)"
    # and the same rejection, in the scene's summary (Figure 4-18a)
    code, out, _ = run("explain", *UPRIGHT_CYLINDER_TO_XYLO)
    assert ("  Open Fingers: criterion(xylo_lay_across), L at least Xylo's arm gap plus a margin (kb/rules.lp:136): "
            "largest horizontal dimension 6 in; needs 23 in") in out


def test_why_not_of_a_user_rule_down_to_an_aggregate(run, tmp_path):
    rules = tmp_path / "two_handled.lp"
    rules.write_text("%@ user(two_handled): An object with two handles.\ntwo_handled(O) :- handle_count(O, 2).\n")
    code, out, err = run("explain", "--rules", rules, "--why-not", "two_handled(cylinder)", "--json")
    assert code == 0, err
    attempt = json.loads(out)["why_not"]["attempts"][0]
    assert attempt["label"] == "user(two_handled)" and attempt["location"].endswith("two_handled.lp:2")
    assert attempt["failed"] == "handle_count(cylinder,2)" and attempt["kind"] == "missing"
    deeper = attempt["missing"]["attempts"][0]
    assert deeper["kind"] == "aggregate" and deeper["failed"].endswith("[= 0]")
    code, out, _ = run("explain", "--rules", rules, "--why", "two_handled(box_with_handles)")
    assert "two_handled(box_with_handles)   [user(two_handled)" in out and "handle_count(box_with_handles,2)" in out


def test_a_user_rule_files_rejection_is_summarised_with_its_file_and_line(run, tmp_path):
    rules = tmp_path / "no_front.lp"
    rules.write_text("%@ user(no_front_approach): Never approach the object from the front.\n"
                     "rejected(1, approach(front), user(no_front_approach), (approach(front),)) :- sc(_, _, _, _, _).\n")
    scene = ["--object", "box", "--orientation", "flat", "--support", "table", "--receiver", "human"]
    code, out, err = run("explain", "--rules", rules, *scene)
    assert code == 0, err
    line = next(line for line in out.splitlines() if "user(no_front_approach)" in line)
    assert line.startswith("  step 1: Approach object from the front: user(no_front_approach) (")
    assert "no_front.lp:2): approach front" in line


def test_why_and_why_not_answer_for_atoms_that_hold_or_not_and_refuse_bad_ones(run):
    code, out, err = run("explain", "--why", "affords(cylinder, roll_when_tapped, flat, table)", "--object", "cylinder")
    assert code == 0, err
    assert "affords(cylinder,roll_when_tapped,flat,table)   [kb/rules.lp:" in out and "[rule(9) kb/rules.lp:" in out
    assert "geom_rolls(cylinder,flat,table)   (computed from the meshes of cylinder, turned flat, resting on table)" in out
    code, out, _ = run("explain", "--why-not", "affords(cylinder, roll_when_tapped, flat, table)", "--object", "cylinder")
    assert code == 0 and "holds in object cylinder: why not does not apply; why:" in out
    code, out, _ = run("explain", "--why-not", "nonsense_predicate(1)")
    assert code == 0 and "the knowledge base has no rule and no fact of nonsense_predicate/1" in out
    code, out, err = run("explain", "--why", "affords(cylinder,")
    assert code == 2 and "--why: 'affords(cylinder,' is not an atom" in err and "Traceback" not in err


def test_a_feasible_strategy_is_told_what_puts_it_behind_rank_1(run, catalogue):
    scene = ["--object", "box_with_handles", "--support", "table", "--orientation", "flat", "--receiver", "human"]
    code, out, err = run("plan", *scene, "--db", catalogue, "--json")
    assert code == 0, err
    ranked = json.loads(out)
    first, second = (" | ".join(step["value"] for step in s["steps"]) for s in ranked[:2])
    code, out, err = run("explain", *scene, "--db", catalogue, "--strategy", second, "--json")
    assert code == 0, err
    ranking = json.loads(out)["ranking"]
    assert ranking["rank"] == 2 and ranking["behind_rank1"] == ranked[1]["reason"]
    assert [s["value"] for s in ranking["rank1"]["steps"]] == [s["value"] for s in ranked[0]["steps"]]
    code, out, _ = run("explain", *scene, "--db", catalogue, "--strategy", first)
    assert f"it is the rank-1 strategy of {len(ranked)}" in out


def test_png_without_graphviz_says_how_to_get_it(run, tmp_path, monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda name, *a, **k: None)  # as on a machine without Graphviz
    picture = tmp_path / "d.png"
    code, _, err = run("explain", *SCENARIO_D, "--step", "7", "--format", "dot", "--png", picture)
    assert code == 2 and "apt-get install graphviz" in err and "Traceback" not in err
    assert not picture.exists()


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz (the system package) is not installed: no picture to draw")
def test_png_draws_the_folded_tree_where_graphviz_is_installed(run, tmp_path):
    picture = tmp_path / "d.png"
    code, _, err = run("explain", *SCENARIO_D, "--step", "7", "--format", "dot", "--png", picture)
    assert code == 0, err
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_dot_picture_is_folded_and_has_each_edge_once(run):
    code, out, err = run("explain", *SCENARIO_D, "--format", "dot")
    assert code == 0, err
    edges = [line.strip() for line in out.splitlines() if "->" in line]
    assert len(edges) == len(set(edges))
    assert "scope(" not in out and "planning_scene(" not in out
    assert "14 in" in out and "does not hold" in out and "rejected by Constraint 2" in out


def test_a_bad_presentation_file_names_the_file_and_field(run, kb_copy):
    presentation = kb_copy / "explain" / "presentation.yaml"
    text = presentation.read_text()
    for bad, field in ((text.replace("desc_height/2: {units: [~, in]", "desc_height/2: {units: [in]"), "units.facts.desc_height/2.units"),
                       (text.replace("  - name: scene", "  - name: Scene"), "scaffolding[0].name"),
                       (text.replace("titles:\n", "titles: [constraint(2)]\nunused:\n"), "unknown field")):
        presentation.write_text(bad)
        code, _, err = run("explain", "--kb", kb_copy, *SCENARIO_D)
        assert code == 2 and "presentation.yaml" in err and field in err and "Traceback" not in err, err


def test_quantities_follow_the_arithmetic_of_thousandths():
    inch, area = Quantity.measure("in"), Quantity.measure("in²")
    assert inch.text(14000) == "14 in" and area.text(16920) == "16.92 in²"
    assert inch.times(inch).unit == area.unit and inch.times(inch).text(1_000_000) == "1 in²"
    ratio = area.times(literal(1000)).divided_by(area)  # Palm * 1000 / Area, kept in thousandths
    assert ratio.text(23) == "0.023" and Quantity.measure("1").text(840) == "0.84"
    assert literal(7).text(7) == "7" and Quantity.measure("°").text(5000) == "5°"
