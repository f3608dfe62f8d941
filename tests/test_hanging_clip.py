"""The hanging support's clip in simulation (sim_check/world.py `_hang`, `_clip`): jaws that hold
a hung object as it is — it neither moves nor turns in them — and let go once it is pulled down
harder than its weight by more than `hanging_support.release_force` throughout `pull_time`."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim_check._pybullet import pb
from sim_check.simulate import build_scene
from sim_check.units import metres, newtons

from engine.strategies import resolve_scene


@pytest.fixture()
def hung_box(kb, reasoner):
    """The thesis's box with handles hung upright from the small hanging support, at rest."""
    world = build_scene(kb, resolve_scene(reasoner, "box_with_handles", "upright", "hang_small", "bin"))
    yield world
    world.close()


def _yaw(world) -> float:
    _, orientation = pb.getBasePositionAndOrientation(world.obj.bodies[0], physicsClientId=world.client)
    return math.degrees(pb.getEulerFromQuaternion(orientation)[2])


def _push(world, force_lbf: float, seconds: float, torque=(0.0, 0.0, 0.0)) -> None:
    """Push the object down with ``force_lbf`` (negative: up) and turn it with ``torque`` (N m)
    at its centre of mass, tick after tick, for ``seconds``."""
    body = world.obj.bodies[0]
    for _ in range(round(seconds / world.dt)):
        position, _ = pb.getBasePositionAndOrientation(body, physicsClientId=world.client)
        pb.applyExternalForce(body, -1, [0.0, 0.0, -newtons(force_lbf)], position, pb.WORLD_FRAME, physicsClientId=world.client)
        pb.applyExternalTorque(body, -1, list(torque), pb.WORLD_FRAME, physicsClientId=world.client)
        world.step(steps=1)


def test_the_clip_holds_a_hung_object_from_turning_about_its_grip(hung_box):
    """A twist about the vertical through the clip (a fingertip touching a flank first) turns
    nothing: a ball joint would let the box spin freely about it."""
    before = _yaw(hung_box)
    _push(hung_box, 0.0, 0.5, torque=(0.0, 0.0, newtons(hung_box.object_weight()) * metres(2.0)))
    assert hung_box.hanging
    assert abs(_yaw(hung_box) - before) < 0.5


def test_the_clip_lets_go_of_a_lasting_pull_and_holds_through_a_jolt_and_a_push_up(hung_box):
    support = hung_box.physics["hanging_support"]
    release, pull_time = support["release_force"], support["pull_time"]
    _push(hung_box, 4 * release, pull_time / 2)          # a press's jolt: hard, but short
    _push(hung_box, 0.0, 0.2)
    _push(hung_box, -4 * release, 2 * pull_time)         # pushed up against it
    assert hung_box.hanging
    start = np.array(hung_box.object_position())
    _push(hung_box, 2 * release, 1.5 * pull_time)        # a pull that lasts
    assert not hung_box.hanging
    hung_box.step(0.3)
    assert hung_box.object_position()[2] < start[2] - 1.0   # let go, it falls
