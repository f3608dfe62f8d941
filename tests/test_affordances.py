"""Affordances derived from rules and meshes; Figure 4-7 holds."""

from __future__ import annotations

import json

from engine.answers import read_affordances


def _affordances(reasoner, obj, orientation, support):
    found = read_affordances(reasoner.solve({"object": obj, "orientation": orientation, "support": support}))
    return {a.name: a.labels for a in found}


def test_figure_4_7_tap_rolls_a_flat_cylinder_and_topples_an_upright_one(reasoner):
    flat = _affordances(reasoner, "cylinder", "flat", "floor")
    upright = _affordances(reasoner, "cylinder", "upright", "floor")
    assert "roll_when_tapped" in flat and "topple_when_tapped" not in flat
    assert "topple_when_tapped" in upright and "roll_when_tapped" not in upright
    assert "rule(9)" in flat["roll_when_tapped"] and "observation(figure_4_7)" in flat["roll_when_tapped"]
    assert "rule(30)" in upright["topple_when_tapped"]


def test_rule_29_objects_without_a_round_feature_do_not_roll(reasoner):
    assert "roll_when_tapped" not in _affordances(reasoner, "box", "flat", "floor")
    assert "roll_when_tapped" in _affordances(reasoner, "foam_ball", "flat", "table")
    # the half cylinder on its round side rocks but does not roll away
    assert "roll_when_tapped" not in _affordances(reasoner, "half_cylinder", "upside_down", "floor")


def test_pendulum_ring_and_xylo_affordances(reasoner):
    hung = _affordances(reasoner, "ring_on_rope", "upright", "hang_large") or _affordances(reasoner, "ring_on_rope", "upright", "hang_small")
    assert set(hung["swing_as_pendulum"]) == {"rule(4)", "rule(5)"}
    assert "loop_over(xylo)" in hung
    # Figure 4-18: the flat cylinder lies across Xylo's arms, the upright one falls between them
    assert "lay_across(xylo)" in _affordances(reasoner, "cylinder", "flat", "floor")
    assert "lay_across(xylo)" not in _affordances(reasoner, "cylinder", "upright", "floor")
    # Scenario D: the box with handles is 14 in across its body, under 23 in, but its handles loop over a rod
    box = _affordances(reasoner, "box_with_handles", "flat", "hang_small")
    assert "lay_across(xylo)" not in box and "loop_over(xylo)" in box
    assert "fit_in(bin)" in box
    assert "fit_in(bin)" not in _affordances(reasoner, "inflatable_ball", "flat", "floor")
    assert "squeeze" in _affordances(reasoner, "foam_ball", "flat", "floor")


def test_affordances_cli(run):
    code, out, err = run("affordances", "cylinder", "--orientation", "flat", "--support", "floor")
    assert code == 0, err
    assert "roll_when_tapped" in out and "rule(9)" in out
    code, out, _ = run("affordances", "box_with_handles", "--orientation", "upright", "--json")
    records = json.loads(out)
    on_floor = next(r for r in records if r["support"] == "floor")
    assert on_floor["excluded"] and on_floor["excluded"][0]["label"] == "constraint(4)"
    code, out, _ = run("affordances", "balls_on_rope", "--support", "hang", "--json")
    assert {r["support"] for r in json.loads(out)} == {"hang_large", "hang_small"}
    code, _, err = run("affordances", "teapot")
    assert code == 2 and "unknown object 'teapot'" in err
