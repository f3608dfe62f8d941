"""Strategy generation reproduces the thesis's Table 4.1, Scenarios A-D, Figures 4-16 and 4-18."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from engine.strategies import lifted_plan, plan, resolve_scene

DATA = Path(__file__).resolve().parent / "data"
EXPECTED = yaml.safe_load((DATA / "expected_strategies.yaml").read_text())


def thesis_wording(step: int, value: str) -> str:
    """The thesis's short cell (expected_strategies.yaml) in the full wording of its tables."""
    if step in (1, 5):
        where = "any direction" if value == "any direction" else f"the {value}"
        return f"Approach {'object' if step == 1 else 'receiver'} from {where}"
    if step in (2, 6):
        direction, hands = [part.strip() for part in value.split(",")]
        return f"Extend {direction} with {hands}"
    return value


def _plan(reasoner, key):
    scene = EXPECTED[key]["scene"]
    return plan(reasoner, resolve_scene(reasoner, scene["object"], scene["orientation"], scene["support"], scene["receiver"]))


def _texts(strategy):
    return [step.text for step in strategy.steps]


@pytest.mark.parametrize("key", ["table_4_1", "scenario_a", "scenario_b", "scenario_c"])
def test_the_thesis_rank_1_strategy_is_feasible(reasoner, key):
    result = _plan(reasoner, key)
    expected = [thesis_wording(int(k.split("_")[0]), v) for k, v in sorted(EXPECTED[key]["steps"].items())]
    assert expected in [_texts(s) for s in result.strategies]


def test_scenario_a_grasps_the_handles_and_c_the_sides_without_them(reasoner):
    a = _plan(reasoner, "scenario_a")
    c = _plan(reasoner, "scenario_c")
    smash_a = {str(s.value(3).value.target) for s in a.strategies if s.value(1).text.endswith("front") and s.value(3).text == "Bimanual Smash"}
    assert "lateral(front)" in smash_a
    # Constraint 5: for the human, no strategy presses both handles (the front faces)
    for strategy in c.strategies:
        assert str(strategy.value(3).value) != "grasp(bimanual_power_grab,lateral(front),2)"
    assert any(r.reason.label == "constraint(5)" and str(r.value) == "grasp(bimanual_power_grab,lateral(front),2)" for r in c.rejections)


def test_criteria_forbid_what_the_thesis_forbids(reasoner):
    for key in ("table_4_1", "scenario_a", "scenario_b", "scenario_c"):
        result = _plan(reasoner, key)
        receiver = EXPECTED[key]["scene"]["receiver"]
        for strategy in result.strategies:
            texts = _texts(strategy)
            if receiver == "human":
                assert texts[4] == "Approach receiver from the front"  # humans only from the front
            if receiver == "bin":
                assert texts[6] == "Open Fingers"
            hands = {step.value.hands for step in strategy.steps if step.step in (2, 3, 6)}
            assert len(hands) == 1  # the same hands throughout
    # Figure 4-19: grasping the upright floor cylinder at its top does not clear the bin
    table_4_1 = _plan(reasoner, "table_4_1")
    assert all("top" not in str(s.value(3).value) for s in table_4_1.strategies)
    assert any(r.reason.label == "criterion(receptacle_clearance)" for r in table_4_1.rejections)


def test_a_rope_lying_on_a_surface_is_too_thin_to_press_off_it(reasoner):
    """criterion(press_height) (Constraint 3) for a member lying on a surface: the 0.5 in rope of
    the balls on rope flat on the table cannot be pressed without touching the table, and nothing
    else takes the object, so the scene is impossible at step 3."""
    result = plan(reasoner, resolve_scene(reasoner, "balls_on_rope", "flat", "table", "bin"))
    assert result.impossible and result.impossible_steps == [3]
    rope = [r for r in result.rejections if str(r.value) == "grasp(bimanual_power_grab,part(rope),2)"]
    assert [(r.reason.label, str(r.reason.detail[0])) for r in rope] == [("constraint(3)", "criterion(press_height)")]


def test_two_hands_press_a_flexible_member_lying_on_a_surface_across_its_run(kb_copy):
    """criterion(press_both_sides): with faces down to 0.4 in pressable, the rope may be pressed;
    lying flat, the balls on rope runs along x (its longer side), so the palms close across it
    only when approached from the side (lateral axis y); hung, it runs up and down."""
    from engine import Reasoner, load_kb
    from engine.strategies import check_strategy

    parameters = kb_copy / "parameters.yaml"
    parameters.write_text(parameters.read_text().replace("min_press_height: 1 ", "min_press_height: 0.4 "))
    reasoner = Reasoner(load_kb(kb_copy))
    scene = resolve_scene(reasoner, "balls_on_rope", "flat", "table", "bin")
    rope_presses = [s for s in plan(reasoner, scene).strategies if str(s.value(3).value) == "grasp(bimanual_power_grab,part(rope),2)"]
    assert rope_presses and {str(s.value(1).value) for s in rope_presses} == {"approach(side)"}
    side = [str(v.value) for v in rope_presses[0].steps]
    front = check_strategy(reasoner, scene, ["approach(front)"] + side[1:])
    assert not front.feasible and [str(label) for label, _ in front.clashes] == ["criterion(press_both_sides)"]
    hung = plan(reasoner, resolve_scene(reasoner, "balls_on_rope", "upright", "hang", "bin"))
    assert {str(s.value(1).value) for s in hung.strategies if "part(rope),2" in str(s.value(3).value)} == {"approach(any)"}


def test_scenario_d_is_impossible_at_step_7_for_both_reasons(reasoner):
    result = _plan(reasoner, "scenario_d")
    assert EXPECTED["scenario_d"]["result"] == "impossible"
    assert result.impossible and result.impossible_steps == [7]
    reasons = {r.reason.label: r for r in result.rejections if r.step == 7}
    assert set(reasons) == {"criterion(xylo_lay_across)", "constraint(2)"}
    lay = reasons["criterion(xylo_lay_across)"].reason.detail
    assert [str(d) for d in lay] == ["largest_horizontal_dimension(14000)", "needs(23000)"]  # 14 in < 23 in


def test_figure_4_18_xylo(reasoner):
    upright = plan(reasoner, resolve_scene(reasoner, "cylinder", "upright", "table", "xylo"))
    flat = plan(reasoner, resolve_scene(reasoner, "cylinder", "flat", "table", "xylo"))
    ring = plan(reasoner, resolve_scene(reasoner, "ring_on_rope", "upright", "hang", "xylo"))
    # (a) the upright cylinder falls between Xylo's arms
    assert any(r.reason.label == "criterion(xylo_lay_across)" for r in upright.rejections if r.step == 7)
    # (b) lying flat it can be laid across them
    assert flat.strategies and all(str(s.value(7).value) == "release(open_fingers,onto_arms)" for s in flat.strategies)
    # (c) the ring on rope is hung on an end effector
    assert ring.strategies and {s.value(7).text for s in ring.strategies} == {"Hang"}


def test_figure_4_16_reach(reasoner):
    lying = plan(reasoner, resolve_scene(reasoner, "cylinder", "flat", "floor", "bin"))
    standing = plan(reasoner, resolve_scene(reasoner, "cylinder", "upright", "floor", "bin"))
    assert lying.impossible and 3 in lying.impossible_steps  # (48 in long, it would not fit in the bin either)
    assert {r.reason.label for r in lying.rejections if r.step == 3} >= {"criterion(grasp_height)"}
    assert standing.strategies


def test_table_4_3_strategies_are_feasible_or_invalid_as_printed(reasoner):
    # (a) one hand at the rope, (b) two at the rope, (c) one at the ring, (d) two at the ring
    grasps = {"a": "grasp(unimanual_power_grab,part(rope),1)", "b": "grasp(bimanual_power_grab,part(rope),2)",
              "c": "grasp(unimanual_power_grab,part(ring),1)", "d": "grasp(bimanual_power_grab,part(ring),2)"}
    for receiver, invalid in (("xylo", set()), ("bin", set()), ("human", {"d"})):
        result = plan(reasoner, resolve_scene(reasoner, "ring_on_rope", "upright", "hang", receiver))
        offered = {str(s.value(3).value) for s in result.strategies}
        for letter, grasp in grasps.items():
            assert (grasp in offered) == (letter not in invalid), (receiver, letter)
    human = plan(reasoner, resolve_scene(reasoner, "ring_on_rope", "upright", "hang", "human"))
    assert any(r.reason.label == "constraint(5)" and str(r.value) == grasps["d"] for r in human.rejections)


def test_plan_cli_text_and_json(run):
    code, out, err = run("plan", "--object", "box_with_handles", "--support", "table", "--orientation", "flat",
                         "--receiver", "human", "--json")
    assert code == 0, err
    strategies = json.loads(out)
    assert strategies and all(len(s["steps"]) == 8 for s in strategies)
    assert [step["step"] for step in strategies[0]["steps"]] == list(range(1, 9))
    assert all(set(step) >= {"step", "value"} for s in strategies for step in s["steps"])
    assert strategies[0]["handoff"][0].startswith("Look toward the human's face")
    code, out, _ = run("plan", "--object", "box_with_handles", "--support", "table", "--orientation", "flat",
                       "--receiver", "human", "--human-attentive", "no", "--detail")
    assert 'Say "Here you go!"' in out and "MANIPULATION SEQUENCE" in out
    code, out, _ = run("plan", "--object", "box_with_handles", "--support", "hang", "--orientation", "flat", "--receiver", "xylo")
    assert code == 0 and "impossible at step 7" in out
    code, _, err = run("plan", "--object", "box_with_handles")
    assert code == 2 and "--orientation" in err


def test_plan_all_experiment_scenes(run):
    code, out, err = run("plan", "--all", "--set", "experiment", "--json")
    assert code == 0, err
    rows = json.loads(out)
    assert len(rows) == 60
    for row in rows:
        assert row["feasible"] > 0 or (row["impossible_step"] and row["reasons"])
    scenario_d = next(r for r in rows if (r["object"], r["support"], r["orientation"], r["receiver"]) == ("box_with_handles", "hang", "flat", "xylo"))
    assert scenario_d["feasible"] == 0 and scenario_d["impossible_step"] == 7


def test_explain_cli(run):
    args = ["explain", "--object", "box_with_handles", "--support", "hang", "--orientation", "flat", "--receiver", "xylo"]
    code, out, err = run(*args, "--step", "7")
    assert code == 0, err
    assert "Constraint 2, may not rotate the object about an axis on its body (kb/constraints/table_3_3.lp:" in out
    assert "criterion(xylo_lay_across)" in out
    assert "largest horizontal dimension 14 in; needs 23 in" in out
    code, out, _ = run(*args, "--format", "json")
    payload = json.loads(out)
    assert payload["impossible"] and payload["impossible_steps"] == [7]
    assert all(r["location"] for r in payload["rejected"])
    code, out, _ = run(*args, "--format", "dot")
    assert out.startswith("digraph explanation {") and "Constraint 2" in out
    code, out, _ = run("explain", "--object", "cylinder", "--support", "floor", "--orientation", "upright",
                       "--receiver", "bin", "--step", "7")
    assert "no explanation: nothing was rejected" in out


def test_the_japan_gift_pack_makes_hand_overs_two_handed(run):
    scene = ["--object", "balls_on_rope", "--support", "hang", "--orientation", "upright", "--receiver", "human"]
    code, out, err = run("plan", *scene, "--json")
    assert code == 0, err
    without = json.loads(out)
    assert any(step["value"] == "Unimanual Power Grab" for s in without for step in s["steps"])
    code, out, err = run("plan", *scene, "--json", "--pack", "japan_gifts")
    assert code == 0, err
    with_pack = json.loads(out)
    assert with_pack and len(with_pack) < len(without)
    assert all(step.get("hands", 2) == 2 for s in with_pack for step in s["steps"])
    code, out, _ = run("explain", *scene, "--pack", "japan_gifts", "--step", "3")
    assert "social(japan_gift_two_hands) (kb/packs/japan_gifts.lp:" in out
    # to the bin, nothing changes: the norm is about people
    bin_scene = scene[:-1] + ["bin"]
    assert json.loads(run("plan", *bin_scene, "--json", "--pack", "japan_gifts")[1]) == json.loads(run("plan", *bin_scene, "--json")[1])
    code, _, err = run("plan", *scene, "--pack", "klingon")
    assert code == 2 and "unknown rule pack 'klingon'" in err


def test_explain_shows_the_derivation_down_to_geometry_and_descriptors(run):
    args = ["explain", "--object", "box_with_handles", "--support", "hang", "--orientation", "flat", "--receiver", "xylo",
            "--step", "7"]
    code, out, err = run(*args, "--full")
    assert code == 0, err
    assert "falls_between_arms(box_with_handles,flat,xylo)   [criterion(xylo_arm_gap) kb/constraints/capability.lp:" in out
    assert ("geom_body_largest_horizontal_dimension(box_with_handles,flat,14 in)   "
            "(computed from the meshes of box_with_handles's body, turned flat)") in out
    assert "desc_receiving(xylo,arm_gap,22 in)   (kb/descriptors/agents/xylo.yaml: receiving.arm_gap)" in out
    assert "if 14 in < 22 in+1 in [14 in < 23 in]" in out
    # --unfold: every atom, in the engine's thousandths as clingo holds them
    code, out, _ = run(*args, "--full", "--unfold")
    assert "geom_body_largest_horizontal_dimension(box_with_handles,flat,14000)   (fact)" in out
    assert "scope(object,box_with_handles)   (fact)" in out
    code, out, _ = run(*args, "--format", "json")
    tree = next(r for r in json.loads(out)["rejected"] if r["label"] == "criterion(xylo_lay_across)")["derivation"]

    def leaves(node):
        return [node["atom"]] if not node["children"] else [a for c in node["children"] for a in leaves(c)]

    assert "geom_body_largest_horizontal_dimension(box_with_handles,flat,14000)" in leaves(tree)
    code, out, _ = run(*args, "--value", "Open Fingers", "--format", "dot")
    assert out.startswith("digraph explanation {") and "geom_body_largest_horizontal_dimension" in out


def test_explain_one_strategy(run):
    scene = ["--object", "box_with_handles", "--support", "table", "--orientation", "flat"]
    thesis_c = ("Approach object from the side | Extend forward with both hands | Bimanual Smash | Upward Bimanual Retract"
                " | Approach receiver from the front | Extend upwards with both hands | Open Fingers | Bimanual Outward Retract")
    code, out, err = run("explain", *scene, "--receiver", "human", "--strategy", thesis_c, "--json")
    assert code == 0, err
    assert json.loads(out)["feasible"] is True
    # pressing the two handled faces for a human: Constraint 5
    front = thesis_c.replace("Approach object from the side", "Approach object from the front").replace(
        "| Bimanual Smash |", "| grasp(bimanual_power_grab,lateral(front),2) |")
    code, out, _ = run("explain", *scene, "--receiver", "human", "--strategy", front)
    assert "not feasible" in out and "constraint(5)" in out
    # one hand out, both hands grasping: the steps do not fit together
    mixed = thesis_c.replace("Extend forward with both hands", "Extend forward with one hand")
    code, out, _ = run("explain", *scene, "--receiver", "human", "--strategy", mixed, "--json")
    payload = json.loads(out)
    assert payload["feasible"] is False and {c["label"] for c in payload["clashes"]} == {"criterion(same_hands)"}
    code, _, err = run("explain", *scene, "--receiver", "human", "--strategy", "Approach object from the side | Hang")
    assert code == 2 and "8 step values" in err


def test_plan_compact_lists_one_line_per_strategy(run):
    scene = ["--object", "cylinder", "--support", "floor", "--orientation", "upright", "--receiver", "bin"]
    code, out, _ = run("plan", *scene, "--compact")
    import re

    rows = [line for line in out.splitlines() if re.match(r"^\s*\d+\. ", line)]
    assert code == 0 and len(rows) == len(json.loads(run("plan", *scene, "--json")[1]))
    assert all(row.count(" | ") == 7 for row in rows)


def test_a_value_no_strategy_carries_cleanly_gets_all_fewest_clash_strategies_whatever_was_solved_before(kb):
    """The half cylinder hung flat: a one-hand upward retraction clashes with every two-hand
    grasp. The strategies that check it are exactly those with the fewest clashes among all
    (counted by enumerating every strategy with clashes allowed), and the same from a fresh
    reasoner as from one that solved other values of the same object first."""
    import clingo

    from engine import Reasoner
    from engine.answers import read_clashes, read_strategy
    from engine.strategies import lifted_plan, terms

    value = clingo.parse_term("retract(unimanual_retract_upward)")
    fresh = Reasoner(kb)
    scene = resolve_scene(fresh, "half_cylinder", "flat", "hang", "bin")
    checked, clashes = lifted_plan(fresh, scene, 4, value)
    every = fresh.enumerate(scene.scope(), lifted=(4, value), allow_clashes=True)
    counts = {terms(read_strategy(m)): len(set(read_clashes(m))) for m in every}
    fewest = min(counts.values())
    assert fewest > 0 and len(checked.strategies) == sum(1 for c in counts.values() if c == fewest) < len(every)
    assert {len(c) for c in clashes.values()} == {fewest} and set(clashes) == {terms(s) for s in checked.strategies}

    used = Reasoner(kb)
    for other in ("retract(unimanual_retract_downward)", "retract(bimanual_retract_upward)"):
        lifted_plan(used, resolve_scene(used, "half_cylinder", "upside_down", "hang", "human"), 4, clingo.parse_term(other))
    again, again_clashes = lifted_plan(used, resolve_scene(used, "half_cylinder", "flat", "hang", "bin"), 4, value)
    assert [terms(s) for s in again.strategies] == [terms(s) for s in checked.strategies] and again_clashes == clashes


def test_a_lifted_rejection_is_switched_on_for_its_own_solve_only(reasoner):
    """The scene and the lifted value are switched on by each solve's assumptions: a plan
    after solving with a rejection lifted is the plan before it, and the lifted plan holds
    that value at its step in every strategy."""
    scene = resolve_scene(reasoner, "box_with_handles", "flat", "hang", "xylo")
    before = plan(reasoner, resolve_scene(reasoner, "box_with_handles", "flat", "table", "human"))
    step, value = 7, next(r.value for r in plan(reasoner, scene).rejections if r.step == 7)
    lifted, _ = lifted_plan(reasoner, scene, step, value)
    assert lifted.strategies and all(str(s.value(step).value) == str(value) for s in lifted.strategies)
    after = plan(reasoner, resolve_scene(reasoner, "box_with_handles", "flat", "table", "human"))
    assert [s.values() for s in after.strategies] == [s.values() for s in before.strategies]
    assert plan(reasoner, scene).impossible and not plan(reasoner, scene).strategies
