"""Where the simulated hands close on shapes the thesis never had (issue 14, item 2: "where the
hands can close"): a one-hand grab takes a member from a side where the U fits round it and the
fingers stay out of the surface it rests on; a human's palms close only where nothing else stands
in their way, and under a ring's rim rather than its hole; two hands pressing meet the object
where it stands out toward them, and the reasoner lets them press only where those two places
face each other (criterion(press_opposite_contacts))."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from engine import Reasoner, load_kb
from engine.answers import parse_step
from engine.geometry import press_offset
from engine.strategies import check_strategy, plan, resolve_scene
from sim_check.execute import _thinnest_across
from sim_check.simulate import simulate

from conftest import rigid_object


#: A bar lying on the table, lower than the U's 2.2 in opening is wide and smaller than one palm
#: (its surface 19.7 in^2 < P / 0.84 = 20.1 in^2): one hand. From the robot's side the U's lower
#: finger would have to go into the table; from above its fingers straddle the bar's 1.2 in width
#: with the palm stopped short of the top, so that they stay above the table.
SMALL_BAR = rigid_object("small_bar", "{name: body, shape: box, size: [3.5, 1.2, 1.2], material: cardboard}")


#: Three 3 x 4 in slabs stacked, each 1 in further along +x than the one below (the middle one
#: 2 in tall): 5 in long, 4 tall. Pressed along x the hands meet its +x end on the top slab
#: (z 3-4 in) and its -x end on the bottom one (z 0-1): the straightest line between them rises
#: 2 in over 5, a tangent of 0.4, outside rubber-on-cardboard's friction cone (0.33); along y its
#: faces are whole sides that face each other.
STEPPED_BLOCK = rigid_object("stepped_block",
                              "{name: low_step, shape: box, size: [3, 4, 1], center: [1.5, 0, 0.5], material: cardboard}",
                              "{name: body, shape: box, size: [3, 4, 2], center: [2.5, 0, 2], material: cardboard}",
                              "{name: high_step, shape: box, size: [3, 4, 1], center: [3.5, 0, 3.5], material: cardboard}")


#: A foam ring 13 in across lying flat: its middle is its hole.
FLAT_RING = rigid_object("wide_ring", "{name: ring, shape: torus, major_radius: 5.62, minor_radius: 0.88, axis: [0, 0, 1], "
                                        "material: foam, role: ring}")


@pytest.fixture(scope="module")
def bar_kb(tmp_path_factory, cache_dir):
    import shutil

    from engine.kb import DEFAULT_KB

    root = tmp_path_factory.mktemp("bar") / "kb"
    shutil.copytree(DEFAULT_KB, root)
    for name, text in (("small_bar", SMALL_BAR), ("stepped_block", STEPPED_BLOCK), ("wide_ring", FLAT_RING)):
        (root / "descriptors" / "objects" / f"{name}.yaml").write_text(text)
    return load_kb(root, cache_dir=cache_dir)


@pytest.mark.parametrize("receiver, delivered", [("bin", "inside the bin"), ("human", "held at the human's hands")])
def test_a_small_bar_on_the_table_is_grabbed_from_above_and_delivered(bar_kb, receiver, delivered):
    reasoner = Reasoner(bar_kb)
    result = plan(reasoner, resolve_scene(reasoner, "small_bar", "flat", "table", receiver))
    # the reasoner offers a one-hand grab of it (the ranking's order is not what this is about)
    best = next(s for s in result.strategies if str(s.value(3).value) == "grasp(unimanual_power_grab,part(body),1)")
    outcome = simulate(bar_kb, result.scene, best.values())
    grasp = outcome.steps[2]
    assert grasp.ok and grasp.detail == "the fingers grip the body", outcome.steps
    # to the human: the robot's hand over the bar stands in the way of a pinch from the sides,
    # so the human's lower palm takes it from below and it rests there
    assert outcome.success and outcome.detail == delivered, (outcome.final, outcome.detail, outcome.steps)


def test_the_u_closes_across_a_members_least_width():
    corners = np.array([[x, y, z] for x in (0, 3.5) for y in (0, 1.2) for z in (0, 1.2)])
    direction, width = _thinnest_across(corners, np.array([0.0, 0.0, -1.0]))   # from above
    assert width == pytest.approx(1.2) and abs(direction[1]) == pytest.approx(1.0)
    direction, width = _thinnest_across(corners, np.array([1.0, 0.0, 0.0]))    # from the side
    assert width == pytest.approx(1.2) and abs(direction @ [0, 1, 0]) + abs(direction @ [0, 0, 1]) == pytest.approx(1.0)


def _box(low, high):
    return np.array([[x, y, z] for x in (low[0], high[0]) for y in (low[1], high[1]) for z in (low[2], high[2])])


def test_a_press_offset_is_the_tangent_off_the_press_of_where_the_hands_meet_the_object():
    box = _box((0, 0, 0), (5, 4, 4))
    assert press_offset(box, 0, 0.25) == 0.0 and press_offset(box, 1, 0.25) == 0.0
    ball = np.array([[np.cos(a) * np.cos(b), np.sin(a) * np.cos(b), np.sin(b)]
                     for a in np.linspace(0, 2 * np.pi, 24, endpoint=False) for b in np.linspace(-1.5, 1.5, 13)])
    assert press_offset(ball, 0, 0.25) == 0.0          # its two sides face each other
    steps = np.vstack([_box((0, -2, 0), (3, 2, 1)), _box((1, -2, 1), (4, 2, 3)), _box((2, -2, 3), (5, 2, 4))])
    assert press_offset(steps, 0, 0.25) == pytest.approx(2 / 5)   # from z 1 down to z 3 up, over 5 in
    assert press_offset(steps, 1, 0.25) == 0.0
    diagonal = np.array([[0, 0, 0], [0, 1, 0], [5, 0, 3], [5, 1, 3], [2, 0, 1.5], [3, 1, 1.5]], dtype=float)
    assert press_offset(diagonal, 0, 0.25) == pytest.approx(3 / 5)   # one point each side, 3 in apart


def test_a_press_whose_contacts_do_not_face_each_other_is_rejected_and_fails_in_physics(bar_kb):
    reasoner = Reasoner(bar_kb)
    result = plan(reasoner, resolve_scene(reasoner, "stepped_block", "flat", "table", "bin"))
    presses = {str(s.value(3).value) for s in result.strategies if "lateral" in str(s.value(3).value)}
    assert presses == {"grasp(bimanual_power_grab,lateral(side),2)"}
    front = ["approach(front)", "extend(forward,2)", "grasp(bimanual_power_grab,lateral(front),2)",
             "retract(bimanual_retract_upward)", "approach(any)", "extend(outward,2)",
             "release(open_fingers,into_receptacle)", "retract(bimanual_outward_retract)"]
    checked = check_strategy(reasoner, result.scene, front)
    assert not checked.feasible
    labels = {str(r.reason.label): [str(d) for d in r.reason.detail] for r in checked.steps[2][3]}
    assert labels["criterion(press_opposite_contacts)"] == ["press_along(x)", "offset(400)", "friction(330)"]
    # physics, from the bodies alone: pressed from the front the block is not taken up; from the side it is delivered
    assert not simulate(bar_kb, result.scene, [parse_step(t) for t in front]).success
    side = [t.replace("front", "side") for t in front]
    outcome = simulate(bar_kb, result.scene, [parse_step(t) for t in side])
    assert outcome.success and outcome.detail == "inside the bin", outcome.steps


def test_a_person_takes_a_ring_by_its_near_rim(bar_kb):
    """The human's palms come under the object's middle; a ring lying flat has nothing there,
    so they close on its rim, on the side nearest the person, and hold it."""
    reasoner = Reasoner(bar_kb)
    result = plan(reasoner, resolve_scene(reasoner, "wide_ring", "flat", "table", "human"))
    assert result.strategies
    outcome = simulate(bar_kb, result.scene, result.strategies[0].values())
    assert outcome.success and outcome.detail == "held at the human's hands", (outcome.final, outcome.detail, outcome.steps)


def test_a_person_pinches_what_a_hand_holds_beside_the_hand(run, tmp_path, cache_dir):
    """random_urdfs/074, a 3.8 in lump hung flat from the small clip, taken off by one hand whose
    U closes round it (its palm, wider than the lump, stands 0.25 in past either end) and handed
    to a person: nothing is clear under it or over it, and palms pinching its ends where it
    stands out of the U would overlap the robot's palm. They now shift along the lump, away from
    the robot's palm, until they clear it, and the person holds it when the fingers open."""
    lump_kb = _random_urdf_kb(run, tmp_path, cache_dir, "074", "held_lump")
    reasoner = Reasoner(lump_kb)
    result = plan(reasoner, resolve_scene(reasoner, "held_lump", "flat", "hang_small", "human"))
    grab = next(s for s in result.strategies if [str(v) for v in s.values()][2:4] == [
        "grasp(unimanual_power_grab,part(body),1)", "retract(unimanual_retract_downward)"])
    outcome = simulate(lump_kb, result.scene, grab.values())
    assert outcome.steps[6].detail.endswith("the human's hands are under it (2)"), outcome.steps
    assert outcome.success and outcome.detail == "held at the human's hands", (outcome.final, outcome.detail, outcome.steps)


def _random_urdf_kb(run, tmp_path, cache_dir, number: str, name: str):
    """The shipped knowledge base with one of pybullet_data's random_urdfs in cardboard, through
    `manip intake`."""
    return _intake_kb(run, tmp_path, cache_dir, f"random_urdfs/{number}/{number}.urdf", name, "cardboard")


def _intake_kb(run, tmp_path, cache_dir, mesh: str, name: str, material: str):
    """The shipped knowledge base with one of pybullet_data's meshes (its path there) in
    ``material``, through `manip intake`."""
    import pybullet_data

    descriptor = tmp_path / f"{name}.yaml"
    code, _, err = run("intake", str(Path(pybullet_data.getDataPath()) / mesh), "--name", name, "--material", material,
                       "--out", str(descriptor))
    assert code == 0, err
    return load_kb(None, [descriptor], cache_dir=cache_dir)


def test_the_palms_press_the_ends_of_a_thin_hung_lump_that_passes_between_the_fingertips(run, tmp_path, cache_dir):
    """random_urdfs/006, a wedge 5.9 in long and 1.2 in high, hung from the small clip: thinner
    than the U's opening, it passes between each hand's fingertips; longer than the two hands'
    fingers, its ends meet the palms before the fingertips meet, so the palms press them flat.
    (Side by side, the fingertips met its ends on a line, and it turned out of them on its clip.)"""
    wedge_kb = _random_urdf_kb(run, tmp_path, cache_dir, "006", "hung_wedge")
    reasoner = Reasoner(wedge_kb)
    result = plan(reasoner, resolve_scene(reasoner, "hung_wedge", "flat", "hang_small", "human"))
    press = next(s for s in result.strategies if str(s.value(3).value) == "grasp(bimanual_power_grab,lateral(front),2)")
    outcome = simulate(wedge_kb, result.scene, press.values())
    assert outcome.steps[2].detail == "both hands press the object", outcome.steps
    assert outcome.success and outcome.detail == "held at the human's hands", (outcome.final, outcome.detail, outcome.steps)


def test_two_hands_press_a_lump_the_clip_holds_from_turning(run, tmp_path, cache_dir):
    """random_urdfs/090 hung from the small clip in its stable pose `pose_4`, pressed from the
    front by two hands and taken off downward into the bin. On a clip that was a ball joint the
    first fingertip to touch a slanting flank spun the lump about the vertical, free of any torque,
    and the other hand's fingertips passed beside it ("only the right hand touches the object");
    the clip's jaws now hold it as it hangs."""
    _assert_pressed_into_the_bin(_random_urdf_kb(run, tmp_path, cache_dir, "090", "hung_lump"), "hung_lump", "pose_4",
                                 support="hang_small", retraction="retract(bimanual_retract_downward)")


def test_a_lump_wedged_in_the_open_hand_is_not_carried_out_over_the_bins_rim(run, tmp_path, cache_dir):
    """random_urdfs/088 hung from the small clip in `pose_3`, taken off by one hand and let go over
    the bin: the lump stays wedged in the opened U. A hand that still touches what it let go goes
    its straight way back to rest, and the lump ends in the bin; going back over it, as a hand
    clear of the object does where its way passes the object, carried the lump out over the rim
    and dropped it beside the bin."""
    lump_kb = _random_urdf_kb(run, tmp_path, cache_dir, "088", "wedged_lump")
    reasoner = Reasoner(lump_kb)
    scene = resolve_scene(reasoner, "wedged_lump", "pose_3", "hang_small", "bin")
    steps = ("approach(front)|extend(forward,1)|grasp(unimanual_power_grab,part(body),1)|retract(unimanual_retract_downward)|"
             "approach(any)|extend(outward,1)|release(open_fingers,into_receptacle)|retract(unimanual_retract_upward)")
    outcome = simulate(lump_kb, scene, [parse_step(term) for term in steps.split("|")])
    assert outcome.success and outcome.detail == "inside the bin", (outcome.final, outcome.detail, outcome.steps)


def test_a_hand_coming_in_first_meets_the_nearest_face_squarely_inside_its_pads():
    """The rays of `_first_met` from a hand's leading faces: a 2 in cube 5 in in front of a palm
    at the origin, its near face square to the press and off the U's opening, is met on that
    face with its outward normal facing the hand; moved off to the side beyond the palm it is
    not met at all; and a pad's edge on the cube's edge does not count as square (inset)."""
    from engine.kb import DEFAULT_KB
    from sim_check.execute import _first_met
    from sim_check.hand import HandSpec, orientation_from
    from sim_check.params import load_physics

    spec = HandSpec.from_physics(load_physics(DEFAULT_KB))
    facing_x = orientation_from([1.0, 0.0, 0.0], [0.0, 0.0, 1.0])   # the press of two hands: the U's closing axis vertical

    def cube(centre, half=1.0):
        normals = np.vstack([np.eye(3), -np.eye(3)])
        return [(normals, normals @ np.asarray(centre, float) + half, 0.5)]

    # the lower fingertip's middle lies 1.575 in below the palm's centre: the cube's face spans it
    point, normal, friction = _first_met(cube([6.0, 0.0, -1.575]), spec, np.zeros(3), facing_x, 0.25)
    assert np.isclose(point[0], 5.0) and np.allclose(normal, [-1.0, 0.0, 0.0]) and friction == 0.5
    assert _first_met(cube([6.0, 5.0, 0.0]), spec, np.zeros(3), facing_x, 0.25) is None
    # a cube whose edge lies 0.1 in inside the palm's outline along its width is met only with the
    # inset off (there the palm's border is all that meets it)
    edge = cube([6.0, spec.palm_height / 2 + 0.9, 0.0])
    assert _first_met(edge, spec, np.zeros(3), facing_x, 0.0) is not None
    assert _first_met(edge, spec, np.zeros(3), facing_x, 0.25) is None


def test_two_hands_land_their_fingertips_on_the_pin_ends_a_lump_stands_out_with(run, tmp_path, cache_dir):
    """random_urdfs/046, a 4 in lump with a 3.7 in pin through its foot, lying on the table in
    its stable pose `pose_7`: the pin's ends, low and 0.9 in forward of the lump's middle, are
    where it stands out most toward each hand, and face each other. Pressed at the middle, the
    fingertips passed beside the pin's ends and the hands met the lump's rounded flank at a
    slant: one hand squeezed it out from between them ("only the right hand touches the
    object"). The hands now move so that their lower fingertips face the pin's ends, and the
    press holds it into the bin."""
    _assert_pressed_into_the_bin(_random_urdf_kb(run, tmp_path, cache_dir, "046", "pinned_lump"), "pinned_lump", "pose_7")


def _assert_pressed_into_the_bin(kb, name: str, orientation: str, support: str = "table",
                                 retraction: str = "retract(bimanual_retract_upward)") -> None:
    """Two hands pressing the object from the front, on ``support`` in ``orientation``, take it
    off with ``retraction`` and carry it into the bin."""
    reasoner = Reasoner(kb)
    result = plan(reasoner, resolve_scene(reasoner, name, orientation, support, "bin"))
    press = next(s for s in result.strategies
                 if [str(v) for v in s.values()][2:4] == ["grasp(bimanual_power_grab,lateral(front),2)", retraction])
    outcome = simulate(kb, result.scene, press.values())
    assert outcome.steps[2].detail == "both hands press the object", outcome.steps
    assert outcome.success and outcome.detail == "inside the bin", (outcome.final, outcome.detail, outcome.steps)


def test_two_hands_land_their_fingertips_where_the_duck_turns_its_flanks_toward_them(run, tmp_path, cache_dir):
    """pybullet_data's duck, lying flat on the table (2.3 in tall: only the lower fingertips reach
    it), pressed from the front: where it stands out most toward each hand nearest the other
    hand's place, its flank slants 33 deg off the line between the two places, outside the cone
    of rubber on foam, and so it does at the middle; the fingertips passed beside it and neither
    hand touched it. Each hand now lands on the outermost place whose face turns most squarely
    toward it, and the press carries the duck into the bin."""
    _assert_pressed_into_the_bin(_intake_kb(run, tmp_path, cache_dir, "duck_vhacd.urdf", "duck", "foam"), "duck", "flat")
