"""The PyBullet check (issue 5, first increment): verdicts from the simulated physics."""

from __future__ import annotations

import subprocess
import sys

import pytest

from engine.answers import parse_step
from engine.strategies import plan, resolve_scene
from sim_check.simulate import simulate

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

def test_figure_4_18a_the_upright_cylinder_is_not_laid_across_xylos_arms(kb, reasoner):
    scene = resolve_scene(reasoner, "cylinder", "upright", "floor", "xylo")
    outcome = simulate(kb, scene, ONTO_ARMS)
    assert outcome.final != "delivered" and "across" not in outcome.detail, (outcome.final, outcome.detail)
    assert outcome.steps[3].ok  # it was picked up: the failure is the delivery's

def test_the_same_seed_gives_the_same_outcome(kb, reasoner):
    scene, terms, _ = _first_strategy(reasoner, "balls_on_rope", "flat", "table", "bin")
    first = simulate(kb, scene, terms, seed=5, noisy=True)
    again = simulate(kb, scene, terms, seed=5, noisy=True)
    assert (first.final, first.position) == (again.final, again.position)

def test_an_unstable_simulation_is_reported_as_such(kb, reasoner, kb_copy, cache_dir):
    from engine import load_kb

    physics = kb_copy / "sim" / "physics.yaml"
    physics.write_text(physics.read_text().replace("unstable_speed: 400", "unstable_speed: 0.01"))
    scene, terms, _ = _first_strategy(reasoner, "balls_on_rope", "flat", "table", "bin")
    outcome = simulate(load_kb(kb_copy, cache_dir=cache_dir), scene, terms)
    assert outcome.final == "unstable" and "flew off" in outcome.detail

def test_the_engine_never_imports_pybullet():
    code = ("import sys; from engine.cli import main; "
            "main(['plan', '--object', 'cylinder', '--orientation', 'flat', '--support', 'table', '--receiver', 'bin', '--no-rank']); "
            "assert 'pybullet' not in sys.modules, 'pybullet imported'")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert result.returncode == 0, result.stderr
