"""A simulated scene (PyBullet DIRECT mode): floor, the scene's support, its receiver, the
object on or hanging from the support, and a simplified Nexi — a mobile base and two U-shaped
hands (:mod:`sim_check.hand`) that hold by contact alone, the whole hand confined to the safe
range H and each within its arm's horizontal reach.

Positions are inches and degrees in this module's interface; PyBullet gets metres through
:mod:`sim_check.units`. The world frame: x and y on the floor, z up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ._pybullet import pb
from .bodies import BuiltObject, Piece, Place, _multibody, build_object, object_model, set_material, static_box, static_cylinder, turned
from .hand import Hand, build_hand, confine, orientation_from
from .motion import HandWorld
from .receivers import Receiver, build_receiver
from .units import inches, metres, newtons

#: A descriptor's front is its -y side: turned by a place's facing plus this, it faces that way
#: (the room's convention, kb/descriptors/room/lab.yaml).
FRONT_TURN = 90.0
PYBULLET_DAMPING = 0.04   # PyBullet's default linear and angular damping of every body (1/s)


@dataclass
class World(HandWorld):
    """A simulated scene and its bodies; it steps and moves its hands as :class:`HandWorld` does."""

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
    pulls: list[float] = field(default_factory=list)   # N: the clips' recent pulls beyond that
    maneuvers: dict[str, dict] = field(default_factory=dict)  # each maneuver's observations (kb/observations)
    time: float = 0.0                                  # simulated seconds stepped
    unstable: str | None = None
    blocks: dict[str, int] = field(default_factory=dict)  # the boxes in the room's way (engine.navigation.Block), by name
    palms_open_flat: bool = False                      # the manipulator's descriptor: its hands can lay their fingers flat
    manipulator_label: str = "Nexi"                    # the manipulator's name in words (its descriptor's label)
    entries: dict = field(default_factory=dict)        # the knowledge base's descriptors by name

    # --- stepping (HandWorld) ----------------------------------------------------------------
    def hand_list(self) -> list[Hand]:
        return list(self.hands.values())

    def after_tick(self) -> None:
        """The hanging support's clip lets go once the object has been pulled down harder than
        its weight by more than the release force throughout the last ``pull_time`` (the rigid clip's
        force swings both ways while hands push the object against it: a swing is not a pull)."""
        if not self.hanging:
            return
        support = self.physics["hanging_support"]
        self.pulls.append(self.clip_pull())
        del self.pulls[:-max(1, round(support["pull_time"] / self.dt))]
        if len(self.pulls) * self.dt >= support["pull_time"] and min(self.pulls) > newtons(support["release_force"]):
            self.unhook()

    def after_step(self) -> None:
        """Watch for an unstable simulation (bodies flying off, NaN)."""
        self._check_stable()

    def clip_pull(self) -> float:
        """How much harder than gravity alone the object pulls down on its clips (N): the clips'
        upward force on it (a fixed constraint in world axes reports it as its third force)."""
        return sum(pb.getConstraintState(c, physicsClientId=self.client)[2] for c in self.hanging) - self.hung_load

    def steady(self) -> None:
        """The experimenter steadies the object before a trial: its motion damped
        (``steadied_damping``) until it is at rest (:meth:`settle`), then left to PyBullet's own
        damping."""
        sim = self.physics["simulation"]
        self._damp(sim["steadied_damping"])
        self.settle(sim["steadied_speed"])
        self._damp(PYBULLET_DAMPING, self.physics["rope"]["damping"])

    def _damp(self, rate: float, rope_rate: float | None = None) -> None:
        """Damp the object's motion at ``rate`` (1/s), its ropes' links at ``rope_rate``."""
        ropes = {body for chain in self.obj.rope_links.values() for body in chain}
        for body in self.obj.all_bodies():
            damping = rope_rate if body in ropes and rope_rate is not None else rate
            pb.changeDynamics(body, -1, linearDamping=damping, angularDamping=damping, physicsClientId=self.client)

    def settle(self, speed: float | None = None) -> None:
        """Step until the object has come to rest (slower than ``speed``, the ``rest_speed``
        unless given), at least ``settle_time`` and at most ``max_settle_time`` simulated seconds."""
        sim = self.physics["simulation"]
        self.step(sim["settle_time"])
        self.wait_for_rest(sim["rest_speed"] if speed is None else speed, sim["max_settle_time"] - sim["settle_time"], 0.25)

    def wait_for_rest(self, speed: float, most: float, step: float) -> None:
        """Step ``step`` seconds at a time while the object moves faster than ``speed`` (in/s)
        and the simulation is stable, at most ``most`` simulated seconds."""
        waited = 0.0
        while waited < most and self.unstable is None and self.object_speed() > speed:
            self.step(step)
            waited += step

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
        """How fast the object's centre of mass moves (in/s): a rope's links may jitter while
        the object as a whole is at rest."""
        total, momentum = 0.0, np.zeros(3)
        for body in self.obj.all_bodies():
            mass = pb.getDynamicsInfo(body, -1, physicsClientId=self.client)[0] or 1e-6
            total += mass
            momentum += mass * np.array(pb.getBaseVelocity(body, physicsClientId=self.client)[0])
        return inches(float(np.linalg.norm(momentum / total)))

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
        points = [((piece.surface() if surface else piece.vertices) - piece.centroid) @ rotation.T + position
                  for piece, rotation, position in self._placed_pieces([part])]
        for body in self.obj.rope_links.get(part, []):
            points.append(np.array([inches(list(pb.getBasePositionAndOrientation(body, physicsClientId=self.client)[0]))]))
        return np.vstack(points) if points else np.zeros((0, 3))

    def part_hulls(self, parts: list[str] | None = None) -> list[tuple[np.ndarray, np.ndarray, str]]:
        """The convex pieces of ``parts`` (all rigid ones if None) where they are now, each as
        its faces' outward normals and offsets (a point x is inside where normals @ x <= offsets;
        inches) and its material."""
        hulls = []
        for piece, rotation, position in self._placed_pieces(parts):
            hull = piece.hull()
            normals = np.asarray(hull.face_normals) @ rotation.T
            corners = (np.asarray(hull.vertices)[hull.faces[:, 0]] - piece.centroid) @ rotation.T + position
            hulls.append((normals, np.einsum("ij,ij->i", normals, corners), piece.material))
        return hulls

    def _placed_pieces(self, parts: list[str] | None):
        """Each rigid piece of ``parts`` (all if None) with its link's rotation matrix and
        position now (inches): a piece's point x (object frame) is then at
        (x - centroid) @ rotation.T + position."""
        for body, pieces in self.obj.pieces.items():
            for link, piece in pieces:
                if parts is None or piece.part in parts:
                    position, orientation = self.link_pose(body, link)
                    yield piece, np.array(pb.getMatrixFromQuaternion(orientation)).reshape(3, 3), position

    def ring_around(self, start, end) -> str | None:
        """The object's ring (a part with a hole: role ``ring`` or ``handle``) that the segment
        from ``start`` to ``end`` (inches) passes through the hole of, if any."""
        start, end = np.array(start, float), np.array(end, float)
        rings = dict.fromkeys(piece.part for piece in self.obj.model.pieces if piece.role in ("ring", "handle"))
        for part in rings:
            points = self.part_points(part)
            centre = points.mean(axis=0)
            axis = np.linalg.svd(points - centre, full_matrices=False)[2][-1]   # the direction of least spread
            along = float((end - start) @ axis)
            if abs(along) < 1e-6:
                continue
            share = float((centre - start) @ axis) / along
            if not 0.0 <= share <= 1.0:
                continue
            crossing = start + (end - start) * share
            offsets = points - centre
            hole = float(np.min(np.linalg.norm(offsets - np.outer(offsets @ axis, axis), axis=1)))
            if float(np.linalg.norm(crossing - centre)) < hole:
                return part
        return None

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
    def move_hands(self, goals: dict[str, tuple[np.ndarray, list[float]]], speed: float | None = None,
                   guard: list[int] | None = None, guard_force: float = 0.3, guard_links=None,
                   acceleration: float | None = None) -> bool:
        """Drive hands (by side) to goal poses (:meth:`HandWorld.move`); False if a goal lies
        outside the safe range H or the arm's reach (the hand stops at the limit)."""
        return self.move({self.hands[side]: goal for side, goal in goals.items()}, speed, acceleration, guard=guard,
                         guard_force=guard_force, guard_links=guard_links)

    def lay_flat(self, sides: list[str]) -> bool:
        """The hands lay their fingers flat (a hand that opens flat: :mod:`sim_check.flat_palms`),
        where they are; False for a manipulator whose palms do not open flat, or a hand that
        touches something (it keeps its shape)."""
        if not self.palms_open_flat:
            return False
        for side in sides:
            old = self.hands[side]
            if old.spec.flat:
                continue
            if pb.getContactPoints(old.body, physicsClientId=self.client):
                return False   # a hand changes shape only where it touches nothing
            for constraint in (old.drive, old.gear):
                pb.removeConstraint(constraint, physicsClientId=self.client)
            pb.removeBody(old.body, physicsClientId=self.client)
            self.hands[side] = self._new_hand(old.target, old.orientation, flat=True)
        return True

    def _new_hand(self, position, orientation, flat: bool = False) -> Hand:
        """A hand at a pose, which does not collide with the robot's base (the arm's)."""
        hand = build_hand(self.client, self.physics, position, orientation, flat)
        for link in range(-1, pb.getNumJoints(hand.body, physicsClientId=self.client)):
            pb.setCollisionFilterPair(hand.body, self.base, link, -1, 0, physicsClientId=self.client)
        return hand

    def limit(self, hand: Hand, position, orientation) -> np.ndarray:
        """Where a hand may go nearest ``position``: the whole hand inside H, the end of the
        hand (its fingertips: the arc of Figure 4-15 "extends to the ends of her end
        effectors") within the arm's horizontal reach from its shoulder."""
        limited = confine(hand.spec, position, orientation, self.reach)
        shoulder = self.shoulder(self.side_of(hand))
        tips = hand.spec.end_offset(np.array(pb.getMatrixFromQuaternion(list(orientation))).reshape(3, 3))
        horizontal = limited[:2] + tips[:2] - shoulder[:2]
        reach = self.physics["hands"]["reach"]
        if np.linalg.norm(horizontal) > reach:
            limited[:2] = shoulder[:2] + horizontal / np.linalg.norm(horizontal) * reach - tips[:2]
        return limited

    def base_runs_into(self) -> list[str]:
        """The boxes in the room's way that the robot's base overlaps where it stands (from the
        bodies: their closest points at zero distance or less)."""
        return [name for name, body in self.blocks.items()
                if pb.getClosestPoints(self.base, body, 0.0, physicsClientId=self.client)]

    def side_of(self, hand: Hand) -> str:
        return next(side for side, other in self.hands.items() if other is hand)

    def support_points(self) -> np.ndarray:
        """The corners of the support's parts' bounding boxes (inches; none on a hanging support)."""
        corners = []
        for body in self.support_bodies:
            low, high = (np.array(inches(list(v))) for v in pb.getAABB(body, physicsClientId=self.client))
            corners.extend([[x, y, z] for x in (low[0], high[0]) for y in (low[1], high[1]) for z in (low[2], high[2])])
        return np.array(corners) if corners else np.zeros((0, 3))

    def maneuver_direction(self, maneuver: str) -> str | None:
        """The direction a repertoire maneuver moves the hands in (the pilot study's observations)."""
        return self.maneuvers.get(maneuver, {}).get("direction")

    def maneuver_hands(self, maneuver: str) -> int | None:
        """How many hands a repertoire maneuver moves (the pilot study's observations)."""
        return self.maneuvers.get(maneuver, {}).get("hands")

    def hand_position(self, side: str) -> np.ndarray:
        """Where a hand's palm actually is (inches); ``Hand.target`` is where it is driven to."""
        return self.hands[side].pose()[0]

    def reachable(self, side: str, position, orientation=None) -> bool:
        """Whether a hand can reach ``position`` (inches) with ``orientation`` (its own unless
        given): the whole hand inside H, within the arm's reach."""
        hand = self.hands[side]
        orientation = hand.orientation if orientation is None else orientation
        return bool(np.allclose(self.limit(hand, np.array(position, float), orientation), position, atol=1e-6))

    def shoulder(self, side: str) -> np.ndarray:
        """A shoulder's position (inches): at the base, half the shoulder width to its side."""
        robot = self.physics["robot"]
        heading = math.radians(self.base_place.facing)
        left = np.array([-math.sin(heading), math.cos(heading)])
        offset = left * robot["shoulder_width"] / 2 * (1 if side == "left" else -1)
        return np.array([self.base_place.x + offset[0], self.base_place.y + offset[1], robot["shoulder_height"]])

    def rest_pose(self, side: str) -> tuple[np.ndarray, list[float]]:
        """A hand at rest: in front of its shoulder, palm facing the other hand, fingers open."""
        heading = math.radians(self.base_place.facing)
        forward = np.array([math.cos(heading), math.sin(heading), 0.0])
        position = self.shoulder(side) + forward * 8 - np.array([0, 0, 6])
        inward = (self.shoulder("right" if side == "left" else "left") - self.shoulder(side))
        return position, orientation_from(inward, [0.0, 0.0, 1.0])

    def grip(self, side: str, part: str) -> bool:
        """Close a power grab's fingers: they close until they stall on what lies between them
        (or close fully); True if both fingers then press the part (friction does the holding)."""
        hand = self.hands[side]
        self.close_fingers([hand])
        return hand.holds(self.part_body_ids(part))

    def part_body_ids(self, part: str) -> list[int]:
        """The bodies a part of the object is made of."""
        return list(dict.fromkeys(body for body, _ in self.obj.part_bodies(part)))

    def holding(self, sides: list[str]) -> bool:
        """The hands hold the object: each touches it (fingers closed on it, or pressing it)."""
        bodies = self.obj.all_bodies()
        return bool(sides) and all(self.hands[side].touching(bodies) for side in sides)

    def let_go(self, sides: list[str]) -> None:
        """Stop pressing and open the fingers fully: the release."""
        hands = [self.hands[side] for side in sides]
        for hand in hands:
            if hand.pressing is not None:
                hand.unpress()
        self.open_fingers(hands)

    def support_from(self, bodies: list[int]) -> float:
        """How much of the object's weight ``bodies`` bear now: the upward part of their contact
        forces on it (normal and friction), lbf."""
        up = 0.0
        for part in self.obj.all_bodies():
            for other in bodies:
                for c in pb.getContactPoints(part, other, physicsClientId=self.client):
                    # c[7]: the normal on ``other``, pointing toward the object; c[10], c[12]: the
                    # friction along c[11], c[13], as PyBullet reports it on the object's side
                    up += c[9] * c[7][2] + c[10] * c[11][2] + c[12] * c[13][2]
        return up / newtons(1.0)

    def object_mass(self) -> float:
        """The object's mass (kg): every link of every body."""
        return sum(pb.getDynamicsInfo(body, link, physicsClientId=self.client)[0] for body in self.obj.all_bodies()
                   for link in range(-1, pb.getNumJoints(body, physicsClientId=self.client)))

    def object_weight(self) -> float:
        """The object's weight (lbf)."""
        return self.object_mass() * 9.81 / newtons(1.0)

    def robot_hands(self) -> list[int]:
        """The bodies of the robot's hands."""
        return [h.body for h in self.hands.values()]

    def robot_bodies(self) -> list[int]:
        return [self.base] + self.robot_hands()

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


def build_world(kb, physics: dict, scene, object_place: Place, receiver_place: Place, base_place: Place,
                blocks=()) -> World:
    """Build a scene: ``scene`` has object, orientation, support and receiver (names);
    ``blocks`` are the boxes in the room's way (:class:`engine.navigation.Block`)."""
    client = pb.connect(pb.DIRECT)
    sim = physics["simulation"]
    pb.setGravity(0, 0, -9.81, physicsClientId=client)
    pb.setPhysicsEngineParameter(fixedTimeStep=sim["timestep"], numSolverIterations=sim["solver_iterations"],
                                 solverResidualThreshold=sim["residual_threshold"], deterministicOverlappingPairs=1,
                                 physicsClientId=client)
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
    obj = build_object(client, model, origin, materials, physics["rope"]["link_length"], physics["simulation"]["least_body_mass"])
    strings = _hang(client, obj, origin) if hanging else []

    receiver = None
    if scene.receiver:
        receiver = build_receiver(client, entries[scene.receiver], physics["receivers"].get(scene.receiver) or {},
                                  physics["receiver_capabilities"], receiver_place, materials["support"])
    world = World(client, physics, manipulator_reach(entries[scene.manipulator]), floor, scene.support, support_bodies, obj,
                  receiver, -1, base_place, {}, strings)
    world.entries = entries
    world.base = static_cylinder(client, physics["robot"]["base_radius"], physics["robot"]["base_height"],
                                  [base_place.x, base_place.y, physics["robot"]["base_height"] / 2], [0, 0, 1], materials["support"])
    for side in ("left", "right"):
        world.hands[side] = world._new_hand(*world.rest_pose(side))
    manipulator = entries[scene.manipulator]
    world.palms_open_flat = palms_open_flat(manipulator)
    world.manipulator_label = manipulator.data.get("label", scene.manipulator)
    for block in blocks:   # static boxes; a block's front is its descriptor's -y side, as a support's
        width, depth, height = block.size
        world.blocks[block.name] = static_box(client, [width, depth, height],
                                              [block.position[0], block.position[1], block.base + height / 2],
                                              materials["support"], math.radians(block.facing + FRONT_TURN))
    world.maneuvers = {m.name: m.data for m in kb.descriptors.maneuvers}
    for capability in receiver.capabilities if receiver is not None else ():
        capability.furnish(world)
    if world.hanging:  # the clips bear the object's weight: a pull beyond it is the hands'
        world.hung_load = 9.81 * world.object_mass()
    world.steady()
    return world


def palms_open_flat(entry) -> bool:
    """Whether a manipulator's descriptor says its hands can lay their fingers flat."""
    return bool(entry.data.get("end_effectors", {}).get("palm_opens_flat"))


def manipulator_reach(entry) -> tuple[float, float]:
    """A manipulator's safe vertical range H from its descriptor (inches, low and high)."""
    reach = entry.data["reach"]
    return reach["range_start_height"], reach["range_start_height"] + reach["safe_vertical_range"]


def _hang(client: int, obj: BuiltObject, origin: np.ndarray) -> list[int]:
    """The hanging support's clip: jaws fixed in space holding the object as it is — at its
    highest point above its centre of mass, or a rope's upper end when it has one."""
    if obj.rope_links:
        chain = next(iter(obj.rope_links.values()))
        body = max((chain[0], chain[-1]), key=lambda b: pb.getBasePositionAndOrientation(b, physicsClientId=client)[0][2])
        centre = body_position(client, body)
        return [_clip(client, body, centre + [0, 0, 1])]
    body = obj.bodies[0]
    centre = _centre_of_mass(client, body)   # of all its links: the base link is only its first piece
    top = (obj.model.points() + origin)[:, 2].max()
    return [_clip(client, body, np.array([centre[0], centre[1], top]))]


def _centre_of_mass(client: int, body: int) -> np.ndarray:
    """Where a multibody's centre of mass is (inches): its links' centres weighted by their masses
    (a ring is built of convex segments, its base link one of them)."""
    links = range(-1, pb.getNumJoints(body, physicsClientId=client))
    masses = np.array([pb.getDynamicsInfo(body, link, physicsClientId=client)[0] for link in links])
    centres = np.array([body_position(client, body) if link == -1 else
                        np.array(inches(list(pb.getLinkState(body, link, physicsClientId=client)[0]))) for link in links])
    return (centres * masses[:, None]).sum(axis=0) / masses.sum() if masses.sum() > 0 else centres[0]


def _clip(client: int, body: int, point: np.ndarray) -> int:
    """A clip's jaws at ``point`` (inches, world) holding ``body`` as it is now: a fixed
    constraint, so the object neither moves nor turns in them. (A point constraint would be a
    ball joint: a lump hung from it spins about the vertical at a fingertip's first touch, free
    of any torque, where jaws that grip it hold it by their friction.) Its frame is the world's,
    so its forces are reported in world axes."""
    position, orientation = pb.getBasePositionAndOrientation(body, physicsClientId=client)
    inverse = pb.invertTransform(position, orientation)
    local, _ = pb.multiplyTransforms(*inverse, metres(list(point)), [0, 0, 0, 1])
    return pb.createConstraint(body, -1, -1, -1, pb.JOINT_FIXED, [0, 0, 0], local, metres(list(point)),
                               parentFrameOrientation=inverse[1], physicsClientId=client)
