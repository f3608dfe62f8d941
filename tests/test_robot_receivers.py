"""Issue 15, item 2: robots as receivers (section 7.3.2). Nexi and Maddox receive with their own
hands and grasp repertoires: the reasoner decides which grasp the receiving robot can take the
object with (its repertoire and capacity, what the giver's hands leave free, Constraint 2 for
both) and explains why not; the simulation runs the receiver's grasp at the hand-over, and the
giver lets go only once the receiver's contacts bear the object's weight."""

from __future__ import annotations

import json

from engine.answers import HandOver
from engine.catalogue import derive_catalogue
from engine.strategies import plan, resolve_scene

BOX = ("--object", "box_with_handles", "--orientation", "flat", "--support", "table")


def hand_over(approach: str, taken: str) -> str:
    """A hand-over strategy's 8 steps: the giver presses the faces ``approach`` presents, the
    receiver takes the object with the grasp ``taken``."""
    return (f"approach({approach}) | extend(forward,2) | grasp(bimanual_power_grab,lateral({approach}),2) | "
            "retract(bimanual_retract_upward) | approach(front) | extend(outward,2) | "
            f"release(open_fingers,to_grasp({taken})) | retract(bimanual_outward_retract)")


def test_a_robot_receiver_takes_the_object_with_a_grasp_of_its_own_repertoire(reasoner):
    result = plan(reasoner, resolve_scene(reasoner, "box_with_handles", "flat", "table", "maddox"))
    assert result.strategies
    for strategy in result.strategies:
        release = strategy.value(7).value
        assert isinstance(release.mode, HandOver) and release.maneuver == "open_fingers"
        given, taken = strategy.value(3).value, release.mode.grasp
        # what the giver holds is not what the receiver takes
        assert str(given.target) != str(taken.target) or given.target is None
    assert strategy.value(7).text.startswith("Open Fingers once Maddox's ")


def test_the_catalogue_keeps_the_thesis_receivers(reasoner):
    receivers = {entry.scene.receiver for entry in derive_catalogue(reasoner, "experiment").scenes}
    assert receivers == {"bin", "human", "xylo"}


def test_a_robot_to_robot_hand_over_is_delivered_once_the_receivers_grasp_bears_the_weight(run, catalogue):
    code, out, err = run("simcheck", *BOX, "--receiver", "maddox", "--db", catalogue, "--json")
    record = json.loads(out)
    assert code == 0 and record["agrees"] and record["physics"]["delivered"], record["physics"]
    assert record["physics"]["detail"] == "held in Maddox's hands"
    release = record["physics"]["steps"][6]["detail"]
    assert release.startswith("Maddox's bimanual power grab bears the object (") and release.endswith("the hands let go")
    assert int(release.split("(")[1].split(" %")[0]) >= 90
    # and the other way round: Maddox gives, Nexi takes
    code, out, err = run("simcheck", *BOX, "--receiver", "nexi", "--manipulator", "maddox", "--db", catalogue, "--json")
    record = json.loads(out)
    assert record["physics"]["delivered"] and record["physics"]["detail"] == "held in Nexi's hands", record["physics"]


def test_the_giver_keeps_hold_when_the_receivers_grasp_does_not_hold(run, catalogue):
    # the giver presses the faces the front presents; the receiver's top press meets the same
    # faces at their top edge, where the giver's palms are (criterion(hand_over_free_faces))
    steps = hand_over("front", "grasp(bimanual_power_grab,top,2)")
    code, out, err = run("simcheck", *BOX, "--receiver", "maddox", "--steps", steps, "--db", catalogue, "--json")
    record = json.loads(out)
    assert record["symbolic"] == "rejected" and "criterion(hand_over_free_faces)" in record["reasons"], record
    physics = record["physics"]
    assert record["agrees"] and physics["failed_step"] == 7 and physics["verdict"] == "held", physics
    assert physics["steps"][6]["detail"].startswith("Maddox's grasp failed"), physics["steps"][6]


def test_an_impossible_robot_to_robot_hand_over_is_explained(run, catalogue):
    scene = ("--object", "balls_on_rope", "--orientation", "flat", "--support", "hang", "--receiver", "nexi",
             "--manipulator", "maddox")
    code, out, err = run("explain", *scene, "--db", catalogue, "--json")
    assert code == 0, err
    record = json.loads(out)
    assert record["feasible"] == 0 and not record["impossible_steps"]
    hand_over = {r["label"] for r in record["rejected"] if r["step"] == 7}
    assert {"rule(5)", "criterion(grasp_capacity)", "criterion(hand_over_in_the_air)"} <= hand_over, hand_over
    # the giver can only take the rope, and so can the receiver: every combination left clashes
    assert {c["label"] for c in record["clashes"]} == {"criterion(hand_over_free_faces)"}, record["clashes"]
    code, out, err = run("explain", *scene, "--db", catalogue)
    assert "every combination of the options left breaks a criterion across steps" in out
    assert "criterion(hand_over_free_faces)" in out and "robot_hand_over.lp" in out


def test_a_robot_does_not_hand_an_object_to_itself(run, catalogue):
    code, out, err = run("explain", *BOX, "--receiver", "nexi", "--db", catalogue, "--json")
    record = json.loads(out)
    assert record["impossible_steps"] == [7]
    lines = record["summary"]["no_option"]
    every = {term for line in lines for term in line["terms"]}
    by_itself = {term for line in lines if line["label"] == "criterion(receiver_is_the_giver)" for term in line["terms"]}
    assert every and by_itself == every   # the criterion rejects every hand-over value on its own


def test_the_receiver_takes_the_part_on_its_own_side(run, catalogue):
    # from the side the giver stands at the +x side and presses the faces across y; the handles
    # are at -x (the receiver's side) and +x (the giver's, behind the object)
    far = hand_over("side", "grasp(bimanual_power_grab,part(handle_right),2)")
    code, out, err = run("explain", *BOX, "--receiver", "maddox", "--strategy", far, "--db", catalogue, "--json")
    record = json.loads(out)
    assert not record["feasible"] and [c["label"] for c in record["clashes"]] == ["criterion(hand_over_near_part)"], record
    near = far.replace("handle_right", "handle_left")
    code, out, err = run("explain", *BOX, "--receiver", "maddox", "--strategy", near, "--db", catalogue, "--json")
    assert json.loads(out)["feasible"]
    # and physics agrees: the far handle is out of the receiver's reach
    code, out, err = run("simcheck", *BOX, "--receiver", "maddox", "--steps", far, "--db", catalogue, "--json")
    record = json.loads(out)
    assert record["agrees"] and not record["physics"]["delivered"] and record["physics"]["failed_step"] == 7, record["physics"]


def test_the_table_shows_where_the_receiver_takes_hold(run, catalogue):
    code, out, err = run("plan", *BOX, "--receiver", "maddox", "--top", "1", "--db", catalogue)
    assert code == 0, err
    line, = [line for line in out.splitlines() if line.strip().startswith("7) IK release maneuver")]
    assert line.endswith("Open Fingers once Maddox's Bimanual Smash holds  (at the handle left)"), line
