"""Figure 4-7 in physics: a tap knocks an upright cylinder over and rolls a cylinder lying flat.

:func:`tap` rests an object on a surface support (floor, table or post) in PyBullet, lets it
settle, taps it and says from the bodies alone what happened: toppled, rolled, stayed, fell off
the support, or an unstable simulation. :func:`tap_agreement` taps every surface configuration
the knowledge base derives and compares with its symbolic affordances ``topple_when_tapped``
(rule 30) and ``roll_when_tapped`` (rule 9).

The tap is a fingertip — a sphere driven at a constant speed by a force-limited constraint,
like Nexi's hands (:mod:`sim_check.world`) — moving horizontally at ``tap.height_fraction`` of
the object's height, through the centre of mass of the object's heaviest rigid body (the
*tapped body*; every measure is of it). It comes across the object's narrowest horizontal
extent, toward the footprint edge nearest the centre of mass, where a tip needs the least tilt
(the direction of the geometry layer's tipping angle); it pushes ``tap.stroke`` past the
surface and withdraws. All its parameters are in the ``tap`` section of ``kb/sim/physics.yaml``.

The measures, from the tapped body's pose and velocity:

* **tilt** — how far it tipped from its rest: the angle its up direction turned through in its
  own frame, not counting turning about a round axis (a round part, as the geometry layer says,
  looks the same to its support however far it turns about its axis: a rolling cylinder does
  not tilt, a sphere never does);
* **turn** — how far it turned about its own axis while that axis lay horizontal (the axis its
  inertia is symmetric about; any horizontal axis for a body without one, such as a sphere);
* **displacement** — how far its centre travelled horizontally;
* whether it came to rest, or fell off the support (its lowest point dropped ``tap.fall_drop``
  below where it rested; the measures are then those of that moment).

Toppled is a tilt beyond ``tap.topple_tilt``; rolled is a displacement of ``tap.roll_distance``
with a turn of ``tap.roll_turn``, without toppling.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from engine.answers import read_affordances, read_configurations
from engine.scenes import Scene

from ._pybullet import pb
from .params import load_physics
from .units import KG_PER_POUND, metres, newtons
from .world import Place, World, body_position, build_world, set_material

#: The affordances a tap tests.
TAP_AFFORDANCES = ("topple_when_tapped", "roll_when_tapped")

#: Where the object is set (the room's layout plays no part in a tap) and where Nexi's base
#: stands, out of the way, its hands at rest.
OBJECT_PLACE = Place(0.0, 0.0, 0.0)
ROBOT_PLACE = Place(-240.0, 0.0, 0.0)

#: A body whose principal moments differ by less than this share has no axis of its own.
SPHERICAL_SHARE = 0.05

#: How much longer (s) than its trip the fingertip is given to get to the end of its stroke.
FINGER_GRACE = 0.25

#: How long (s) slower than ``tap.rest_speed`` counts as having come to rest.
REST_TIME = 0.25


@dataclass
class TapOutcome:
    """What a tap did, measured from the tapped body."""

    toppled: bool                   # tipped further than tap.topple_tilt
    rolled: bool                    # travelled and turned about its own axis, without toppling
    fell_off: bool                  # left its support
    at_rest: bool                   # came to rest before the observation ended
    displacement: float             # in: how far its centre travelled horizontally
    tilt: float                     # degrees it tipped from its rest
    turn: float                     # degrees it turned about its own (horizontal) axis
    verdict: str                    # toppled, rolled, stayed (on its support, upright), fell off the support, unstable
    simulated_seconds: float
    wall_seconds: float
    detail: str = ""                # what happened, in words

    def summary(self) -> str:
        """The outcome in one line."""
        return (f"{self.verdict}: tilt {self.tilt:.0f} deg, moved {self.displacement:.1f} in, "
                f"turned {self.turn:.0f} deg{', at rest' if self.at_rest else ''}")


@dataclass
class TapCheck:
    """One configuration tapped: physics against the affordances the rules derive."""

    object: str
    orientation: str
    support: str
    outcome: TapOutcome
    expected: tuple[str, ...]       # the tap affordances derived for it (none, one or both)
    agrees: bool

    @property
    def config(self) -> tuple[str, str, str]:
        return (self.object, self.orientation, self.support)

    @property
    def expectation(self) -> str:
        """The derived tap affordances in words (``neither`` when none is)."""
        return " and ".join(self.expected) or "neither"


# --- the tap ----------------------------------------------------------------------------------

def tap(kb, obj: str, orientation: str, support: str, seed: int = 0, noisy: bool = False) -> TapOutcome:
    """Rest ``obj`` in ``orientation`` on the surface support ``support``, tap it (Figure 4-7)
    and measure what it did. ``noisy`` adds the hands' placement noise (``noise.hand_position``,
    seeded by ``seed``) to where the fingertip aims; without it the seed changes nothing."""
    started = time.perf_counter()
    entry = next((e for e in kb.descriptors.supports if e.name == support), None)
    if entry is None or entry.data.get("type") != "surface":
        raise ValueError(f"a tap needs a surface support (floor, table, post), not {support!r}")
    physics = load_physics(kb.root)
    world = build_world(kb, physics, Scene(obj, orientation, support), OBJECT_PLACE, ROBOT_PLACE, ROBOT_PLACE)
    try:
        body = _tapped_body(world)
        watch = _Watch(world, body, _is_round(kb, world, body), physics["tap"])
        _strike(world, body, physics, np.random.default_rng(seed), noisy, watch)
        watch.observe(physics["tap"]["observe_time"])
        return watch.outcome(round(world.time, 3), round(time.perf_counter() - started, 3))
    finally:
        world.close()


def _strike(world: World, body: int, physics: dict, rng, noisy: bool, watch: "_Watch") -> None:
    """Drive the fingertip into the object and back, at the tap's speed."""
    spec = physics["tap"]
    points = world.object_points()
    low, high = points[:, 2].min(), points[:, 2].max()
    centre = body_position(world.client, body)
    direction = _tap_direction(points, centre)
    aim = np.array([centre[0], centre[1], low + spec["height_fraction"] * (high - low)])
    if noisy:  # where the fingertip lands: off the aimed line across it, and up or down within the object's height
        across = np.array([-direction[1], direction[0], 0.0])
        offset = rng.normal(0, physics["noise"]["hand_position"], 2)
        aim = aim + across * offset[0]
        aim[2] = min(max(aim[2] + offset[1], low), high)
    # the fingertip starts clear of the object on the tap's line, and goes `stroke` past its surface
    clear = float(((points - centre) @ -direction).max()) + spec["approach"] + spec["finger_radius"]
    start = aim - direction * clear
    surface = _surface_distance(world, start, direction, clear + float(np.ptp(points @ direction)))
    end = start + direction * (surface - spec["finger_radius"] + spec["stroke"])
    finger, drive = _fingertip(world, start, physics)
    _drive_fingertip(world, finger, drive, start, end, spec, watch)
    _drive_fingertip(world, finger, drive, body_position(world.client, finger), start, spec, watch)  # and back
    pb.removeConstraint(drive, physicsClientId=world.client)
    pb.removeBody(finger, physicsClientId=world.client)


def _drive_fingertip(world: World, finger: int, drive: int, start: np.ndarray, end: np.ndarray, spec: dict,
                     watch: "_Watch") -> None:
    """Move the fingertip's target from ``start`` toward ``end`` (and on) at the tap's speed until
    the fingertip itself gets there — its drive, like the hands', trails its target — or until
    it has had ``FINGER_GRACE`` more than the trip takes (the object stopped it)."""
    dt = world.physics["simulation"]["timestep"]
    length = float(np.linalg.norm(end - start))
    heading = (end - start) / length if length > 0 else np.zeros(3)
    steps = int(round((length / spec["speed"] + FINGER_GRACE) / dt))
    for index in range(1, steps + 1):
        if (body_position(world.client, finger) - start) @ heading >= length:
            return
        target = start + heading * spec["speed"] * dt * index
        pb.changeConstraint(drive, metres(list(target)), maxForce=newtons(spec["finger_force"]), physicsClientId=world.client)
        watch.step()


def _fingertip(world: World, position: np.ndarray, physics: dict) -> tuple[int, int]:
    """The fingertip (a sphere of the hand's material) and the constraint that drives it; it
    touches only the object."""
    spec = physics["tap"]
    client = world.client
    shape = pb.createCollisionShape(pb.GEOM_SPHERE, radius=metres(spec["finger_radius"]), physicsClientId=client)
    finger = pb.createMultiBody(spec["finger_mass"] * KG_PER_POUND, shape, -1, metres(list(position)), physicsClientId=client)
    set_material(client, finger, -1, physics["materials"]["hand"])
    for other in [world.floor, *world.support_bodies, *world.robot_bodies()]:
        pb.setCollisionFilterPair(finger, other, -1, -1, 0, physicsClientId=client)
    drive = pb.createConstraint(finger, -1, -1, -1, pb.JOINT_FIXED, [0, 0, 0], [0, 0, 0], metres(list(position)),
                                physicsClientId=client)
    pb.changeConstraint(drive, maxForce=newtons(spec["finger_force"]), physicsClientId=client)
    return finger, drive


def _tap_direction(points: np.ndarray, centre: np.ndarray) -> np.ndarray:
    """The horizontal direction of the tap: across the footprint's narrower extent (the place's
    front or side; the front when they are equal), toward the edge nearer the centre of mass
    (away from the front when it is central)."""
    front = OBJECT_PLACE.front()
    side = np.array([-front[1], front[0], 0.0])
    extents = {tuple(axis): float(np.ptp(points @ axis)) for axis in (front, side)}
    axis = side if extents[tuple(side)] < 0.99 * extents[tuple(front)] else front
    ahead = float((points @ axis).max() - centre @ axis)
    behind = float(centre @ axis - (points @ axis).min())
    return axis if ahead < behind - 0.01 else -axis


def _surface_distance(world: World, start: np.ndarray, direction: np.ndarray, length: float) -> float:
    """How far along the tap's line from ``start`` the object's surface is (``length`` if the
    line misses it)."""
    end = start + direction * length
    for hit in pb.rayTestBatch([metres(list(start))], [metres(list(end))], physicsClientId=world.client):
        if hit[0] in world.obj.all_bodies():
            return hit[2] * length
    return length


# --- the tapped body --------------------------------------------------------------------------

def _mass(client: int, body: int) -> float:
    return sum(pb.getDynamicsInfo(body, link, physicsClientId=client)[0]
               for link in range(-1, pb.getNumJoints(body, physicsClientId=client)))


def _tapped_body(world: World) -> int:
    """The object's heaviest rigid body (the object itself when it has no rope)."""
    return max(world.obj.bodies, key=lambda body: _mass(world.client, body))


def _is_round(kb, world: World, body: int) -> bool:
    """Whether the body's largest piece is round (the geometry layer's measure of its part)."""
    largest = max((piece for _, piece in world.obj.pieces[body]), key=lambda piece: piece.volume)
    return bool(kb.metrics[world.obj.model.name]["parts"][largest.part]["round"])


def _own_axis(world: World, body: int) -> np.ndarray | None:
    """The axis the body's inertia is symmetric about, in its own frame (the principal axis
    whose moment stands apart from the other two); None when all three are about equal."""
    import trimesh

    points = np.vstack([piece.vertices for _, piece in world.obj.pieces[body]])
    hull = trimesh.convex.convex_hull(points)
    moments, vectors = hull.principal_inertia_components, hull.principal_inertia_vectors
    apart = [min(abs(moments[i] - moments[j]) for j in range(3) if j != i) for i in range(3)]
    best = int(np.argmax(apart))
    if apart[best] < SPHERICAL_SHARE * max(moments):
        return None
    # a body's frame starts aligned with the object's frame (bodies.build_object): the axis as built is its own
    return np.array(vectors[best], float) / np.linalg.norm(vectors[best])


def _angle(a: np.ndarray, b: np.ndarray) -> float:
    return math.degrees(math.acos(max(-1.0, min(1.0, float(np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b)))))))


class _Watch:
    """The tapped body watched step by step from the tap on: tilt, turn, travel, fall, rest."""

    def __init__(self, world: World, body: int, round_: bool, spec: dict):
        self.world, self.body, self.round, self.spec = world, body, round_, spec
        self.axis = _own_axis(world, body)
        self.start = body_position(world.client, body)
        self.up_start = self._up()
        self.rest_low = float(world.object_points()[:, 2].min())
        self.turned = np.zeros(3)          # the integral of the horizontal angular velocity (rad)
        self.turned_about_axis = 0.0       # its part about the own axis (rad)
        self.still = 0.0                   # how long it has been slower than rest_speed (s)
        self.fell_off = False
        self.at_rest = False

    def _rotation(self) -> np.ndarray:
        _, orientation = pb.getBasePositionAndOrientation(self.body, physicsClientId=self.world.client)
        return np.array(pb.getMatrixFromQuaternion(orientation)).reshape(3, 3)

    def _up(self) -> np.ndarray:
        """The world's up direction in the body's frame."""
        return self._rotation().T @ np.array([0.0, 0.0, 1.0])

    def step(self) -> None:
        """One physics step, and what it did to the body."""
        world = self.world
        dt = world.physics["simulation"]["timestep"]
        world.step(dt)
        spin = np.array(pb.getBaseVelocity(self.body, physicsClientId=world.client)[1])
        spin[2] = 0.0  # turning about the vertical moves nothing along the support
        self.turned += spin * dt
        if self.axis is not None:
            self.turned_about_axis += float(spin @ (self._rotation() @ self.axis)) * dt
        self.still = self.still + dt if world.object_speed() < self.spec["rest_speed"] else 0.0
        self.fell_off = float(world.object_points()[:, 2].min()) < self.rest_low - self.spec["fall_drop"]

    def observe(self, seconds: float) -> None:
        """Watch until ``seconds`` have passed, the object comes to rest or falls off, or the
        simulation becomes unstable."""
        dt = self.world.physics["simulation"]["timestep"]
        for _ in range(int(round(seconds / dt))):
            self.step()
            if self.fell_off or self.world.unstable:
                return
            if self.still >= REST_TIME:
                self.at_rest = True
                return

    def tilt(self) -> float:
        """Degrees the body tipped from its rest, not counting turning about a round axis."""
        up = self._up()
        if not self.round:
            return _angle(up, self.up_start)
        if self.axis is None:
            return 0.0
        return abs(_angle(up, self.axis) - _angle(self.up_start, self.axis))

    def turn(self) -> float:
        """Degrees the body turned about its own axis along the support (net: rocking cancels)."""
        return abs(math.degrees(self.turned_about_axis if self.axis is not None else float(np.linalg.norm(self.turned))))

    def outcome(self, simulated: float, wall: float) -> TapOutcome:
        """What the tap did, as watched so far."""
        spec = self.spec
        moved = body_position(self.world.client, self.body) - self.start
        displacement = float(np.linalg.norm(moved[:2]))
        tilt, turn = self.tilt(), self.turn()
        toppled = tilt > spec["topple_tilt"]
        rolled = not toppled and displacement >= spec["roll_distance"] and turn >= spec["roll_turn"]
        if self.world.unstable:
            verdict, detail = "unstable", self.world.unstable
        elif self.fell_off:
            verdict, detail = "fell off the support", "toppled off" if toppled else "rolled off" if rolled else "pushed off"
        else:
            verdict = "toppled" if toppled else "rolled" if rolled else "stayed"
            detail = f"slid {displacement:.1f} in" if verdict == "stayed" and displacement >= spec["roll_distance"] else ""
        return TapOutcome(toppled, rolled, self.fell_off, self.at_rest, round(displacement, 2), round(tilt, 1), round(turn, 1),
                          verdict, simulated, wall, detail)


# --- agreement with the rules -----------------------------------------------------------------

def tap_agreement(kb, reasoner, objects=None, seed: int = 0) -> list[TapCheck]:
    """Tap every configuration the knowledge base derives on a surface support and does not
    exclude (of ``objects``, or of every object), and compare with the rules: physics toppled
    it exactly when ``topple_when_tapped`` is derived, and rolled it exactly when
    ``roll_when_tapped`` is."""
    surfaces = {e.name for e in kb.descriptors.supports if e.data.get("type") == "surface"}
    names = objects or [e.name for e in kb.descriptors.objects]
    checks = []
    for name in names:
        answer = reasoner.solve({"object": name})
        configs, excluded = read_configurations(answer)
        derived = {(a.object, a.orientation, a.support, a.name) for a in read_affordances(answer)}
        for obj, orientation, support in configs:
            if support not in surfaces or (obj, orientation, support) in excluded:
                continue
            expected = tuple(a for a in TAP_AFFORDANCES if (obj, orientation, support, a) in derived)
            outcome = tap(kb, obj, orientation, support, seed=seed)
            agrees = (outcome.toppled == ("topple_when_tapped" in expected)
                      and outcome.rolled == ("roll_when_tapped" in expected))
            checks.append(TapCheck(obj, orientation, support, outcome, expected, agrees))
    return checks


def agreement_table(checks: list[TapCheck]) -> str:
    """The checks as a text table, with the share that agrees."""
    rows = [("configuration", "physics", "measured", "rules derive", "agrees")]
    for check in checks:
        outcome = check.outcome
        verdict = outcome.verdict + (f" ({outcome.detail})" if outcome.detail and outcome.verdict != "unstable" else "")
        rows.append((f"{check.object} {check.orientation} on {check.support}", verdict,
                     f"tilt {outcome.tilt:.0f}, moved {outcome.displacement:.1f} in, turned {outcome.turn:.0f}",
                     check.expectation, "yes" if check.agrees else "NO"))
    widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(cell.ljust(width) for cell, width in zip(row, widths)).rstrip() for row in rows]
    agreeing = sum(c.agrees for c in checks)
    lines.append(f"{agreeing} of {len(checks)} agree")
    return "\n".join(lines)
