"""One simulated check: a scene from the room's layout, a strategy executed, the outcome.

The places of the support and the receiver come from the room descriptor
(``kb/descriptors/room/``, read by :mod:`engine.navigation`); where the robot stands to
grasp is the simulation's: facing the object from the strategy's approach direction, as close
as its base and the support's footprint allow.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from engine.answers import Approach, Grasp

from .bodies import object_model, turned
from .execute import Outcome, PickUp, execute, pick_up
from engine.navigation import load_room
from .params import load_physics
from .world import FRONT_TURN, Place, World, build_world, support_parts


def _place(room_place) -> Place:
    """The simulation's place of a room's place (world.py turns descriptors by FRONT_TURN)."""
    x, y = room_place.position
    return Place(float(x), float(y), float(room_place.facing))


def _extent(points: np.ndarray, centre: np.ndarray, direction: np.ndarray) -> float:
    """How far ``points`` reach from ``centre`` along ``direction`` (inches)."""
    return float(np.max((points[:, :2] - centre[:2]) @ direction[:2])) if len(points) else 0.0


def setting(physics: dict, kb, scene, support_place: Place, approach: str, part: str | None = None) -> tuple[Place, Place]:
    """Where the experimenter sets the object and where the base stands to grasp it.

    The base faces the object from the strategy's approach direction (its front, or 90 degrees
    off it for ``side``, on the side of the grasped ``part`` where it has one). Horizontal reach is not part of the reasoning (the thesis: Nexi
    "drives up to stand in front"), so on a support wider than the object the object is set
    ``scene.edge_inset`` in from the edge Nexi approaches, as an experimenter would; the base
    stops ``approach_distance`` from the object's centre, or farther where the support's edge
    or the object itself is in the way."""
    front = support_place.front()
    entries = {e.name: e for e in (*kb.descriptors.supports, *kb.descriptors.objects)}
    geometry = {**kb.parameters["geometry"], **physics["meshes"]}
    centre = np.array([support_place.x, support_place.y])
    # a part standing above the floor is in the base's way (the floor itself is not)
    in_the_way = [v for _, v in support_parts(entries[scene.support], support_place, geometry) if v[:, 2].max() > 1.0]
    support_points = np.vstack(in_the_way) if in_the_way else np.zeros((0, 3))
    model = turned(object_model(entries[scene.object], scene.orientation, geometry), support_place.facing + FRONT_TURN)
    points = model.points()
    object_centre = (points.min(axis=0) + points.max(axis=0)) / 2
    # what two hands pressing the whole object take, where that is not all of it (its rigid
    # parts, a rope trailing): the base stands to them
    rigid = None if part else model.rigid_parts()
    held = np.vstack([model.part_points(name) for name in rigid]) if rigid else points
    held_offset = (held.min(axis=0) + held.max(axis=0)) / 2 - object_centre
    direction = front
    if approach == "side":
        side = np.array([-front[1], front[0], 0.0])
        toward = model.part_points(part).mean(axis=0) - object_centre if part else held_offset if rigid else side
        direction = side if float(toward @ side) >= 0 else -side
    object_reach = _extent(points, object_centre, direction)
    edge = _extent(support_points, np.append(centre, 0), direction)
    shift = max(0.0, edge - object_reach - physics["scene"]["edge_inset"])
    placed = centre + direction[:2] * shift
    robot = physics["robot"]
    ahead = float(held_offset[:2] @ direction[:2])
    distance = max(robot["approach_distance"] + ahead, object_reach + robot["base_radius"] + 1.0,
                   edge - shift + robot["base_radius"] + 1.0)
    aside = held_offset[:2] - direction[:2] * ahead
    heading = math.degrees(math.atan2(-direction[1], -direction[0]))
    base = Place(float(placed[0] + aside[0] + direction[0] * distance), float(placed[1] + aside[1] + direction[1] * distance),
                 heading)
    return Place(float(placed[0]), float(placed[1]), support_place.facing), base


def build_scene(kb, scene, approach: str = "front", part: str | None = None) -> World:
    """The scene built in the room: the support where the room has it, the object set on it,
    the robot standing to grasp it (the ``part`` of it) from the ``approach`` direction, and the
    receiver where the room has it (none in a training scene: ``scene.receiver`` is None)."""
    physics = load_physics(kb.root)
    room = load_room(kb)
    receiver_place = _place(room.places[scene.receiver]) if scene.receiver else None
    object_place, base = setting(physics, kb, scene, _place(room.places[scene.support]), approach, part)
    return build_world(kb, physics, scene, object_place, receiver_place, base, room.blocks)


def _world(kb, scene, steps: Sequence) -> World:
    """The scene built for executing ``steps``: approached as step 1 says, for step 3's grasp."""
    approach = steps[0].direction if isinstance(steps[0], Approach) else "front"
    part = steps[2].part if len(steps) > 2 and isinstance(steps[2], Grasp) else None
    return build_scene(kb, scene, approach, part)


def simulate(kb, scene, steps: Sequence, seed: int = 0, noisy: bool | float = False, on_step=None, snapshots=None,
             recalibrated: bool = False) -> Outcome:
    """Build the scene, execute the 8 (typed) step values and report what physics did.
    ``on_step(world, step_result)`` is called after each step; ``snapshots`` (a
    :class:`sim_check.render.Snapshots`) pictures the scene before, after each step and at the end;
    ``recalibrated``: the hands' placement bias cleared (a retry after a sensor error)."""
    world = _world(kb, scene, steps)

    def after_step(world, result):
        if snapshots is not None:
            snapshots(world, result)
        if on_step is not None:
            on_step(world, result)

    try:
        if snapshots is not None:
            snapshots.start(world)
        outcome = execute(world, steps, seed=seed, noisy=noisy, on_step=after_step, recalibrated=recalibrated)
        if snapshots is not None:
            snapshots.final(outcome, world)
        return outcome
    finally:
        world.close()


def simulate_pick_up(kb, scene, steps: Sequence, seed: int = 0, noisy: bool = False) -> PickUp:
    """Build a training scene (no receiver), execute the first four step values (approach,
    extend, grasp, retract) and report how the object was held (:func:`sim_check.execute.pick_up`)."""
    world = _world(kb, scene, steps)
    try:
        return pick_up(world, list(steps)[:4], seed=seed, noisy=noisy)
    finally:
        world.close()
