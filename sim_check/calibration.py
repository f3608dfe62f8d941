"""The thesis's calibration experiments (sections 4.10.1-4.10.2) with the contact-only hand of
:mod:`sim_check.hand`, each on a minimal world of its own: a floor, a table or a hanging
support, the object, and one or two hands confined to the safe vertical range H.

Every verdict comes from physics: positions, contacts and their forces. No constraint ever
joins a hand to an object.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ._pybullet import pb
from .bodies import BuiltObject, build_object, object_model, set_material
from .hand import (FINGER_LEFT, FINGER_RIGHT, PALM, Hand, build_hand, confine, motion_duration, orientation_from,
                   slerp, smooth_share, vertical_extent)
from .units import KG_PER_POUND, inches, metres

#: The table's top (kb/descriptors/supports/table.yaml: a 1.5 in top centred at 28.25 in).
TABLE_TOP = 29.0

DOWN = np.array([0.0, 0.0, -1.0])
UP = np.array([0.0, 0.0, 1.0])


@dataclass
class Rig:
    """A minimal world: a floor, gravity, static supports, objects and hands."""

    physics: dict
    reach: tuple[float, float]
    client: int = -1
    floor: int = -1
    supports: list[int] = field(default_factory=list)
    hands: list[Hand] = field(default_factory=list)
    time: float = 0.0
    log: list = field(default_factory=list)
    watch: object = None     # called after every step (e.g. to check for constraints)

    def __post_init__(self):
        sim = self.physics["simulation"]
        self.client = pb.connect(pb.DIRECT)
        pb.setGravity(0, 0, -9.81, physicsClientId=self.client)
        pb.setPhysicsEngineParameter(fixedTimeStep=sim["timestep"], numSolverIterations=sim["solver_iterations"],
                                     deterministicOverlappingPairs=1, physicsClientId=self.client)
        self.floor = pb.createMultiBody(0, pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=self.client),
                                        physicsClientId=self.client)
        set_material(self.client, self.floor, -1, self.physics["materials"]["support"])
        self.supports.append(self.floor)

    @property
    def dt(self) -> float:
        return self.physics["simulation"]["timestep"]

    def close_world(self) -> None:
        pb.disconnect(self.client)

    # --- building -------------------------------------------------------------------------
    def box(self, size, centre, material: str = "support", mass: float = 0.0, yaw: float = 0.0) -> int:
        """A box (inches); static unless ``mass`` (lb)."""
        shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=metres([s / 2 for s in size]), physicsClientId=self.client)
        body = pb.createMultiBody(mass * KG_PER_POUND, shape, -1, metres(list(centre)), pb.getQuaternionFromEuler([0, 0, yaw]),
                                  physicsClientId=self.client)
        set_material(self.client, body, -1, self.physics["materials"][material])
        if not mass:
            self.supports.append(body)
        return body

    def table(self, centre_xy=(0.0, 0.0), size=(48.0, 30.0)) -> int:
        """The table's top (its legs stand clear of where the hands work)."""
        return self.box([size[0], size[1], 1.5], [centre_xy[0], centre_xy[1], TABLE_TOP - 0.75])

    def sphere(self, diameter: float, centre, material: str = "foam") -> int:
        mat = self.physics["materials"][material]
        radius = diameter / 2
        mass = 4 / 3 * math.pi * radius ** 3 * mat["density"] * KG_PER_POUND
        shape = pb.createCollisionShape(pb.GEOM_SPHERE, radius=metres(radius), physicsClientId=self.client)
        body = pb.createMultiBody(mass, shape, -1, metres(list(centre)), physicsClientId=self.client)
        set_material(self.client, body, -1, mat)
        return body

    def hand(self, position, orientation) -> Hand:
        hand = build_hand(self.client, self.physics, confine(_spec(self.physics), position, orientation, self.reach), orientation)
        for support in self.supports:
            pass
        self.hands.append(hand)
        return hand

    # --- stepping ---------------------------------------------------------------------------
    def step(self, seconds: float = 0.0, steps: int | None = None) -> None:
        for _ in range(steps if steps is not None else max(1, round(seconds / self.dt))):
            for hand in self.hands:
                hand.update(self.dt)
            pb.stepSimulation(physicsClientId=self.client)
            self.time += self.dt
            for hand in self.hands:
                hand.observe()
            if self.watch is not None:
                self.watch(self)

    def move(self, goals: dict, speed: float | None = None, acceleration: float | None = None,
             guard: list[int] | None = None, guard_force: float = 0.3) -> bool:
        """Drive hands to goal poses along straight lines (minimum-jerk, at most the hands'
        speed and acceleration). Every goal is confined to H first; False if one had to be.
        With ``guard``, a hand stops where it first presses one of those bodies with more than
        ``guard_force`` lbf (a guarded move: Nexi feels the contact in its motor currents)."""
        hands_cfg = self.physics["hands"]
        speed = speed or hands_cfg["speed"]
        acceleration = acceleration or hands_cfg["acceleration"]
        within = True
        plans = []
        for hand, (position, orientation) in goals.items():
            orientation = hand.orientation if orientation is None else orientation
            confined = confine(hand.spec, position, orientation, self.reach)
            within &= bool(np.allclose(confined, position, atol=1e-6))
            plans.append((hand, hand.target.copy(), confined, list(hand.orientation), orientation))
        distance = max(float(np.linalg.norm(end - start)) for _, start, end, _, _ in plans)
        turn = max(_angle_between(q0, q1) for _, _, _, q0, q1 in plans)
        duration = max(motion_duration(distance, speed, acceleration), motion_duration(turn * 3.0, speed, acceleration), self.dt)
        steps = max(1, round(duration / self.dt))
        stopped: set[int] = set()
        for index in range(1, steps + 1):
            share = smooth_share(index / steps)
            for hand, start, end, q0, q1 in plans:
                if hand.body in stopped:
                    continue
                hand.drive_to(start + (end - start) * share, slerp(q0, q1, share))
            self.step(steps=1)
            if guard:
                for hand, *_ in plans:
                    if hand.body not in stopped and sum(c.normal_force for c in hand.contacts(guard)) > guard_force:
                        stopped.add(hand.body)
                        position, _ = hand.pose()
                        hand.drive_to(position)
        return within

    def close(self, hands: list[Hand], force: float | None = None, timeout: float = 3.0) -> None:
        """Close the fingers of ``hands`` and wait until each has stalled or closed fully."""
        for hand in hands:
            hand.history.clear()
            hand.close(force)
        waited = 0.0
        while waited < timeout:
            self.step(steps=12)
            waited += 12 * self.dt
            if all(hand.stalled() or hand.fully_closed() for hand in hands):
                break

    def open(self, hands: list[Hand], timeout: float = 2.0) -> None:
        for hand in hands:
            hand.open()
        waited = 0.0
        while waited < timeout and not all(hand.fully_open() for hand in hands):
            self.step(steps=12)
            waited += 12 * self.dt

    # --- observing --------------------------------------------------------------------------
    def position(self, body: int) -> np.ndarray:
        return np.array(inches(list(pb.getBasePositionAndOrientation(body, physicsClientId=self.client)[0])))

    def orientation(self, body: int) -> list[float]:
        return list(pb.getBasePositionAndOrientation(body, physicsClientId=self.client)[1])

    def touching(self, a: int, bodies) -> bool:
        return any(pb.getContactPoints(a, b, physicsClientId=self.client) for b in bodies)

    def fixed_constraints_between(self, hand_bodies, object_bodies) -> list[int]:
        """Constraints of type JOINT_FIXED (or any other) joining a hand to an object."""
        found = []
        hands, objects = set(hand_bodies), set(object_bodies)
        for index in range(pb.getNumConstraints(physicsClientId=self.client)):
            uid = pb.getConstraintUniqueId(index, physicsClientId=self.client)
            info = pb.getConstraintInfo(uid, physicsClientId=self.client)
            parent, child = info[0], info[2]
            if (parent in hands and child in objects) or (parent in objects and child in hands):
                found.append(uid)
        return found


def _spec(physics: dict):
    from .hand import HandSpec
    return HandSpec.from_physics(physics)


def _angle_between(q0, q1) -> float:
    dot = abs(float(np.dot(np.array(q0, float), np.array(q1, float))))
    return 2 * math.acos(min(1.0, dot))


def reach_of(kb) -> tuple[float, float]:
    """H from Nexi's descriptor: (low, high) inches above the floor."""
    nexi = next(entry for entry in kb.descriptors.agents if entry.name == "nexi")
    low = nexi.data["reach"]["range_start_height"]
    return low, low + nexi.data["reach"]["safe_vertical_range"]


# --- the four balls (section 4.10.2) ----------------------------------------------------------

#: The thesis's balls: total surface areas (in^2). A sphere of area A has diameter sqrt(A / pi).
BALL_AREAS = (6.79, 11.522, 20.143, 25.804)


def ball_diameter(area: float) -> float:
    return math.sqrt(area / math.pi)


def ball_one_hand(physics: dict, diameter: float, reach=(3.0, 43.8), hold: float = 1.5, trace: dict | None = None) -> bool:
    """A power grab of a foam ball on the table: the U comes down over it (palm down, fingers
    open, stopping where it first presses the ball), the fingers close until they stall, the
    hand lifts 5 in and holds. Held: the ball came off the table with the hand, both fingers
    still grip it, and it stayed in the U."""
    rig = Rig(physics, reach)
    try:
        rig.table()
        radius = diameter / 2
        ball = rig.sphere(diameter, [0, 0, TABLE_TOP + radius + 0.001])
        rig.step(0.2)
        spec = _spec(physics)
        down = orientation_from(DOWN, [1, 0, 0])  # palm down, fingers closing along x
        reach_height = spec.palm_thickness / 2 + spec.finger_length
        centre = rig.position(ball)
        # the fingertips stop 0.15 in above the table (or on the ball, if it does not fit)
        goal = np.array([centre[0], centre[1], TABLE_TOP + 0.15 + reach_height])
        hand = rig.hand(goal + [0, 0, 3.0], down)
        rig.step(0.2)
        rig.move({hand: (goal, None)}, guard=[ball])
        rig.close([hand])
        grasped = rig.position(ball)
        rig.move({hand: (hand.target + [0, 0, 5.0], None)})
        rig.step(hold)
        final = rig.position(ball)
        in_u = hand.to_hand(final)[0]
        held = (final[2] - grasped[2] > 4.0 and hand.holds([ball]) and not rig.touching(ball, rig.supports))
        if trace is not None:
            trace.update(grasped=grasped, final=final, in_hand=in_u, opening=hand.opening(),
                         contacts=[(c.hand_link, round(c.normal_force, 4)) for c in hand.contacts([ball])])
        return bool(held)
    finally:
        rig.close_world()


def ball_two_hands(physics: dict, diameter: float, reach=(3.0, 43.8), hold: float = 1.5, trace: dict | None = None) -> bool:
    """Two hands press a foam ball on the table from opposite sides with the press force (the
    closed fingers' tips on the ball's sides, closing axis horizontal, each hand's lower edge
    just above the table), then lift 5 in and hold."""
    rig = Rig(physics, reach)
    try:
        rig.table()
        radius = diameter / 2
        ball = rig.sphere(diameter, [0, 0, TABLE_TOP + radius + 0.001])
        rig.step(0.2)
        spec = _spec(physics)
        centre = rig.position(ball)
        height = TABLE_TOP + 0.2 + spec.palm_height / 2
        hands = []
        for side in (1, -1):
            normal = np.array([-side, 0.0, 0.0])
            orientation = orientation_from(normal, [0, 1, 0])
            # the fingertips (or palm, inside the U) 1 in off the ball
            # offset across by half a finger: the ball meets one closed finger's tip face, not the
            # seam between the two (pressed at the seam, a ball pries the fingers apart: the press
            # force is 12 times the finger force)
            start = np.array([centre[0] + side * (radius + spec.finger_length + spec.palm_thickness / 2 + 1.0),
                              centre[1] - spec.finger_thickness / 2, height])
            hands.append(rig.hand(start, orientation))
        # the fingers closed: two opposed open U's meet fingertip to fingertip round a ball
        # narrower than the opening (their palms cannot reach it), so the hands press with the
        # tips of their closed fingers, whatever the ball's size
        rig.close(hands)
        press_pair(rig, hands, [ball], centre)
        rig.step(0.5)
        grasped = rig.position(ball)
        rig.move({hand: (hand.target + [0, 0, 5.0], None) for hand in hands})
        rig.step(hold)
        final = rig.position(ball)
        touching = all(rig.touching(hand.body, [ball]) for hand in hands)
        held = final[2] - grasped[2] > 4.0 and touching and not rig.touching(ball, rig.supports)
        if trace is not None:
            trace.update(grasped=grasped, final=final)
        return bool(held)
    finally:
        rig.close_world()


def press_pair(rig: Rig, hands: list[Hand], bodies: list[int], centre, depth: float = 0.6, timeout: float = 4.0) -> bool:
    """Two hands facing each other close on ``bodies`` along their palm normals (a guarded
    move: each stops where it first touches), then each drive pushes with at most the press
    force towards a point ``depth`` inches further in. True if both touch."""
    centre = np.array(centre, float)
    goals = {}
    for hand in hands:
        normal = hand.rotation()[:, 0]
        # as far as the palm's centre would go to reach the centre line: the guard stops it first
        along = float((centre - hand.target) @ normal)
        goals[hand] = (hand.target + normal * along, None)
    rig.move(goals, speed=rig.physics["hands"]["speed"] / 2, guard=bodies, guard_force=0.02)
    for hand in hands:
        normal = hand.rotation()[:, 0]
        hand.press()
        hand.drive_to(hand.pose()[0] + normal * depth)
    rig.step(0.5)
    return all(hand.touching(bodies) for hand in hands)


def balls(physics: dict, reach=(3.0, 43.8), hold: float = 1.5) -> list[dict]:
    """Each of the thesis's four balls taken by one hand and by two: which are held."""
    rows = []
    for area in BALL_AREAS:
        diameter = ball_diameter(area)
        rows.append({"area": area, "diameter": round(diameter, 3),
                     "one_hand_held": ball_one_hand(physics, diameter, reach, hold),
                     "two_hands_held": ball_two_hands(physics, diameter, reach, hold)})
    return rows
