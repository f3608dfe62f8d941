"""One simulated check: a scene from the room's layout, a strategy executed, the outcome.

The places of the support and the receiver come from the room descriptor
(``kb/descriptors/room/``, read by :mod:`sim_check.navigation`); where the robot stands to
grasp is the simulation's: facing the object from the strategy's approach direction, as close
as its base and the support's footprint allow.
"""

from __future__ import annotations

import math

import numpy as np

from .execute import Outcome, execute
from .navigation import load_room
from .params import load_physics
from .world import Place, build_world


def _place(room_place) -> Place:
    """The simulation's place of a room's place (world.py turns descriptors by FRONT_TURN)."""
    x, y = room_place.position
    return Place(float(x), float(y), float(room_place.facing))


def grasping_pose(physics: dict, kb, scene, object_place: Place, approach: str) -> Place:
    """Where the base stands to grasp: in front of (or beside) the object, clear of the
    support's footprint and of the object."""
    front = object_place.front()
    direction = np.array([-front[1], front[0], 0.0]) if approach == "side" else front
    entries = {e.name: e for e in kb.descriptors.supports}
    support = entries[scene.support].data
    half = 0.0
    for part in support.get("parts") or []:
        size = part.get("size") or [2 * part.get("radius", 0)] * 3
        top = part.get("center", [0, 0, 0])[2] + size[2] / 2
        if top > 1.0:  # a part standing above the floor is in the base's way (the floor itself is not)
            half = max(half, (size[1] if approach != "side" else size[0]) / 2)
    distance = max(physics["robot"]["approach_distance"], half + physics["robot"]["base_radius"] + 1.0)
    heading = math.degrees(math.atan2(-direction[1], -direction[0]))
    return Place(object_place.x + direction[0] * distance, object_place.y + direction[1] * distance, heading)


def simulate(kb, scene, terms: list[str], seed: int = 0, noisy: bool = False, on_step=None) -> Outcome:
    """Build the scene, execute the 8 step values (terms) and report what physics did."""
    physics = load_physics(kb.root)
    room = load_room(kb)
    object_place = _place(room.places[scene.support])
    receiver_place = _place(room.places[scene.receiver])
    approach = terms[0][len("approach("):-1] if terms[0].startswith("approach(") else "front"
    base = grasping_pose(physics, kb, scene, object_place, approach)
    world = build_world(kb, physics, scene, object_place, receiver_place, base)
    try:
        return execute(world, terms, seed=seed, noisy=noisy, on_step=on_step)
    finally:
        world.close()
