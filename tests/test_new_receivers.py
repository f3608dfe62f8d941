"""Issue 15, item 1: new receivers by data alone. The three example receivers of
kb/examples/receivers/ (a shelf with a cavity at a height, a Xylo-like robot whose arms are 16 in
apart, a child smaller than the adult with hands lower) are added to a copy of the knowledge base
as data only — a descriptor each, a place in the room, a body for the simulation — and each is
planned by the reasoner, executed in simulation and judged by physics, with no Python change."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
import yaml

from conftest import KB

EXAMPLES = KB / "examples" / "receivers"


def add_example_receivers(kb: Path) -> None:
    """Add the example receivers to the knowledge base at ``kb`` the way a user would: each
    descriptor into descriptors/agents/, their places into the room, their bodies into the
    simulation's physics (kb/examples/receivers/room_and_physics.yaml says what)."""
    additions = yaml.safe_load((EXAMPLES / "room_and_physics.yaml").read_text())
    for descriptor in EXAMPLES.glob("*.yaml"):
        if descriptor.name != "room_and_physics.yaml":
            shutil.copy(descriptor, kb / "descriptors" / "agents" / descriptor.name)
    room_file = kb / "descriptors" / "room" / "lab.yaml"
    room = yaml.safe_load(room_file.read_text())
    for key in ("places", "footprints"):
        room[key].update(additions["room"][key])
    room_file.write_text(yaml.safe_dump(room, sort_keys=False))
    physics_file = kb / "sim" / "physics.yaml"
    physics = yaml.safe_load(physics_file.read_text())
    physics["receivers"].update(additions["physics"]["receivers"])
    physics_file.write_text(yaml.safe_dump(physics, sort_keys=False))


@pytest.fixture(scope="module")
def wider_kb(tmp_path_factory) -> Path:
    """A copy of the shipped knowledge base with the three example receivers added."""
    target = tmp_path_factory.mktemp("receivers") / "kb"
    shutil.copytree(KB, target)
    add_example_receivers(target)
    return target


def _manip(run, command: str, kb: Path, catalogue, scene: tuple, codes=(0,)):
    obj, orientation, support, receiver = scene
    code, out, err = run(command, "--kb", kb, "--db", catalogue, "--object", obj, "--orientation", orientation,
                         "--support", support, "--receiver", receiver, "--json")
    assert code in codes, err
    return json.loads(out)


def _rank_1_steps(run, kb: Path, catalogue, *scene) -> list[str]:
    """The terms of the rank-1 strategy of ``manip plan`` (none: the scene is impossible)."""
    strategies = _manip(run, "plan", kb, catalogue, scene)
    return [step["term"] for step in strategies[0]["steps"]] if strategies else []


def _no_option(run, kb: Path, catalogue, *scene) -> set[str]:
    """The labels that reject every value of the impossible step (``manip explain``)."""
    summary = _manip(run, "explain", kb, catalogue, scene)["summary"]
    return {rejection["label"] for rejection in summary["no_option"]}


def _simcheck(run, kb: Path, catalogue, *scene) -> dict:
    return _manip(run, "simcheck", kb, catalogue, scene, codes=(0, 1))


def test_the_examples_are_data_the_shipped_kb_does_not_load(kb):
    """The shipped knowledge base keeps the thesis's three receivers (and the two robots that
    receive with their own grasp only when asked, tests/test_robot_receivers.py); the examples
    are files to add."""
    receivers = [e for e in kb.descriptors.agents if "receiver" in e.get("roles", [])]
    assert sorted(e.name for e in receivers if not (e.get("receiving") or {}).get("own_grasp")) == ["bin", "human", "xylo"]
    assert sorted(p.stem for p in EXAMPLES.glob("*.yaml")) == ["child", "room_and_physics", "shelf", "xylo_narrow"]


def test_a_shelf_takes_what_fits_its_cavity_at_a_height(run, wider_kb, catalogue):
    assert _rank_1_steps(run, wider_kb, catalogue, "foam_ball", "flat", "table", "shelf")[6] == \
        "release(open_fingers,into_receptacle)"
    checked = _simcheck(run, wider_kb, catalogue, "foam_ball", "flat", "table", "shelf")
    assert checked["rank"] == 1 and checked["agrees"], checked["physics"]
    assert checked["physics"]["detail"] == "inside the shelf"
    assert checked["physics"]["position"][2] > 30   # on the cavity's floor, 30 in up, not on the room's
    # what does not fit its 20 x 14 x 8 in cavity is refused by the volume rule (rule 11), from
    # the descriptor's numbers: the flat box with handles, which the 24 x 18 x 17 in bin takes
    assert _rank_1_steps(run, wider_kb, catalogue, "box_with_handles", "flat", "table", "shelf") == []
    assert _no_option(run, wider_kb, catalogue, "box_with_handles", "flat", "table", "shelf") == {"rule(11)"}
    assert _rank_1_steps(run, wider_kb, catalogue, "box_with_handles", "flat", "table", "bin")


def test_a_narrower_xylo_takes_what_xylo_lets_fall_between_its_arms(run, wider_kb, catalogue):
    scene = ("half_cylinder", "flat", "table")
    assert _rank_1_steps(run, wider_kb, catalogue, *scene, "xylo") == []
    assert "criterion(xylo_lay_across)" in _no_option(run, wider_kb, catalogue, *scene, "xylo")
    assert _rank_1_steps(run, wider_kb, catalogue, *scene, "xylo_narrow")[6] == "release(open_fingers,onto_arms)"
    checked = _simcheck(run, wider_kb, catalogue, *scene, "xylo_narrow")
    assert checked["agrees"] and checked["physics"]["detail"] == "resting across the narrow Xylo's arms", checked["physics"]


def test_a_child_takes_the_object_in_its_own_lower_hands(run, wider_kb, catalogue):
    checked = _simcheck(run, wider_kb, catalogue, "cylinder", "flat", "table", "child")
    assert checked["rank"] == 1 and checked["agrees"], checked["physics"]
    assert checked["physics"]["detail"] == "held at the child's hands"
    assert checked["steps"][6] == "release(open_fingers,into_hands)"


def test_the_childs_body_and_hands_come_from_its_physics_entry(wider_kb):
    """The child is built from its own numbers, not the adult's: its palms wait lower."""
    from engine import load_kb
    from sim_check.params import load_physics
    from sim_check.receivers import Hands, build_receiver
    from sim_check._pybullet import pb
    from sim_check.bodies import Place

    kb = load_kb(wider_kb)
    physics = load_physics(kb.root)
    agents = {e.name: e for e in kb.descriptors.agents}
    client = pb.connect(pb.DIRECT)
    try:
        heights = {}
        for name in ("human", "child"):
            receiver = build_receiver(client, agents[name], physics["receivers"][name], physics["receiver_capabilities"],
                                      Place(0.0, 0.0, 180.0), physics["materials"]["support"])
            hands, = [c for c in receiver.capabilities if isinstance(c, Hands)]
            heights[name] = float(hands.target()[2])
    finally:
        pb.disconnect(client)
    assert heights == {"human": 20.0, "child": 14.0}
