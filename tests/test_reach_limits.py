"""Where the safe vertical range H stops the hands, for shapes the thesis never had (issue 14,
item 2): two hands press an object as near its middle as the whole hands can go inside H, and
physics decides whether a press off the middle holds; the reasoner lets the hands lift an object
off a surface only if they have room to rise inside H (criterion(lift_room))."""

from __future__ import annotations

import pytest

from engine import Reasoner, load_kb
from engine.answers import parse_step
from engine.strategies import plan, resolve_scene
from sim_check.simulate import simulate

from conftest import rigid_object

#: On the post (top at 36 in) its mid-height is 42 in: inside H (3-43.8 in) by more than the
#: grasp margin, but the hands closed round it reach 2.05 in higher, to 44.05 in, and cannot rise.
BIG_BALL = rigid_object("big_ball", "{name: body, shape: sphere, radius: 6, material: foam}")

#: Lying on the floor its mid-height is 4.7 in: a hand 4.1 in tall centred there would reach 0.35 in
#: below H's 3 in, so the hands press 0.35 in higher (within press_shift, 0.5 in).
LOW_CRATE = rigid_object("low_crate", "{name: body, shape: box, size: [12, 10, 9.4], material: cardboard}")

#: Its mid-height is 4 in: the hands would have to press 1.05 in above it, farther than 0.5 in.
LOWER_CRATE = rigid_object("lower_crate", "{name: body, shape: box, size: [12, 10, 8], material: cardboard}")

TWO_HANDS_PRESS_THE_MIDDLE = ("approach(front)|extend(forward,2)|grasp(bimanual_power_grab,lateral(any),2)|"
                        "retract(bimanual_retract_upward)|approach(front)|extend(upward,2)|"
                        "release(open_fingers,into_hands)|retract(bimanual_outward_retract)")


@pytest.fixture(scope="module")
def reach_kb(tmp_path_factory, cache_dir):
    folder = tmp_path_factory.mktemp("reach")
    paths = []
    for name, text in (("big_ball", BIG_BALL), ("low_crate", LOW_CRATE), ("lower_crate", LOWER_CRATE)):
        paths.append(folder / f"{name}.yaml")
        paths[-1].write_text(text)
    return load_kb(None, paths, cache_dir=cache_dir)


def test_the_hands_may_not_close_round_a_ball_too_big_to_lift_off_the_post_inside_h(reach_kb):
    reasoner = Reasoner(reach_kb)
    result = plan(reasoner, resolve_scene(reasoner, "big_ball", "flat", "post", "human"))
    lifts = {str(r.value) for r in result.rejections if r.step == 3 and r.reason.label == "criterion(lift_room)"}
    assert lifts == {"grasp(bimanual_power_grab,lateral(any),2)", "grasp(bimanual_power_grab,lateral(front),2)",
                     "grasp(bimanual_power_grab,lateral(side),2)", "grasp(push_and_collect,ends,2)",
                     "grasp(unimanual_power_grab,part(body),1)"}
    assert all(not str(s.value(3).value).startswith("grasp(bimanual_power_grab,lateral(") for s in result.strategies)
    # the training foam ball (6 in) on the same post leaves the hands room: Appendix A scene 34
    small = plan(reasoner, resolve_scene(reasoner, "foam_ball", "flat", "post", "human"))
    assert any(str(s.value(3).value).startswith("grasp(bimanual_power_grab,lateral(") for s in small.strategies)
    assert not any(r.reason.label == "criterion(lift_room)" for r in small.rejections)


def test_pressed_anyway_the_big_ball_stays_on_the_post(reach_kb):
    """Physics agrees: the hands reach the ball inside H and press it, but cannot rise."""
    reasoner = Reasoner(reach_kb)
    scene = plan(reasoner, resolve_scene(reasoner, "big_ball", "flat", "post", "human")).scene
    outcome = simulate(reach_kb, scene, [parse_step(term) for term in TWO_HANDS_PRESS_THE_MIDDLE.split("|")])
    assert outcome.steps[2].ok, outcome.steps
    assert not outcome.steps[3].ok and not outcome.success, outcome.steps


def test_two_hands_press_a_low_crate_on_the_floor_above_its_middle_and_lift_it(reach_kb):
    reasoner = Reasoner(reach_kb)
    result = plan(reasoner, resolve_scene(reasoner, "low_crate", "flat", "floor", "human"))
    press = next(s for s in result.strategies if str(s.value(3).value).startswith("grasp(bimanual_power_grab,lateral("))
    outcome = simulate(reach_kb, result.scene, press.values())
    # steps 2-4: the hands reach it (inside H), press it, and it comes away with them
    assert all(step.ok for step in outcome.steps[1:4]), outcome.steps


def test_a_crate_whose_middle_is_too_low_for_the_hands_is_out_of_reach_to_both(reach_kb):
    reasoner = Reasoner(reach_kb)
    result = plan(reasoner, resolve_scene(reasoner, "lower_crate", "flat", "floor", "human"))
    assert result.impossible
    assert {r.reason.label for r in result.rejections if r.step == 3} >= {"criterion(grasp_height)"}
    outcome = simulate(reach_kb, result.scene, [parse_step(term) for term in TWO_HANDS_PRESS_THE_MIDDLE.split("|")])
    assert not outcome.steps[1].ok and "outside the safe range H" in outcome.steps[1].detail, outcome.steps
