"""The Figure 4-5 filter derives Table 4.2 for Nexi, and another repertoire for Maddox."""

from __future__ import annotations

import json

from engine.answers import read_repertoire

from conftest import read_csv


def test_nexi_repertoire_is_table_4_2(reasoner):
    entries, dropped, navigation = read_repertoire(reasoner.solve(), "nexi")
    assert [e.name for e in entries] == [row["name"] for row in read_csv("table_4_2_repertoire.csv")]
    # every human maneuver that did not make it has a labelled reason
    reasons = {d.maneuver: d.label for d in dropped}
    assert reasons == {
        "toss": "figure_4_5(flat_palm)",
        "scoop": "figure_4_5(flat_palm)",
        "overhead_lift": "figure_4_5(range_of_motion)",
        "whole_arm_carry": "figure_4_5(whole_arm)",
        "whole_body_carry": "figure_4_5(whole_body)",
        "reorient_to_present_handle": "figure_4_5(regrasp)",
        "hand_to_hand_regrasp": "figure_4_5(regrasp)",
        "approach_from_behind": "figure_4_5(behind_human)",
    }
    replaced = {d.maneuver: d.replaced_by for d in dropped if d.replaced_by}
    assert replaced == {"reorient_to_present_handle": "bimanual_power_grab"}
    assert navigation == ["approach_from_front", "approach_from_side"]
    for d in dropped:
        assert reasoner.kb.label(d.label) is not None


def test_maddox_keeps_the_flat_palm_maneuvers(reasoner):
    nexi = [e.name for e in read_repertoire(reasoner.solve(), "nexi")[0]]
    maddox = [e.name for e in read_repertoire(reasoner.solve(), "maddox")[0]]
    assert set(maddox) - set(nexi) == {"Toss", "Scoop"}
    assert set(nexi) <= set(maddox)


def test_a_human_manipulator_keeps_whole_body_carries(reasoner):
    human = {e.name for e in read_repertoire(reasoner.solve(), "human")[0]}
    assert {"whole-arm carry", "whole-body carry", "Overhead Lift", "Scoop"} <= human


def test_repertoire_cli(run):
    code, out, err = run("repertoire", "--json")
    assert code == 0, err
    records = json.loads(out)
    assert [r["name"] for r in records][:2] == ["Push and Collect", "Bimanual Smash"] and len(records) == 11
    code, out, _ = run("repertoire", "--agent", "nexi", "--explain")
    assert code == 0
    assert "scoop: figure_4_5(flat_palm) (kb/repertoire/filter.lp:" in out
    assert "lacks palm opens flat" in out
    code, out, _ = run("repertoire", "--agent", "maddox", "--explain", "--json")
    payload = json.loads(out)
    assert len(payload["repertoire"]) == 13 and {d["maneuver"] for d in payload["dropped"]} >= {"whole_body_carry"}
    code, _, err = run("repertoire", "--agent", "xylo")
    assert code == 2 and "unknown manipulator 'xylo'" in err
