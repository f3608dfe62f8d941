"""Open, flat palms: the scoop that lifts an object on them (Figure 4-4b), how they let it go
again, and the toss (Figure 4-4a).

A manipulator whose palms open flat (its descriptor's ``palm_opens_flat``: Maddox) lays its
fingers flat before a scoop (:meth:`sim_check.world.World.lay_flat`); one whose palms do not
(Nexi) scoops with the U-shaped hands it has, and physics says what that does. Nothing here
decides an outcome: the palms move, and the object rests on them, rolls off or stays behind as
the contacts have it.

The palms' pose: face up, tilted ``scoop_tilt`` degrees down toward the object (a V between
them), the leading edge (the fingertips laid flat, the palm's top edge for a U hand) toward the
object along the robot's left-right axis, the left hand on the object's left.
"""

from __future__ import annotations

import math

import numpy as np

from .hand import Hand, orientation_from

SIDES = {"left": 1.0, "right": -1.0}   # which way along the robot's left each hand stands


def _leading_edge(hand: Hand) -> float:
    """How far the hand reaches past the palm's centre along its height (+z), inches."""
    return max(float(high[2]) for _, high in hand.spec.boxes(hand.spec.opening))


def inward(side: str, left: np.ndarray) -> np.ndarray:
    """The horizontal direction from a hand toward the object it scoops."""
    return -left * SIDES[side]


def scoop_poses(hands: dict[str, Hand], points: np.ndarray, left: np.ndarray, bottom: float, clearance: float,
                tilt_degrees: float, support_clearance: float, under: float | None = None) -> dict[str, tuple[np.ndarray, list[float]]]:
    """Both palms' poses for a scoop of the object at ``points`` (inches, as perceived): each
    leading edge's lower corner ``support_clearance`` above the object's ``bottom`` and
    ``clearance`` inches outside its outline along ``left`` (the robot's left), or, with
    ``under``, in under the object to that many inches from its centre line."""
    centre = (points.min(axis=0) + points.max(axis=0)) / 2
    up = np.array([0.0, 0.0, 1.0])
    tilt = math.radians(tilt_degrees)
    poses = {}
    for side in SIDES:
        toward = inward(side, left)
        outward = -toward
        along = math.cos(tilt) * toward - math.sin(tilt) * up        # the palm's height, toward the object, dipping
        normal = math.sin(tilt) * toward + math.cos(tilt) * up       # the palm's face, up and leaning in
        across = np.cross(along, normal)                            # so that normal x across = along
        hand = hands[side]
        reach = float(np.max((points - centre) @ outward))
        corner = centre + outward * (reach + clearance if under is None else under)
        corner[2] = bottom + support_clearance
        position = corner - along * _leading_edge(hand) + normal * (hand.spec.palm_thickness / 2)
        poses[side] = (position, orientation_from(normal, across))
    return poses


def part_palms(world, sides: list[str], left: np.ndarray, distance: float, speed: float | None = None,
               acceleration: float | None = None) -> None:
    """Draw the palms apart along ``left``, each ``distance`` inches outward: what rests on
    them falls between them."""
    world.move_hands({side: (world.hands[side].target - inward(side, left) * distance, None)
                      for side in sides}, speed=speed, acceleration=acceleration)


def toss(world, sides: list[str], left: np.ndarray, spread: float) -> None:
    """A toss: the palms flick up ``toss.rise`` inches faster than gravity can follow them
    down (so what rests on them leaves them), then draw apart while it is in the air."""
    spec = world.physics["hands"]["toss"]
    world.move_hands({side: (world.hands[side].target + [0.0, 0.0, spec["rise"]], None) for side in sides},
                     speed=spec["speed"], acceleration=spec["acceleration"])
    part_palms(world, sides, left, spread, speed=spec["speed"], acceleration=spec["acceleration"])
