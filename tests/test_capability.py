"""Capability criteria (sections 4.9, 4.10.2): reach, grasp capacity, receivers' needs."""

from __future__ import annotations


def _rows(reasoner, name, arity, scope=None):
    return set(reasoner.solve(scope).rows(name, arity))


def test_figure_4_16_flat_cylinder_on_the_floor_is_out_of_reach(reasoner):
    reachable = _rows(reasoner, "reachable", 4, {"object": "cylinder", "support": "floor"})
    assert ("nexi", "cylinder", "upright", "floor") in reachable
    assert ("nexi", "cylinder", "flat", "floor") not in reachable
    reasons = {row[4] for row in _rows(reasoner, "out_of_reach", 6, {"object": "cylinder", "support": "floor"})
               if row[:4] == ("nexi", "cylinder", "flat", "floor")}
    assert {str(r) for r in reasons} == {"criterion(grasp_height)"}


def test_the_31_percent_share_of_d(reasoner):
    spans = {row[:4]: row[4:] for row in _rows(reasoner, "inside_range", 6, {"object": "cylinder"})}
    inside, d = spans[("nexi", "cylinder", "upright", "floor")]
    assert d == 48000 and inside == 40800  # H is 40.8 in, all of it alongside the upright cylinder
    inside, d = spans[("nexi", "cylinder", "flat", "floor")]
    assert (inside, d) == (3000, 6000)  # H starts 3 in up: half of the lying cylinder is inside H
    # flat objects lower than H's start have no share at all
    low = {row[:4]: row[4:] for row in _rows(reasoner, "inside_range", 6, {"object": "half_cylinder", "support": "floor"})}
    assert low[("nexi", "half_cylinder", "flat", "floor")][0] == 0
    assert ("nexi", "half_cylinder", "flat", "floor") in {r[:4] for r in _rows(reasoner, "out_of_reach", 6, {"object": "half_cylinder"})}


def test_hung_objects_are_within_reach(reasoner):
    reachable = _rows(reasoner, "reachable", 4)
    for obj, support in [("box_with_handles", "hang_small"), ("inflatable_ball", "hang_large"), ("ring_on_rope", "hang_large")]:
        assert ("nexi", obj, "flat", support) in reachable


def test_grasp_capacity_against_the_calibration_cut_off(reasoner):
    hands = {(obj, part): n for agent, obj, part, n in _rows(reasoner, "hands_needed", 4) if agent == "nexi"}
    # a 3 in ball has 28.3 in^2, more than the 20.1 in^2 cut-off ball: two hands, like the 36 in ball
    assert hands[("balls_on_rope", "ball_left")] == 2
    assert hands[("inflatable_ball", "ball")] == 2


def test_the_grasped_area_is_the_whole_rigid_object_or_the_member_a_flexible_one_hangs_from(reasoner):
    """Section 4.9.2's "surface area of each object", read as in docs/decisions.md: a compact part
    (the calibration balls) and any part of a rigid object offer the object's whole surface, so
    one hand cannot take the 14 x 9 x 10 in box by a handle (Scenarios A-C: two hands); a member
    of a flexible object offers the girth under the palm, the rest hanging from it (rule 5), so
    one hand holds the ring on rope at its rope or its ring (Table 4.3 a, c)."""
    hands = {(obj, part): n for agent, obj, part, n in _rows(reasoner, "hands_needed", 4) if agent == "nexi"}
    areas = {(obj, part): area for agent, obj, part, area in _rows(reasoner, "grasp_area", 4) if agent == "nexi"}
    whole = {obj: area for obj, area in _rows(reasoner, "geom_surface_area", 2)}
    assert hands[("box_with_handles", "handle_left")] == hands[("box_with_handles", "handle_right")] == 2
    assert areas[("box_with_handles", "handle_left")] == whole["box_with_handles"]
    assert hands[("ring_on_rope", "rope")] == hands[("ring_on_rope", "ring")] == 1
    assert areas[("ring_on_rope", "ring")] < whole["ring_on_rope"] / 10


CALIBRATION_BALLS = {"ball_1": 6.79, "ball_2": 11.522, "ball_3": 20.143, "ball_4": 25.804}  # in^2, section 4.10.2


def test_section_4_10_2_calibration_balls(run, tmp_path):
    import json
    import math

    entries = [
        {"kind": "object", "name": name, "set": "calibration",
         "parts": [{"name": "ball", "shape": "sphere", "radius": math.sqrt(area / (4 * math.pi))}]}
        for name, area in CALIBRATION_BALLS.items()
    ]
    path = tmp_path / "calibration.yaml"
    path.write_text(json.dumps(entries))  # JSON is YAML
    code, out, err = run("query", "hands_needed(nexi,O,ball,N)", "--descriptors", path, "--json")
    assert code == 0, err
    hands = {r["bindings"]["O"]: int(r["bindings"]["N"]) for r in json.loads(out) if r["bindings"]["O"] in CALIBRATION_BALLS}
    # Nexi held balls 1 and 2 with one hand and needed two for balls 3 and 4
    assert hands == {"ball_1": 1, "ball_2": 1, "ball_3": 2, "ball_4": 2}


def test_figure_4_19_receptacle_clearance(reasoner):
    clears = _rows(reasoner, "clears_receptacle", 5, {"object": "cylinder"})
    assert ("nexi", "cylinder", "upright", "bin", "middle") in clears
    assert ("nexi", "cylinder", "upright", "bin", "top") not in clears


def test_xylo_arm_gap(reasoner):
    falls = _rows(reasoner, "falls_between_arms", 3)
    assert ("cylinder", "upright", "xylo") in falls  # Figure 4-18a
    assert ("cylinder", "flat", "xylo") not in falls  # Figure 4-18b
    assert ("box_with_handles", "flat", "xylo") in falls  # Scenario D: 14 in < 23 in
