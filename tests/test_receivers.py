"""Receivers in the simulation are built from the capabilities in their descriptors, never from
their names (sim_check/receivers.py)."""

from __future__ import annotations

import numpy as np
import pytest

from engine import Reasoner, load_kb
from engine.strategies import plan, resolve_scene
from sim_check.execute import backing_needed, verdict
from sim_check.receivers import Arms, Cavity, Hands, Rods, capabilities_of
from sim_check.simulate import build_scene, simulate


def test_capabilities_come_from_the_descriptor(kb):
    agents = {entry.name: entry for entry in kb.descriptors.agents}
    assert capabilities_of(agents["bin"]) == [Cavity]
    assert capabilities_of(agents["xylo"]) == [Arms, Rods]
    assert capabilities_of(agents["human"]) == [Hands]


CRATE = """kind: agent
name: crate
label: crate
agent_type: receptacle
physical: true
roles: [receiver]
height: 16
arms: 0
mobile: false
can_manipulate: false
has_face: false
has_eyes: false
receiving:
  cavity_opening: [26, 20]
  cavity_depth: 15
  approach: any
"""


@pytest.fixture
def crate_kb(kb_copy, cache_dir):
    (kb_copy / "descriptors" / "agents" / "crate.yaml").write_text(CRATE)
    room = kb_copy / "descriptors" / "room" / "lab.yaml"
    room.write_text(room.read_text().replace("  bin:        {position: [156, 28], facing: 180}",
                                             "  bin:        {position: [156, 28], facing: 180}\n"
                                             "  crate:      {position: [132, 130], facing: 270}"))
    return load_kb(kb_copy, cache_dir=cache_dir)


def test_a_receptacle_added_as_data_is_built_and_judged_by_its_cavity(crate_kb):
    reasoner = Reasoner(crate_kb)
    result = plan(reasoner, resolve_scene(reasoner, "half_cylinder", "flat", "table", "crate"))
    assert result.strategies and all(str(s.value(7).value) == "release(open_fingers,into_receptacle)" for s in result.strategies)
    outcome = simulate(crate_kb, result.scene, result.strategies[0].values())
    assert outcome.success and outcome.detail == "inside the crate", (outcome.final, outcome.detail, outcome.steps)


def _placed(world, where) -> tuple[str, str]:
    """The verdict after the object's lowest point is put at ``where`` (inches) and it settles."""
    points = world.object_points()
    lowest = points[points[:, 2].argmin()]
    centre = world.object_position()
    world.move_object([where[0] - centre[0], where[1] - centre[1], where[2] - lowest[2] + 0.2])
    world.settle()
    return verdict(world)


def _scene_world(kb, reasoner, *scene):
    return build_scene(kb, resolve_scene(reasoner, *scene))


def test_the_verdict_reads_the_bodies_alone(kb, reasoner):
    """Worlds set by hand, no strategy executed: the verdict sees where the object lies."""
    world = _scene_world(kb, reasoner, "half_cylinder", "flat", "table", "bin")
    try:
        assert verdict(world) == ("not picked up", "on its support")
        bin_floor = world.receiver.capabilities[0].target() - [0, 0, 15]
        assert _placed(world, bin_floor) == ("delivered", "inside the bin")
        assert _placed(world, [40.0, 20.0, 0.0])[0] == "dropped"
    finally:
        world.close()
    world = _scene_world(kb, reasoner, "cylinder", "flat", "table", "xylo")
    try:
        across = world.receiver.target() + [0, 0, 1.5]
        assert _placed(world, across) == ("delivered", "resting across Xylo's arms")
    finally:
        world.close()



def _executed(kb, reasoner, scene, steps: str):
    """``steps`` (the rank-1 strategy of ``manip simcheck --all``) executed in ``scene``."""
    from engine.answers import parse_step

    return simulate(kb, resolve_scene(reasoner, *scene), [parse_step(term) for term in steps.split("|")])


def test_the_human_takes_what_rests_in_its_palms_and_what_dangles_from_nexis_hand(kb, reasoner):
    """The same two palms: under and over a box carried by two pressing hands; closing from two
    clear sides on the balls on rope dangling from the one hand that holds its rope (nothing
    joins them to the object)."""
    for scene, steps in (
            (("box_with_handles", "flat", "table", "human"),
             "approach(side)|extend(forward,2)|grasp(bimanual_power_grab,lateral(side),2)|retract(bimanual_retract_upward)|"
             "approach(front)|extend(outward,2)|release(open_fingers,into_hands)|retract(bimanual_outward_retract)"),
            (("balls_on_rope", "upright", "hang_small", "human"),
             "approach(any)|extend(forward,1)|grasp(unimanual_power_grab,part(rope),1)|retract(unimanual_retract_downward)|"
             "approach(front)|extend(outward,1)|release(open_fingers,into_hands)|retract(unimanual_retract_upward)"),
            # held at the rope's middle, both balls dangle side by side: the palms pinch the lower
            # ball itself (not one ball against the other), turned to face each other (scene 35)
            (("balls_on_rope", "flat", "hang_small", "human"),
             "approach(front)|extend(forward,1)|grasp(unimanual_power_grab,part(rope),1)|retract(unimanual_retract_downward)|"
             "approach(front)|extend(upward,1)|release(open_fingers,into_hands)|retract(unimanual_retract_upward)")):
        outcome = _executed(kb, reasoner, scene, steps)
        assert outcome.success and outcome.detail == "held at the human's hands", (scene, outcome.final, outcome.detail, outcome.steps)


def test_a_ring_carried_over_the_rods_is_threaded_from_in_front_of_a_tip(kb, reasoner):
    """Scenario B (Table 6.2): carried in above Xylo's arms, the box with handles hung upright is
    taken out in front of a rod's tip and down to it before its upper handle slides on; straight
    down from above the arms, its body met the rod and the hands were dragged out of reach. Out
    in front of the tip, the box's lower handle would be pulled into the top of Nexi's own base,
    which stands 8 in from the tip: the robot steps back first (it failed so on one CPU and not
    on another before)."""
    outcome = _executed(kb, reasoner, ("box_with_handles", "upright", "hang_small", "xylo"),
                        "approach(front)|extend(forward,2)|grasp(bimanual_power_grab,lateral(front),2)|retract(bimanual_retract_downward)|"
                        "approach(front)|extend(outward,2)|release(hang,onto_end_effector)|retract(bimanual_outward_retract)")
    assert outcome.success and outcome.detail == "looped over Xylo's end effector", (outcome.final, outcome.detail, outcome.steps)


def test_a_cavity_is_approached_from_a_side_the_object_fits_from(kb, reasoner):
    """The 23 in box with handles fits the bin's 24 x 18 in opening only along its 24 in side."""
    outcome = _executed(kb, reasoner, ("box_with_handles", "flat", "floor", "bin"),
                        "approach(side)|extend(forward,2)|grasp(bimanual_power_grab,lateral(side),2)|retract(bimanual_retract_upward)|"
                        "approach(any)|extend(outward,2)|release(open_fingers,into_receptacle)|retract(bimanual_outward_retract)")
    assert outcome.success and outcome.detail == "inside the bin", (outcome.final, outcome.detail, outcome.steps)


def test_the_robot_steps_back_just_far_enough_for_what_it_holds():
    """How far a base (a cylinder of radius 10 in, 36 in tall, at the origin) must back along +x
    for points of a held object to clear it: each point ends on its circle."""
    away = np.array([1.0, 0.0])

    def needed(*points):
        return backing_needed(np.array(points, float), np.zeros(2), 10.0, 36.0, away)

    assert needed((-5, 0, 20)) == pytest.approx(5.0)          # straight ahead, 5 in inside
    assert needed((-5, 8, 20)) == pytest.approx(1.0)          # off to the side: |(-6, 8)| = 10
    assert needed((-5, 0, 40)) == 0.0                         # above the base's top
    assert needed((-15, 0, 20)) == 0.0                        # already clear in front
    assert needed((-5, 12, 20)) == 0.0                        # beside it, never in its way
    assert needed((-5, 0, 20), (-2, 0, 10)) == pytest.approx(8.0)   # the deepest point decides
