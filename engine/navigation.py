"""Navigation (thesis section 4.7): Nexi's A* planner in the research room.

The room (a ``kind: room`` descriptor, ``kb/descriptors/room/lab.yaml``) says where Nexi
starts, where each support and receiver stands and which way its front faces, and the
planner's numbers. A route has two legs: to the object, which stands at its support's place
(strategy step 1), then to the receiver (step 5). Each leg ends at a goal pose at the safe
approach distance from the target's centre, reached from the asked direction, facing the
target (the thesis's "approach distance" and "final orientation vector").

Obstacles (section 4.7): every receiver in the room, and the scene's support when it stands
on the ground (a surface support whose top is above the floor: the table, the post); hanging
supports and the object's spot on the floor are not obstacles. Other things in the way (thesis
7.3.1: boxes, a chair, a second object on the table) are *blocks*: the room descriptor's
``obstacles`` and the command line's ``--obstacle`` entries (:func:`parse_block`), boxes
standing on the floor or raised by ``base``. Each obstacle is a convex
footprint inflated by Nexi's radius, and the walls are moved in by it, so the planner treats
Nexi as a point.

The planner: A* (networkx) over an 8-connected grid of the free points, diagonal steps
costing sqrt(2) times the grid step, with the Euclidean heuristic; the path is then smoothed
by line of sight. Positions are inches in the room's frame, directions degrees
counter-clockwise from +x. matplotlib is imported only by :func:`draw_route`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import networkx as nx
import numpy as np

from engine.errors import KBError
from engine.scenes import OBJECT_APPROACHES, RECEIVER_APPROACHES
from engine.schema import Validator

Point = tuple[float, float]


#: The goal's direction from the target, relative to the target's facing, for each approach;
#: "any" tries a goal every 5 degrees round the approach circle.
APPROACH_OFFSETS = {"front": (0.0,), "side": (90.0, -90.0), "any": tuple(float(a) for a in range(0, 360, 5))}

#: A descriptor's front is its -y side (the table's ``leg_front_*`` legs stand at -y): placing
#: a footprint turns it by ``facing - DESCRIPTOR_FRONT``.
DESCRIPTOR_FRONT = 270.0

#: Rounding of the reported positions, lengths and headings (inches, degrees).
DECIMALS = 2


# --- geometry -------------------------------------------------------------------------------

def _unit(degrees: float) -> np.ndarray:
    angle = math.radians(degrees)
    return np.array([math.cos(angle), math.sin(angle)])


def _heading(origin: Point, target: Point) -> float:
    """The direction from ``origin`` to ``target`` in degrees, in [0, 360)."""
    return round(math.degrees(math.atan2(target[1] - origin[1], target[0] - origin[0])), 9) % 360.0


def _edges(core: tuple[Point, ...]) -> np.ndarray:
    """The edges of a polygon as an E x 2 x 2 array (a single point is one degenerate edge)."""
    corners = np.asarray(core, float)
    return np.stack([corners, np.roll(corners, -1, axis=0)], axis=1)


def _point_segment_distances(points: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """Distances from each of ``points`` (N x 2) to each segment of ``edges`` (E x 2 x 2): N x E."""
    a, ab = edges[:, 0], edges[:, 1] - edges[:, 0]                      # E x 2
    length2 = np.einsum("ij,ij->i", ab, ab)
    offsets = points[:, None, :] - a[None, :, :]                           # N x E x 2
    t = np.clip(np.einsum("nej,ej->ne", offsets, ab) / np.where(length2 > 0, length2, 1.0), 0.0, 1.0)
    return np.linalg.norm(offsets - t[:, :, None] * ab[None, :, :], axis=2)


def _inside(points: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """Which of ``points`` lie inside the convex polygon of ``edges`` (either winding)."""
    if len(edges) < 3:
        return np.zeros(len(points), dtype=bool)
    a, ab = edges[:, 0], edges[:, 1] - edges[:, 0]
    sides = ab[None, :, 0] * (points[:, None, 1] - a[None, :, 1]) - ab[None, :, 1] * (points[:, None, 0] - a[None, :, 0])
    return (sides >= 0).all(axis=1) | (sides <= 0).all(axis=1)


def _polygon_distances(points: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """Distances from each of ``points`` (N x 2) to the convex polygon of ``edges`` (0 inside)."""
    distances = _point_segment_distances(points, edges).min(axis=1)
    distances[_inside(points, edges)] = 0.0
    return distances


def _crosses(a: Point, b: Point, edges: np.ndarray) -> bool:
    """Whether the segment a-b properly crosses any of ``edges`` (touching is left to distances)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    c, d = edges[:, 0], edges[:, 1]

    def side(p, q, r):
        return (q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1]) - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0])
    return bool(((side(c, d, a) * side(c, d, b) < 0) & (side(a, b, c) * side(a, b, d) < 0)).any())


@dataclass(frozen=True)
class Obstacle:
    """What Nexi's centre must keep out of: the points within ``radius`` of the convex polygon
    ``core`` (room frame, inches). A rectangular footprint is its corners with Nexi's radius;
    a round one its centre with its own radius plus Nexi's."""

    name: str
    core: tuple[Point, ...]
    radius: float

    @cached_property
    def edges(self) -> np.ndarray:
        """The core's edges (E x 2 x 2)."""
        return _edges(self.core)

    @cached_property
    def enclosing_circle(self) -> tuple[np.ndarray, float]:
        """A circle holding the whole inflated obstacle: its centre and radius."""
        corners = np.asarray(self.core, float)
        centre = corners.mean(axis=0)
        return centre, float(np.linalg.norm(corners - centre, axis=1).max()) + self.radius

    def clearance(self, points) -> np.ndarray:
        """How far each point (N x 2) lies outside the obstacle (negative inside)."""
        return _polygon_distances(np.asarray(points, float).reshape(-1, 2), self.edges) - self.radius

    def covers(self, points: np.ndarray) -> np.ndarray:
        """Which points (N x 2) lie inside the obstacle (only those within its enclosing circle
        are measured)."""
        centre, reach = self.enclosing_circle
        near = np.hypot(*(points - centre).T) < reach
        inside = np.zeros(len(points), bool)
        if near.any():
            inside[near] = self.clearance(points[near]) < 0
        return inside

    def segment_clearance(self, a: Point, b: Point) -> float:
        """How far the segment a-b passes outside the obstacle (negative if it enters it)."""
        ends = np.array([a, b], float)
        if _inside(ends, self.edges).any() or _crosses(a, b, self.edges):
            return -self.radius
        nearest = min(_polygon_distances(ends, self.edges).min(),
                      _point_segment_distances(np.asarray(self.core, float), ends[None]).min())
        return float(nearest) - self.radius

    def clears(self, a: Point, b: Point) -> bool:
        """Whether the segment a-b stays outside the obstacle (first by its enclosing circle)."""
        centre, reach = self.enclosing_circle
        if _point_segment_distances(centre[None], np.array([[a, b]], float))[0, 0] >= reach:
            return True
        return self.segment_clearance(a, b) >= -1e-9

    def record(self) -> dict:
        """The obstacle as JSON."""
        return {"name": self.name, "core": [[round(x, DECIMALS), round(y, DECIMALS)] for x, y in self.core],
                "radius": round(self.radius, DECIMALS)}


@dataclass(frozen=True)
class Block:
    """A box in the room's way (thesis 7.3.1): ``size`` its width (across its front), depth and
    height, ``position`` its centre on the floor, ``facing`` the direction its front faces,
    ``base`` the height of its underside (a box on a table stands on the table's top)."""

    name: str
    size: tuple[float, float, float]
    position: Point
    facing: float = 0.0
    base: float = 0.0

    def corners(self) -> tuple[Point, ...]:
        """Its footprint's corners in the room (inches)."""
        width, depth, _ = self.size
        outline = [(-width / 2, -depth / 2), (width / 2, -depth / 2), (width / 2, depth / 2), (-width / 2, depth / 2)]
        return _placed(outline, Place(self.name, self.position, self.facing))


#: ``--obstacle NAME:WIDTHxDEPTHxHEIGHT@X,Y[,FACING][+BASE]``, e.g. ``crate:30x12x30@62,106``.
BLOCK_SYNTAX = "NAME:WIDTHxDEPTHxHEIGHT@X,Y[,FACING][+BASE] (inches, degrees), e.g. crate:30x12x30@62,106"


def parse_block(text: str) -> Block:
    """A block from its command-line form (:data:`BLOCK_SYNTAX`); ValueError says what is wrong."""
    name, colon, rest = text.partition(":")
    size, at, where = rest.partition("@")
    where, plus, base = where.partition("+")
    if not (colon and at and name.isidentifier() and name == name.lower()):
        raise ValueError(f"expected {BLOCK_SYNTAX}, got {text!r}")
    try:
        numbers = [float(v) for v in size.lower().split("x")]
        place = [float(v) for v in where.split(",")]
        raised = float(base) if plus else 0.0
    except ValueError:
        raise ValueError(f"expected numbers in {BLOCK_SYNTAX}, got {text!r}") from None
    if len(numbers) != 3 or min(numbers) <= 0 or len(place) not in (2, 3) or raised < 0 \
            or not all(math.isfinite(v) for v in (*numbers, *place, raised)):
        raise ValueError(f"expected three positive sizes and a position (and a facing), {BLOCK_SYNTAX}; got {text!r}")
    return Block(name, tuple(numbers), (place[0], place[1]), place[2] if len(place) == 3 else 0.0, raised)


# --- the room -------------------------------------------------------------------------------

@dataclass(frozen=True)
class Place:
    """Where a support or receiver stands: its centre (inches) and the direction (degrees) its
    front faces."""

    name: str
    position: Point
    facing: float

    def point(self, offset: float, distance: float) -> Point:
        """The point ``distance`` from the centre, ``offset`` degrees off the facing."""
        x, y = np.asarray(self.position, float) + distance * _unit(self.facing + offset)
        return (float(x), float(y))


@dataclass(frozen=True)
class Room:
    """A room read from its descriptor: places, obstacles and the planner's numbers."""

    name: str
    path: Path
    size: Point
    start: Point
    start_heading: float
    places: dict[str, Place]
    supports: tuple[str, ...]            # the placed supports
    receivers: tuple[str, ...]           # the placed receivers that are always there: every one is an obstacle
    on_call: tuple[str, ...]             # the placed receivers there only in their own scenes: robots that receive with their own grasp (section 7.3.2)
    front_only: frozenset[str]           # receivers approached only from the front: humans (section 4.6.2)
    obstacles: dict[str, Obstacle]       # every placed receiver, ground-standing support and block, inflated
    blocks: tuple[Block, ...]            # the boxes in the way: the descriptor's obstacles, then the extra ones
    grid_step: float
    robot_radius: float
    approach_distance: dict[str, float]  # "object" and "receiver": target centre to Nexi's centre

    @property
    def placed_receivers(self) -> tuple[str, ...]:
        """Every placed receiver: those always there, then those on call."""
        return (*self.receivers, *self.on_call)

    def fail(self, field_path: str, message: str) -> KBError:
        """An error naming the room's file, entry and field."""
        return Validator(self.path, f"room '{self.name}'").fail(field_path, message)


def load_room(kb, name: str | None = None) -> Room:
    """The room of a loaded knowledge base (``engine.load_kb()``): the only one, or ``name``,
    with the descriptor's ``obstacles`` and the knowledge base's extra ones (``kb.blocks``:
    the command line's ``--obstacle``) as blocks.

    Footprints: a standing support's is the outline of its top (computed from its parts); a
    receiver's is a circle of the room's ``footprints`` radius, else the rectangle of its
    ``receiving.cavity_opening``. Each is turned to the place's facing and inflated by Nexi's
    radius.
    """
    rooms = {entry.name: entry for entry in kb.descriptors.rooms}
    if not rooms:
        raise KBError("the knowledge base has no room: add a descriptor of kind 'room' (see kb/descriptors/room/lab.yaml)")
    if name is None and len(rooms) > 1:
        raise KBError(f"the knowledge base has {len(rooms)} rooms ({', '.join(rooms)}): name one")
    entry = rooms.get(name) if name is not None else next(iter(rooms.values()))
    if entry is None:
        raise KBError(f"unknown room {name!r} (known: {', '.join(rooms)})")
    data, navigation = entry.data, entry.data["navigation"]
    radius = float(navigation["robot_radius"])
    places = {key: Place(key, _point(value["position"]), float(value["facing"]) % 360.0)
              for key, value in data["places"].items()}
    supports = tuple(e.name for e in kb.descriptors.supports if e.name in places)
    receiver_entries = [e for e in kb.descriptors.agents if e.name in places and "receiver" in e.data["roles"]]
    obstacles = {}
    for agent in receiver_entries:
        place, footprint = places[agent.name], entry.get("footprints", {}).get(agent.name)
        if footprint is not None:
            obstacles[agent.name] = Obstacle(agent.name, (place.position,), float(footprint) + radius)
        else:  # the descriptors' check guarantees a cavity opening
            width, depth = agent.data["receiving"]["cavity_opening"]
            corners = [(-width / 2, -depth / 2), (width / 2, -depth / 2), (width / 2, depth / 2), (-width / 2, depth / 2)]
            obstacles[agent.name] = Obstacle(agent.name, _placed(corners, place), radius)
    for support in supports:
        top = kb.support_tops.get(support)
        if top is not None and top["height"] > 0:  # stands on the ground; the floor's top is the ground
            obstacles[support] = Obstacle(support, _placed(top["polygon"], places[support]), radius)
    blocks = tuple(Block(key, tuple(float(v) for v in value["box"]), _point(value["position"]),
                         float(value.get("facing", 0.0)), float(value.get("base", 0.0)))
                   for key, value in (data.get("obstacles") or {}).items()) + tuple(getattr(kb, "blocks", ()))
    fail = Validator(entry.path, f"room '{entry.name}'").fail
    for block in blocks:
        if not (block.name.isidentifier() and block.name == block.name.lower()):
            raise fail(f"obstacles.{block.name}", "an obstacle's name must be a lowercase identifier (it names it in the rules)")
        if block.name in obstacles or block.name in places:
            raise fail(f"obstacles.{block.name}", "an obstacle's name must differ from every place's and obstacle's")
        obstacles[block.name] = Obstacle(block.name, block.corners(), radius)
    room = Room(
        name=entry.name, path=entry.path, size=_point(data["size"]),
        start=_point(data["robot_start"]["position"]), start_heading=float(data["robot_start"]["heading"]) % 360.0,
        places=places, supports=supports,
        receivers=tuple(e.name for e in receiver_entries if not _on_call(e)),
        on_call=tuple(e.name for e in receiver_entries if _on_call(e)),
        front_only=frozenset(e.name for e in receiver_entries if e.data["agent_type"] == "human"),
        obstacles=obstacles, blocks=blocks, grid_step=float(navigation["grid_step"]), robot_radius=radius,
        approach_distance={key: float(value) for key, value in navigation["approach_distance"].items()},
    )
    if min(room.size) < 2 * radius:
        raise room.fail("navigation.robot_radius", f"Nexi ({2 * radius:g} in across) does not fit in the "
                                                   f"{room.size[0]:g} x {room.size[1]:g} in room")
    return room


def _point(values) -> Point:
    return (float(values[0]), float(values[1]))


def _placed(outline, place: Place) -> tuple[Point, ...]:
    """A footprint given in its descriptor's frame, turned to the place's facing and moved there."""
    angle = math.radians(place.facing - DESCRIPTOR_FRONT)
    rotation = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    points = np.asarray(outline, float) @ rotation.T + np.asarray(place.position, float)
    return tuple((float(x), float(y)) for x, y in points)


# --- the grid and A* ------------------------------------------------------------------------

START, SINK = "start", "sink"


class _Grid:
    """The free points of the room's grid as an 8-connected networkx graph.

    The grid spans the area Nexi's centre may reach (``robot_radius`` in from the walls). A
    point is free when it clears every obstacle by half a diagonal step: since the distance to
    an obstacle changes no faster than one moves, every grid edge between two free points then
    clears the obstacles too. Start and goal points join the graph by segments checked exactly.
    """

    def __init__(self, room: Room, obstacles: list[Obstacle]):
        self.room, self.obstacles = room, obstacles
        step, radius = room.grid_step, room.robot_radius
        self.xs = np.arange(radius, room.size[0] - radius + 1e-9, step)
        self.ys = np.arange(radius, room.size[1] - radius + 1e-9, step)
        columns, rows = len(self.xs), len(self.ys)
        graph = nx.grid_2d_graph(columns, rows)
        nx.set_edge_attributes(graph, step, "weight")
        graph.add_edges_from(
            (edge for i in range(columns - 1) for j in range(rows - 1)
             for edge in (((i, j), (i + 1, j + 1)), ((i + 1, j), (i, j + 1)))),
            weight=step * math.sqrt(2))
        nodes = list(graph.nodes)
        points = np.array([(self.xs[i], self.ys[j]) for i, j in nodes])
        free = self.clears(points, margin=step * math.sqrt(2) / 2)
        graph.remove_nodes_from(node for node, ok in zip(nodes, free) if not ok)
        self.graph = graph
        self.positions: dict = {node: (float(self.xs[node[0]]), float(self.ys[node[1]])) for node in graph}

    def clears(self, points: np.ndarray, margin: float = 0.0) -> np.ndarray:
        """Which points Nexi's centre may occupy: inside the walls and clear of every obstacle."""
        radius, (width, depth) = self.room.robot_radius, self.room.size
        inside = ((points[:, 0] >= radius) & (points[:, 0] <= width - radius)
                  & (points[:, 1] >= radius) & (points[:, 1] <= depth - radius))
        for obstacle in self.obstacles:
            inside &= obstacle.clearance(points) >= margin
        return inside

    def blocker(self, point: Point) -> str:
        """Why Nexi's centre cannot be at ``point``: the obstacle it lies in, or the walls."""
        for obstacle in self.obstacles:
            if obstacle.clearance([point])[0] < 0:
                return f"it lies inside the inflated {obstacle.name}"
        return f"it lies less than {self.room.robot_radius:g} in (Nexi's radius) from a wall"

    def in_sight(self, a: Point, b: Point) -> bool:
        """Whether Nexi's centre can go straight from ``a`` to ``b`` (both inside the walls)."""
        return all(obstacle.clears(a, b) for obstacle in self.obstacles)

    def join(self, node, point: Point) -> None:
        """Add ``point`` as ``node``, joined to the grid points around it that are in sight."""
        self.positions[node] = point
        self.graph.add_node(node)
        step = self.room.grid_step
        i0 = int(math.floor((point[0] - self.xs[0]) / step))
        j0 = int(math.floor((point[1] - self.ys[0]) / step))
        for neighbour in ((i, j) for i in range(i0 - 1, i0 + 3) for j in range(j0 - 1, j0 + 3)):
            there = self.positions.get(neighbour)  # None where the grid point is blocked
            if there is not None and self.in_sight(point, there):
                self.graph.add_edge(node, neighbour, weight=math.dist(point, there))

    def shortest_path(self, start: Point, goals: list[Point]) -> tuple[int, list[Point]]:
        """A* from ``start`` to the nearest reachable of ``goals``: (its index, the grid path).

        Every goal is joined to one sink at no cost; the heuristic, the distance to the nearest
        goal, stays admissible. Raises ``nx.NetworkXNoPath`` when no goal can be reached.
        """
        goal_nodes = [("goal", index) for index in range(len(goals))]
        added, ends = [START, SINK, *goal_nodes], {SINK, *goal_nodes}
        try:
            self.join(START, start)
            for node, goal in zip(goal_nodes, goals):
                self.join(node, goal)
                self.graph.add_edge(node, SINK, weight=0.0)
                if self.in_sight(start, goal):
                    self.graph.add_edge(START, node, weight=math.dist(start, goal))
            targets = np.array(goals, float)

            def heuristic(node, _sink) -> float:
                if node in ends:
                    return 0.0
                return float(np.hypot(*(targets - self.positions[node]).T).min())

            path = nx.astar_path(self.graph, START, SINK, heuristic=heuristic, weight="weight")
            return path[-2][1], [self.positions[node] for node in path[:-1]]
        finally:
            self.graph.remove_nodes_from(node for node in added if node in self.graph)
            for node in added:
                self.positions.pop(node, None)

    def smoothed(self, path: list[Point]) -> list[Point]:
        """The path's waypoints: from each, straight on to the farthest later point in sight
        (which also drops collinear points)."""
        waypoints, index = [path[0]], 0
        while index < len(path) - 1:
            reach = next((j for j in range(len(path) - 1, index + 1, -1) if self.in_sight(path[index], path[j])),
                         index + 1)  # the next point is always in sight: it is a grid edge or a checked join
            waypoints.append(path[reach])
            index = reach
        return waypoints


# --- routes ---------------------------------------------------------------------------------

@dataclass(frozen=True)
class Leg:
    """One leg of a route: from the previous pose to a goal pose facing the target.

    ``approach`` is the direction the target was approached from (``asked`` is what was
    asked); ``forced_front`` is true when the target is approached only from the front (a
    human, section 4.6.2), whatever was asked.
    """

    target: str
    kind: str                     # "object" (at its support's place) or "receiver"
    approach: str
    asked: str
    goal: Point
    waypoints: list[Point]        # start to goal, inches
    length: float                 # inches
    final_heading: float          # degrees, facing the target
    forced_front: bool

    def record(self) -> dict:
        """The leg as JSON."""
        return {"target": self.target, "kind": self.kind, "approach": self.approach, "asked": self.asked,
                "goal": _rounded(self.goal), "waypoints": [_rounded(p) for p in self.waypoints],
                "length": round(self.length, DECIMALS), "final_heading": round(self.final_heading, DECIMALS),
                "forced_front": self.forced_front}


@dataclass(frozen=True)
class Route:
    """Nexi's two legs in a scene: to the object, then to the receiver."""

    room: Room
    support: str
    receiver: str
    legs: tuple[Leg, Leg]
    obstacles: tuple[Obstacle, ...]  # the inflated obstacles the legs avoid

    @property
    def length(self) -> float:
        """Both legs' length in inches."""
        return sum(leg.length for leg in self.legs)

    def record(self) -> dict:
        """The route as JSON: ``{"scene", "legs", "obstacles"}``."""
        return {"scene": {"room": self.room.name, "support": self.support, "receiver": self.receiver,
                          "start": _rounded(self.room.start), "start_heading": round(self.room.start_heading, DECIMALS)},
                "legs": [leg.record() for leg in self.legs],
                "obstacles": [obstacle.record() for obstacle in self.obstacles]}


def _rounded(point: Point) -> list[float]:
    return [round(point[0], DECIMALS), round(point[1], DECIMALS)]


def _on_call(entry) -> bool:
    """A receiver that is in the room only when it receives: a robot that takes the object with
    its own grasp (its descriptor's ``receiving.own_grasp``)."""
    return bool((entry.data.get("receiving") or {}).get("own_grasp"))


def scene_obstacles(room: Room, support: str, receiver: str | None = None) -> list[Obstacle]:
    """What Nexi keeps out of in a scene on ``support`` (to ``receiver``): every receiver that
    is always there, the scene's receiver, the support itself when it stands on the ground
    (only the scene's own support is in the room), every block."""
    called = [receiver] if receiver in room.on_call else []
    names = [*room.receivers, *called, *([support] if support in room.obstacles else []), *(b.name for b in room.blocks)]
    return [room.obstacles[name] for name in names]


#: Spacing (inches) of the points along the hands' way from a goal to its target that must
#: clear the obstacles.
PATH_STEP = 2.0


def blocked_approaches(room: Room) -> list[tuple[str, str, str, tuple[str, ...]]]:
    """Every approach of strategy steps 1 and 5 that has no usable goal, as (target, support,
    approach, blockers): the target ``object`` (at the support's place) or a receiver, in a
    scene on ``support``.

    A goal (:data:`APPROACH_OFFSETS`, at the approach distance) is usable when Nexi may stand
    there — inside the walls, clear of every obstacle — and the way from it to the target's
    centre, as wide as Nexi, crosses no obstacle but the target's own (the support it reaches
    over, or the receiver itself). The blockers: for each goal, ``walls``, the obstacle it lies
    in or the first obstacle across its way, without repeats. Whether the goal can be reached
    from where Nexi starts is the route planner's (:func:`plan_route`), not checked here.
    """
    found = []
    for support in room.supports:
        targets = [("object", room.places[support], OBJECT_APPROACHES, support)]
        targets += [(name, room.places[name], RECEIVER_APPROACHES, name) for name in room.placed_receivers]
        for target, place, approaches, own in targets:
            kind = "object" if target == "object" else "receiver"
            obstacles = scene_obstacles(room, support, None if kind == "object" else target)
            for approach in approaches:
                blockers = _blockers(room, obstacles, place, room.approach_distance[kind], approach, own)
                if all(blockers):
                    found.append((target, support, approach, tuple(dict.fromkeys(blockers))))
    return found


def _blockers(room: Room, obstacles: list[Obstacle], target: Place, distance: float, approach: str,
              own: str) -> list[str]:
    """For each goal of an approach to ``target``: what blocks it ('' where nothing does)."""
    goals = np.array([target.point(offset, distance) for offset in APPROACH_OFFSETS[approach]])
    radius, (width, depth) = room.robot_radius, room.size
    blockers = np.where((goals[:, 0] < radius) | (goals[:, 0] > width - radius) | (goals[:, 1] < radius)
                        | (goals[:, 1] > depth - radius), "walls", "").astype(object)
    for obstacle in obstacles:
        blockers[(blockers == "") & obstacle.covers(goals)] = obstacle.name
    # the hands' way: points from each goal to the target's centre, nearest the goal first
    steps = max(1, int(math.ceil(distance / PATH_STEP)))
    shares = np.linspace(0.0, 1.0, steps + 1)
    centre = np.asarray(target.position, float)
    ways = goals[:, None, :] + (centre - goals)[:, None, :] * shares[None, :, None]
    first = np.full(len(goals), np.inf)
    first_name = np.full(len(goals), "", dtype=object)
    for obstacle in obstacles:
        if obstacle.name == own:
            continue
        crossed = obstacle.covers(ways.reshape(-1, 2)).reshape(len(goals), -1)
        where = np.where(crossed.any(axis=1), crossed.argmax(axis=1), np.inf)
        nearer = where < first
        first[nearer], first_name[nearer] = where[nearer], obstacle.name
    blockers[blockers == ""] = first_name[blockers == ""]
    return [str(b) for b in blockers]


def plan_route(room: Room, support: str, receiver: str, object_approach: str = "front",
               receiver_approach: str = "front") -> Route:
    """Nexi's route in the scene of ``support`` and ``receiver``: from its start to the object
    (standing at the support's place) from ``object_approach`` (front, side or any), then to
    the receiver from ``receiver_approach`` (front or any; humans always from the front).

    "side" is the side (90 degrees off the facing) with the shorter path; "any" the goal round
    the approach circle with the shortest path. Raises :class:`KBError` naming the goal when
    no goal is free or none can be reached.
    """
    if support not in room.supports:
        raise room.fail("places", f"no place for support {support!r} (placed supports: {', '.join(room.supports)})")
    if receiver not in room.placed_receivers:
        raise room.fail("places", f"no place for receiver {receiver!r} (placed receivers: {', '.join(room.placed_receivers)})")
    for asked, known, what in ((object_approach, OBJECT_APPROACHES, "object"), (receiver_approach, RECEIVER_APPROACHES, "receiver")):
        if asked not in known:
            raise KBError(f"the approach to the {what} must be one of {', '.join(known)}, got {asked!r}")
    obstacles = scene_obstacles(room, support, receiver)
    grid = _Grid(room, obstacles)
    if not grid.clears(np.array([room.start]))[0]:
        raise room.fail("robot_start.position", f"Nexi cannot start at {_words(room.start)}: {grid.blocker(room.start)}")
    to_object = _leg(grid, room.start, room.places[support], "object", object_approach, forced=False)
    to_receiver = _leg(grid, to_object.goal, room.places[receiver], "receiver", receiver_approach,
                       forced=receiver in room.front_only)
    return Route(room, support, receiver, (to_object, to_receiver), tuple(obstacles))


def _leg(grid: _Grid, start: Point, target: Place, kind: str, asked: str, forced: bool) -> Leg:
    approach = "front" if forced else asked
    distance = grid.room.approach_distance[kind]
    goals = [target.point(offset, distance) for offset in APPROACH_OFFSETS[approach]]
    free = [goal for goal, ok in zip(goals, grid.clears(np.array(goals))) if ok]
    where = f"the {approach} approach to the {target.name} ({distance:g} in from its centre at {_words(target.position)})"
    if not free:
        reasons = "; ".join(f"{_words(goal)}: {grid.blocker(goal)}" for goal in goals[:2])
        more = f" (and {len(goals) - 2} more goals round it)" if len(goals) > 2 else ""
        raise grid.room.fail(f"places.{target.name}", f"no free goal for {where}: {reasons}{more}")
    try:
        index, path = grid.shortest_path(start, free)
    except nx.NetworkXNoPath:
        goal_words = f"the goal {_words(free[0])}" if len(free) == 1 else f"any of the {len(free)} free goals"
        raise grid.room.fail(f"places.{target.name}", f"no path from {_words(start)} to {goal_words} of {where}: "
                                                      "obstacles and walls close it off") from None
    waypoints = grid.smoothed(path)
    length = sum(math.dist(a, b) for a, b in zip(waypoints, waypoints[1:]))
    goal = free[index]
    return Leg(target.name, kind, approach, asked, goal, waypoints, length, _heading(goal, target.position), forced)


def _words(point: Point) -> str:
    """A point in a message, to a tenth of an inch."""
    return f"({round(point[0], 1):g}, {round(point[1], 1):g})"


# --- drawing ----------------------------------------------------------------------------------

def draw_route(route: Route, path: Path, title: str | None = None) -> None:
    """A top view of the route as a PNG (Figure 4-13): the room, the inflated obstacles, the
    places, both legs, and the start and goal poses with their headings."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import Polygon, Rectangle

    room = route.room
    width, depth = room.size
    figure = Figure(figsize=(9, 9 * depth / width + 0.8), dpi=100)
    FigureCanvasAgg(figure)
    axes = figure.add_subplot()
    axes.add_patch(Rectangle((0, 0), width, depth, fill=False, linewidth=2, edgecolor="black"))
    radius = room.robot_radius
    axes.add_patch(Rectangle((radius, radius), width - 2 * radius, depth - 2 * radius, fill=False,
                             linestyle=":", edgecolor="grey", label=f"reach of Nexi's centre ({radius:g} in from the walls)"))
    for index, obstacle in enumerate(route.obstacles):
        axes.add_patch(Polygon(_inflated_outline(obstacle), closed=True, facecolor="#f4c7c3", edgecolor="#c0392b",
                               alpha=0.8, label="obstacles, inflated by Nexi's radius" if index == 0 else None))
        if len(obstacle.core) > 2:
            axes.add_patch(Polygon(obstacle.core, closed=True, facecolor="#c0392b", alpha=0.6))
    for place in room.places.values():
        marker = "o" if place.name in room.placed_receivers else "s"
        axes.plot(*place.position, marker=marker, color="black", markersize=4)
        axes.annotate(place.name, place.position, textcoords="offset points", xytext=(5, 4), fontsize=8)
    for leg, colour in zip(route.legs, ("#1f77b4", "#2ca02c")):
        xs, ys = zip(*leg.waypoints)
        axes.plot(xs, ys, "-o", color=colour, markersize=3, linewidth=2,
                  label=f"to the {leg.target} ({leg.approach}): {leg.length:.0f} in")
        _pose(axes, leg.goal, leg.final_heading, colour)
    _pose(axes, room.start, room.start_heading, "black")
    axes.annotate("start", room.start, textcoords="offset points", xytext=(-10, -14), fontsize=8)
    axes.set_xlim(-6, width + 6)
    axes.set_ylim(-6, depth + 6)
    axes.set_aspect("equal")
    axes.set_xlabel("x (in)")
    axes.set_ylabel("y (in)")
    axes.set_title(title or f"room '{room.name}': {route.support} to {route.receiver}", fontsize=10)
    axes.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize=8, frameon=False)
    figure.tight_layout()
    figure.savefig(path)


def _pose(axes, position: Point, heading: float, colour: str) -> None:
    """A pose: a dot and an arrow along its heading."""
    tip = np.asarray(position) + 12 * _unit(heading)
    axes.annotate("", xy=tuple(tip), xytext=position, arrowprops={"arrowstyle": "-|>", "color": colour, "linewidth": 1.5})


def _inflated_outline(obstacle: Obstacle, samples: int = 48) -> np.ndarray:
    """The outline of an obstacle: the convex hull of circles round its core's corners."""
    angles = np.linspace(0, 2 * math.pi, samples, endpoint=False)
    circle = obstacle.radius * np.column_stack([np.cos(angles), np.sin(angles)])
    points = np.concatenate([circle + corner for corner in np.asarray(obstacle.core, float)])
    if len(obstacle.core) == 1:
        return points
    from scipy.spatial import ConvexHull

    return points[ConvexHull(points).vertices]
