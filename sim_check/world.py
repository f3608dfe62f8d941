"""A simulated scene (PyBullet DIRECT mode): floor, the scene's support, its receiver, the
object on or hanging from the support, and a simplified Nexi — a mobile base and two U-shaped
hands driven by force-limited constraints, confined to the safe range H.

Positions are inches and degrees in this module's interface; PyBullet gets metres through
:mod:`sim_check.units`. The world frame: x and y on the floor, z up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ._pybullet import pb
from .bodies import BuiltObject, Piece, Place, _multibody, build_object, object_model, set_material, static_cylinder, turned
from .receivers import Receiver, build_receiver
from .units import KG_PER_POUND, inches, metres, newtons

#: A descriptor's front is its -y side: turned by a place's facing plus this, it faces that way
#: (the room's convention, kb/descriptors/room/lab.yaml).
FRONT_TURN = 90.0


@dataclass
class Hand:
    """One of Nexi's hands and the constraint that drives it."""

    side: str
    body: int
    drive: int
    position: np.ndarray
    orientation: list[float]
    grip: int | None = None            # the constraint of a closed power grab
    force: float | None = None         # lbf the drive may exert; None: the full drive force


@dataclass
class World:
    """A simulated scene and its bodies."""

    client: int
    physics: dict
    reach: tuple[float, float]         # the safe vertical range H (inches, low and high)
    floor: int
    support: str
    support_bodies: list[int]
    obj: BuiltObject
    receiver: Receiver
    base: int
    base_place: Place
    hands: dict[str, Hand]
    hanging: list[int] = field(default_factory=list)   # the clips an object hangs by
    hung_load: float = 0.0                             # N the clips bear when nothing but gravity pulls
    directions: dict[str, str] = field(default_factory=dict)  # each maneuver's direction (kb/observations)
    time: float = 0.0                                  # simulated seconds stepped
    unstable: str | None = None

    # --- stepping ---------------------------------------------------------------------------
    def step(self, seconds: float) -> None:
        """Advance the physics; watch for an unstable simulation (bodies flying off, NaN)."""
        dt = self.physics["simulation"]["timestep"]
        for _ in range(max(1, round(seconds / dt))):
            self._tick()
        self.time += seconds
        self._check_stable()

    def _tick(self) -> None:
        """One time step, and the hanging support's clip lets go if pulled down hard enough."""
        pb.stepSimulation(physicsClientId=self.client)
        if self.hanging and self.clip_pull() > newtons(self.physics["hanging_support"]["release_force"]):
            self.unhook()

    def clip_pull(self) -> float:
        """How much harder than gravity alone the object pulls down on its clips (N)."""
        return -sum(pb.getConstraintState(c, physicsClientId=self.client)[2] for c in self.hanging) - self.hung_load

    def settle(self) -> None:
        """Step until the object has come to rest (``rest_speed``), at least ``settle_time``
        and at most ``max_settle_time`` simulated seconds."""
        sim = self.physics["simulation"]
        self.step(sim["settle_time"])
        waited = sim["settle_time"]
        while waited < sim["max_settle_time"] and self.unstable is None and self.object_speed() > sim["rest_speed"]:
            self.step(0.25)
            waited += 0.25

    def _check_stable(self) -> None:
        limit = metres(self.physics["simulation"]["unstable_speed"])
        for body in self.obj.all_bodies():
            position, _ = pb.getBasePositionAndOrientation(body, physicsClientId=self.client)
            velocity, _ = pb.getBaseVelocity(body, physicsClientId=self.client)
            if not all(math.isfinite(v) for v in (*position, *velocity)):
                self.unstable = "a pose or velocity became NaN"
            elif float(np.linalg.norm(velocity)) > limit or abs(position[2]) > 50:
                self.unstable = f"a body moved at {inches(float(np.linalg.norm(velocity))):.0f} in/s (flew off)"

    # --- the object ---------------------------------------------------------------------------
    def object_position(self) -> np.ndarray:
        """The object's centre of mass (inches)."""
        total, weighted = 0.0, np.zeros(3)
        for body in self.obj.all_bodies():
            mass = pb.getDynamicsInfo(body, -1, physicsClientId=self.client)[0] or 1e-6
            position, _ = pb.getBasePositionAndOrientation(body, physicsClientId=self.client)
            total += mass
            weighted += mass * np.array(inches(list(position)))
        return weighted / total

    def move_object(self, offset) -> None:
        """Move every body of the object by ``offset`` (inches), at rest."""
        for body in self.obj.all_bodies():
            position, orientation = pb.getBasePositionAndOrientation(body, physicsClientId=self.client)
            pb.resetBasePositionAndOrientation(body, metres(list(np.array(inches(list(position))) + offset)), orientation,
                                               physicsClientId=self.client)
            pb.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0], physicsClientId=self.client)

    def object_rotation(self) -> np.ndarray:
        """The rotation matrix of the object's first body."""
        _, orientation = pb.getBasePositionAndOrientation(self.obj.all_bodies()[0], physicsClientId=self.client)
        return np.array(pb.getMatrixFromQuaternion(orientation)).reshape(3, 3)

    def tipped_since(self, rotation: np.ndarray) -> float:
        """How far (degrees) the object has tipped since it had ``rotation``: the angle the
        vertical turned through (turning about the vertical is not tipping)."""
        up = (self.object_rotation() @ rotation.T)[:, 2]
        return math.degrees(math.acos(max(-1.0, min(1.0, float(up[2])))))

    def object_speed(self) -> float:
        """The fastest of the object's bodies (in/s)."""
        return max(inches(float(np.linalg.norm(pb.getBaseVelocity(b, physicsClientId=self.client)[0])))
                   for b in self.obj.all_bodies())

    def object_points(self, surface: bool = False) -> np.ndarray:
        """The object's vertices (rope capsule centres included) where they are now (inches);
        with ``surface``, points all over its rigid pieces' surfaces."""
        return np.vstack([self.part_points(part, surface) for part in self.obj.part_names()])

    def link_pose(self, body: int, link: int) -> tuple[np.ndarray, list[float]]:
        if link < 0:
            position, orientation = pb.getBasePositionAndOrientation(body, physicsClientId=self.client)
        else:
            state = pb.getLinkState(body, link, physicsClientId=self.client)
            position, orientation = state[0], state[1]
        return np.array(inches(list(position))), orientation

    def part_points(self, part: str, surface: bool = False) -> np.ndarray:
        """Where a part's vertices (a rope's capsule centres) are now (inches); with
        ``surface``, points all over its rigid pieces' surfaces."""
        points = []
        for body, pieces in self.obj.pieces.items():
            for link, piece in pieces:
                if piece.part == part:
                    position, orientation = self.link_pose(body, link)
                    rotation = np.array(pb.getMatrixFromQuaternion(orientation)).reshape(3, 3)
                    points.append(((piece.surface() if surface else piece.vertices) - piece.centroid) @ rotation.T + position)
        for body in self.obj.rope_links.get(part, []):
            points.append(np.array([inches(list(pb.getBasePositionAndOrientation(body, physicsClientId=self.client)[0]))]))
        return np.vstack(points) if points else np.zeros((0, 3))

    def touching(self, bodies: list[int]) -> bool:
        """Whether any of the object's bodies touches any of ``bodies``."""
        return any(pb.getContactPoints(a, b, physicsClientId=self.client)
                   for a in self.obj.all_bodies() for b in bodies)

    def clearance(self, bodies: list[int], within: float = 6.0) -> float:
        """The least distance (inches) between the object and ``bodies``, up to ``within``."""
        gaps = [point[8] for a in self.obj.all_bodies() for b in bodies
                for point in pb.getClosestPoints(a, b, metres(within), physicsClientId=self.client)]
        return inches(min(gaps)) if gaps else within

    def touching_parts(self, bodies: list[int], margin: float = 0.0) -> set[str]:
        """The object's parts that touch any of ``bodies`` (or come within ``margin`` inches)."""
        def near(a: int, b: int):
            if margin:
                return pb.getClosestPoints(a, b, metres(margin), physicsClientId=self.client)
            return pb.getContactPoints(a, b, physicsClientId=self.client)

        parts = set()
        for body, pieces in self.obj.pieces.items():
            links = {link: piece.part for link, piece in pieces}
            for other in bodies:
                for contact in near(body, other):
                    parts.add(links.get(contact[3], links[-1]))
        for part, chain in self.obj.rope_links.items():
            if any(near(b, other) for b in chain for other in bodies):
                parts.add(part)
        return parts

    # --- the hands ----------------------------------------------------------------------------
    def move_hands(self, goals: dict[str, tuple[np.ndarray, list[float]]], speed: float | None = None) -> bool:
        """Drive hands to goal poses at the hands' speed; False if a goal lies outside the
        safe range H or the arms' reach (the hand stops at the limit)."""
        speed = speed or self.physics["hands"]["speed"]
        reachable = True
        clipped = {}
        for side, (position, orientation) in goals.items():
            limited = self._within_reach(np.array(position, float), side)
            reachable &= bool(np.allclose(limited, position, atol=1e-6))
            clipped[side] = (limited, orientation)
        distance = max(float(np.linalg.norm(p - self.hands[s].position)) for s, (p, _) in clipped.items())
        steps = max(1, int(distance / speed / self.physics["simulation"]["timestep"]))
        starts = {side: self.hands[side].position.copy() for side in clipped}
        for index in range(1, steps + 1):
            share = index / steps
            for side, (position, orientation) in clipped.items():
                self._drive(side, starts[side] + (position - starts[side]) * share, orientation)
            self._tick()
        self.time += steps * self.physics["simulation"]["timestep"]
        self._check_stable()
        return reachable

    def _drive(self, side: str, position: np.ndarray, orientation: list[float]) -> None:
        hand = self.hands[side]
        hand.position, hand.orientation = np.array(position, float), list(orientation)
        pb.changeConstraint(hand.drive, metres(list(hand.position)), jointChildFrameOrientation=hand.orientation,
                            maxForce=newtons(hand.force or self.physics["hands"]["drive_force"]), physicsClientId=self.client)

    def support_points(self) -> np.ndarray:
        """The corners of the support's parts' bounding boxes (inches; none on a hanging support)."""
        corners = []
        for body in self.support_bodies:
            low, high = (np.array(inches(list(v))) for v in pb.getAABB(body, physicsClientId=self.client))
            corners.extend([[x, y, z] for x in (low[0], high[0]) for y in (low[1], high[1]) for z in (low[2], high[2])])
        return np.array(corners) if corners else np.zeros((0, 3))

    def maneuver_direction(self, maneuver: str) -> str | None:
        """The direction a repertoire maneuver moves the hands in (the pilot study's observations)."""
        return self.directions.get(maneuver)

    def hand_position(self, side: str) -> np.ndarray:
        """Where a hand actually is (inches); ``Hand.position`` is where it is driven to."""
        return body_position(self.client, self.hands[side].body)

    def press(self, sides: list[str]) -> None:
        """From now on the hands push no harder than the press force: palms squeezing an object
        between them hold it by friction, not by crushing it."""
        for side in sides:
            self.hands[side].force = self.physics["hands"]["press_force"]

    def reachable(self, side: str, position) -> bool:
        """Whether a hand can reach ``position`` (inches): inside H and the arm's reach."""
        return bool(np.allclose(self._within_reach(np.array(position, float), side), position, atol=1e-6))

    def _within_reach(self, position: np.ndarray, side: str) -> np.ndarray:
        low, high = self.reach
        limited = position.copy()
        limited[2] = min(max(limited[2], low), high)
        shoulder = self.shoulder(side)
        horizontal = limited[:2] - shoulder[:2]
        reach = self.physics["hands"]["reach"]
        if np.linalg.norm(horizontal) > reach:
            limited[:2] = shoulder[:2] + horizontal / np.linalg.norm(horizontal) * reach
        return limited

    def shoulder(self, side: str) -> np.ndarray:
        """A shoulder's position (inches): at the base, half the shoulder width to its side."""
        robot = self.physics["robot"]
        heading = math.radians(self.base_place.facing)
        left = np.array([-math.sin(heading), math.cos(heading)])
        offset = left * robot["shoulder_width"] / 2 * (1 if side == "left" else -1)
        return np.array([self.base_place.x + offset[0], self.base_place.y + offset[1], robot["shoulder_height"]])

    def rest_pose(self, side: str) -> tuple[np.ndarray, list[float]]:
        """A hand at rest: in front of its shoulder, palm facing the other hand."""
        heading = math.radians(self.base_place.facing)
        forward = np.array([math.cos(heading), math.sin(heading), 0.0])
        position = self.shoulder(side) + forward * 8 - np.array([0, 0, 6])
        inward = (self.shoulder("right" if side == "left" else "left") - self.shoulder(side))
        return position, palm_facing(inward)

    def grip(self, side: str, part: str) -> bool:
        """Close a power grab on a part within the hand's fingers: a constraint that holds up to
        the grip force. False when no piece of the part is within the hand."""
        hand = self.hands[side]
        reach = self.physics["hands"]["finger_length"] + self.physics["hands"]["palm"][2]
        best = None
        for body, link in self.obj.part_bodies(part):
            for contact in pb.getClosestPoints(hand.body, body, metres(reach), -1, link, physicsClientId=self.client):
                if best is None or contact[8] < best[0]:
                    best = (contact[8], body, link)
        if best is None or not self.fits_between_fingers(side, part):
            return False
        _, body, link = best
        hand.grip = self.fasten(hand.body, body, link, self.physics["hands"]["grip_force"])
        return True

    def fits_between_fingers(self, side: str, part: str) -> bool:
        """Whether the part, where it lies in the U's channel, is no wider than the gap between
        the fingers (a ball or a box face is not gripped just because the palm touches it)."""
        if part in self.obj.rope_links:
            return True  # a rope near the fingers is drawn in as they close: it always fits
        hands = self.physics["hands"]
        hand = self.hands[side]
        rotation = np.array(pb.getMatrixFromQuaternion(hand.orientation)).reshape(3, 3)
        local = (self.part_points(part, surface=True) - hand.position) @ rotation  # x: palm normal, y: across the fingers
        palm_face = hands["palm"][2] / 2
        in_channel = local[(local[:, 0] > palm_face - 0.5) & (local[:, 0] < palm_face + hands["finger_length"])
                           & (np.abs(local[:, 2]) < hands["palm"][1] / 2)]
        gap = hands["palm"][0] - 2 * hands["finger_thickness"]
        return len(in_channel) > 0 and float(np.ptp(in_channel[:, 1])) <= gap + 0.2

    def fasten(self, holder: int, body: int, link: int, force: float) -> int:
        """Hold ``body`` (``link``) where it is relative to ``holder``: a fixed constraint that
        gives way beyond ``force`` (lbf). Returns the constraint."""
        holder_pos, holder_orn = pb.getBasePositionAndOrientation(holder, physicsClientId=self.client)
        if link < 0:
            obj_pos, obj_orn = pb.getBasePositionAndOrientation(body, physicsClientId=self.client)
        else:
            state = pb.getLinkState(body, link, physicsClientId=self.client)
            obj_pos, obj_orn = state[0], state[1]
        inverse_pos, inverse_orn = pb.invertTransform(holder_pos, holder_orn)
        local_pos, local_orn = pb.multiplyTransforms(inverse_pos, inverse_orn, obj_pos, obj_orn)
        constraint = pb.createConstraint(holder, -1, body, link, pb.JOINT_FIXED, [0, 0, 0], local_pos, [0, 0, 0],
                                         parentFrameOrientation=local_orn, physicsClientId=self.client)
        pb.changeConstraint(constraint, maxForce=newtons(force), physicsClientId=self.client)
        return constraint

    def open_hand(self, side: str) -> None:
        """Open a closed grab, or stop pressing."""
        hand = self.hands[side]
        hand.force = None
        if hand.grip is not None:
            pb.removeConstraint(hand.grip, physicsClientId=self.client)
            hand.grip = None

    def robot_hands(self) -> list[int]:
        """The bodies of the robot's hands."""
        return [h.body for h in self.hands.values()]

    def robot_bodies(self) -> list[int]:
        return [self.base] + [h.body for h in self.hands.values()]

    def unhook(self) -> None:
        """The hanging support lets go of the object."""
        for constraint in self.hanging:
            pb.removeConstraint(constraint, physicsClientId=self.client)
        self.hanging = []

    def close(self) -> None:
        pb.disconnect(self.client)


def body_position(client: int, body: int) -> np.ndarray:
    """Where a body's centre of mass is (inches)."""
    return np.array(inches(list(pb.getBasePositionAndOrientation(body, physicsClientId=client)[0])))


def palm_facing(direction) -> list[float]:
    """The hand orientation whose palm normal (local +x) points along ``direction`` (horizontal)."""
    direction = np.array(direction, float)
    yaw = math.atan2(direction[1], direction[0])
    return list(pb.getQuaternionFromEuler([0, 0, yaw]))


# --- building -------------------------------------------------------------------------------

def _support_bodies(client: int, entry, place: Place, geometry_params: dict, materials: dict) -> tuple[list[int], float]:
    """The support's parts as static bodies at its place, and the height of its top (inches)."""
    static = {**materials, "support": {**materials["support"], "density": 0}}  # supports never move
    bodies, top = [], 0.0
    for name, vertices in support_parts(entry, place, geometry_params):
        bodies.append(_multibody(client, [Piece(name, "support", vertices)], np.zeros(3), static))
        top = max(top, float(vertices[:, 2].max()))
    return bodies, top


def support_parts(entry, place: Place, geometry_params: dict) -> list[tuple[str, np.ndarray]]:
    """Each part of a support descriptor and its vertices where the support stands (inches)."""
    from engine.geometry import build_part_mesh

    yaw = math.radians(place.facing + FRONT_TURN)
    rotation = np.array([[math.cos(yaw), -math.sin(yaw), 0], [math.sin(yaw), math.cos(yaw), 0], [0, 0, 1]])
    return [(part["name"], build_part_mesh(part, geometry_params).vertices @ rotation.T + [place.x, place.y, 0])
            for part in entry.data.get("parts") or []]


def build_world(kb, physics: dict, scene, object_place: Place, receiver_place: Place, base_place: Place) -> World:
    """Build a scene: ``scene`` has object, orientation, support and receiver (names)."""
    client = pb.connect(pb.DIRECT)
    sim = physics["simulation"]
    pb.setGravity(0, 0, -9.81, physicsClientId=client)
    pb.setPhysicsEngineParameter(fixedTimeStep=sim["timestep"], numSolverIterations=sim["solver_iterations"],
                                 deterministicOverlappingPairs=1, physicsClientId=client)
    materials = physics["materials"]
    floor = pb.createMultiBody(0, pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=client), physicsClientId=client)
    set_material(client, floor, -1, materials["support"])
    geometry = {**kb.parameters["geometry"], **physics["meshes"]}
    entries = {e.name: e for e in (*kb.descriptors.objects, *kb.descriptors.supports, *kb.descriptors.agents)}
    support = entries[scene.support]
    hanging = support.data.get("type") == "hanging"
    support_bodies, top = ([], 0.0) if hanging else _support_bodies(client, support, object_place, geometry, materials)

    model = turned(object_model(entries[scene.object], scene.orientation, geometry), object_place.facing + FRONT_TURN)
    points = model.points()
    low, high = points[:, 2].min(), points[:, 2].max()
    centre_xy = (points[:, :2].min(axis=0) + points[:, :2].max(axis=0)) / 2
    if hanging:
        bottom = support.data["hold_height"] - (high - low) / 2
    else:
        bottom = top + 0.02
    origin = np.array([object_place.x - centre_xy[0], object_place.y - centre_xy[1], bottom - low])
    obj = build_object(client, model, origin, materials, physics["rope"]["link_length"])
    strings = _hang(client, obj, origin) if hanging else []

    receiver = None
    if scene.receiver:
        receiver = build_receiver(client, entries[scene.receiver], physics["receivers"].get(scene.receiver) or {},
                                  physics["receiver_capabilities"], receiver_place, materials["support"])
    reach = entries[scene.manipulator].data["reach"]
    low_h = reach["range_start_height"]
    world = World(client, physics, (low_h, low_h + reach["safe_vertical_range"]), floor, scene.support, support_bodies, obj, receiver,
                  -1, base_place, {}, strings)
    world.base = static_cylinder(client, physics["robot"]["base_radius"], physics["robot"]["base_height"],
                                  [base_place.x, base_place.y, physics["robot"]["base_height"] / 2], [0, 0, 1], materials["support"])
    for side in ("left", "right"):
        position, orientation = world.rest_pose(side)
        body = _hand_body(client, physics, position, orientation)
        drive = pb.createConstraint(body, -1, -1, -1, pb.JOINT_FIXED, [0, 0, 0], [0, 0, 0], metres(list(position)),
                                    childFrameOrientation=orientation, physicsClientId=client)
        world.hands[side] = Hand(side, body, drive, position, orientation)
        world._drive(side, position, orientation)
    pb.setCollisionFilterPair(world.hands["left"].body, world.base, -1, -1, 0, physicsClientId=client)
    pb.setCollisionFilterPair(world.hands["right"].body, world.base, -1, -1, 0, physicsClientId=client)
    world.directions = {m.name: m.data.get("direction") for m in kb.descriptors.maneuvers if m.data.get("direction")}
    if world.hanging:  # the clips bear the object's weight: a pull beyond it is the hands'
        world.hung_load = 9.81 * sum(pb.getDynamicsInfo(b, link, physicsClientId=client)[0]
                                     for b in obj.all_bodies() for link in range(-1, pb.getNumJoints(b, physicsClientId=client)))
    world.step(sim["settle_time"])
    return world


def _hang(client: int, obj: BuiltObject, origin: np.ndarray) -> list[int]:
    """The hanging support's clip: a point fixed in space holding the object where it is — at
    its highest point above its centre of mass, or a rope's upper end when it has one."""
    if obj.rope_links:
        chain = next(iter(obj.rope_links.values()))
        body = max((chain[0], chain[-1]), key=lambda b: pb.getBasePositionAndOrientation(b, physicsClientId=client)[0][2])
        centre = body_position(client, body)
        return [_clip(client, body, centre + [0, 0, 1])]
    body = obj.bodies[0]
    centre = body_position(client, body)
    top = (obj.model.points() + origin)[:, 2].max()
    return [_clip(client, body, np.array([centre[0], centre[1], top]))]


def _clip(client: int, body: int, point: np.ndarray) -> int:
    """A point constraint holding ``body`` at ``point`` (inches, world), as it is now."""
    position, orientation = pb.getBasePositionAndOrientation(body, physicsClientId=client)
    inverse = pb.invertTransform(position, orientation)
    local, _ = pb.multiplyTransforms(*inverse, metres(list(point)), [0, 0, 0, 1])
    return pb.createConstraint(body, -1, -1, -1, pb.JOINT_POINT2POINT, [0, 0, 0], local, metres(list(point)),
                               physicsClientId=client)


def _hand_body(client: int, physics: dict, position, orientation) -> int:
    """A U-shaped hand: a palm plate and two fingers along the palm's normal (local +x)."""
    hands = physics["hands"]
    width, height, thickness = hands["palm"]
    finger, finger_t = hands["finger_length"], hands["finger_thickness"]
    shape = pb.createCollisionShapeArray(
        [pb.GEOM_BOX] * 3,
        halfExtents=[metres([thickness / 2, width / 2, height / 2]),
                     metres([finger / 2, finger_t / 2, height / 2]), metres([finger / 2, finger_t / 2, height / 2])],
        collisionFramePositions=[[0, 0, 0], metres([finger / 2, width / 2 - finger_t / 2, 0]),
                                 metres([finger / 2, -(width / 2 - finger_t / 2), 0])],
        physicsClientId=client)
    mass = width * height * thickness * physics["materials"]["hand"]["density"] * KG_PER_POUND
    body = pb.createMultiBody(max(mass, 0.05), shape, -1, metres(list(position)), orientation, physicsClientId=client)
    set_material(client, body, -1, physics["materials"]["hand"])
    return body
