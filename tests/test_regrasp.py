"""Issue 15, item 5: regrasp where tactile sensing allows it (section 7.2.2, Figure 3-1). The
example manipulator kb/examples/manipulators/nexi_tactile.yaml is Nexi with tactile sensing in
her hands, added as data alone: Constraint 2's ban on regrasping does not bind it, Figure 3-1's
regrasp to present a handle joins its repertoire, strategies with it are generated, and the
friction hands execute it — two hands take the handles, turn the object a quarter turn, one lets
go, the other carries it hung from a handle — judged from the bodies. With Nexi nothing changes."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from conftest import KB
from engine.answers import Turn
from engine.strategies import plan, resolve_scene
from sim_check import agreement, regrasp
from sim_check._pybullet import pb
from sim_check.simulate import simulate

EXAMPLE = KB / "examples" / "manipulators" / "nexi_tactile.yaml"
#: The box with handles lying flat on the table, its handles on its two ends, for the human.
FLAT_BOX = ("box_with_handles", "flat", "table", "human")


@pytest.fixture(scope="module")
def tactile_kb(tmp_path_factory) -> Path:
    """A copy of the shipped knowledge base with the tactile Nexi's descriptor added."""
    target = tmp_path_factory.mktemp("tactile") / "kb"
    shutil.copytree(KB, target)
    shutil.copy(EXAMPLE, target / "descriptors" / "agents" / EXAMPLE.name)
    return target


@pytest.fixture(scope="module")
def tactile(tactile_kb, cache_dir):
    """The knowledge base with the tactile Nexi, and its reasoner."""
    from engine import Reasoner, load_kb

    kb = load_kb(tactile_kb, cache_dir=cache_dir)
    return kb, Reasoner(kb)


def _terms(result) -> list[list[str]]:
    return [[str(value) for value in strategy.values()] for strategy in result.strategies]


def _regrasps(result) -> list:
    return [s for s in result.strategies if isinstance(s.value(3).value.target, Turn)]


def test_constraint_2_binds_nexi_and_not_a_robot_with_tactile_hands(run, tactile_kb):
    code, out, err = run("repertoire", "--agent", "nexi", "--explain", "--json")
    assert code == 0, err
    dropped, = [e for e in json.loads(out)["dropped"] if e["maneuver"] == "reorient_to_present_handle"]
    assert dropped["label"] == "figure_4_5(regrasp)" and dropped["replaced_by"] == "bimanual_power_grab", dropped
    code, out, err = run("repertoire", "--kb", tactile_kb, "--agent", "nexi_tactile", "--json")
    assert code == 0, err
    assert "regrasp to present a handle" in [entry["name"] for entry in json.loads(out)]


def test_a_tactile_robot_is_offered_figure_3_1s_regrasp_and_nexi_is_not(reasoner, tactile):
    _, with_tactile = tactile
    result = plan(with_tactile, resolve_scene(with_tactile, *FLAT_BOX, manipulator="nexi_tactile"))
    turns = _regrasps(result)
    assert {str(s.value(3).value) for s in turns} == {"grasp(reorient_to_present_handle,turn(handle_left,handle_right),2)"}
    for strategy in turns:
        values = strategy.values()
        # the handles lie on the box's ends, across a robot that comes from the front; both hands
        # reach and lift, one delivers and withdraws
        assert str(values[0]) == "approach(front)" and values[1].hands == 2 and values[5].hands == 1, values
        assert str(values[3]) == "retract(bimanual_retract_upward)" and str(values[7]) == "retract(unimanual_retract_upward)"
        assert [str(variant.value(3).value) for variant in strategy.variants] == \
            ["grasp(reorient_to_present_handle,turn(handle_right,handle_left),2)"]
    # Nexi, in the same knowledge base, plans exactly what she plans in the shipped one
    nexi = plan(with_tactile, resolve_scene(with_tactile, *FLAT_BOX))
    assert not _regrasps(nexi) and _terms(nexi) == _terms(plan(reasoner, resolve_scene(reasoner, *FLAT_BOX)))


def test_the_regrasp_presents_a_handle_only_to_a_receiver_who_needs_one(run, tactile_kb, catalogue):
    code, out, err = run("explain", "--kb", tactile_kb, "--db", catalogue, "--object", "box_with_handles", "--orientation",
                         "flat", "--support", "table", "--receiver", "bin", "--manipulator", "nexi_tactile", "--json")
    assert code == 0, err
    turns = [r for r in json.loads(out)["rejected"] if "turn(" in r["term"]]
    assert turns and {r["label"] for r in turns} == {"criterion(regrasp_presents_a_handle)"}, turns
    assert all(r["location"].split(":")[0].endswith("kb/strategies/regrasp.lp") for r in turns), turns


def test_the_friction_hands_turn_the_box_one_hand_delivers_it_and_simcheck_agrees(run, tactile, tactile_kb, catalogue,
                                                                                  monkeypatch):
    """`manip simcheck --manipulator nexi_tactile --steps` of the planned regrasp, its physics
    watched step by step (one run serves both): a quarter turn, one hand alone bearing the
    weight, nothing teleported or welded, delivered; the reasoner's verdict agrees. For Nexi
    the regrasp is no value of step 3 at all."""
    kb, with_tactile = tactile
    result = plan(with_tactile, resolve_scene(with_tactile, *FLAT_BOX, manipulator="nexi_tactile"))
    strategy = _regrasps(result)[0]
    seen, regrasping, moved, outcomes = {}, [], [], []

    def watched(function):
        def wrapper(world, *args, **kwargs):
            regrasping.append(True)
            try:
                return function(world, *args, **kwargs)
            finally:
                regrasping.pop()
        return wrapper

    reset = pb.resetBasePositionAndOrientation

    def recorded_reset(body, *args, **kwargs):
        if regrasping:
            moved.append(body)
        return reset(body, *args, **kwargs)

    def after(world, step):
        if step.step == 4:
            seen["lifted"] = world.object_rotation()
        if step.step == 5:
            holding = [side for side, hand in world.hands.items() if hand.touching(world.obj.all_bodies())]
            seen["turned"] = round(world.tipped_since(seen["lifted"]))
            seen["holding"] = holding
            seen["borne"] = world.support_from([world.hands[holding[0]].body]) / world.object_weight()
            own = set(world.obj.all_bodies())
            seen["attached"] = [i for i in range(pb.getNumConstraints(physicsClientId=world.client))
                                if {pb.getConstraintInfo(pb.getConstraintUniqueId(i, physicsClientId=world.client),
                                                         physicsClientId=world.client)[j] for j in (0, 2)} & own]

    def watched_simulate(*args, **kwargs):
        outcomes.append(simulate(*args, on_step=after, **kwargs))
        return outcomes[-1]

    monkeypatch.setattr(regrasp, "turn_over", watched(regrasp.turn_over))
    monkeypatch.setattr(regrasp, "let_one_go", watched(regrasp.let_one_go))
    monkeypatch.setattr(pb, "resetBasePositionAndOrientation", recorded_reset)
    monkeypatch.setattr(agreement, "simulate", watched_simulate)
    steps = " | ".join(str(value) for value in strategy.values())
    scene = ["--object", "box_with_handles", "--orientation", "flat", "--support", "table", "--receiver", "human"]
    code, out, err = run("simcheck", "--kb", tactile_kb, "--db", catalogue, *scene, "--manipulator", "nexi_tactile",
                         "--steps", steps, "--json")
    record = json.loads(out)
    assert code == 0 and record["symbolic"] == "feasible" and record["agrees"], record
    [outcome] = outcomes
    assert outcome.success and outcome.detail == "held at the human's hands", (outcome.final, outcome.detail, outcome.steps)
    assert "turned a quarter turn" in outcome.steps[4].detail and "hangs from the" in outcome.steps[4].detail
    # a quarter turn, then one hand alone bears the whole weight; nothing was teleported or welded
    assert 80 <= seen["turned"] <= 100 and len(seen["holding"]) == 1 and seen["borne"] > 0.95, seen
    assert seen["attached"] == [] and moved == [], (seen, moved)
    # for Nexi the regrasp is no value of step 3 at all: her repertoire has dropped it (Constraint 2)
    code, out, err = run("simcheck", "--kb", tactile_kb, "--db", catalogue, *scene, "--steps", steps, "--json")
    assert code == 2 and "step 3" in err and "names no value of the step" in err, err


def test_explain_says_why_a_regrasp_strategy_does_not_fit(run, tactile_kb, catalogue):
    strategy = ("approach(side) | extend(forward,2) | grasp(reorient_to_present_handle,turn(handle_left,handle_right),2) | "
                "retract(bimanual_retract_upward) | approach(front) | extend(upward,2) | release(open_fingers,into_hands) | "
                "retract(bimanual_outward_retract)")
    code, out, err = run("explain", "--kb", tactile_kb, "--db", catalogue, "--object", "box_with_handles", "--orientation", "flat",
                         "--support", "table", "--receiver", "human", "--manipulator", "nexi_tactile", "--strategy", strategy, "--json")
    assert code == 0, err
    record = json.loads(out)
    clashes = {(c["label"], tuple(c["detail"])) for c in record["clashes"]}
    # the side approach meets the faces without handles; after the regrasp one hand delivers
    assert record["feasible"] is False and clashes == {
        ("criterion(regrasp_follows_approach)", ("approach(side)", "handles_along(x)")),
        ("criterion(regrasp_one_hand)", ("step(3)", "step(6)")),
        ("criterion(regrasp_one_hand)", ("step(3)", "step(8)"))}, clashes
