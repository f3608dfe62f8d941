"""Where the simulated hands close on shapes the thesis never had (issue 14, item 2: "where the
hands can close"): a one-hand grab takes a member from a side where the U fits round it and the
fingers stay out of the surface it rests on; a human's palms close only where nothing else stands
in their way."""

from __future__ import annotations

import numpy as np
import pytest

from engine import Reasoner, load_kb
from engine.strategies import plan, resolve_scene
from sim_check.execute import _thinnest_across
from sim_check.simulate import simulate

#: A bar lying on the table, lower than the U's 2.2 in opening is wide and smaller than one palm
#: (its surface 19.7 in^2 < P / 0.84 = 20.1 in^2): one hand. From the robot's side the U's lower
#: finger would have to go into the table; from above its fingers straddle the bar's 1.2 in width
#: with the palm stopped short of the top, so that they stay above the table.
SMALL_BAR = """kind: object
name: small_bar
label: small bar
set: intake
parts:
- {name: body, shape: box, size: [3.5, 1.2, 1.2], material: cardboard}
properties: {is_rigid: true, is_flexible: false, is_solid: true, has_handles: false}
"""


@pytest.fixture(scope="module")
def bar_kb(tmp_path_factory, cache_dir):
    import shutil

    from engine.kb import DEFAULT_KB

    root = tmp_path_factory.mktemp("bar") / "kb"
    shutil.copytree(DEFAULT_KB, root)
    (root / "descriptors" / "objects" / "small_bar.yaml").write_text(SMALL_BAR)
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
