"""The thesis's calibration experiments (sections 4.10.1-4.10.2) with the contact-only hand
(sim_check/hand.py): every verdict comes from contacts, friction and force."""

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pybullet")

from sim_check import calibration as C  # noqa: E402
from sim_check._pybullet import pb  # noqa: E402
from sim_check.params import load_physics  # noqa: E402
from conftest import command_answer  # noqa: E402

pytestmark = pytest.mark.xdist_group("calibration")   # one worker computes the calibration's run once (make test: --dist loadgroup)

KB = Path(__file__).resolve().parents[1] / "kb"


@pytest.fixture(scope="module")
def physics():
    return load_physics(KB)


@pytest.fixture(scope="module")
def calibrated(reasoner, cache_dir, data_dir, tmp_path_factory) -> dict:
    """`manip simcheck --calibrate --render DIR`'s answer (a minute of physics), computed once:
    the JSON that --json prints and the text printed without it."""
    return command_answer(reasoner, "simcheck", "--calibrate", "--render", tmp_path_factory.mktemp("calibration") / "pictures")


def test_balls_split_one_hand_from_two(calibrated):
    """Section 4.10.2: one hand holds balls 1 and 2 and not 3 and 4; two hands hold all four.
    The balls are spheres of the printed total areas (diameters 1.47-2.87 in)."""
    rows = calibrated["json"]["balls"]
    assert [round(row["diameter"], 2) for row in rows] == [1.47, 1.92, 2.53, 2.87]
    assert [row["one_hand_held"] for row in rows] == [True, True, False, False]
    assert [row["two_hands_held"] for row in rows] == [True, True, True, True]


@pytest.mark.parametrize("obj, limit", [("cylinder", "top"), ("ring_on_rope", "top"), ("ring_on_rope", "bottom")])
def test_reach_limit_is_31_percent_within_10_points(physics, obj, limit):
    """Section 4.10.2: hung flat at H's limits, the two-hand press holds once about 31 % of D
    lies inside H: not at 21 %, and at 41 %. (The cylinder cannot be hung low enough to test
    H's bottom: the floor is in the way.)"""
    H = C.safe_range()
    D = C.diameter_of(obj)
    below = C.reach_trial(physics, obj, "press", C.reach_centre(0.21, D, limit, H), H)
    above = C.reach_trial(physics, obj, "press", C.reach_centre(0.41, D, limit, H), H)
    assert above.held, above
    assert not below.held, below


def test_figure_4_20(calibrated):
    """Figure 4-20: one hand cannot pick the box up (S = 0); two hands with few contact points
    (the lower fingertips on the faces' top edges) hold it but it slips or turns (S = 1); two
    hands with more contact (both fingertips on the faces at its centre height) hold it steadily
    (S = 2)."""
    rows = {row["grasp"]: row["S"] for row in calibrated["json"]["figure_4_20"]}
    assert rows == {"one_hand": 0, "few_contacts": 1, "more_contact": 2}


def test_one_hand_holds_what_fits_the_U(physics):
    """The hand the balls fix: a 3 in foam ball and the 3 in thick half cylinder do not fit one
    hand's U (the reasoner rejects both); the 1 in handle tube, the ring's 2 in tube and the
    0.5 in rope do."""
    assert C.one_hand(physics) == {"foam ball 3 in": False, "half cylinder 3 in thick": False,
                                   "handle tube 1 in": True, "ring tube 2 in": True, "rope 0.5 in": True}


def test_no_constraint_ever_joins_a_hand_to_an_object(physics):
    """Through a whole grasp (approach, close, let go, retract, hold) no constraint of any kind
    joins a hand to the object: the drives join hands to the world, the gear a hand's fingers,
    the support the object to the world (until it lets go), the rope its capsules."""
    H = C.safe_range()
    seen: set[tuple[int, int]] = set()
    joined: list[tuple] = []
    original = C.Rig.step

    def watching(self, seconds=0.0, steps=None):
        original(self, seconds, steps)
        hands = {hand.body for hand in self.hands}
        for index in range(pb.getNumConstraints(physicsClientId=self.client)):
            uid = pb.getConstraintUniqueId(index, physicsClientId=self.client)
            info = pb.getConstraintInfo(uid, physicsClientId=self.client)
            pair = (info[0], info[2])
            seen.add((uid, info[4]))
            if (pair[0] in hands) != (pair[1] in hands) and -1 not in pair:
                joined.append((uid, info[4], pair))

    C.Rig.step = watching
    try:
        assert C.reach_trial(physics, "ring_on_rope", "below", sum(H) / 2 + 5, H).held
        assert C.reach_trial(physics, "cylinder", "press", 40.0, H).held
        assert C.ball_one_hand(physics, C.ball_diameter(C.ball_areas()[0]))
    finally:
        C.Rig.step = original
    assert seen, "no constraint was looked at"
    assert not joined, f"constraints joining a hand to something else: {joined}"


def test_the_whole_hand_stays_inside_H(physics):
    """H confines every point of the hand: at H's top, pressing an object above it, the hands'
    highest point is at most H's top."""
    H = C.safe_range()
    rig = C.Rig(physics, H)
    try:
        hung = C.hang_cylinder(rig, H[1] + 2.0)
        centre = hung.centre
        hands, _ = C.press_member(rig, hung, [centre + [0, 3, 0], centre - [0, 3, 0]],
                                  [np.array([0.0, -1, 0]), np.array([0.0, 1, 0])], C.UP)
        for hand in hands:
            low, high = hand.vertical_extent(*hand.pose())
            assert high <= H[1] + 0.05 and low >= H[0]
    finally:
        rig.close_world()


def test_simcheck_calibrate_prints_the_experiments_beside_the_thesis(calibrated):
    """`manip simcheck --calibrate --render DIR`: the experiments beside the thesis, as JSON,
    as text and as pictures."""
    from matplotlib.image import imread

    output = calibrated
    assert output["status"] == 0
    record = output["json"]
    assert [(row["area"], row["one_hand_held"], row["two_hands_held"]) for row in record["balls"]] == [
        (6.79, True, True), (11.522, True, True), (20.143, False, True), (25.804, False, True)]
    assert all({"object", "height", "fraction_in_h", "held"} <= set(row) for row in record["reach"])
    assert {row["object"] for row in record["reach"]} == {"cylinder", "ring_on_rope"}
    assert all(0.21 <= row["fraction_in_h"] <= 0.41 for row in record["reach_limits"]), record["reach_limits"]
    assert [(row["grasp"], row["S"]) for row in record["figure_4_20"]] == [("one_hand", 0), ("few_contacts", 1), ("more_contact", 2)]
    assert record["agrees"] is True
    for path in record["pictures"]:
        picture = imread(path)
        assert picture.std() > 0.05, path                      # a figure, not a blank page
    assert [Path(p).name for p in record["pictures"]] == ["calibration-balls.png", "calibration-reach.png"]
    text = output["text"]
    assert "thesis: 31 %" in text and "thesis: S = 1" in text and "DIFFERS" not in text and "calibration-reach.png" in text
