"""PyBullet bodies from the knowledge base's descriptors and trimesh meshes.

An object is built in its orientation from the same part meshes the geometry layer measures
(engine/geometry.py): each rigid part is a convex piece of one multibody (a torus is split
into convex segments, so a ring keeps its hole), each rope a chain of capsules joined at their
ends so it hangs and swings. Every body frame is its centre of mass. Lengths are inches here;
only :mod:`sim_check.units` turns them into metres.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from engine.errors import KBError
from engine.descriptors import orientations_of
from engine.geometry import build_part_mesh, orientation_matrix

from ._pybullet import pb
from .units import KG_PER_POUND, metres

#: Convex segments a torus is split into.
TORUS_SEGMENTS = 8


@dataclass
class Piece:
    """A convex piece of an object: its part, material and hull vertices (inches, object frame)."""

    part: str
    material: str
    vertices: np.ndarray
    role: str | None = None

    @property
    def centroid(self) -> np.ndarray:
        return self.hull().center_mass

    @property
    def volume(self) -> float:
        return float(self.hull().volume)

    def hull(self):
        import trimesh

        if not hasattr(self, "_hull"):
            self._hull = trimesh.convex.convex_hull(self.vertices)
        return self._hull

    def surface(self) -> np.ndarray:
        """Points all over the hull's surface, at most 1 in apart (a box's eight corners say
        nothing about where its faces are)."""
        import trimesh

        if not hasattr(self, "_surface"):
            hull = self.hull()
            self._surface, _ = trimesh.remesh.subdivide_to_size(hull.vertices, hull.faces, max_edge=1.0)
        return self._surface


@dataclass
class Rope:
    """A flexible member: its end points (inches, object frame), radius and material."""

    part: str
    start: np.ndarray
    end: np.ndarray
    radius: float
    material: str


@dataclass
class ObjectModel:
    """An object as the simulation builds it, in its orientation."""

    name: str
    pieces: list[Piece]
    ropes: list[Rope]
    source: str = ""  # the descriptor file it was built from, for messages

    def points(self) -> np.ndarray:
        """Every vertex, rope ends included (inches, object frame)."""
        extra = [p for r in self.ropes for p in (r.start, r.end)]
        return np.vstack([p.vertices for p in self.pieces] + ([np.array(extra)] if extra else []))

    def ring_parts(self) -> list[str]:
        """The parts a hook or a hand goes through or round as rings: role ring or handle."""
        return list(dict.fromkeys(p.part for p in self.pieces if p.role in ("ring", "handle")))

    def rigid_parts(self) -> list[str] | None:
        """The parts a two-hand press of the whole object squeezes and a lift takes up, where
        that is not all of it: the rigid ones, when the object has ropes too (else None). A rope
        bears no press and no lift of its own: between two palms it buckles, and lifted by what
        it is tied to it hangs or trails (a ring on rope pressed by its ring and lifted off a
        table with its rope trailing: S = 2 in Appendix A)."""
        rigid = list(dict.fromkeys(p.part for p in self.pieces))
        return rigid if self.ropes and rigid else None

    def part_points(self, part: str) -> np.ndarray:
        """One part's vertices (a rope's end points; inches, object frame)."""
        rope = [p for r in self.ropes if r.part == part for p in (r.start, r.end)]
        return np.vstack([p.vertices for p in self.pieces if p.part == part] + ([np.array(rope)] if rope else []))


def object_model(entry, orientation: str, geometry_params: dict) -> ObjectModel:
    """The object of a descriptor entry in an orientation: convex pieces and ropes."""
    data = entry.resolved()   # mesh parts' paths are relative to their descriptor file
    rotation = orientation_matrix(orientations_of(data, geometry_params)[orientation])
    pieces, ropes = [], []
    for part in data["parts"]:
        material = part.get("material", "foam")
        if part.get("flexible"):
            axis = np.array(part.get("axis", [0, 0, 1]), float)
            axis /= np.linalg.norm(axis)
            center = np.array(part.get("center", [0, 0, 0]), float)
            half = axis * float(part["length"]) / 2
            ropes.append(Rope(part["name"], rotation @ (center - half), rotation @ (center + half), float(part["radius"]), material))
            continue
        mesh = build_part_mesh(part, geometry_params)
        vertices = mesh.vertices @ rotation.T
        if part["shape"] == "torus":
            center = rotation @ np.array(part.get("center", [0, 0, 0]), float)
            axis = rotation @ _unit(part.get("axis", [0, 0, 1]))
            pieces.extend(Piece(part["name"], material, chunk, part.get("role")) for chunk in _torus_segments(vertices, center, axis))
        else:
            pieces.append(Piece(part["name"], material, vertices, part.get("role")))
    return ObjectModel(entry.name, pieces, ropes, str(entry.path))


def turned(model: ObjectModel, degrees: float) -> ObjectModel:
    """The model turned about the vertical by ``degrees`` (counter-clockwise)."""
    angle = math.radians(degrees)
    rotation = np.array([[math.cos(angle), -math.sin(angle), 0], [math.sin(angle), math.cos(angle), 0], [0, 0, 1]])
    return ObjectModel(model.name, [Piece(p.part, p.material, p.vertices @ rotation.T, p.role) for p in model.pieces],
                       [Rope(r.part, rotation @ r.start, rotation @ r.end, r.radius, r.material) for r in model.ropes],
                       model.source)


def _unit(vector) -> np.ndarray:
    vector = np.array(vector, float)
    return vector / np.linalg.norm(vector)


def _torus_segments(vertices: np.ndarray, center: np.ndarray, axis: np.ndarray) -> list[np.ndarray]:
    """The vertices of a torus in overlapping angular segments about its axis (each convex)."""
    reference = np.cross(axis, [1, 0, 0] if abs(axis[0]) < 0.9 else [0, 1, 0])
    reference /= np.linalg.norm(reference)
    other = np.cross(axis, reference)
    offsets = vertices - center
    angles = np.arctan2(offsets @ other, offsets @ reference)
    step = 2 * math.pi / TORUS_SEGMENTS
    chunks = []
    for index in range(TORUS_SEGMENTS):
        low = -math.pi + index * step
        delta = (angles - low) % (2 * math.pi)
        chosen = vertices[delta <= step * 1.05]
        if len(chosen) >= 4:
            chunks.append(chosen)
    return chunks


@dataclass
class BuiltObject:
    """An object in the simulation: its rigid body (or bodies) and rope links."""

    model: ObjectModel
    bodies: list[int]                       # the rigid multibodies (one per rigid cluster)
    pieces: dict[int, list[tuple[int, Piece]]]  # body -> (link index, piece); the base is link -1
    rope_links: dict[str, list[int]] = field(default_factory=dict)  # rope part -> capsule bodies
    constraints: list[int] = field(default_factory=list)

    def part_names(self) -> list[str]:
        """The object's parts (rigid and ropes), in descriptor order."""
        return list(dict.fromkeys([p.part for p in self.model.pieces] + [r.part for r in self.model.ropes]))

    def all_bodies(self) -> list[int]:
        return self.bodies + [b for chain in self.rope_links.values() for b in chain]

    def part_bodies(self, part: str) -> list[tuple[int, int]]:
        """(body, link) pairs of a part's pieces; a rope's capsules as (body, -1)."""
        if part in self.rope_links:
            return [(b, -1) for b in self.rope_links[part]]
        return [(body, link) for body, items in self.pieces.items() for link, piece in items if piece.part == part]


def build_object(client: int, model: ObjectModel, origin_in: np.ndarray, materials: dict, rope_link_length: float,
                 least_mass: float = 0.0) -> BuiltObject:
    """Create the object with its object-frame origin at ``origin_in`` (inches, world); a rigid
    body lighter than ``least_mass`` (lb) is made that heavy (kb/sim/physics.yaml
    ``least_body_mass``: below it the contact solver cannot squeeze it steadily)."""
    check_materials(model, materials)
    clusters = _rigid_clusters(model)
    bodies, pieces = [], {}
    for cluster in clusters:
        body = _multibody(client, cluster, origin_in, materials, least_mass)
        bodies.append(body)
        pieces[body] = list(enumerate(cluster, start=-1))
    built = BuiltObject(model, bodies, pieces)
    for rope in model.ropes:
        chain = _rope_chain(client, rope, origin_in, materials, rope_link_length)
        built.rope_links[rope.part] = chain
        for end, capsule, local in ((rope.start, chain[0], -1), (rope.end, chain[-1], 1)):
            attached = _piece_touching(built, end, rope.radius)
            if attached is not None:
                body, link, centre = attached
                half = _capsule_half_length(rope, rope_link_length)
                built.constraints.append(pb.createConstraint(
                    body, link, capsule, -1, pb.JOINT_POINT2POINT, [0, 0, 0],
                    metres(list(end - centre)), [0, 0, metres(local * half)], physicsClientId=client))
                # the tied end lies inside the piece it is tied to: they must not push apart
                neighbours = chain[:2] if local < 0 else chain[-2:]
                for other_link, _ in built.pieces[body]:
                    for link_body in neighbours:
                        pb.setCollisionFilterPair(body, link_body, other_link, -1, 0, physicsClientId=client)
    return built


def _rigid_clusters(model: ObjectModel) -> list[list[Piece]]:
    """Rigid pieces that are one body: all of them for a rigid object; for an object with a
    rope, each part apart (the rope joins them)."""
    if not model.ropes:
        return [model.pieces] if model.pieces else []
    by_part: dict[str, list[Piece]] = {}
    for piece in model.pieces:
        by_part.setdefault(piece.part, []).append(piece)
    return list(by_part.values())


def _material(materials: dict, name: str) -> dict:
    return materials[name]


def check_materials(model: ObjectModel, materials: dict) -> None:
    """Every part's material must be one kb/sim/physics.yaml gives numbers for: the simulation
    does not guess a density or a friction (a wooden handle built as foam flies off)."""
    for part, material in [(p.part, p.material) for p in model.pieces] + [(r.part, r.material) for r in model.ropes]:
        if material not in materials:
            known = ", ".join(sorted(m for m in materials if m not in ("support", "hand")))
            raise KBError(f"{model.source or 'descriptor'}: object '{model.name}', part '{part}', field 'material': "
                          f"the simulation has no numbers for {material!r} (kb/sim/physics.yaml materials: {known}); "
                          "add it there with its density and friction, or name one of those")


def _multibody(client: int, pieces: list[Piece], origin_in: np.ndarray, materials: dict, least_mass: float = 0.0) -> int:
    """One multibody whose base is the first piece and whose other pieces are fixed links; its
    pieces' masses scaled up together where they weigh less than ``least_mass`` (lb) in all."""
    shapes, visuals, masses, centroids = [], [], [], []
    for piece in pieces:
        centroid = piece.centroid
        shapes.append(pb.createCollisionShape(pb.GEOM_MESH, vertices=[metres(list(v - centroid)) for v in piece.vertices],
                                              physicsClientId=client))
        # a convex mesh given by vertices only is not drawn: its hull's triangles are (render.py)
        hull = piece.hull()
        visuals.append(pb.createVisualShape(pb.GEOM_MESH, vertices=[metres(list(v - centroid)) for v in hull.vertices],
                                            indices=[int(i) for i in hull.faces.flatten()], physicsClientId=client))
        masses.append(piece.volume * _material(materials, piece.material)["density"] * KG_PER_POUND)
        centroids.append(centroid)
    total = sum(masses)
    if 0 < total < least_mass * KG_PER_POUND:   # the same centre of mass, and the same shares of it
        masses = [mass * least_mass * KG_PER_POUND / total for mass in masses]
    base = centroids[0]
    body = pb.createMultiBody(
        baseMass=masses[0], baseCollisionShapeIndex=shapes[0], baseVisualShapeIndex=visuals[0],
        basePosition=metres(list(origin_in + base)),
        linkMasses=masses[1:], linkCollisionShapeIndices=shapes[1:], linkVisualShapeIndices=visuals[1:],
        linkPositions=[metres(list(c - base)) for c in centroids[1:]], linkOrientations=[[0, 0, 0, 1]] * (len(pieces) - 1),
        linkInertialFramePositions=[[0, 0, 0]] * (len(pieces) - 1),
        linkInertialFrameOrientations=[[0, 0, 0, 1]] * (len(pieces) - 1),
        linkParentIndices=[0] * (len(pieces) - 1), linkJointTypes=[pb.JOINT_FIXED] * (len(pieces) - 1),
        linkJointAxis=[[0, 0, 1]] * (len(pieces) - 1), physicsClientId=client)
    for link, piece in enumerate(pieces, start=-1):
        set_material(client, body, link, _material(materials, piece.material))
    return body


def set_material(client: int, body: int, link: int, material: dict) -> None:
    """Friction, rolling friction and restitution of a body's link."""
    pb.changeDynamics(body, link, lateralFriction=material["friction"], rollingFriction=metres(material["rolling_friction"]),
                      spinningFriction=metres(material["rolling_friction"]), restitution=material["restitution"],
                      physicsClientId=client)


def _capsule_half_length(rope: Rope, link_length: float) -> float:
    length = float(np.linalg.norm(rope.end - rope.start))
    count = max(1, round(length / link_length))
    return length / count / 2


def _rope_chain(client: int, rope: Rope, origin_in: np.ndarray, materials: dict, link_length: float) -> list[int]:
    """A rope as capsules from its start to its end, each joined to the next at their ends."""
    direction = rope.end - rope.start
    length = float(np.linalg.norm(direction))
    count = max(1, round(length / link_length))
    half = length / count / 2
    axis = direction / length
    orientation = quaternion_z_to(axis)
    material = _material(materials, rope.material)
    shape = pb.createCollisionShape(pb.GEOM_CAPSULE, radius=metres(rope.radius), height=metres(max(2 * half - 2 * rope.radius, 0.01)),
                                    physicsClientId=client)
    mass = math.pi * rope.radius ** 2 * 2 * half * material["density"] * KG_PER_POUND
    chain = []
    for index in range(count):
        centre = origin_in + rope.start + axis * (half * (2 * index + 1))
        body = pb.createMultiBody(mass, shape, -1, metres(list(centre)), orientation, physicsClientId=client)
        set_material(client, body, -1, material)
        if chain:
            pb.createConstraint(chain[-1], -1, body, -1, pb.JOINT_POINT2POINT, [0, 0, 0], [0, 0, metres(half)],
                                [0, 0, -metres(half)], physicsClientId=client)
            pb.setCollisionFilterPair(chain[-1], body, -1, -1, 0, physicsClientId=client)
        chain.append(body)
    return chain


def quaternion_z_to(axis: np.ndarray) -> list[float]:
    """The rotation taking +z to ``axis`` as a quaternion (x, y, z, w)."""
    z = np.array([0.0, 0.0, 1.0])
    cross = np.cross(z, axis)
    dot = float(np.dot(z, axis))
    if np.linalg.norm(cross) < 1e-9:
        return [0, 0, 0, 1] if dot > 0 else [1, 0, 0, 0]
    quaternion = np.array([*cross, 1.0 + dot])
    return list(quaternion / np.linalg.norm(quaternion))


def _piece_touching(built: BuiltObject, point: np.ndarray, tolerance: float):
    """The rigid piece nearest a rope's end, if the end lies on or near it: (body, link, centroid)."""
    best = None
    for body, pieces in built.pieces.items():
        for link, piece in pieces:
            distance = float(np.min(np.linalg.norm(piece.vertices - point, axis=1)))
            if distance <= 4 * tolerance + 0.5 and (best is None or distance < best[0]):
                best = (distance, body, link, piece.centroid)
    return None if best is None else best[1:]


# --- places and static primitives -------------------------------------------------------------

@dataclass(frozen=True)
class Place:
    """Where something stands: its centre on the floor (inches) and the direction its front faces."""

    x: float
    y: float
    facing: float  # degrees, 0 = +x, counter-clockwise

    def front(self) -> np.ndarray:
        angle = math.radians(self.facing)
        return np.array([math.cos(angle), math.sin(angle), 0.0])

    def left(self) -> np.ndarray:
        """The horizontal direction to the left of the front."""
        front = self.front()
        return np.array([-front[1], front[0], 0.0])

    def centre(self) -> np.ndarray:
        return np.array([self.x, self.y, 0.0])


def static_box(client: int, size_in, centre_in, material: dict, yaw: float = 0.0) -> int:
    """A static box (inches), turned ``yaw`` radians about the vertical."""
    shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=metres([s / 2 for s in size_in]), physicsClientId=client)
    body = pb.createMultiBody(0, shape, -1, metres(list(centre_in)), pb.getQuaternionFromEuler([0, 0, yaw]),
                              physicsClientId=client)
    set_material(client, body, -1, material)
    return body


def static_cylinder(client: int, radius: float, length: float, centre_in, axis, material: dict) -> int:
    """A static cylinder (inches) along ``axis``."""
    shape = pb.createCollisionShape(pb.GEOM_CYLINDER, radius=metres(radius), height=metres(length), physicsClientId=client)
    body = pb.createMultiBody(0, shape, -1, metres(list(centre_in)), quaternion_z_to(_unit(axis)), physicsClientId=client)
    set_material(client, body, -1, material)
    return body


def static_sphere(client: int, radius: float, centre_in) -> int:
    """A static sphere (inches), of the engine's default material (a ball tip)."""
    shape = pb.createCollisionShape(pb.GEOM_SPHERE, radius=metres(radius), physicsClientId=client)
    return pb.createMultiBody(0, shape, -1, metres(list(centre_in)), physicsClientId=client)
