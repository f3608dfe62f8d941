"""The thesis's calibration experiments (sections 4.10.1-4.10.2) with the contact-only hand of
:mod:`sim_check.hand`, each on a minimal world of its own: a floor, a table or a hanging
support, the object, and one or two hands confined to the safe vertical range H.

Every verdict comes from physics: positions, contacts and their forces. No constraint ever
joins a hand to an object.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from pathlib import Path

import numpy as np

from engine.descriptors import read_yaml
from engine.kb import DEFAULT_KB

from ._pybullet import pb
from .bodies import ObjectModel, Rope, build_object, quaternion_z_to, set_material
from .hand import FINGER_LEFT, FINGER_RIGHT, PALM, Hand, build_hand, confine, orientation_from, vertical_extent
from .motion import HandWorld, angle_between
from .params import load_calibration
from .units import KG_PER_POUND, inches, metres, newtons

#: The shipped knowledge base (the experiments' objects and the thesis's findings).
KB_ROOT = DEFAULT_KB

#: The table's top (kb/descriptors/supports/table.yaml: a 1.5 in top centred at 28.25 in).
TABLE_TOP = 29.0

DOWN = np.array([0.0, 0.0, -1.0])
UP = np.array([0.0, 0.0, 1.0])


@dataclass
class Rig(HandWorld):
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
                                     solverResidualThreshold=sim["residual_threshold"], deterministicOverlappingPairs=1,
                                     physicsClientId=self.client)
        self.floor = pb.createMultiBody(0, pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=self.client),
                                        physicsClientId=self.client)
        set_material(self.client, self.floor, -1, self.physics["materials"]["support"])
        self.supports.append(self.floor)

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
        self.hands.append(hand)
        return hand

    # --- stepping and motions: sim_check.motion.HandWorld -----------------------------------
    def hand_list(self) -> list[Hand]:
        return self.hands

    def after_tick(self) -> None:
        if self.watch is not None:
            self.watch(self)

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


# --- the four balls (section 4.10.2) ----------------------------------------------------------

def thesis(root=None) -> dict:
    """The thesis's calibration experiments and findings (kb/sim/calibration.yaml)."""
    return load_calibration(root or KB_ROOT)


def ball_areas(root=None) -> list[float]:
    """The thesis's four balls: their total surface areas (in^2)."""
    return [ball["area"] for ball in thesis(root)["balls"]]


def ball_diameter(area: float) -> float:
    """A sphere of total surface area ``area`` has diameter sqrt(area / pi) (the reading the
    reasoner's criterion(grasp_capacity) uses: docs/decisions.md)."""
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
        rig.close_fingers([hand])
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
    """Two hands press a foam ball on the table from opposite sides with the press force: the
    U's open towards it with their closing axis vertical, the lower finger's underside 0.15 in
    above the table, so the lower fingertip meets the ball at (or, for the two larger balls,
    just below) its equator. Then both lift 5 in and hold. (Two opposed open U's cannot press
    a ball narrower than their opening between their palms: their fingertips meet first.)"""
    rig = Rig(physics, reach)
    try:
        rig.table()
        radius = diameter / 2
        ball = rig.sphere(diameter, [0, 0, TABLE_TOP + radius + 0.001])
        rig.step(0.2)
        spec = _spec(physics)
        centre = rig.position(ball)
        height = TABLE_TOP + 0.15 + spec.palm_width / 2
        hands = []
        for side in (1, -1):
            normal = np.array([-side, 0.0, 0.0])
            start = np.array([centre[0] + side * (radius + spec.finger_length + spec.palm_thickness / 2 + 1.0), centre[1], height])
            hands.append(rig.hand(start, orientation_from(normal, UP)))
        rig.step(0.2)
        rig.press_pair(hands, [ball], centre)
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


def balls(physics: dict, reach=(3.0, 43.8), hold: float = 1.5, root=None) -> list[dict]:
    """Each of the thesis's four balls taken by one hand and by two: which are held."""
    rows = []
    for area in ball_areas(root):
        diameter = ball_diameter(area)
        rows.append({"area": area, "diameter": round(diameter, 3),
                     "one_hand_held": ball_one_hand(physics, diameter, reach, hold),
                     "two_hands_held": ball_two_hands(physics, diameter, reach, hold)})
    return rows


# --- the adjustable hanging support (section 4.10.2) -----------------------------------------

def descriptor(kind: str, name: str, root: Path = KB_ROOT) -> dict:
    """A descriptor's YAML (kind: objects, supports, agents)."""
    return read_yaml(Path(root) / "descriptors" / kind / f"{name}.yaml")


def safe_range(root: Path = KB_ROOT) -> tuple[float, float]:
    """H from Nexi's descriptor: (low, high) inches above the floor."""
    reach = descriptor("agents", "nexi", root)["reach"]
    return reach["range_start_height"], reach["range_start_height"] + reach["safe_vertical_range"]


def _part(entry: dict, name: str) -> dict:
    return next(part for part in entry["parts"] if part["name"] == name)


@dataclass
class Hung:
    """An object held still by the adjustable support until the grasp has closed."""

    bodies: list[int]
    held: int                      # the rigid body the hands take (the cylinder, the ring)
    support: list[int]             # the support's constraints (removed when it lets go)
    diameter: float                # the member's vertical dimension D (in)
    centre: np.ndarray             # the member's centre where the hands take it (in)
    across: np.ndarray             # horizontal, across the member there (a one-hand U closes along it)

    def let_go(self, rig: Rig) -> None:
        for constraint in self.support:
            pb.removeConstraint(constraint, physicsClientId=rig.client)
        self.support = []


def _hold_still(rig: Rig, body: int) -> int:
    """The support: the body held where it is (a fixed constraint to the world; the hands are
    never joined to anything)."""
    position, orientation = pb.getBasePositionAndOrientation(body, physicsClientId=rig.client)
    constraint = pb.createConstraint(body, -1, -1, -1, pb.JOINT_FIXED, [0, 0, 0], [0, 0, 0], position,
                                     childFrameOrientation=orientation, physicsClientId=rig.client)
    pb.changeConstraint(constraint, maxForce=newtons(1000), physicsClientId=rig.client)
    return constraint


def hang_cylinder(rig: Rig, centre_height: float, root: Path = KB_ROOT) -> Hung:
    """The training cylinder lying flat (its axis horizontal, along x: end-on to the robot,
    which stands on the -x side), its centre at ``centre_height``. A primitive cylinder, so its
    surface normals are exact (the 20-sided hull the scenes use turns them in 18 degree steps,
    which would decide the wedge angles this experiment measures)."""
    part = _part(descriptor("objects", "cylinder", root), "body")
    radius, length = float(part["radius"]), float(part["length"])
    material = rig.physics["materials"][part.get("material", "foam")]
    mass = math.pi * radius ** 2 * length * material["density"] * KG_PER_POUND
    shape = pb.createCollisionShape(pb.GEOM_CYLINDER, radius=metres(radius), height=metres(length), physicsClientId=rig.client)
    centre = np.array([0.0, 0.0, centre_height])
    body = pb.createMultiBody(mass, shape, -1, metres(list(centre)), pb.getQuaternionFromEuler([0, math.pi / 2, 0]),
                              physicsClientId=rig.client)
    set_material(rig.client, body, -1, material)
    return Hung([body], body, [_hold_still(rig, body)], 2 * radius, centre, np.array([0.0, 1.0, 0.0]))


def hang_ring(rig: Rig, centre_height: float, root: Path = KB_ROOT, segments: int = 16) -> Hung:
    """The ring on rope lying flat (ring horizontal) with its centre at ``centre_height``, the
    rope tied to its +x edge and hanging free. The ring is a closed chain of ``segments``
    capsules along its centre circle (each capsule's section is the tube's exact circle; the
    8-sided tube of the scenes' meshes would turn its normals in 45 degree steps); 16, the most
    one PyBullet compound shape takes (more are dropped silently), put its centre line within
    0.1 in of the circle. The rope is sim_check/bodies.py's capsule chain."""
    assert segments <= 16, "a PyBullet compound shape has at most 16 children"
    entry = descriptor("objects", "ring_on_rope", root)
    ring, rope = _part(entry, "ring"), _part(entry, "rope")
    major, minor = float(ring["major_radius"]), float(ring["minor_radius"])
    material = rig.physics["materials"][ring.get("material", "foam")]
    chord = 2 * major * math.sin(math.pi / segments)
    positions, orientations = [], []
    for index in range(segments):
        angle = 2 * math.pi * (index + 0.5) / segments
        positions.append(metres([major * math.cos(angle) * math.cos(math.pi / segments),
                                 major * math.sin(angle) * math.cos(math.pi / segments), 0.0]))
        tangent = np.array([-math.sin(angle), math.cos(angle), 0.0])
        orientations.append(quaternion_z_to(tangent))
    shape = pb.createCollisionShapeArray([pb.GEOM_CAPSULE] * segments, radii=[metres(minor)] * segments,
                                         lengths=[metres(chord)] * segments, collisionFramePositions=positions,
                                         collisionFrameOrientations=orientations, physicsClientId=rig.client)
    mass = 2 * math.pi ** 2 * major * minor ** 2 * material["density"] * KG_PER_POUND
    centre = np.array([0.0, 0.0, centre_height])
    body = pb.createMultiBody(mass, shape, -1, metres(list(centre)), [0, 0, 0, 1], physicsClientId=rig.client)
    set_material(rig.client, body, -1, material)
    support = [_hold_still(rig, body)]
    bodies = [body]
    if rope is not None:
        axis = np.array(rope.get("axis", [1, 0, 0]), float)
        axis /= np.linalg.norm(axis)
        middle = np.array(rope.get("center", [0, 0, 0]), float)
        half = axis * float(rope["length"]) / 2
        tie = middle - half
        # hanging from its tie, slanting outwards just enough to end above the floor
        length = float(rope["length"])
        drop = min(length, centre_height + tie[2] - 0.5)
        end = tie + np.array([math.sqrt(max(length ** 2 - drop ** 2, 0.0)), 0.0, -drop])
        model = ObjectModel("rope", [], [Rope("rope", tie, end, float(rope["radius"]), rope.get("material", "rope"))])
        built = build_object(rig.client, model, centre, rig.physics["materials"], rig.physics["rope"]["link_length"],
                             rig.physics["simulation"]["least_body_mass"])
        chain = built.rope_links["rope"]
        half_link = _capsule_half(float(rope["length"]), rig.physics["rope"]["link_length"])
        # tied to the ring's outer edge: the rope's first capsule's end at its tie
        pb.createConstraint(body, -1, chain[0], -1, pb.JOINT_POINT2POINT, [0, 0, 0], metres(list(tie)),
                            [0, 0, -metres(half_link)], physicsClientId=rig.client)
        for link in chain[:2]:
            pb.setCollisionFilterPair(body, link, -1, -1, 0, physicsClientId=rig.client)
        bodies.extend(chain)
    # the hand takes the tube 30 degrees round from the rope's tie: the rope then hangs beside the
    # hand (0.7 in off the tube's tangent there), not from the far side of the ring, and the
    # palm clears it
    angle = math.radians(30.0)
    radial = np.array([math.cos(angle), math.sin(angle), 0.0])
    # the chain's centre line there (a chord of the circle, up to 0.1 in inside it)
    step = 2 * math.pi / segments
    off_middle = (angle % step) - step / 2
    along = major * math.cos(step / 2) / math.cos(off_middle)
    return Hung(bodies, body, support, 2 * minor, centre + radial * along, radial)


def _capsule_half(length: float, link_length: float) -> float:
    count = max(1, round(length / link_length))
    return length / count / 2


@dataclass
class Trial:
    """One grasp at the hanging support."""

    object: str
    grasp: str
    height: float                # the member's centre (in)
    fraction_in_h: float         # the share of D inside H
    held: bool
    reached: bool                # the hand(s) touched the member before the support let go
    note: str = ""


def fraction_inside(centre: float, diameter: float, reach: tuple[float, float]) -> float:
    """The share of a member's vertical dimension D (centred at ``centre``) inside H."""
    low, high = centre - diameter / 2, centre + diameter / 2
    inside = max(0.0, min(high, reach[1]) - max(low, reach[0]))
    return inside / diameter


def _retract(rig: Rig, hands: list[Hand]) -> None:
    """The retraction off the hanging support: 4 in back towards the robot (-x) and down as
    far as H allows, up to 2 in (the thesis retracts downward off a hanging support)."""
    room = min(vertical_extent(hand.spec, hand.target, hand.orientation)[0] - rig.reach[0] for hand in hands)
    down = max(0.0, min(2.0, room))
    rig.move({hand: (hand.target + [-4.0, 0.0, -down], None) for hand in hands})


def _followed(rig: Rig, body: int, start_body: np.ndarray, hands: list[Hand], start_hands: list[np.ndarray],
              tolerance: float = 1.5) -> bool:
    """The body moved with the hands (within ``tolerance`` inches)."""
    moved = rig.position(body) - start_body
    hand_moved = np.mean([hand.pose()[0] - start for hand, start in zip(hands, start_hands)], axis=0)
    return float(np.linalg.norm(moved - hand_moved)) < tolerance


def _squeezing(hand: Hand, body: int) -> bool:
    """The hand presses ``body`` from the side: its contact force (normals weighted by their
    forces) points within 45 degrees of horizontal (not up under the body, as when it rests on
    the fingers)."""
    total = sum((c.normal * c.normal_force for c in hand.contacts([body])), np.zeros(3))
    norm = float(np.linalg.norm(total))
    return norm > 0 and abs(total[2]) / norm < math.sin(math.radians(45))


def grab_member(rig: Rig, hung: Hung, from_side: str, guard_links=(PALM,)) -> tuple[Hand, bool]:
    """One hand's power grab of a horizontal round member running along y at ``hung.centre``:
    the U comes up from below (``from_side`` "below"), down from above ("above") or in from
    the robot's side ("side"), as close as H allows, and the fingers close on it. The U slides
    on until one of ``guard_links`` meets the member (its palm: a finger brushing a member that
    fits does not stop it; all links for a member that may not fit)."""
    spec = _spec(rig.physics)
    centre, radius = hung.centre, hung.diameter / 2
    depth = radius + 0.1 + spec.palm_thickness / 2          # palm centre to the member's centre
    if from_side == "below":
        normal, across = UP, hung.across
    elif from_side == "above":
        normal, across = DOWN, hung.across
    else:   # from outside the ring, the U's fingers above and below the tube
        normal, across = -hung.across, UP
    orientation = orientation_from(normal, across)
    hand = rig.hand(centre - normal * (depth + 3.0), orientation)
    rig.step(0.1)
    rig.move({hand: (centre - normal * depth, None)}, speed=rig.physics["hands"]["speed"] / 2, guard=[hung.held],
             guard_links=guard_links)
    rig.close_fingers([hand])
    return hand, bool(hand.touching([hung.held]))


def press_member(rig: Rig, hung: Hung, centres: list[np.ndarray], normals: list[np.ndarray], across) -> tuple[list[Hand], bool]:
    """Two hands press a member at ``centres`` along ``normals`` (fingers open, their closing
    axis ``across``), each as close to the member's height as H allows, with the press force."""
    spec = _spec(rig.physics)
    hands = []
    for centre, normal in zip(centres, normals):
        start = np.array(centre, float) - np.array(normal) * (spec.finger_length + spec.palm_thickness / 2 + 1.5)
        hands.append(rig.hand(start, orientation_from(normal, across)))
    rig.step(0.1)
    touching = rig.press_pair(hands, [hung.held], np.mean(centres, axis=0))
    return hands, touching


def reach_trial(physics: dict, obj: str, grasp: str, centre_height: float, reach=None, root: Path = KB_ROOT,
                hold: float = 1.0) -> Trial:
    """One trial at the adjustable hanging support: the object hung flat with its member's
    centre at ``centre_height``; the grasp closes; the support lets go; the hands retract and
    hold for ``hold`` s. ``obj``: "cylinder" or "ring_on_rope"; ``grasp``: "press" (two hands
    on the member's sides), "below", "above", "side" (one hand's U round the ring's tube) or
    "grab" (below or above, whichever side of H's middle the member is)."""
    reach = reach or safe_range(root)
    rig = Rig(physics, reach)
    try:
        if obj == "cylinder":
            hung = hang_cylinder(rig, centre_height, root)
        else:
            hung = hang_ring(rig, centre_height, root)
        rig.step(1.0)                                     # a rope settles
        radius = hung.diameter / 2
        if grasp == "grab":   # the U's open end towards where the member sticks out of H
            grasp = "below" if centre_height > sum(reach) / 2 else "above"
        if grasp == "press":
            if obj == "cylinder":
                centre = hung.centre
                centres = [centre + [0, radius, 0], centre - [0, radius, 0]]
            else:   # the ring's rim at +-y, where its tube runs along x
                ring_centre = rig.position(hung.held)
                major = float(np.linalg.norm((hung.centre - ring_centre)[:2]))
                centres = [ring_centre + [0, major + radius, 0], ring_centre - [0, major + radius, 0]]
            normals = [np.array([0.0, -1.0, 0.0]), np.array([0.0, 1.0, 0.0])]
            # the closing axis vertical: the upper finger's top is the hand's top (and the
            # lower finger's underside its bottom), the hand's extremes meet the member
            hands, reached = press_member(rig, hung, centres, normals, UP)
        else:
            hand, reached = grab_member(rig, hung, grasp)
            hands = [hand]
        start_body = rig.position(hung.held)
        start_hands = [hand.pose()[0] for hand in hands]
        hung.let_go(rig)
        rig.step(0.3)
        _retract(rig, hands)
        rig.step(hold)
        note = ""
        if grasp == "press":
            held = all(hand.touching([hung.held]) for hand in hands)
            if held and not all(_squeezing(hand, hung.held) for hand in hands):
                # the squeeze pushed it up off the fingertips' edges and it came down on top of
                # the fingers: carried like a tray, no longer pressed between the hands
                held, note = False, "rests on the fingers"
        else:   # still gripped by both fingers (it may have turned in the hand: see ring_lever)
            held = hands[0].holds([hung.held])
        held = reached and held and not rig.touching(hung.held, rig.supports)
        if held and not note and not _followed(rig, hung.held, start_body, hands, start_hands):
            note = "turned or slid in the hand"
        return Trial(obj, grasp, centre_height, round(fraction_inside(centre_height, hung.diameter, reach), 4), bool(held),
                     bool(reached), note)
    finally:
        rig.close_world()


# --- Figure 4-20: the training box (section 4.10.1) ------------------------------------------

def _box_on_floor(rig: Rig, root: Path = KB_ROOT) -> tuple[int, np.ndarray]:
    """The training box (24 x 18 x 18 in cardboard) on the floor, its 24 in length along x, its
    front (-y) towards the robot. On the floor its faces lie inside H (3-18 in); on the 29 in
    table its top (47 in) would be above H's 43.8 in and a 5 in lift would take the hands out
    of H. A primitive box (exact faces)."""
    part = _part(descriptor("objects", "box", root), "body")
    size = [float(v) for v in part["size"]]
    material = rig.physics["materials"][part.get("material", "cardboard")]
    mass = size[0] * size[1] * size[2] * material["density"]
    centre = np.array([0.0, 0.0, size[2] / 2 + 0.001])
    body = rig.box(size, centre, part.get("material", "cardboard"), mass=mass)
    return body, np.array(size)


def _pose_in(frame_position, frame_orientation, position, orientation):
    inverse = pb.invertTransform(metres(list(frame_position)), frame_orientation)
    local_position, local_orientation = pb.multiplyTransforms(inverse[0], inverse[1], metres(list(position)), orientation)
    return np.array(inches(list(local_position))), local_orientation


def box_trial(physics: dict, grasp: str, offset: float = 0.0, root: Path = KB_ROOT, hold: float = 1.0,
              trace: dict | None = None) -> int:
    """One Figure 4-20 trial on the box; returns S by the rule of section 4.10.1 measured in
    physics: 0 the pick-up failed (the box is not held clear of the floor after the hold), 1
    held but it moved more than ``training.slip_distance`` or turned more than
    ``training.slip_angle`` in the hands from the grasp to the end of the hold, 2 held steadily.

    ``grasp``: "one_hand" (a hand's fingertips pressed on a side face at the box's centre height
    with the press force, fingers closing, then the lift: Figure 4-20a); "few_contacts" (two
    hands press the side faces at their top edge: only each hand's lower fingertip meets its
    face, over its top 0.5 in: Figure 4-20b); "more_contact" (two hands press the side faces at
    the box's centre height, both fingertips of each hand on its face, 3.1 in apart: Figure
    4-20c). ``offset``: where the hands land along the faces (y, in) off their centres (a
    placement error). Then the hands lift 5 in and retract 4 in towards the robot (minimum-jerk,
    the hands' speed and acceleration) and hold."""
    rig = Rig(physics, safe_range(root))
    try:
        box, size = _box_on_floor(rig, root)
        rig.step(0.3)
        spec = _spec(physics)
        reach_in = spec.finger_length + spec.palm_thickness / 2
        top = size[2]
        if grasp == "few_contacts":
            # the lower finger (its underside 2.05 in below the hand's centre) half over the edge
            height = top + spec.palm_width / 2 - spec.finger_thickness / 2
        else:
            height = size[2] / 2
        sides = (1,) if grasp == "one_hand" else (1, -1)
        hands = []
        for side in sides:
            face = np.array([side * size[0] / 2, offset, height])
            normal = np.array([-side, 0.0, 0.0])
            hands.append(rig.hand(face - normal * (reach_in + 1.5), orientation_from(normal, UP)))
        rig.step(0.1)
        centre = np.array([0.0, offset, height])
        rig.press_pair(hands, [box], centre)
        if grasp == "one_hand":
            rig.close_fingers(hands)
        rig.step(0.3)
        def frame():
            positions = [hand.pose()[0] for hand in hands]
            return np.mean(positions, axis=0), hands[0].pose()[1]
        grasp_pose = _pose_in(*frame(), rig.position(box), rig.orientation(box))
        rig.move({hand: (hand.target + [0.0, 0.0, 5.0], None) for hand in hands})
        rig.move({hand: (hand.target + [0.0, -4.0, 0.0], None) for hand in hands})
        rig.step(hold)
        final_pose = _pose_in(*frame(), rig.position(box), rig.orientation(box))
        lowest = inches(pb.getAABB(box, physicsClientId=rig.client)[0][2])
        held = lowest > 1.0 and all(hand.touching([box]) for hand in hands) and not rig.touching(box, rig.supports)
        moved = float(np.linalg.norm(final_pose[0] - grasp_pose[0]))
        turned = math.degrees(angle_between(final_pose[1], grasp_pose[1]))
        if trace is not None:
            trace.update(held=held, moved=round(moved, 3), turned=round(turned, 2), lowest=round(lowest, 2))
        if not held:
            return 0
        training = physics["training"]
        return 1 if moved > training["slip_distance"] or turned > training["slip_angle"] else 2
    finally:
        rig.close_world()


FIGURE_4_20 = ("one_hand", "few_contacts", "more_contact")


def figure_4_20(physics: dict, root: Path = KB_ROOT) -> list[dict]:
    """Figure 4-20's three grasps of the box, each tried three times (section 4.10: "three
    times"), the hands landing at their aim and one perception error (``noise.hand_position``)
    either side of it along the faces; S is the worst trial's (a maneuver that fails or slips in
    one of three trials has "a high probability of failure")."""
    error = physics["noise"]["hand_position"]
    rows = []
    for grasp in FIGURE_4_20:
        trials = []
        for offset in (0.0, -error, error):
            trace: dict = {}
            score = box_trial(physics, grasp, offset, root, trace=trace)
            trials.append({"offset": offset, "S": score, **trace})
        rows.append({"grasp": grasp, "S": min(t["S"] for t in trials), "trials": trials})
    return rows


#: The grasps tried at the hanging support: the cylinder is two-handed (its 6 in body does not
#: fit a U), the ring on rope is taken by one hand round its tube (from below at H's top, from
#: above at its bottom) or pressed by two hands at opposite sides of its rim.
REACH_GRASPS = {"cylinder": ("press",), "ring_on_rope": ("press", "grab")}


def diameter_of(obj: str, root=None) -> float:
    """The vertical dimension D the thesis gives an object hung flat (kb/sim/calibration.yaml)."""
    return float(thesis(root)["reach"]["objects"][obj])
#: A hung object's lowest point must stay this far above the floor (below, the floor holds it).
FLOOR_CLEARANCE = 0.3


def reach_centre(fraction: float, diameter: float, limit: str, reach: tuple[float, float]) -> float:
    """The member's centre height that puts ``fraction`` of its D inside H at H's ``limit``
    ("top": the member above H's top, or "bottom": below H's bottom)."""
    if limit == "top":
        return reach[1] + diameter / 2 - fraction * diameter
    return reach[0] - diameter / 2 + fraction * diameter


def _reach_trial_once(trials: dict, physics: dict, obj: str, grasp: str, centre: float, H, root: Path) -> Trial:
    """:func:`reach_trial`, run once for each object, grasp and height kept in ``trials`` (a
    trial's physics is deterministic: the reach rows and the limits' bisection share the
    heights they both try)."""
    key = (obj, grasp, round(float(centre), 9), tuple(H))
    if key not in trials:
        trials[key] = reach_trial(physics, obj, grasp, centre, H, root)
    return trials[key]


def reach(physics: dict, root: Path = KB_ROOT, step: float = 1.0, trials: dict | None = None) -> list[dict]:
    """Section 4.10.2's adjustable hanging support: each object hung flat at centre heights
    ``step`` inches apart around H's top and bottom (where the floor allows), each grasp of
    REACH_GRASPS tried there; each row {object, grasp, limit, height, fraction_in_h, held,
    note}. ``trials`` keeps the trials run (:func:`_reach_trial_once`)."""
    H = safe_range(root)
    trials = {} if trials is None else trials
    rows = []
    for obj, grasps in REACH_GRASPS.items():
        diameter = diameter_of(obj, root)
        for grasp in grasps:
            for limit in ("top", "bottom"):
                count = int(round(diameter / step))
                for index in range(count + 1):
                    centre = reach_centre(index * step / diameter, diameter, limit, H)
                    if centre - diameter / 2 < FLOOR_CLEARANCE:
                        continue
                    trial = _reach_trial_once(trials, physics, obj, grasp, centre, H, root)
                    rows.append({"object": obj, "grasp": trial.grasp, "limit": limit, "height": round(centre, 3),
                                 "fraction_in_h": trial.fraction_in_h, "held": trial.held, "note": trial.note})
    return rows


def limiting_fraction(physics: dict, obj: str, grasp: str, limit: str, root: Path = KB_ROOT,
                      tolerance: float = 0.02, trials: dict | None = None) -> float | None:
    """The least share of D inside H at which ``grasp`` holds ``obj`` hung at H's ``limit``
    (bisection, to ``tolerance``, assuming more inside never holds worse). None if it does not
    hold even wholly inside H, or the floor is in the way of the search. ``trials`` keeps the
    trials run (:func:`_reach_trial_once`)."""
    H = safe_range(root)
    diameter = diameter_of(obj, root)
    trials = {} if trials is None else trials

    def holds(fraction: float) -> bool:
        centre = reach_centre(fraction, diameter, limit, H)
        return _reach_trial_once(trials, physics, obj, grasp, centre, H, root).held

    if reach_centre(0.0, diameter, limit, H) - diameter / 2 < FLOOR_CLEARANCE or not holds(1.0):
        return None
    low, high = 0.0, 1.0
    while high - low > tolerance:
        middle = (low + high) / 2
        if holds(middle):
            high = middle
        else:
            low = middle
    return round(high, 3)


# --- one hand: what fits, what turns, what slips, what is carried ----------------------------

def _hold_member(rig: Rig, body: int, member_centre, across, diameter: float, from_side: str) -> Hand:
    hung = Hung([body], body, [_hold_still(rig, body)], diameter, np.array(member_centre, float), np.array(across, float))
    hand, _ = grab_member(rig, hung, from_side)
    hung.let_go(rig)
    return hand


def _ring_body(rig: Rig, major: float, minor: float, centre, material: str = "foam", segments: int = 16, box=None) -> int:
    """A flat ring (axis vertical) of capsules round its centre circle, as in hang_ring; with
    ``box`` = (size, offset, material), a box in the same body (the box with handles: its
    handle turned flat, the box beside it), the body's centre of mass where the masses put it."""
    children = segments + (1 if box else 0)
    assert children <= 16, "a PyBullet compound shape has at most 16 children"
    chord = 2 * major * math.sin(math.pi / segments)
    types, radii, lengths, halves, positions, orientations = [], [], [], [], [], []
    for index in range(segments):
        angle = 2 * math.pi * (index + 0.5) / segments
        types.append(pb.GEOM_CAPSULE)
        radii.append(metres(minor))
        lengths.append(metres(chord))
        halves.append([0, 0, 0])
        positions.append(metres([major * math.cos(angle) * math.cos(math.pi / segments),
                                 major * math.sin(angle) * math.cos(math.pi / segments), 0.0]))
        orientations.append(quaternion_z_to(np.array([-math.sin(angle), math.cos(angle), 0.0])))
    ring_mass = 2 * math.pi ** 2 * major * minor ** 2 * rig.physics["materials"][material]["density"]
    mass, moment = ring_mass, np.zeros(3)
    if box:
        size, offset, box_material = box
        types.append(pb.GEOM_BOX)
        radii.append(0)
        lengths.append(0)
        halves.append(metres([v / 2 for v in size]))
        positions.append(metres(list(offset)))
        orientations.append([0, 0, 0, 1])
        box_mass = size[0] * size[1] * size[2] * rig.physics["materials"][box_material]["density"]
        mass += box_mass
        moment = np.array(offset, float) * box_mass
    com = moment / mass
    # the shapes' frames relative to the centre of mass (the body's frame)
    positions = [list(np.array(p) - metres(list(com))) for p in positions]
    shape = pb.createCollisionShapeArray(types, radii=radii, lengths=lengths, halfExtents=halves, collisionFramePositions=positions,
                                         collisionFrameOrientations=orientations, physicsClientId=rig.client)
    body = pb.createMultiBody(mass * KG_PER_POUND, shape, -1, metres(list(np.array(centre, float) + com)), [0, 0, 0, 1],
                              physicsClientId=rig.client)
    set_material(rig.client, body, -1, rig.physics["materials"][material])
    return body


def _grab_and_hold(rig: Rig, body: int, member, across, diameter: float, from_side: str, hold: float = 1.5,
                   guard_links=(PALM,)) -> dict:
    """The support holds ``body`` still; one hand's U closes on the member at ``member``; the
    support lets go; the hand lifts 2 in and holds. How it went: held (both fingers grip it,
    off every support), and how far it turned and moved in the hand."""
    hung = Hung([body], body, [_hold_still(rig, body)], diameter, np.array(member, float), np.array(across, float))
    hand, reached = grab_member(rig, hung, from_side, guard_links)
    before = _pose_in(*hand.pose(), rig.position(body), rig.orientation(body))
    hung.let_go(rig)
    rig.step(0.3)
    rig.move({hand: (hand.target + [0.0, 0.0, 2.0], None)})
    rig.step(hold)
    after = _pose_in(*hand.pose(), rig.position(body), rig.orientation(body))
    held = reached and hand.holds([body]) and not rig.touching(body, rig.supports)
    return {"held": bool(held), "turned": round(math.degrees(angle_between(before[1], after[1])), 1),
            "moved": round(float(np.linalg.norm(after[0] - before[0])), 2)}


def one_hand(physics: dict, root: Path = KB_ROOT) -> dict:
    """The consequences of the hand the balls fix, each from physics: what one hand's power grab
    holds. The 3 in foam ball (on the table, as the balls) and the 3 in thick half cylinder
    (hung flat, the U from its side across its thickness) do not fit the U; the box with
    handles' 1 in handle tube (alone), the ring on rope's 2 in tube (beside the rope's tie) and
    the 0.5 in rope (hung from its top end, taken at its middle) do."""
    results = {"foam ball 3 in": ball_one_hand(physics, 3.0)}
    reach_ = safe_range(root)
    # the half cylinder, 6 in wide and 3 in thick, flat face down, 18 in long along y
    rig = Rig(physics, reach_)
    try:
        part = _part(descriptor("objects", "half_cylinder", root), "body")
        radius, length = float(part["radius"]), float(part["length"])
        angles = np.linspace(0, math.pi, 48)
        section = [(radius * math.cos(a), radius * math.sin(a)) for a in angles]
        centroid_z = 4 * radius / (3 * math.pi)
        vertices = [metres([x, y, z - centroid_z]) for x, z in section for y in (-length / 2, length / 2)]
        shape = pb.createCollisionShape(pb.GEOM_MESH, vertices=vertices, physicsClientId=rig.client)
        material = rig.physics["materials"][part.get("material", "foam")]
        mass = math.pi * radius ** 2 / 2 * length * material["density"] * KG_PER_POUND
        centre = np.array([0.0, 0.0, 24.0 + centroid_z])
        body = pb.createMultiBody(mass, shape, -1, metres(list(centre)), physicsClientId=rig.client)
        set_material(rig.client, body, -1, material)
        # the U from the -x side at the body's middle, its fingers above and below the 3 in
        # thickness (centred on it): it does not fit, the fingertips meet the rounded edge
        member = np.array([-radius + 0.5, 0.0, 24.0 + radius / 2])
        results["half cylinder 3 in thick"] = _grab_and_hold(rig, body, member, [-1, 0, 0], radius, "side",
                                                             guard_links=(PALM, FINGER_LEFT, FINGER_RIGHT))["held"]
    finally:
        rig.close_world()
    # the box with handles' handle alone: a 4.5 in ring of 1 in foam tube
    handle = _part(descriptor("objects", "box_with_handles", root), "handle_right")
    rig = Rig(physics, reach_)
    try:
        major, minor = float(handle["major_radius"]), float(handle["minor_radius"])
        body = _ring_body(rig, major, minor, [0, 0, 24.0], handle.get("material", "foam"), segments=12)
        step = 2 * math.pi / 12
        along = major * math.cos(step / 2) / math.cos((0.0 % step) - step / 2)
        results["handle tube 1 in"] = _grab_and_hold(rig, body, [along, 0, 24.0], [1, 0, 0], 2 * minor, "below")["held"]
    finally:
        rig.close_world()
    results["ring tube 2 in"] = reach_trial(physics, "ring_on_rope", "below", sum(reach_) / 2 + 5, reach_, root).held
    # the rope: 18 in of 0.5 in rope hanging from its top end
    rig = Rig(physics, reach_)
    try:
        rope = _part(descriptor("objects", "ring_on_rope", root), "rope")
        top = np.array([0.0, 0.0, 40.0])
        model = ObjectModel("rope", [], [Rope("rope", top, top - [0, 0, float(rope["length"])], float(rope["radius"]),
                                                  rope.get("material", "rope"))])
        chain = build_object(rig.client, model, np.zeros(3), rig.physics["materials"], rig.physics["rope"]["link_length"]).rope_links["rope"]
        half = _capsule_half(float(rope["length"]), rig.physics["rope"]["link_length"])
        string = pb.createConstraint(chain[0], -1, -1, -1, pb.JOINT_POINT2POINT, [0, 0, 0], [0, 0, metres(half)],
                                     metres(list(top)), physicsClientId=rig.client)
        rig.step(0.5)
        middle = chain[len(chain) // 2]
        at = rig.position(middle)
        hand = rig.hand(at - [4.0, 0, 0], orientation_from([1, 0, 0], [0, 1, 0]))
        rig.step(0.1)
        spec = _spec(physics)
        rig.move({hand: (at - [spec.palm_thickness / 2 + float(rope["radius"]) + 0.1, 0, 0], None)},
                 speed=physics["hands"]["speed"] / 2, guard=chain, guard_links=[PALM])
        rig.close_fingers([hand])
        pb.removeConstraint(string, physicsClientId=rig.client)
        rig.step(0.3)
        rig.move({hand: (hand.target + [0.0, 0.0, 2.0], None)})
        rig.step(1.5)
        results["rope 0.5 in"] = bool(hand.holds(chain))
    finally:
        rig.close_world()
    return results


def ring_lever(physics: dict, root: Path = KB_ROOT) -> dict:
    """A ring held by one hand at its rim, where its weight has a lever: the ring on rope's ring
    taken opposite the rope's tie (the ring's centre 5 in and the rope 10 in from the grasp),
    and the box with handles taken by a handle turned flat (the box's centre 10.5 in from the
    grasp); and a wide object, the flat plate by a long edge. Does it turn in the hand, and does
    it stay there?"""
    reach_ = safe_range(root)
    results = {}
    rig = Rig(physics, reach_)
    try:
        hung = hang_ring(rig, 24.0, root)
        rig.step(1.0)
        ring_centre = rig.position(hung.held)
        radial = np.array([-1.0, 0.0, 0.0])
        step = 2 * math.pi / 16
        along = 5.0 * math.cos(step / 2) / math.cos((math.pi % step) - step / 2)
        results["ring on rope, opposite its rope"] = _grab_and_hold(rig, hung.held, ring_centre + radial * along, radial, 2.0, "below")
    finally:
        rig.close_world()
    rig = Rig(physics, reach_)
    try:
        entry = descriptor("objects", "box_with_handles", root)
        box, handle = _part(entry, "body"), _part(entry, "handle_right")
        major, minor = float(handle["major_radius"]), float(handle["minor_radius"])
        size = [float(v) for v in box["size"]]
        # the handle flat (its ring horizontal), the box beside it on -x, joined as one body
        offset = [-(float(handle["center"][0])), 0.0, 0.0]
        body = _ring_body(rig, major, minor, [0, 0, 24.0], handle.get("material", "foam"), segments=12,
                          box=(size, offset, box.get("material", "cardboard")))
        step = 2 * math.pi / 12
        along = major * math.cos(step / 2) / math.cos((0.0 % step) - step / 2)
        results["box with handles, by a handle"] = _grab_and_hold(rig, body, [along, 0, 24.0], [1, 0, 0], 2 * minor, "below")
    finally:
        rig.close_world()
    # a wide object: the flat plate (30 x 18 x 0.25 in cardboard) by the middle of a long edge,
    # the U's fingers above and below it (its centre of mass 9 in out)
    rig = Rig(physics, reach_)
    try:
        part = _part(descriptor("objects", "flat_plate", root), "plate")
        length, width, thickness = (float(v) for v in part["size"])
        material = part.get("material", "cardboard")
        size = [width, length, thickness]
        body = rig.box(size, [0, 0, 24.0], material, mass=width * length * thickness * physics["materials"][material]["density"])
        results["flat plate, by a long edge"] = _grab_and_hold(rig, body, [-width / 2 + 0.5, 0, 24.0], [-1, 0, 0], thickness, "side",
                                                               guard_links=(PALM, FINGER_LEFT, FINGER_RIGHT))
    finally:
        rig.close_world()
    return results


def carry(physics: dict, root: Path = KB_ROOT, distance: float = 40.0, speed: float = 12.0, lower: float = 10.0) -> dict:
    """An object held by one hand carried ``distance`` inches sideways at ``speed`` in/s
    (minimum-jerk, the hands' acceleration) and lowered ``lower`` inches: ball 2 (1.92 in,
    taken from the table) and the ring on rope (by its tube beside the rope's tie). Held
    throughout: both fingers grip it at every step; slip: how far it moved in the hand."""
    results = {}
    for name in ("ball 2", "ring on rope"):
        rig = Rig(physics, safe_range(root))
        try:
            if name == "ball 2":
                rig.table()
                diameter = ball_diameter(ball_areas(root)[1])
                body = rig.sphere(diameter, [0, 0, TABLE_TOP + diameter / 2 + 0.001])
                rig.step(0.2)
                spec = _spec(physics)
                goal = np.array([0.0, 0.0, TABLE_TOP + 0.15 + spec.palm_thickness / 2 + spec.finger_length])
                hand = rig.hand(goal + [0, 0, 3.0], orientation_from(DOWN, [1, 0, 0]))
                rig.step(0.2)
                rig.move({hand: (goal, None)}, guard=[body])
                rig.close_fingers([hand])
                rig.move({hand: (hand.target + [0, 0, 5.0], None)})
            else:
                hung = hang_ring(rig, 30.0, root)
                rig.step(1.0)
                body = hung.held
                hand, _ = grab_member(rig, hung, "below")
                hung.let_go(rig)
                rig.step(0.3)
                rig.move({hand: (hand.target + [0, 0, -2.0], None)})
            rig.step(0.5)
            start = _pose_in(*hand.pose(), rig.position(body), rig.orientation(body))
            lost = []
            rig.watch = lambda r: lost.append(r.time) if not hand.holds([body]) else None
            rig.move({hand: (hand.target + [0.0, distance, 0.0], None)}, speed=speed)
            rig.move({hand: (hand.target + [0.0, 0.0, -lower], None)}, speed=speed)
            rig.step(1.0)
            rig.watch = None
            end = _pose_in(*hand.pose(), rig.position(body), rig.orientation(body))
            results[name] = {"held_throughout": not lost, "held_at_end": bool(hand.holds([body])),
                             "moved": round(float(np.linalg.norm(end[0] - start[0])), 2),
                             "turned": round(math.degrees(angle_between(end[1], start[1])), 1)}
        finally:
            rig.close_world()
    return results


# --- all three, beside the thesis (manip simcheck --calibrate) ---------------------------------

#: The reach trials whose limit is compared with the thesis's 31 %: the presses, at H's top and
#: bottom where the floor allows (the one-hand grab is reported beside them).
REACH_LIMITS = (("cylinder", "press", "top"), ("ring_on_rope", "press", "top"), ("ring_on_rope", "press", "bottom"))


def calibrate(physics: dict, root: Path = KB_ROOT, progress=None) -> dict:
    """The calibration experiments in physics beside the thesis's findings: the balls, the
    adjustable hanging support (each height's trial, and the limiting share of D inside H for
    each press) and Figure 4-20's box. ``progress(done, total, what)`` is told of each."""
    found = thesis(root)
    H = safe_range(root)
    steps = ["balls", "reach", *(f"limit: {obj} {limit}" for obj, _, limit in REACH_LIMITS), "figure 4-20"]
    done = []

    def tell(what):
        done.append(what)
        if progress:
            progress(len(done), len(steps), what)

    ball_rows = balls(physics, H, root=root)
    for row, expected in zip(ball_rows, found["balls"]):
        row["thesis_hands"] = expected["hands"]
        row["agrees"] = row["one_hand_held"] == (expected["hands"] == 1) and row["two_hands_held"]
    tell("balls")
    trials: dict = {}   # the heights the reach rows and the limits both try are run once
    reach_rows = reach(physics, root, trials=trials)
    tell("reach")
    low, high = found["reach"]["fraction"] - found["reach"]["tolerance"], found["reach"]["fraction"] + found["reach"]["tolerance"]
    limits = []
    for obj, grasp, limit in REACH_LIMITS:
        fraction = limiting_fraction(physics, obj, grasp, limit, root, trials=trials)
        limits.append({"object": obj, "grasp": grasp, "limit": limit, "D": diameter_of(obj, root), "fraction_in_h": fraction,
                       "thesis": found["reach"]["fraction"], "agrees": fraction is not None and low <= fraction <= high})
        tell(f"limit: {obj} {limit}")
    box_rows = figure_4_20(physics, root)
    for row in box_rows:
        row["thesis_S"] = found["figure_4_20"][row["grasp"]]
        row["agrees"] = row["S"] == row["thesis_S"]
    tell("figure 4-20")
    rows = ball_rows + limits + box_rows
    return {"balls": ball_rows, "reach": reach_rows, "reach_limits": limits, "figure_4_20": box_rows,
            "safe_range": list(H), "agrees": all(row["agrees"] for row in rows)}


def draw_balls(rows: list[dict], path: Path) -> None:
    """The ball experiment as one figure: each ball's diameter (its area beneath), held by one
    hand and by two in physics, and the thesis's verdict beside."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    figure = Figure(figsize=(7.0, 3.6), dpi=100)
    FigureCanvasAgg(figure)
    axes = figure.add_subplot(1, 1, 1)
    diameters = [row["diameter"] for row in rows]
    for y, key in ((1.0, "one_hand_held"), (0.0, "two_hands_held")):
        for x, row in zip(diameters, rows):
            held = row[key]
            axes.scatter([x], [y], s=900 * (x / max(diameters)) ** 2, color="#2e9e4f" if held else "white",
                         edgecolor="#2e9e4f" if held else "firebrick", linewidth=2, zorder=3)
            axes.annotate("held" if held else "not held", (x, y), xytext=(0, -26), textcoords="offset points",
                          ha="center", fontsize=8, color="black" if held else "firebrick")
    for x, row in zip(diameters, rows):
        axes.annotate(f"thesis: {row['thesis_hands']} hand{'s' if row['thesis_hands'] > 1 else ''}", (x, 1.45),
                      ha="center", fontsize=8, color="#1f4e9a")
    axes.set_yticks([1.0, 0.0], ["one hand", "two hands"])
    axes.set_xticks(diameters, [f"{row['diameter']:.2f} in\n({row['area']:g} in²)" for row in rows], fontsize=8)
    axes.set_ylim(-0.6, 2.2)
    axes.set_xlim(min(diameters) - 0.35, max(diameters) + 0.35)
    axes.set_xlabel("ball diameter (total surface area), foam, on the table", fontsize=9)
    axes.set_title("Section 4.10.2's balls in physics: held by one hand, by two (green), and the thesis", fontsize=10)
    axes.legend(handles=[Line2D([], [], marker="o", linestyle="", markerfacecolor="#2e9e4f", markeredgecolor="#2e9e4f",
                                label="held in simulation"),
                         Line2D([], [], marker="o", linestyle="", markerfacecolor="white", markeredgecolor="firebrick",
                                label="not held")], loc="upper left", fontsize=8, ncol=2)
    figure.tight_layout()
    figure.savefig(path)


def draw_reach(rows: list[dict], limits: list[dict], thesis_fraction: float, path: Path) -> None:
    """The hanging-support trials: each height's share of D inside H and whether it held, one
    row per object, grasp and limit of H, the thesis's 31 % drawn across."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    series = sorted({(row["object"], row["grasp"], row["limit"]) for row in rows})
    figure = Figure(figsize=(7.0, 0.9 + 0.55 * len(series)), dpi=100)
    FigureCanvasAgg(figure)
    axes = figure.add_subplot(1, 1, 1)
    for y, key in enumerate(series):
        points = [row for row in rows if (row["object"], row["grasp"], row["limit"]) == key]
        axes.scatter([100 * row["fraction_in_h"] for row in points], [y] * len(points), s=60,
                     c=["#2e9e4f" if row["held"] else "white" for row in points],
                     edgecolors=["#2e9e4f" if row["held"] else "firebrick" for row in points], zorder=3)
        limit = next((l["fraction_in_h"] for l in limits if (l["object"], l["grasp"], l["limit"]) == key), None)
        if limit is not None:
            axes.plot([100 * limit], [y], marker="|", markersize=16, color="black")
    axes.axvline(100 * thesis_fraction, color="#1f4e9a", linestyle="--", label=f"thesis: {100 * thesis_fraction:.0f} %")
    axes.set_yticks(range(len(series)), [f"{o.replace('_', ' ')}, {g}, H's {l}" for o, g, l in series], fontsize=8)
    axes.set_xlabel("share of D inside H (%): green held, white not; | the limit found by bisection", fontsize=9)
    axes.set_xlim(-5, 105)
    axes.legend(loc="lower right", fontsize=8)
    figure.tight_layout()
    figure.savefig(path)
