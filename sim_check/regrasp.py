"""The regrasp of Figure 3-1, executed by the friction hands: the object, held by two handles (one
in each hand), is turned a quarter turn between the hands until one handle is over its centre of
mass; the hand on the other handle lets go; the hand on the top handle carries it.

Nothing is teleported or attached: the two hands' drives move along the arc of the turn in small
steps, turning as they go, and the object turns only as far as the fingers' grip on its handles
carries it. Whether the turn brought the handle on top, whether the last hand holds the object
alone, are read from the bodies (the part's position, the contacts).
"""

from __future__ import annotations

import math

import numpy as np

from ._pybullet import pb
from .hand import rotation_quaternion
from .world import World


def _rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    """The rotation matrix of ``angle`` radians about the unit ``axis`` (Rodrigues)."""
    x, y, z = axis
    cross = np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    return np.eye(3) + math.sin(angle) * cross + (1 - math.cos(angle)) * cross @ cross


def _arc(world: World, sides: list[str], pivot: np.ndarray, axis: np.ndarray, steps: int) -> list[dict]:
    """The hands' poses (by side) at each step of a quarter turn about ``axis`` through ``pivot``."""
    hands = world.hands
    start = {side: (hands[side].target.copy(), list(hands[side].orientation)) for side in sides}
    path = []
    for step in range(1, steps + 1):
        rotation = _rotation(axis, math.pi / 2 * step / steps)
        quaternion = rotation_quaternion(rotation)
        poses = {}
        for side, (position, orientation) in start.items():
            _, turned = pb.multiplyTransforms([0, 0, 0], quaternion, [0, 0, 0], orientation)
            poses[side] = (pivot + rotation @ (position - pivot), list(turned))
        path.append(poses)
    return path


def turn_over(world: World, up: str, down: str, top_part: str, steps: int = 18) -> tuple[bool, str]:
    """Turn what the ``up`` and ``down`` hands hold a quarter turn about the horizontal through the
    middle between them, square to the line joining them, so that the ``up`` hand rises over the
    middle and the ``down`` hand goes under it; first lowered (or raised) as little as the two
    hands need to stay inside the safe range H all the way round. True with what happened, or
    False with why the turn failed."""
    hands = world.hands
    both = [up, down]
    pivot = (hands[up].target + hands[down].target) / 2
    across = hands[up].target - pivot
    across[2] = 0.0
    radius = float(np.linalg.norm(across))
    if radius < 1.0:
        return False, "the hands are too close together to turn the object between them"
    axis = np.cross(across / radius, [0.0, 0.0, 1.0])   # a positive turn about it raises the up hand
    path = _arc(world, both, pivot, axis, steps)
    extents = [hands[side].vertical_extent(position, orientation) for poses in path for side, (position, orientation) in poses.items()]
    lowest, highest = min(low for low, _ in extents), max(high for _, high in extents)
    low, high = world.reach
    if highest - lowest > high - low:
        return False, f"the turn needs {highest - lowest:.1f} in of height, more than H's {high - low:.1f} in"
    shift = np.array([0.0, 0.0, min(max(0.0, low - lowest), high - highest)])   # as little as fits H
    if abs(shift[2]) > 0.05:
        world.move_hands({side: (hands[side].target + shift, None) for side in both}, speed=world.physics["hands"]["speed"] / 2)
    speed = world.physics["hands"]["speed"] / 4
    for poses in path:
        if not world.move_hands({side: (position + shift, orientation) for side, (position, orientation) in poses.items()}, speed=speed):
            return False, "the turn took a hand outside the safe range H or the arms' reach"
    world.step(0.5)
    if not world.holding(both):
        return False, "the object slipped out of the hands as they turned it"
    rise = float(world.part_points(top_part).mean(axis=0)[2] - world.object_position()[2])
    if rise < radius / 2:
        return False, f"the object did not turn with the hands: the {top_part.replace('_', ' ')} is {rise:+.1f} in over its centre"
    return True, f"turned a quarter turn, the {top_part.replace('_', ' ')} {rise:.1f} in over the centre of mass"


def _touching_besides(world: World, hand: int) -> set[int]:
    """The bodies other than ``hand`` and the object's own that the object touches."""
    own = set(world.obj.all_bodies())
    return {contact[2] for body in own for contact in pb.getContactPoints(body, physicsClientId=world.client)
            if contact[2] not in own and contact[2] != hand}


def let_one_go(world: World, keep: str, free: str) -> tuple[bool, str]:
    """The ``free`` hand opens and goes back to rest; True if the ``keep`` hand then holds the
    object alone and it hangs still from it."""
    world.let_go([free])
    # back along the palm's normal, the finger out of the hole, until the fingertips are an inch
    # behind the object's nearest point; from there to rest, clear of it
    hand = world.hands[free]
    normal = hand.rotation()[:, 0]
    nearest = float(np.min((world.object_points() - hand.target) @ normal))
    back = max(0.0, world.physics["hands"]["finger_length"] + 1.0 - nearest)
    world.move_hands({free: (hand.target - normal * back, None)})
    world.move_hands({free: world.rest_pose(free)})
    world.step(1.0)
    if not world.holding([keep]):
        return False, f"the {keep} hand alone did not hold the object: it fell as the {free} hand let go"
    resting_on = _touching_besides(world, world.hands[keep].body)
    if resting_on:
        return False, f"the object rests on something besides the {keep} hand (bodies {sorted(resting_on)}): the hold is not the hand's alone"
    speed = world.object_speed()
    if speed > 1.0:
        return False, f"the object still swings from the {keep} hand ({speed:.1f} in/s)"
    return True, f"the {free} hand let go; the object hangs from the {keep} hand"
