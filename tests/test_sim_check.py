"""The PyBullet check (issue 5, first increment): verdicts from the simulated physics."""

from __future__ import annotations

import subprocess
import sys

import pytest

from engine.answers import parse_step
from engine.errors import KBError
from engine.strategies import plan, resolve_scene
from sim_check.execute import _Runner
from sim_check.params import load_physics
from sim_check.simulate import simulate
from sim_check.world import World

from conftest import ROOT

ONTO_ARMS = tuple(parse_step(term) for term in (
    "approach(front)", "extend(forward,2)", "grasp(bimanual_power_grab,lateral(front),2)",
    "retract(bimanual_retract_upward)", "approach(front)", "extend(outward,2)",
    "release(open_fingers,onto_arms)", "retract(bimanual_outward_retract)"))

def _first_strategy(reasoner, *scene):
    result = plan(reasoner, resolve_scene(reasoner, *scene))
    return result.scene, result.strategies[0].values(), result

@pytest.mark.parametrize("scene, grasp, delivered", [
    (("balls_on_rope", "upright", "hang", "bin"), "grasp(unimanual_power_grab,part(rope),1)", "inside the bin"),
    (("box_with_handles", "flat", "table", "human"), "grasp(bimanual_power_grab,lateral(side),2)",
     "held at the human's hands"),
])
def test_feasible_strategies_deliver_in_simulation(kb, reasoner, scene, grasp, delivered):
    result = plan(reasoner, resolve_scene(reasoner, *scene))
    strategy = next(s for s in result.strategies if str(s.value(3).value) == grasp)
    outcome = simulate(kb, result.scene, strategy.values())
    assert outcome.final == "delivered" and outcome.detail == delivered, (outcome.final, outcome.detail, outcome.steps)
    assert [s.ok for s in outcome.steps] == [True] * 8
    assert outcome.simulated_seconds > 5 and outcome.wall_seconds < outcome.simulated_seconds

@pytest.mark.parametrize("approach", ["front", "side"])
def test_two_hands_press_a_ring_on_rope_by_its_ring_and_lift_it_with_its_rope_trailing(kb, reasoner, approach):
    """Appendix A scenes 12-13: the ring on rope lying on the table, pressed by two hands
    approached from the front or the side and lifted, S = 2. The base stands to the ring and the
    palms press it, which bears a squeeze, not the tip of the rope tied to it, which buckles; the
    lift takes the ring off the table while the rope still trails on it (a rope bears no lift of
    its own: sim_check.bodies.ObjectModel.rigid_parts)."""
    result = plan(reasoner, resolve_scene(reasoner, "ring_on_rope", "flat", "table", "human"))
    grasp = f"grasp(bimanual_power_grab,lateral({approach}),2)"
    strategy = next(s for s in result.strategies if str(s.value(3).value) == grasp and str(s.value(1).value) == f"approach({approach})")
    seen = {}

    def after(world, step):
        if step.step == 3:
            seen["palms on the ring"] = [bool(world.hands[side].touching(world.part_body_ids("ring"))) for side in ("left", "right")]
        if step.step == 4:
            seen["on the table"] = sorted(world.touching_parts(world.support_bodies))

    outcome = simulate(kb, result.scene, strategy.values(), on_step=after)
    assert [s.ok for s in outcome.steps[:4]] == [True] * 4, outcome.steps
    assert seen == {"palms on the ring": [True, True], "on the table": ["rope"]}


def test_a_ring_held_flat_between_two_palms_is_tilted_on_edge_and_looped_over_xylos_rod(kb, reasoner):
    """The ring on rope pressed flat off the table by two palms, handed to Xylo by its ring: the
    wrists tilt it on edge about the line between the palms before it is turned to face the rod
    and threaded (a ring held flat cannot go over a level rod)."""
    result = plan(reasoner, resolve_scene(reasoner, "ring_on_rope", "flat", "table", "xylo"))
    strategy = next(s for s in result.strategies
                    if [str(s.value(n).value) for n in (1, 3, 6, 7)] == ["approach(front)", "grasp(bimanual_power_grab,lateral(front),2)",
                                                                         "extend(outward,2)", "release(hang,onto_end_effector)"])
    outcome = simulate(kb, result.scene, strategy.values())
    assert outcome.final == "delivered" and outcome.detail == "looped over Xylo's end effector", (outcome.final, outcome.steps)


def test_figure_4_18a_the_upright_cylinder_is_not_laid_across_xylos_arms(kb, reasoner):
    scene = resolve_scene(reasoner, "cylinder", "upright", "floor", "xylo")
    outcome = simulate(kb, scene, ONTO_ARMS)
    assert outcome.final != "delivered" and "across" not in outcome.detail, (outcome.final, outcome.detail)
    assert outcome.steps[3].ok  # it was picked up: the failure is the delivery's

def test_the_same_seed_gives_the_same_outcome(kb, reasoner):
    scene, terms, _ = _first_strategy(reasoner, "balls_on_rope", "upright", "hang", "bin")
    first = simulate(kb, scene, terms, seed=5, noisy=True)
    again = simulate(kb, scene, terms, seed=5, noisy=True)
    assert (first.final, first.position) == (again.final, again.position)

def test_an_unstable_simulation_is_reported_as_such(kb, reasoner, kb_copy, cache_dir):
    from engine import load_kb

    physics = kb_copy / "sim" / "physics.yaml"
    physics.write_text(physics.read_text().replace("unstable_speed: 400", "unstable_speed: 0.01"))
    scene, terms, _ = _first_strategy(reasoner, "balls_on_rope", "upright", "hang", "bin")
    outcome = simulate(load_kb(kb_copy, cache_dir=cache_dir), scene, terms)
    assert outcome.final == "unstable" and "flew off" in outcome.detail

def test_the_engine_never_imports_pybullet():
    code = ("import sys; from engine.cli import main; "
            "main(['plan', '--object', 'cylinder', '--orientation', 'flat', '--support', 'table', '--receiver', 'bin', '--no-rank']); "
            "assert 'pybullet' not in sys.modules, 'pybullet imported'")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert result.returncode == 0, result.stderr


def test_no_constraint_ever_joins_a_hand_to_the_object(kb, reasoner, monkeypatch):
    """A whole strategy executed (a two-hand press, carried to the human, handed over): after
    every motion and wait, no constraint of any kind joins Nexi's hands or the receiver to the
    object. The object is held by contact and friction alone."""
    from sim_check._pybullet import pb

    joined, looked = [], []
    original = World.after_step

    def watching(world):
        original(world)
        holders = set(world.robot_hands()) | set(world.receiver.bodies.values() if world.receiver else [])
        held = set(world.obj.all_bodies())
        for index in range(pb.getNumConstraints(physicsClientId=world.client)):
            info = pb.getConstraintInfo(pb.getConstraintUniqueId(index, physicsClientId=world.client), physicsClientId=world.client)
            looked.append(info[4])
            pair = {info[0], info[2]}
            if pair & holders and pair & held:
                joined.append((info[0], info[2], info[4]))

    monkeypatch.setattr(World, "after_step", watching)
    result = plan(reasoner, resolve_scene(reasoner, "box_with_handles", "flat", "table", "human"))
    strategy = next(s for s in result.strategies if str(s.value(3).value) == "grasp(bimanual_power_grab,lateral(side),2)")
    outcome = simulate(kb, result.scene, strategy.values())
    assert outcome.success, outcome.steps
    assert looked and not joined, joined


@pytest.mark.parametrize("direction, lifts", [("upward", None), ("downward", 1)])
def test_a_retraction_stops_once_the_object_no_longer_follows(kb, reasoner, monkeypatch, direction, lifts):
    """Step 4 lifts (or lowers) lift after lift while the object follows the hands. Lowering a
    box that stands on the table moves it by nothing: the retraction ends after that one lift
    (it fails, as constraint 8 says) instead of pressing the hands on into the table."""
    moves, inside = [], []
    original_move, original_retract = World.move_hands, _Runner.retract_with_object

    def counting_move(world, *args, **kwargs):
        if inside:
            moves.append(args)
        return original_move(world, *args, **kwargs)

    def watched_retract(runner, value):
        inside.append(True)
        try:
            return original_retract(runner, value)
        finally:
            inside.clear()

    monkeypatch.setattr(World, "move_hands", counting_move)
    monkeypatch.setattr(_Runner, "retract_with_object", watched_retract)
    scene = resolve_scene(reasoner, "box_with_handles", "flat", "table", "human")
    steps = tuple(parse_step(term) for term in (
        "approach(side)", "extend(forward,2)", "grasp(bimanual_power_grab,lateral(side),2)",
        f"retract(bimanual_retract_{direction})", "approach(front)", "extend(outward,2)",
        "release(open_fingers,into_hands)", "retract(bimanual_outward_retract)"))
    outcome = simulate(kb, scene, steps)
    if lifts is None:  # lifted clear: the object followed every lift
        assert outcome.steps[3].ok and len(moves) >= 1, (outcome.steps[3], len(moves))
    else:
        assert not outcome.steps[3].ok and len(moves) == lifts, (outcome.steps[3], len(moves))


def test_the_retraction_share_is_validated(kb_copy):
    physics = kb_copy / "sim" / "physics.yaml"
    physics.write_text(physics.read_text().replace("retract_follow: 0.1", "retract_follow: 1.5"))
    with pytest.raises(KBError, match="robot.retract_follow"):
        load_physics(kb_copy)


def test_a_body_lighter_than_a_gram_is_held_by_the_fingers_not_squirted_out(run, tmp_path):
    """An 0.8 in foam cube weighs 0.26 g: the fingers' 1 lbf squeeze on it does not converge in
    the solver's iterations, and they sank into it and shot it across the table ("the fingers
    closed but do not grip the body"). Rigid bodies lighter than kb/sim/physics.yaml's
    least_body_mass (0.82 g) are simulated that heavy, and the one-hand grab holds it."""
    import json

    from conftest import rigid_object

    descriptor = tmp_path / "tiny_cube.yaml"
    descriptor.write_text(rigid_object("tiny_cube", "{name: body, shape: box, size: [0.8, 0.8, 0.8], material: foam}"))
    code, out, err = run("simcheck", "--descriptors", descriptor, "--object", "tiny_cube", "--orientation", "flat",
                         "--support", "table", "--receiver", "human", "--json")
    assert code == 0, err
    physics = json.loads(out)["physics"]
    grasp = physics["steps"][2]
    assert grasp["value"] == "grasp(unimanual_power_grab,part(body),1)" and grasp["detail"] == "the fingers grip the body"
    assert physics["verdict"] == "delivered", physics
