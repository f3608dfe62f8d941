"""Stepping a PyBullet world with Nexi's hands in it, and moving them: what the simulated scenes
(:class:`sim_check.world.World`) and the calibration rigs (:class:`sim_check.calibration.Rig`)
share, so that the hand is calibrated and used by the same motions.

Every time step moves each hand's finger targets on (:meth:`sim_check.hand.Hand.update`)
before the physics steps. A motion drives the hands' palms along straight lines with a
minimum-jerk profile (at most the hands' speed and acceleration), each goal first confined to
where the hand may go (the safe vertical range H for the whole hand); a guarded motion stops a
hand where it first presses given bodies (Nexi feels the contact in its motor currents).
"""

from __future__ import annotations

import math

import numpy as np

from ._pybullet import pb
from .hand import Hand, confine, motion_duration, slerp, smooth_share


def angle_between(q0, q1) -> float:
    """The angle (radians) between two orientations (quaternions)."""
    dot = abs(float(np.dot(np.array(q0, float), np.array(q1, float))))
    return 2 * math.acos(min(1.0, dot))


class HandWorld:
    """A stepped world with hands. Subclasses have ``client``, ``physics``, ``reach`` (H: low
    and high, inches) and ``time`` (simulated seconds), and say which hands there are."""

    client: int
    physics: dict
    reach: tuple[float, float]
    time: float

    def hand_list(self) -> list[Hand]:
        """The hands the world steps."""
        raise NotImplementedError

    @property
    def dt(self) -> float:
        return self.physics["simulation"]["timestep"]

    def limit(self, hand: Hand, position, orientation) -> np.ndarray:
        """Where a hand may go nearest ``position``: the whole hand inside H."""
        return confine(hand.spec, position, orientation, self.reach)

    def after_tick(self) -> None:
        """Called after every time step."""

    def after_step(self) -> None:
        """Called after every :meth:`step`."""

    # --- stepping -----------------------------------------------------------------------------
    def step(self, seconds: float = 0.0, steps: int | None = None) -> None:
        """Advance the physics by ``seconds`` (or ``steps`` time steps)."""
        hands, dt = self.hand_list(), self.dt
        for _ in range(steps if steps is not None else max(1, round(seconds / dt))):
            self._tick(hands, dt)
        self.after_step()

    def _tick(self, hands: list[Hand], dt: float) -> None:
        """One time step of ``dt`` seconds with ``hands`` (looked up once per motion: a tick
        is the simulation's inner loop)."""
        for hand in hands:
            hand.update(dt)
        pb.stepSimulation(physicsClientId=self.client)
        self.time += dt
        for hand in hands:
            hand.stepped()
            hand.observe()
        self.after_tick()

    # --- motions --------------------------------------------------------------------------------
    def move(self, goals: dict, speed: float | None = None, acceleration: float | None = None,
             guard: list[int] | None = None, guard_force: float = 0.3, guard_links=None) -> bool:
        """Drive hands to goal poses ``{hand: (position, orientation or None)}`` along straight
        lines (minimum-jerk, at most the hands' speed and acceleration). Every goal is limited
        to where its hand may go first (:meth:`limit`); False if one had to be. With ``guard``,
        a hand stops where it first presses one of those bodies with more than ``guard_force``
        lbf, counting only its ``guard_links`` if given."""
        hands_spec = self.physics["hands"]
        speed = speed or hands_spec["speed"]
        acceleration = acceleration or hands_spec["acceleration"]
        within = True
        plans = []
        for hand, (position, orientation) in goals.items():
            orientation = hand.orientation if orientation is None else orientation
            limited = self.limit(hand, np.array(position, float), orientation)
            within &= bool(np.allclose(limited, position, atol=1e-6))
            plans.append((hand, hand.target.copy(), limited, list(hand.orientation), orientation))
        if not plans:
            return within
        distance = max(float(np.linalg.norm(end - start)) for _, start, end, _, _ in plans)
        turn = max(angle_between(q0, q1) for _, _, _, q0, q1 in plans)
        hands, dt = self.hand_list(), self.dt
        duration = max(motion_duration(distance, speed, acceleration), motion_duration(turn * 3.0, speed, acceleration), dt)
        steps = max(1, round(duration / dt))
        stopped: set[int] = set()
        # an orientation that does not change is the same at every share (slerp gives q0 exactly)
        paths = [(hand, start, end - start, q0, q1, None if list(q0) != list(q1) else slerp(q0, q1, 0.0))
                 for hand, start, end, q0, q1 in plans]
        for index in range(1, steps + 1):
            share = smooth_share(index / steps)
            for hand, start, delta, q0, q1, fixed in paths:
                if hand.body not in stopped:
                    hand.drive_to(start + delta * share, slerp(q0, q1, share) if fixed is None else fixed)
            self._tick(hands, dt)
            if guard:
                for hand, *_ in plans:
                    pressed = sum(c.normal_force for c in hand.contacts(guard) if guard_links is None or c.hand_link in guard_links)
                    if hand.body not in stopped and pressed > guard_force:
                        stopped.add(hand.body)
                        hand.drive_to(hand.pose()[0])
        self.after_step()
        return within

    def close_fingers(self, hands: list[Hand], force: float | None = None, timeout: float = 3.0) -> None:
        """Close the fingers of ``hands`` and wait until each has stalled or closed fully; then
        the arms hold the hands where they are."""
        for hand in hands:
            hand.history.clear()
            hand.close(force)
        waited = 0.0
        while waited < timeout:
            self.step(steps=12)
            waited += 12 * self.dt
            if all(hand.stalled() or hand.fully_closed() for hand in hands):
                break
        for hand in hands:
            hand.hold()

    def open_fingers(self, hands: list[Hand], timeout: float = 2.0) -> None:
        """Open the fingers of ``hands`` fully (the release), waiting at most ``timeout`` s."""
        for hand in hands:
            hand.open()
        waited = 0.0
        while waited < timeout and not all(hand.fully_open() for hand in hands):
            self.step(steps=12)
            waited += 12 * self.dt

    def press_pair(self, hands: list[Hand], bodies: list[int], centre) -> bool:
        """Two hands facing each other close on ``bodies`` along their palm normals (a guarded
        move: each stops where it first touches), then each presses with the press force
        (:meth:`sim_check.hand.Hand.press`). True if both touch."""
        centre = np.array(centre, float)
        goals = {}
        for hand in hands:
            normal = hand.rotation()[:, 0]
            # as far as the palm's centre would go to reach the centre line: the guard stops it first
            along = float((centre - hand.target) @ normal)
            goals[hand] = (hand.target + normal * along, None)
        self.move(goals, speed=self.physics["hands"]["speed"] / 2, guard=bodies, guard_force=0.02)
        for hand in hands:
            hand.press()
        self.step(0.5)
        return all(hand.touching(bodies) for hand in hands)
