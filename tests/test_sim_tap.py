"""Figure 4-7 in physics: a tap knocks an upright cylinder over and rolls a flat one, and the
physics agrees with the affordance rules (rule 9 roll_when_tapped, rule 30 topple_when_tapped)."""

from __future__ import annotations

import pytest

from engine.errors import KBError
from sim_check.params import load_physics
from sim_check.tap import tap, tap_agreement


def test_figure_4_7_a_tap_knocks_the_upright_cylinder_over(kb):
    outcome = tap(kb, "cylinder", "upright", "floor")
    assert outcome.verdict == "toppled" and outcome.toppled and not outcome.rolled, outcome
    assert outcome.tilt > 80 and not outcome.fell_off  # it lies on the floor
    assert outcome.wall_seconds < outcome.simulated_seconds


def test_figure_4_7_the_same_tap_rolls_the_cylinder_lying_flat(kb):
    outcome = tap(kb, "cylinder", "flat", "floor")
    assert outcome.verdict == "rolled" and outcome.rolled and not outcome.toppled, outcome
    assert outcome.tilt < 10                              # its axis stays level
    assert outcome.displacement > 12 and outcome.turn > 180  # it rolled, not slid: over half a turn
    # rolling without slipping: the distance is about the turn times its 3 in radius
    assert outcome.displacement == pytest.approx(outcome.turn / 180 * 3.14159 * 3, rel=0.25)


def test_objects_that_neither_roll_nor_topple_stay(kb):
    sliding = tap(kb, "box_with_handles", "flat", "floor")   # tipping angle 42 deg: it slides a little
    rocking = tap(kb, "half_cylinder", "upside_down", "floor")  # on its round side: it rocks back
    for outcome in (sliding, rocking):
        assert outcome.verdict == "stayed" and not (outcome.toppled or outcome.rolled), outcome
    assert sliding.turn < 5 and sliding.tilt < 5
    # it rocks back onto its round side where it was, give or take the slide the tap gives it
    assert rocking.tilt < 5 and rocking.displacement < 3


def test_a_tap_rolls_the_foam_ball_off_the_post(kb):
    """The one disagreement with the rules: on the 2 in post a ball is balanced only while it
    touches the post's 1 in radius top, so any tap rolls it off, though neither rule 9
    (geom_rolls fails at the 20 deg roll tilt) nor rule 30 (tipping angle 19.7 > 15) derives it."""
    outcome = tap(kb, "foam_ball", "flat", "post")
    assert outcome.verdict == "fell off the support" and outcome.fell_off and outcome.detail == "rolled off", outcome


def test_the_same_seed_gives_the_same_outcome(kb):
    first = tap(kb, "cylinder", "flat", "floor", seed=3, noisy=True)
    again = tap(kb, "cylinder", "flat", "floor", seed=3, noisy=True)
    other = tap(kb, "cylinder", "flat", "floor", seed=4, noisy=True)
    measures = lambda o: (o.verdict, o.displacement, o.tilt, o.turn, o.simulated_seconds)
    assert measures(first) == measures(again)
    assert measures(first) != measures(other)  # the seed moves where the fingertip lands
    assert other.verdict == "rolled"          # but not what the tap does


def test_physics_agrees_with_the_tap_affordances(kb, reasoner):
    checks = tap_agreement(kb, reasoner, objects=["cylinder", "half_cylinder", "box_with_handles"])
    derived = {check.config: check.expected for check in checks}
    assert derived == {  # every configuration on a surface the rules keep, and what they derive
        ("cylinder", "flat", "floor"): ("roll_when_tapped",), ("cylinder", "flat", "table"): ("roll_when_tapped",),
        ("cylinder", "upright", "floor"): ("topple_when_tapped",), ("cylinder", "upright", "table"): ("topple_when_tapped",),
        ("half_cylinder", "flat", "floor"): (), ("half_cylinder", "flat", "table"): (),
        ("half_cylinder", "upright", "floor"): ("topple_when_tapped",), ("half_cylinder", "upright", "table"): ("topple_when_tapped",),
        ("half_cylinder", "upside_down", "floor"): (), ("half_cylinder", "upside_down", "table"): (),
        ("box_with_handles", "flat", "floor"): (), ("box_with_handles", "flat", "table"): (),
    }
    disagreements = [(c.config, c.outcome.summary(), c.expectation) for c in checks if not c.agrees]
    assert not disagreements
    # on the 30 in deep table the flat cylinder rolls off it: still a roll
    table = next(c.outcome for c in checks if c.config == ("cylinder", "flat", "table"))
    assert table.rolled and table.fell_off and table.detail == "rolled off"


def test_the_tap_needs_a_surface_support(kb):
    with pytest.raises(ValueError, match="surface support"):
        tap(kb, "ring_on_rope", "upright", "hang_large")


def test_the_tap_parameters_are_validated(kb_copy):
    physics = kb_copy / "sim" / "physics.yaml"
    physics.write_text(physics.read_text().replace("height_fraction: 0.75", "height_fraction: 1.5"))
    with pytest.raises(KBError, match="tap.height_fraction"):
        load_physics(kb_copy)
    physics.write_text(physics.read_text().replace("  stroke: 1 ", "  strok: 1 "))
    with pytest.raises(KBError, match="strok"):
        load_physics(kb_copy)
