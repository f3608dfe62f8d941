"""Receivers built from their capabilities, never from their names.

A receiver is a body (``receivers.<name>.body`` of kb/sim/physics.yaml: boxes and cylinders
stacked from the floor; none for a bin) and the capabilities its descriptor's ``receiving``
section and end effectors give it, one small class each:

* :class:`Cavity` — ``cavity_opening`` and ``cavity_depth``: a floor and four walls; the
  object is delivered when it lies inside (the receptacle, section 4.9.3);
* :class:`Arms` — ``arm_gap``: two horizontal rods that far apart, reaching forward from the
  body; the object is delivered when it rests across both (Xylo, Figure 4-18a/b);
* :class:`Rods` — ``rod_diameter``: an end effector a ring can be looped over; the arms'
  rods when the receiver has arms, else one rod; delivered when it hangs on one (Figure 4-18c);
* :class:`Hands` — a receiver that can manipulate and has end effectors: two palms that come
  under the object and close on it (the human's hand-over, section 4.6.2);
* :class:`Grasping` — ``own_grasp``: a robot that takes the object with its own hands and
  grasp repertoire (section 7.3.2); sim_check/execute.py runs its grasp at the hand-over.

Each capability builds its bodies, says where a delivery to it aims, what the receiver does as
the object is released, and — from the bodies alone — whether the object is delivered to it.
The capability a delivery uses is the one whose ``mode`` is the release mode of step 7
(kb/strategies/steps.lp offers each mode for the descriptor field that gives the capability).
Numbers the simulation needs are ``receiver_capabilities`` in kb/sim/physics.yaml, which a
receiver's own entry in ``receivers`` may override.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from engine.answers import HandOver

from ._pybullet import pb
from .bodies import Place, set_material, static_box, static_cylinder, static_sphere
from .units import KG_PER_POUND, inches, metres, newtons


# --- the capabilities -----------------------------------------------------------------------

@dataclass
class Capability:
    """One way a receiver takes an object: its bodies, its aim, its delivered test."""

    #: The release mode of step 7 that delivers with this capability.
    mode: ClassVar[str] = ""
    #: The name of its numbers in ``receiver_capabilities`` (kb/sim/physics.yaml).
    section: ClassVar[str] = ""

    receiver: "Receiver"
    spec: dict
    bodies: dict[str, int] = field(default_factory=dict)

    def build(self, client: int, material: dict) -> None:
        """Create the capability's bodies (static unless it moves them itself)."""

    def target(self) -> np.ndarray:
        """Where a delivery to it aims (inches): the base drives to face this point."""
        return self.receiver.place.centre()

    def goal(self, centre: np.ndarray, half_height: float) -> np.ndarray:
        """Where the held object's centre goes for the release (its centre ``centre`` now)."""
        return self.target() + [0, 0, half_height + 1.0]

    def sides(self, along: float, across: float) -> list[np.ndarray]:
        """The horizontal directions (from the target) the robot may come from to deliver an
        object that spans ``along`` inches along the robot's heading and ``across`` inches
        across it; empty: any."""
        return []

    def moving(self) -> list[int]:
        """Its bodies that move to meet the object (none: all are rigid)."""
        return []

    def receive(self, world) -> None:
        """What the receiver does as the object arrives, before the release."""

    def take(self, world) -> list[str]:
        """What the receiver does at the release; the names of the bodies that took hold."""
        return []

    def furnish(self, world) -> None:
        """Bodies that need the scene's world to be built (a robot receiver's hands)."""

    def expected(self) -> str:
        """What a delivery to it looks like, in words."""
        return f"delivered to the {self.receiver.name}"

    def delivered(self, world, floor: bool) -> str | None:
        """How the object is delivered to it (:meth:`expected`), from the bodies alone; None
        when it is not. ``floor``: the object touches the floor."""
        return None


@dataclass
class Cavity(Capability):
    """An open box (a receptacle): a floor and four walls round ``cavity_opening``."""

    mode: ClassVar[str] = "into_receptacle"
    section: ClassVar[str] = "cavity"

    def build(self, client: int, material: dict) -> None:
        receiving = self.receiver.receiving
        place, wall = self.receiver.place, self.spec["wall"]
        width, depth = receiving["cavity_opening"]     # across the front, along it
        height = self.receiver.height
        floor_z = height - receiving["cavity_depth"]
        front, left, centre = place.front(), place.left(), place.centre()
        yaw = math.radians(place.facing)
        self.bodies["bottom"] = static_box(client, [depth + 2 * wall, width + 2 * wall, floor_z], centre + [0, 0, floor_z / 2],
                                           material, yaw)
        for name, offset, size in (("wall_front", front * (depth / 2 + wall / 2), [wall, width + 2 * wall, height]),
                                   ("wall_back", -front * (depth / 2 + wall / 2), [wall, width + 2 * wall, height]),
                                   ("wall_left", left * (width / 2 + wall / 2), [depth + 2 * wall, wall, height]),
                                   ("wall_right", -left * (width / 2 + wall / 2), [depth + 2 * wall, wall, height])):
            self.bodies[name] = static_box(client, size, centre + offset + [0, 0, height / 2], material, yaw)

    def target(self) -> np.ndarray:
        return self.receiver.place.centre() + [0, 0, self.receiver.height]

    def goal(self, centre: np.ndarray, half_height: float) -> np.ndarray:
        return self.target() + [0, 0, half_height + 2.0]

    def sides(self, along: float, across: float) -> list[np.ndarray]:
        """The sides from which the held object, as it is held, fits the opening (every side
        when it fits none: it is let go as near as it gets)."""
        width, depth = self.receiver.receiving["cavity_opening"]     # across the front, along it
        front, left = self.receiver.place.front()[:2], self.receiver.place.left()[:2]
        facing_front = [front, -front] if along <= depth and across <= width else []
        facing_side = [left, -left] if along <= width and across <= depth else []
        return facing_front + facing_side

    def delivered(self, world, floor: bool) -> str | None:
        """Its centre of mass over the cavity and its lowest point in the cavity's lower half (a
        tall object may stand out of the opening; one too big for it rests on the rim, its
        underside only dipping into the opening)."""
        receiving, place = self.receiver.receiving, self.receiver.place
        width, depth = receiving["cavity_opening"]
        floor_z = self.receiver.height - receiving["cavity_depth"]
        offset = world.object_position() - place.centre()
        lowest = float(world.object_points()[:, 2].min())
        inside = (abs(offset @ place.front()) <= depth / 2 and abs(offset @ place.left()) <= width / 2
                  and floor_z - 1 <= lowest <= floor_z + receiving["cavity_depth"] / 2)
        return self.expected() if inside else None

    def expected(self) -> str:
        return f"inside the {self.receiver.name}"


@dataclass
class Arms(Capability):
    """Two horizontal rods with ``arm_gap`` of clear space between them (what an object laid
    across must span, criterion(xylo_lay_across)), reaching ``length`` forward from the body's
    front at ``height``, each ending in a ball."""

    mode: ClassVar[str] = "onto_arms"
    section: ClassVar[str] = "arms"

    def build(self, client: int, material: dict) -> None:
        place, receiving = self.receiver.place, self.receiver.receiving
        gap, radius, length = receiving["arm_gap"], receiving.get("rod_diameter", 1.5) / 2, self.spec["length"]
        front = place.front()
        for name, sign in (("arm_left", 1), ("arm_right", -1)):
            root = self.root(sign * (gap / 2 + radius))
            self.bodies[name] = static_cylinder(client, radius, length, root + front * length / 2, front, material)
            self.bodies[name + "_tip"] = static_sphere(client, self.spec["tip_diameter"] / 2, root + front * length)
            self.receiver.rods.append(Rod(name, self.bodies[name], self.bodies[name + "_tip"], root, root + front * length,
                                           self.spec["tip_diameter"] / 2))

    def root(self, aside: float) -> np.ndarray:
        """Where an arm leaves the body's front face, ``aside`` inches to the left of its middle."""
        place = self.receiver.place
        height = self.spec["height"]
        return (place.centre() + place.front() * self.receiver.front_face(height) + place.left() * aside
                + [0, 0, height])

    def target(self) -> np.ndarray:
        return self.receiver.rods_target()

    def delivered(self, world, floor: bool) -> str | None:
        """Resting across both arms (leaning on the body as well still counts), at rest."""
        on = [world.touching([rod.body, rod.tip_body]) for rod in self.receiver.rods]
        if not floor and world.object_speed() < 2 and len(on) >= 2 and all(on):
            return self.expected()
        return None

    def expected(self) -> str:
        return f"resting across {self.receiver.label}'s arms"


@dataclass
class Rods(Capability):
    """End effectors a ring can be looped over: the arms' rods, or one rod of its own."""

    mode: ClassVar[str] = "onto_end_effector"
    section: ClassVar[str] = "rods"

    def build(self, client: int, material: dict) -> None:
        if self.receiver.rods:
            return  # the arms are the rods
        place, receiving = self.receiver.place, self.receiver.receiving
        length, height = self.spec["length"], self.spec["height"]
        root = place.centre() + place.front() * self.receiver.front_face(height) + [0, 0, height]
        tip = root + place.front() * length
        self.bodies["rod"] = static_cylinder(client, receiving["rod_diameter"] / 2, length, (root + tip) / 2, place.front(), material)
        self.bodies["rod_tip"] = static_sphere(client, self.spec["tip_diameter"] / 2, tip)
        self.receiver.rods.append(Rod("rod", self.bodies["rod"], self.bodies["rod_tip"], root, tip, self.spec["tip_diameter"] / 2))

    def target(self) -> np.ndarray:
        return self.receiver.rods_target()

    def delivered(self, world, floor: bool) -> str | None:
        """Looped over a rod: it touches the rod and one of its rings is round it (the rod
        passes through the ring's hole), off the floor; it may still swing."""
        if floor:
            return None
        for rod in self.receiver.rods:
            if world.touching([rod.body, rod.tip_body]) and world.ring_around(rod.root, rod.tip) is not None:
                return self.expected()
        return None

    def expected(self) -> str:
        return f"looped over {self.receiver.label}'s end effector"


#: How far above the object (inches) a human's palm waits that takes no part in a hand-over:
#: above where the palms' rays start (120 in over it).
PARKED_ABOVE = 200.0


@dataclass
class Hands(Capability):
    """Two palms, waiting ``reach`` in front of the body at ``height``, ``gap`` apart: at the
    hand-over one comes under the object's lowest part and the other onto it from above, and
    they close on it — the lower one holds up to ``support`` lbf, the upper one presses with
    ``squeeze`` lbf — before the robot lets go. Nothing joins them to the object: it is held by
    their push and friction, or falls."""

    mode: ClassVar[str] = "into_hands"
    section: ClassVar[str] = "hands"
    drives: dict[str, int] = field(default_factory=dict)
    pinch: np.ndarray | None = None      # the axis the palms close along from two sides, when they do

    def build(self, client: int, material: dict) -> None:
        place, spec = self.receiver.place, self.spec
        shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=metres([s / 2 for s in spec["palm"]]), physicsClientId=client)
        orientation = pb.getQuaternionFromEuler([0, 0, math.radians(place.facing)])
        for name, sign in (("palm_under", 1), ("palm_over", -1)):
            centre = (place.centre() + place.front() * spec["reach"] + place.left() * sign * spec["gap"] / 2
                      + [0, 0, spec["height"]])
            body = pb.createMultiBody(spec["palm_mass"] * KG_PER_POUND, shape, -1, metres(list(centre)), orientation,
                                      physicsClientId=client)
            set_material(client, body, -1, {**material, "friction": 1.0})
            self.drives[name] = pb.createConstraint(body, -1, -1, -1, pb.JOINT_FIXED, [0, 0, 0], [0, 0, 0], metres(list(centre)),
                                                    childFrameOrientation=orientation, physicsClientId=client)
            pb.changeConstraint(self.drives[name], maxForce=newtons(spec["support"]), physicsClientId=client)
            self.bodies[name] = body

    def target(self) -> np.ndarray:
        spec = self.spec
        return self.receiver.place.centre() + self.receiver.place.front() * spec["reach"] + [0, 0, spec["height"]]

    def goal(self, centre: np.ndarray, half_height: float) -> np.ndarray:
        """The human reaches to where the object is held (criterion(human_unbounded_range)): it
        comes at the height it is carried."""
        target = self.target()
        return np.array([target[0], target[1], centre[2]])

    def moving(self) -> list[int]:
        return list(self.bodies.values())

    def _orientation(self) -> list[float]:
        """The palms' orientation: flat, facing up and down, or, for a pinch, turned so they
        face each other along the pinch's axis."""
        place, pinch = self.receiver.place, self.pinch
        roll = math.pi / 2 if pinch is not None and abs(float(pinch @ place.left())) > 0.9 else 0.0
        pitch = math.pi / 2 if pinch is not None and abs(float(pinch @ place.front())) > 0.9 else 0.0
        return pb.getQuaternionFromEuler([roll, pitch, math.radians(place.facing)])

    def _place(self, world, name: str, centre, force: float) -> None:
        body, orientation = self.bodies[name], self._orientation()
        pb.resetBasePositionAndOrientation(body, metres(list(centre)), orientation, physicsClientId=world.client)
        pb.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0], physicsClientId=world.client)
        pb.changeConstraint(self.drives[name], metres(list(centre)), jointChildFrameOrientation=orientation,
                            maxForce=newtons(force), physicsClientId=world.client)

    def receive(self, world) -> None:
        """The palms come to the object where it is held (humans receive anywhere within their
        reach), at its lowest part: one under it and one over it where nothing else is above
        it and rigid with it; where something else is (a hand holding a hung object, or the
        rest of a flexible one), the two close on the part from two sides where nothing is in
        their way (a hand round a dangling object)."""
        spec = self.spec
        self.pinch = None
        low_part = min(world.obj.part_names(), key=lambda part: float(world.part_points(part)[:, 2].min()))
        points = world.part_points(low_part, surface=True)
        centre = (points.min(axis=0) + points.max(axis=0)) / 2
        # a palm pressing from above holds the low part only through what is rigid with it: on
        # a flexible object the rest above it would fold under the palm
        low_bodies = {body for body, _ in world.obj.part_bodies(low_part)}
        # out of the rays' way: high above where they start (under the floor, the floor's
        # half-space would throw a palm up into the scene)
        parked = [centre[0], centre[1], centre[2] + PARKED_ABOVE]
        for name in self.bodies:
            self._place(world, name, parked, spec["support"])
        place = self.receiver.place
        vertical = np.array([0.0, 0.0, 1.0])
        under = None    # where the lower palm comes under the object, if it can
        column = self._column(world, points, centre, place)
        for axis in (vertical, place.left(), place.front()):
            # where a palm coming along ``axis`` (and against it) first meets something
            reach = 120.0 if axis is vertical else spec["max_reach"]
            middle = column if axis is vertical else centre
            starts = [middle - axis * (middle[2] - 0.5), middle + axis * reach] if axis is vertical else \
                [middle - axis * reach, middle + axis * reach]
            hits = pb.rayTestBatch([metres(list(p)) for p in starts], [metres(list(middle))] * 2, physicsClientId=world.client)
            if axis is vertical and hits[0][0] in world.obj.all_bodies():
                under = self._off(hits[0], -axis)
                self._place(world, "palm_under", under, spec["support"])
                if hits[1][0] in low_bodies:
                    self._place(world, "palm_over", self._off(hits[1], axis), spec["support"])
                    return
                continue  # nothing over it: try a pinch from the sides
            slide = self._clear_pinch(world, hits, axis) if all(hit[0] in low_bodies for hit in hits) else None
            if slide is not None:
                self.pinch = axis
                self._place(world, "palm_under", self._off(hits[0], -axis) + slide, spec["support"])
                self._place(world, "palm_over", self._off(hits[1], axis) + slide, spec["support"])
                return
        # no pinch: the lower palm alone, under it (the object rests on it), the other out of the way
        self._place(world, "palm_over", parked, spec["support"])
        self._place(world, "palm_under", under if under is not None else parked, spec["support"])

    @staticmethod
    def _column(world, points: np.ndarray, centre: np.ndarray, place) -> np.ndarray:
        """Where a palm coming up from below takes the object's lowest part: under its middle,
        or, where nothing of it is there (a ring's hole), under its material nearest the middle,
        on the side nearest the receiver (a person takes a ring by its near rim)."""
        off_middle = np.hypot(*(points[:, :2] - centre[:2]).T)
        nearest = points[off_middle <= off_middle.min() + 0.25]
        chosen = nearest[np.argmin(np.hypot(*(nearest[:, :2] - place.centre()[:2]).T))]
        outward = (chosen - centre) * [1, 1, 0] / max(float(np.hypot(*(chosen - centre)[:2])), 1e-9)
        # the middle first, then from the material's edge into it, a tenth of an inch at a time
        columns = [centre] + [np.array([chosen[0], chosen[1], centre[2]]) + outward * step for step in np.arange(1, 21) * 0.1]
        hits = pb.rayTestBatch([metres([c[0], c[1], 0.5]) for c in columns], [metres(list(c)) for c in columns],
                               physicsClientId=world.client)
        return next((c for c, hit in zip(columns, hits) if hit[0] in world.obj.all_bodies()), centre)

    def _clear_pinch(self, world, hits, axis: np.ndarray) -> np.ndarray | None:
        """Where the two palms, pressing the object along ``axis`` where the rays ``hits`` met
        it, overlap nothing but the object: the shift across ``axis`` (inches, world) that clears
        them — none if it can, else the least one, both palms together, that keeps the places
        they press ``pinch_inset`` inside their edges (a person takes what a robot hand holds by
        the parts that stand out of it, the hand beside theirs) — or None where no shift does."""
        self.pinch = axis
        mine = set(self.bodies.values()) | set(world.obj.all_bodies())
        others = [b for b in range(pb.getNumBodies(physicsClientId=world.client))
                  if pb.getBodyUniqueId(b, physicsClientId=world.client) not in mine]
        touching = {name: self._off(hit, outward) - outward * 0.3
                    for name, hit, outward in (("palm_under", hits[0], -axis), ("palm_over", hits[1], axis))}

        def clear(shift: np.ndarray) -> bool:
            for name, centre in touching.items():
                self._place(world, name, centre + shift, self.spec["support"])
                if any(pb.getClosestPoints(self.bodies[name], other, 0.0, physicsClientId=world.client) for other in others):
                    return False
            return True

        found = next((shift for shift in self._shifts(axis) if clear(shift)), None)
        self.pinch = None
        return found

    def _shifts(self, axis: np.ndarray, step: float = 0.25) -> list[np.ndarray]:
        """The shifts across ``axis`` a pinching palm may make, least first: none, then along
        each of its face's two edges both ways, a quarter inch at a time, until the place it
        presses would lie ``pinch_inset`` from its edge."""
        rotation = np.array(pb.getMatrixFromQuaternion(self._orientation())).reshape(3, 3)
        half = np.array(self.spec["palm"]) / 2
        shifts = [np.zeros(3)]
        for column in range(3):
            edge = rotation[:, column]
            if abs(float(edge @ axis)) > 0.5:   # the palm's thickness, along the pinch
                continue
            reach = half[column] - self.spec["pinch_inset"]
            shifts += [edge * sign * amount for amount in np.arange(1, int(reach / step) + 1) * step for sign in (1, -1)]
        return sorted(shifts, key=lambda shift: float(np.linalg.norm(shift)))

    def _off(self, hit, outward: np.ndarray) -> np.ndarray:
        """A palm's centre just off a ray's hit point, on the side ``outward`` points to."""
        return np.array(inches(list(hit[3]))) + outward * (self.spec["palm"][2] / 2 + 0.3)

    def take(self, world) -> list[str]:
        """The palms close on the object: the lower one pushes up, holding at most ``support``
        lbf, the upper one down with ``squeeze`` lbf (or the two press it from the sides with
        ``squeeze`` lbf each); the palms that touch it."""
        spec = self.spec
        orientation = self._orientation()
        if self.pinch is None:
            moves = (("palm_under", np.array([0, 0, 0.35]), spec["support"]), ("palm_over", np.array([0, 0, -1.0]), spec["squeeze"]))
        else:
            moves = (("palm_under", self.pinch * 1.0, spec["squeeze"]), ("palm_over", -self.pinch * 1.0, spec["squeeze"]))
        for name, move, force in moves:
            position = np.array(inches(list(pb.getBasePositionAndOrientation(self.bodies[name], physicsClientId=world.client)[0])))
            pb.changeConstraint(self.drives[name], metres(list(position + move)), jointChildFrameOrientation=orientation,
                                maxForce=newtons(force), physicsClientId=world.client)
        world.step(0.3)
        return [name for name, palm in self.bodies.items() if world.touching([palm])]

    def delivered(self, world, floor: bool) -> str | None:
        """Held at its hands: they touch it, off the floor."""
        if world.touching(list(self.bodies.values())) and not floor:
            return self.expected()
        return None

    def expected(self) -> str:
        return f"held at the {self.receiver.label}'s hands"


@dataclass
class Grasping(Capability):
    """A robot that takes the object with its own hands and grasp repertoire (section 7.3.2):
    its two hands, built as the giver's are (fingers laid flat for a scoop if its palms open
    flat), wait at rest in front of it; the giver brings the object to the hand-over point,
    ``reach`` in front of the receiver at ``height``. sim_check/execute.py then runs the
    receiver's grasp in :attr:`view` — the scene seen as the receiving robot's: its base, its
    hands, its reach H — and the giver lets go once the receiver's contacts bear ``bears`` of the
    object's weight. Delivered when the receiver's hands alone hold it."""

    mode: ClassVar[str] = "to_grasp"
    section: ClassVar[str] = "grasping"
    view: object = None          # the World as the receiving robot's (sim_check.world.World)

    def furnish(self, world) -> None:
        from dataclasses import replace as copy_with

        from .world import manipulator_reach, palms_open_flat   # world.py builds receivers: imported here

        receiver = self.receiver
        front = receiver.place.front()
        base = Place(receiver.place.x, receiver.place.y, math.degrees(math.atan2(front[1], front[0])))
        entry = world.entries[receiver.name]
        self.view = copy_with(world, hands={}, base=next(iter(receiver.body.values()), -1), base_place=base, reach=manipulator_reach(entry),
                              support_bodies=[], hanging=[], receiver=None, blocks={},
                              palms_open_flat=palms_open_flat(entry),
                              manipulator_label=receiver.label)
        for side in ("left", "right"):
            self.view.hands[side] = self.view._new_hand(*self.view.rest_pose(side))
            self.bodies[f"hand_{side}"] = self.view.hands[side].body

    def target(self) -> np.ndarray:
        spec = self.spec
        return self.receiver.place.centre() + self.receiver.place.front() * spec["reach"] + [0, 0, spec["height"]]

    def goal(self, centre: np.ndarray, half_height: float) -> np.ndarray:
        return self.target()

    def hand_bodies(self) -> list[int]:
        return [hand.body for hand in self.view.hands.values()]

    def moving(self) -> list[int]:
        return self.hand_bodies()

    def expected(self) -> str:
        return f"held in {self.receiver.label}'s hands"

    def delivered(self, world, floor: bool) -> str | None:
        """In the receiving robot's hands, off the floor (the giver's are no longer on it:
        :func:`sim_check.execute.verdict` asks that first)."""
        return self.expected() if not floor and world.touching(self.hand_bodies()) else None


#: The capabilities in the order a delivery is judged (resting across arms before hanging on one).
CAPABILITIES = (Cavity, Arms, Rods, Hands, Grasping)


def capabilities_of(entry) -> list[type[Capability]]:
    """The capability classes a receiver's descriptor gives it."""
    data = entry.data
    receiving = data.get("receiving") or {}
    found = []
    if "cavity_opening" in receiving and "cavity_depth" in receiving:
        found.append(Cavity)
    if "arm_gap" in receiving:
        found.append(Arms)
    if "rod_diameter" in receiving:
        found.append(Rods)
    if receiving.get("own_grasp"):
        found.append(Grasping)
    elif data.get("can_manipulate") and (data.get("end_effectors") or {}).get("count"):
        found.append(Hands)
    return found


# --- the receiver ---------------------------------------------------------------------------

@dataclass(frozen=True)
class Rod:
    """A horizontal rod a ring can be looped over: its body, its ball tip, its two ends and the
    tip's radius (inches)."""

    name: str
    body: int
    tip_body: int
    root: np.ndarray
    tip: np.ndarray
    tip_radius: float


@dataclass
class Receiver:
    """A receiver in the simulation: its body, its capabilities and where it stands."""

    name: str
    label: str
    place: Place
    height: float
    receiving: dict
    approach: str                                   # front: it must be approached from the front
    body: dict[str, int] = field(default_factory=dict)
    parts: list[tuple[float, float, float]] = field(default_factory=list)  # the body's (depth, bottom, top)
    capabilities: list[Capability] = field(default_factory=list)
    rods: list["Rod"] = field(default_factory=list)   # the end effectors a ring can hang on (its arms, or a rod)

    @property
    def bodies(self) -> dict[str, int]:
        """Every body of the receiver by name."""
        named = dict(self.body)
        for capability in self.capabilities:
            named.update(capability.bodies)
        return named

    def front(self) -> np.ndarray:
        return self.place.front()

    def front_face(self, height: float) -> float:
        """How far in front of its centre the body's front face is at ``height`` (inches): the
        part at that height, else the highest part below it (0 without a body)."""
        below = [(bottom, depth) for depth, bottom, top in self.parts if bottom <= height]
        at = [depth for depth, bottom, top in self.parts if bottom <= height <= top]
        return (at[0] if at else max(below)[1] if below else 0.0) / 2

    def target(self) -> np.ndarray:
        """Where a delivery to the receiver aims when the strategy names none of its capabilities."""
        return self.capabilities[0].target() if self.capabilities else self.place.centre()

    def rods_target(self) -> np.ndarray:
        """Between the rods, 0.6 of their length out: where a delivery onto them aims."""
        return np.mean([rod.root + (rod.tip - rod.root) * 0.6 for rod in self.rods], axis=0)

    def capability(self, mode) -> Capability | None:
        """The capability a release mode delivers with (None: the receiver has none); a
        hand-over to a robot's own grasp (:class:`engine.answers.HandOver`) is its :class:`Grasping`."""
        name = Grasping.mode if isinstance(mode, HandOver) else mode
        return next((c for c in self.capabilities if c.mode == name), None)

    def receiving_bodies(self) -> list[int]:
        """What takes the object: every capability's bodies."""
        return [body for capability in self.capabilities for body in capability.bodies.values()]

    def body_bodies(self) -> list[int]:
        """The rest of the receiver, which a delivered object must not run into."""
        return list(self.body.values())

    def rigid(self) -> list[int]:
        """Everything but the bodies that move to meet the object (a human's palms)."""
        moving = {body for capability in self.capabilities for body in capability.moving()}
        return [body for body in self.bodies.values() if body not in moving]

    def delivered(self, world, floor: bool) -> tuple[Capability, str] | None:
        """The capability the object is delivered to, and how, from the bodies alone."""
        for capability in self.capabilities:
            detail = capability.delivered(world, floor)
            if detail is not None:
                return capability, detail
        return None


def build_receiver(client: int, entry, spec: dict, defaults: dict, place: Place, material: dict) -> Receiver:
    """The receiver of a descriptor ``entry`` at ``place``: its body (``spec['body']``, parts
    stacked from the floor) and its capabilities, each with ``defaults[section]`` updated by
    ``spec[section]``."""
    data = entry.data
    receiver = Receiver(entry.name, data.get("label", entry.name), place, float(data.get("height", 0)),
                        data.get("receiving") or {}, (data.get("receiving") or {}).get("approach", "any"))
    bottom = 0.0
    for name, part in (spec.get("body") or {}).items():
        (shape, size), = part.items()
        height = size[-1]
        centre = place.centre() + [0, 0, bottom + height / 2]
        if shape == "box":
            receiver.body[name] = static_box(client, size, centre, material, math.radians(place.facing))
            receiver.parts.append((size[0], bottom, bottom + height))
        else:
            receiver.body[name] = static_cylinder(client, size[0], height, centre, [0, 0, 1], material)
            receiver.parts.append((2 * size[0], bottom, bottom + height))
        bottom += height
    for kind in capabilities_of(entry):
        numbers = {**defaults.get(kind.section, {}), **spec.get(kind.section, {})}
        capability = kind(receiver, numbers)
        capability.build(client, material)
        receiver.capabilities.append(capability)
    # judged in a fixed order: resting across arms before hanging on one
    receiver.capabilities.sort(key=lambda c: CAPABILITIES.index(type(c)))
    return receiver
