"""Issue 15, item 3: Maddox as manipulator, in physics. Its hands open flat (its descriptor's
palm_opens_flat), so its repertoire keeps the Scoop and the Toss of the pilot study (Figure 4-4a-b);
the reasoner generates strategies with them, and the simulation executes them with hands whose
fingers are laid flat — the object rests on the palms by gravity and friction alone."""

from __future__ import annotations

import json

import pytest

from engine.answers import UNDER, parse_step
from engine.strategies import plan, resolve_scene
from sim_check import motion
from sim_check._pybullet import pb
from sim_check.simulate import simulate

#: The 36 in inflatable ball on the table (Table 5.1's scenes 56 and 57): too big for Nexi's
#: presses, scooped by Maddox.
BIG_BALL = ("inflatable_ball", "flat", "table")
SCOOP = "grasp(scoop,under,2)"


def _steps(text: str) -> list:
    return [parse_step(term) for term in text.split(" | ")]


SCOOP_INTO_BIN = ("approach(any) | extend(forward,2) | grasp(scoop,under,2) | retract(bimanual_retract_upward) | "
                  "approach(any) | extend(outward,2) | release({release},into_receptacle) | retract(bimanual_outward_retract)")


def test_a_scene_nexi_cannot_do_is_done_by_maddoxs_scoop(reasoner):
    nexi = plan(reasoner, resolve_scene(reasoner, *BIG_BALL, "human"))
    assert not nexi.strategies
    maddox = plan(reasoner, resolve_scene(reasoner, *BIG_BALL, "human", manipulator="maddox"))
    assert maddox.strategies and {str(s.value(3).value) for s in maddox.strategies} == {SCOOP}


def test_nexi_may_not_scoop_its_palms_do_not_open_flat(run):
    code, out, err = run("repertoire", "--agent", "nexi", "--explain", "--json")
    assert code == 0, err
    scoop, = [entry for entry in json.loads(out)["dropped"] if entry["maneuver"] == "scoop"]
    assert scoop["label"] == "figure_4_5(flat_palm)" and scoop["replaced_by"] is None, scoop


def test_maddoxs_scoop_delivers_the_big_ball_to_the_human_on_flat_palms(kb, reasoner):
    result = plan(reasoner, resolve_scene(reasoner, *BIG_BALL, "human", manipulator="maddox"))
    seen = {}

    def after(world, step):
        if step.step == 3:   # what the bodies say once the palms are under it
            hands = list(world.hands.values())
            seen["flat"] = [hand.spec.flat for hand in hands]
            seen["fingers"] = [pb.getNumJoints(hand.body, physicsClientId=world.client) for hand in hands]
            seen["on support"] = world.touching(world.support_bodies + [world.floor])
            seen["on palms"] = [hand.touching(world.obj.all_bodies()) != set() for hand in hands]

    outcome = simulate(kb, result.scene, result.strategies[0].values(), on_step=after)
    assert outcome.success and outcome.detail == "held at the human's hands", (outcome.final, outcome.detail, outcome.steps)
    # the fingers were laid flat (one plate, nothing to close), and the palms alone bore the ball
    assert seen == {"flat": [True, True], "fingers": [0, 0], "on support": False, "on palms": [True, True]}


def test_nexis_u_shaped_hands_do_not_get_under_the_ball_that_maddoxs_flat_palms_scoop(kb, reasoner):
    steps = _steps(SCOOP_INTO_BIN.format(release="open_fingers"))
    outcomes = {who: simulate(kb, resolve_scene(reasoner, "foam_ball", "upright", "table", "bin", manipulator=who), steps)
                for who in ("nexi", "maddox")}
    assert outcomes["maddox"].success and outcomes["maddox"].steps[2].detail == "the object rests on both palms"
    nexi = outcomes["nexi"]
    assert not nexi.success and nexi.failed_step == 3 and nexi.steps[2].detail.startswith("neither palm bears the object"), nexi.steps


def test_the_toss_throws_the_ball_off_the_palms_into_the_bin(kb, reasoner, monkeypatch):
    scene = resolve_scene(reasoner, "foam_ball", "upright", "table", "bin", manipulator="maddox")
    in_flight = []
    tick = motion.HandWorld._tick

    def watched(world, hands, dt):
        tick(world, hands, dt)
        if world.hands and all(hand.spec.flat for hand in world.hands.values()):
            in_flight.append(not world.touching(world.robot_hands()) and not world.touching(world.support_bodies))

    monkeypatch.setattr(motion.HandWorld, "_tick", watched)
    outcome = simulate(kb, scene, _steps(SCOOP_INTO_BIN.format(release="toss")))
    assert outcome.success and outcome.detail == "inside the bin", (outcome.final, outcome.detail, outcome.steps)
    assert outcome.steps[6].detail.startswith("the palms tossed it")
    # after the scoop the ball lay on the palms until the toss; in the air for a while after it
    first_free = in_flight.index(True, in_flight.index(False))
    assert sum(in_flight[first_free:first_free + 10]) == 10


def test_a_scoop_needs_an_undercut_and_physics_agrees(run, catalogue):
    scene = ("--object", "box", "--orientation", "flat", "--support", "table", "--receiver", "human", "--manipulator", "maddox")
    code, out, err = run("explain", *scene, "--db", catalogue)
    assert code == 0, err
    line, = [line for line in out.splitlines() if line.strip().startswith("step 3: Scoop")]
    assert "criterion(scoop_needs_an_undercut)" in line and "kb/constraints/strategy.lp" in line
    steps = ("approach(any) | extend(forward,2) | grasp(scoop,under,2) | retract(bimanual_retract_upward) | "
             "approach(front) | extend(outward,2) | release(open_fingers,into_hands) | retract(bimanual_outward_retract)")
    code, out, err = run("simcheck", *scene, "--db", catalogue, "--steps", steps, "--json")
    record = json.loads(out)
    assert code == 0 and record["symbolic"] == "rejected" and record["agrees"], record
    assert not record["physics"]["delivered"] and record["physics"]["failed_step"] == 3, record["physics"]
    assert record["physics"]["steps"][2]["detail"].startswith("neither palm bears the object"), record["physics"]


@pytest.mark.parametrize("scene, label", [
    (("foam_ball", "upright", "hang", "bin"), "criterion(scoop_from_a_surface)"),
    (("foam_ball", "upright", "floor", "bin"), "criterion(scoop_reach)"),
])
def test_the_scoops_other_criteria(run, catalogue, scene, label):
    obj, orientation, support, receiver = scene
    code, out, err = run("explain", "--object", obj, "--orientation", orientation, "--support", support,
                         "--receiver", receiver, "--manipulator", "maddox", "--db", catalogue, "--json")
    assert code == 0, err
    scoops = [r for r in json.loads(out)["rejected"] if r["term"] == SCOOP]
    assert any(label == r["label"] or label in r["detail"] for r in scoops), scoops


def test_a_toss_follows_only_a_scoop(reasoner):
    result = plan(reasoner, resolve_scene(reasoner, "foam_ball", "upright", "table", "bin", manipulator="maddox"))
    tosses = [s for s in result.strategies if str(s.value(7).value).startswith("release(toss")]
    assert tosses and all(str(s.value(3).value) == SCOOP for s in tosses)
    assert any(str(s.value(3).value) != SCOOP for s in result.strategies)   # the presses stay, with Open Fingers


def test_simcheck_all_executes_the_catalogue_with_the_manipulator_asked_for(run, catalogue):
    code, out, err = run("simcheck", "--all", "--manipulator", "maddox", "--scenes", "56", "--db", catalogue, "--json")
    record = json.loads(out)
    rank_1, = [check for check in record["checks"] if check["symbolic"] == "feasible"]
    assert rank_1["scene"]["manipulator"] == "maddox" and rank_1["steps"][2] == SCOOP
    assert rank_1["physics"]["delivered"] and rank_1["agrees"], rank_1["physics"]
    # Nexi has no strategy for the scene: nothing to execute at rank 1
    code, out, err = run("simcheck", "--all", "--scenes", "56", "--db", catalogue, "--json")
    assert json.loads(out)["impossible_scenes"] == [56]
