"""Executing a strategy's 8 steps in a simulated scene, and what physics says happened.

The verdict comes from the simulated bodies — contacts, positions, velocities — never from the
answer set: a strategy the reasoner rejects can be executed too, to see whether physics agrees.
Driving is kinematic (the base, the hands and what they hold are moved together along the
path); everything the hands do is simulated.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from engine.answers import ENDS, TOP, UNDER, Approach, Extend, Grasp, HandOver, Release, Turn

from . import flat_palms, regrasp
from ._pybullet import pb
from .units import inches, metres
from .receivers import Grasping, Rods
from .hand import PALM, confine, orientation_from
from .world import World

#: How far (inches) what the hands hold keeps off what it must pass: the ball on a rod's tip it
#: is threaded onto, the robot's own body it is drawn back toward.
CLEARANCE = 1.0
#: The rays that find where a hand coming in meets the object (:func:`_first_met`): this far
#: apart (inches) over the hand's leading faces, cast from this far behind its pose.
LANDING_RAYS = 0.1
LANDING_RUN = 1000.0


@dataclass
class StepResult:
    """One executed step: its value, whether physics let it happen, and what was seen."""

    step: int
    value: str
    ok: bool
    detail: str


@dataclass
class Outcome:
    """How an executed strategy ended."""

    steps: list[StepResult]
    final: str                      # delivered, dropped, held, not picked up, unstable (:func:`verdict`)
    detail: str                     # e.g. "inside the bin", "on the floor at (52, 71)"
    expected: str                   # what the release mode counts as delivered
    position: list[float]           # the object's centre at the end (inches)
    simulated_seconds: float
    wall_seconds: float
    failed_step: int | None = None

    @property
    def success(self) -> bool:
        """Delivered, by the strategy as planned (every step done): not by an accident after
        a failed step."""
        return self.final == "delivered" and len(self.steps) == 8 and all(step.ok for step in self.steps)


class _Perception:
    """Perception noise: where the object is believed to be, and each hand's placement bias."""

    def __init__(self, physics: dict, seed: int, noisy: bool | float, recalibrated: bool = False):
        rng = np.random.default_rng(seed)
        noise = physics["noise"]
        scale = float(noisy)  # True: the noise of physics.yaml; a number scales it
        self.object_offset = rng.normal(0, noise["object_position"] * scale, 3)
        self.hand_bias = {side: rng.normal(0, noise["hand_position"] * scale, 3) for side in ("left", "right")}
        if recalibrated:  # section 4.10.4: after a sensor error the hands are recalibrated
            self.hand_bias = {side: np.zeros(3) for side in self.hand_bias}


def execute(world: World, values: Sequence, seed: int = 0, noisy: bool | float = False, on_step=None,
            recalibrated: bool = False) -> Outcome:
    """Execute the 8 step values (typed, :mod:`engine.answers`) in ``world``. ``noisy``:
    perception noise (True: as kb/sim/physics.yaml has it; a number scales it);
    ``recalibrated`` clears the hands' placement bias (the object's pose error stays)."""
    started = time.perf_counter()
    values = list(values)
    perception = _Perception(world.physics, seed, noisy, recalibrated)
    runner = _Runner(world, values, perception)
    results: list[StepResult] = []
    for number, value in enumerate(values, start=1):
        ok, detail = runner.run(number, value)
        results.append(StepResult(number, str(value), ok and world.unstable is None, world.unstable or detail))
        if on_step:
            on_step(world, results[-1])
        if not ok or world.unstable:
            break
    world.settle()
    final, detail = verdict(world)
    failed = next((r.step for r in results if not r.ok), None)
    if final != "delivered" and failed is None:
        failed = 7 if len(results) == 8 else len(results)
    return Outcome(results, final, detail, runner.expected(),
                   [round(v, 2) for v in world.object_position()], round(world.time, 3),
                   round(time.perf_counter() - started, 3), failed)


@dataclass
class PickUp:
    """How a pick-up went (the first four steps, as a training trial tries them, section 4.10.1):
    whether the object came away and stayed in the hands, and how much it moved in them."""

    steps: list[StepResult]
    held: bool                      # clear of its support and still in the hands after the hold
    slip: float                     # in the held part moved relative to the hand, grasp to end of hold
    turn: float                     # degrees it turned relative to the hand over the same time
    unstable: str | None            # the simulation became unstable (not a verdict on the strategy)
    simulated_seconds: float
    wall_seconds: float

    @property
    def failed_step(self) -> int | None:
        """The first step physics did not let happen, if any."""
        return next((r.step for r in self.steps if not r.ok), None)


def pick_up(world: World, values: Sequence, seed: int = 0, noisy: bool = False) -> PickUp:
    """Execute approach, extension, grasp and retraction (typed values) in ``world``, hold the object
    ``training.hold`` seconds, and measure how far the held part moved in the hand from the
    moment the grasp closed."""
    started = time.perf_counter()
    values = list(values)
    runner = _Runner(world, values, _Perception(world.physics, seed, noisy))
    results: list[StepResult] = []
    grasped = None
    for number, value in enumerate(values, start=1):
        ok, detail = runner.run(number, value)
        results.append(StepResult(number, str(value), ok and world.unstable is None, world.unstable or detail))
        if not results[-1].ok:
            break
        if number == 3:
            grasped = _held_link(world, runner)
    held, slip, turn = False, 0.0, 0.0
    if len(results) == len(values) == 4 and all(r.ok for r in results):
        before = _pose_in_hand(world, runner, grasped)
        world.step(world.physics["training"]["hold"])
        held = world.holding(runner.hands_used) and not world.touching(world.support_bodies + [world.floor])
        slip, turn = _pose_change(before, _pose_in_hand(world, runner, grasped))
    return PickUp(results, held and world.unstable is None, round(slip, 3), round(turn, 2), world.unstable,
                  round(world.time, 3), round(time.perf_counter() - started, 3))


def _held_link(world: World, runner: "_Runner") -> tuple[int, int]:
    """The (body, link) of the grasped part nearest the first hand: what the slip is measured on."""
    part = runner.grasp.part
    candidates = world.obj.part_bodies(part) if part else [(body, -1) for body in world.obj.bodies]
    hand = world.hands[runner.hands_used[0]]
    return min(candidates, key=lambda pair: float(np.linalg.norm(world.link_pose(*pair)[0] - hand.target)))


def _pose_in_hand(world: World, runner: "_Runner", link: tuple[int, int]):
    """The pose of ``link`` in the frame of the first hand (metres, quaternion)."""
    hand = pb.getBasePositionAndOrientation(world.hands[runner.hands_used[0]].body, physicsClientId=world.client)
    position, orientation = world.link_pose(*link)
    inverse = pb.invertTransform(*hand)
    return pb.multiplyTransforms(*inverse, metres(list(position)), orientation)


def _pose_change(before, after) -> tuple[float, float]:
    """How far (in) and by how much (degrees) a pose in the hand's frame changed."""
    distance = inches(float(np.linalg.norm(np.array(after[0]) - np.array(before[0]))))
    dot = min(1.0, abs(float(np.dot(before[1], after[1]))))
    return distance, math.degrees(2 * math.acos(dot))


class _Runner:
    """The motions of each step, and the physical checks after them."""

    def __init__(self, world: World, values: list, perception: _Perception):
        self.world = world
        self.values = values
        self.perception = perception
        self.hands_used: list[str] = []
        self._grab_sides: dict = {}            # a power grab's approach and member axis, once chosen
        self._turn_hands: dict[str, str] = {}  # a regrasp's handle in each hand, once chosen
        self.grasp = values[2] if len(values) > 2 else None
        release = values[6] if len(values) > 6 else None
        self.release_mode = release.mode if isinstance(release, Release) else None
        # the receiver's capability the strategy delivers with (None: it has none for this release)
        self.delivery = world.receiver.capability(self.release_mode) if world.receiver is not None else None

    def expected(self) -> str:
        """What the strategy's release counts as delivered."""
        return self.delivery.expected() if self.delivery is not None else "delivered"

    # -- perception -------------------------------------------------------------------------
    def perceived_points(self, part: str | None = None) -> np.ndarray:
        points = self.world.part_points(part) if part else self.world.object_points()
        return points + self.perception.object_offset

    def _rigid_parts(self) -> list[str] | None:
        """The parts a two-hand press of the whole object squeezes and a lift takes up, where
        that is not all of it (:meth:`sim_check.bodies.ObjectModel.rigid_parts`)."""
        return self.world.obj.model.rigid_parts()

    def _squeezable_points(self) -> np.ndarray:
        """Where two hands pressing the whole object squeeze it: its rigid parts
        (:meth:`_rigid_parts`), or all of it."""
        parts = self._rigid_parts()
        return self.perceived_points() if parts is None else np.vstack([self.perceived_points(part) for part in parts])

    def _squeezable_bodies(self) -> list[int]:
        """The bodies a two-hand press of the whole object stops at (a guarded move): the rigid
        parts'; a hand that meets a rope first pushes it aside."""
        parts = self._rigid_parts()
        if parts is None:
            return self.world.obj.all_bodies()
        return list(dict.fromkeys(body for part in parts for body in self.world.part_body_ids(part)))

    def _off_support(self) -> bool:
        """Whether the lift has taken the object off what it rested on: nothing of it (or of its
        rigid parts, :meth:`_rigid_parts`: a rope may trail) touches the support or the floor,
        and no hanging support holds it."""
        world = self.world
        below = world.support_bodies + [world.floor]
        parts = self._rigid_parts()
        resting = world.touching(below) if parts is None else bool(world.touching_parts(below) & set(parts))
        return not resting and not world.hanging

    def _with_bias(self, goals: dict) -> dict:
        return {side: (position + self.perception.hand_bias[side], orientation) for side, (position, orientation) in goals.items()}

    # -- the steps --------------------------------------------------------------------------
    def run(self, number: int, value) -> tuple[bool, str]:
        if number in (1, 5):
            return self.approach(number, value)
        if number == 2:
            return self.extend_to_object(value)
        if number == 3:
            return self.close_grasp(value)
        if number == 4:
            return self.retract_with_object(value)
        if number == 6:
            return self.extend_to_receiver(value)
        if number == 7:
            return self.release(value)
        if number == 8:
            return self.withdraw()
        return False, f"unknown step {number} ({value})"

    def approach(self, number: int, value) -> tuple[bool, str]:
        if number == 1:
            blocked = self.world.base_runs_into()
            if blocked:
                return False, f"the robot cannot stand there to face the object: its base runs into {', '.join(blocked)}"
            return True, f"at the object, facing it ({value.direction})"
        receiver = self.world.receiver
        if receiver is None:
            return False, "no receiver in the scene"
        world = self.world
        target = (self.delivery or receiver).target()
        regrasped = ""
        if isinstance(self.grasp, Grasp) and isinstance(self.grasp.target, Turn):
            # Figure 3-1b-c on the way, halfway there, clear of the support and the receiver
            start = np.array([world.base_place.x, world.base_place.y])
            _carry(world, start + (target[:2] - start) / 2, world.base_place.facing)
            turned, how = self._regrasp(self.grasp.target)
            if not turned:
                return False, how
            regrasped = f"on the way {how}; "
        direction = target[:2] - np.array([world.base_place.x, world.base_place.y])
        base_heading = math.radians(world.base_place.facing)
        forward = np.array([math.cos(base_heading), math.sin(base_heading)])
        left = np.array([-forward[1], forward[0]])
        front = receiver.front()
        offset = front[:2] if receiver.approach == "front" or value.direction == "front" else -direction / np.linalg.norm(direction)
        if not (receiver.approach == "front" or value.direction == "front") and self.delivery is not None:
            # from the nearest side the held object fits the receiver from, if it says
            points = world.object_points()[:, :2]
            sides = self.delivery.sides(float(np.ptp(points @ forward)), float(np.ptp(points @ left)))
            if sides:
                offset = max(sides, key=lambda side: float(side @ offset))
        # stop where the held object comes 3 in short of the target (the extension brings it
        # the rest of the way), and no nearer than the safe delivery distance
        held = world.object_position()[:2] - np.array([world.base_place.x, world.base_place.y])
        ahead, aside = float(held @ forward), float(held @ left)
        distance = max(world.physics["robot"]["delivery_distance"], ahead + 3.0)
        heading = math.degrees(math.atan2(-offset[1], -offset[0]))
        new_left = np.array([offset[1], -offset[0]])  # the robot's left when it faces -offset
        goal = target[:2] + offset * distance - new_left * aside
        self._carry_above(receiver)
        _carry(world, goal, heading)
        # a large object would end up inside the receiver's body: stop short, clear of it
        for _ in range(40):
            if world.clearance(receiver.rigid()) > 1.0:
                break
            distance += 1.0
            _carry(world, target[:2] + offset * distance - new_left * aside, heading)
        blocked = world.base_runs_into()
        if blocked:
            return False, f"the robot cannot stand there to face the receiver: its base runs into {', '.join(blocked)}"
        world.step(0.5)
        if self.hands_used and not world.holding(self.hands_used):
            return False, "the object fell while the robot drove to the receiver"
        return True, f"{regrasped}in front of the {receiver.name}, {distance:.0f} in from its target"

    def _carry_above(self, receiver) -> None:
        """Raise what the hands hold (within H) until its bottom clears the top of what
        receives it by 2 in, so it is carried over the receiver's edges, not into them."""
        world = self.world
        top = max(inches(pb.getAABB(body, physicsClientId=world.client)[1][2]) for body in receiver.receiving_bodies())
        rise = top + 2.0 - float(world.object_points()[:, 2].min())
        if rise > 0:
            lift = np.array([0.0, 0.0, min(rise, self._room_above())])
            world.move_hands({side: (world.hands[side].target + lift, None) for side in self.hands_used},
                             speed=world.physics["hands"]["speed"] / 2)

    def _room_above(self) -> float:
        """How far the hands in use can rise with the whole hand still inside H (inches)."""
        world = self.world
        return max(0.0, min(world.reach[1] - world.hands[side].vertical_extent()[1] for side in self.hands_used))

    def _grasp_axis(self) -> np.ndarray:
        heading = math.radians(self.world.base_place.facing)
        return np.array([-math.sin(heading), math.cos(heading), 0.0])  # the robot's left

    def _grasp_poses(self, value, clearance: float) -> dict[str, tuple[np.ndarray, list[float]]]:
        """Hand poses for a grasp: a power grab's palm ``clearance`` inches off the member it
        takes; two hands' fingertips ``clearance`` inches off the faces they press, the U's
        closing axis vertical (both fingertips of a hand on its face; side by side on a hung
        member thinner than the opening; the palms on the ends of a long one), at the press height:
        the object's middle (moved into H if the hands need little, :meth:`_within_h`), its top
        edge under the lower fingertip, or its ends low over the support)."""
        hands = self.world.physics["hands"]
        if value.target == UNDER:
            return self._scoop_poses(clearance)
        if isinstance(value.target, Turn):   # a regrasp: each hand takes the handle on its side
            return {side: self._handle_pose(part, clearance) for side, part in self._handles_by_hand(value.target).items()}
        reach_out = hands["palm"][2] / 2 + hands["finger_length"]   # palm centre to fingertips
        part = value.part
        points = self.perceived_points(part) if part else self._squeezable_points()
        left = self._press_axis(points) if part else self._grasp_axis()
        low, high = points.min(axis=0), points.max(axis=0)
        centre = (low + high) / 2
        if value.hands == 1:
            hand = self.hands_used[0] if self.hands_used else self._one_hand(part)  # chosen once, at the extension
            return {hand: self._grab_pose(part, clearance)}
        spread = float(np.max((points - centre) @ left))
        spread_other = float(np.max((points - centre) @ -left))
        # at the middle; on a surface, with the hand's lower edge just clear of it
        height = centre[2]
        resting_on = float(self.perceived_points()[:, 2].min())   # the whole object's bottom
        lowest = resting_on + hands["palm"][0] / 2 + hands["support_clearance"]
        resting = self.world.touching(self.world.support_bodies + [self.world.floor])
        if resting:
            height = max(height, lowest)
        finger = (hands["palm"][0] - hands["opening"]) / 2
        if value.target == TOP:   # the lower fingertip half over the top edge (Figure 4-20b)
            height = high[2] + hands["palm"][0] / 2 - finger / 2
        elif value.target == ENDS:  # low on the ends
            height = lowest
        base = np.array([centre[0], centre[1], height])
        across = np.array([0.0, 0.0, 1.0])   # the U's closing axis: both fingertips on the face
        if not resting and value.target not in (TOP, ENDS) and high[2] - low[2] < hands["opening"]:
            # a hung member thinner than the U's opening passes between the fingertips: where the
            # palms reach its ends before the two hands' fingertips meet, the palms press them;
            # else the fingertips go side by side, both on its edge
            if spread + spread_other > 2 * hands["finger_length"]:
                reach_out = hands["palm"][2] / 2
            else:
                across = np.cross(left, across)
        poses = {"left": (base + left * (spread + reach_out + clearance), orientation_from(-left, across)),
                 "right": (base - left * (spread_other + reach_out + clearance), orientation_from(left, across))}
        if value.target in (TOP, ENDS):
            return poses
        aimed = self._within_h(poses)
        if across[2] != 1.0:   # the fingertips side by side on a hung member's edge
            return aimed
        return self._land_fingertips(aimed, poses, points, left, lowest if resting else None, clearance,
                                     [part] if part else self._rigid_parts())

    def _land_fingertips(self, aimed: dict, poses: dict, points: np.ndarray, left: np.ndarray, lowest: float | None,
                         clearance: float, parts: list[str] | None) -> dict:
        """Two hands' press poses, moved across the press where the press as ``aimed`` would not
        hold so that the fingertips land where the object stands out most toward each hand.
        Friction holds an object between two pushes only if the line between the two places
        they meet it lies within the friction cone at both (the antipodal condition,
        :meth:`_press_holds`): a box's faces or a ball's sides pressed at their middle meet it
        so. A lump's outermost places can lie between the U's fingertips or beside them, and
        each hand comes on until an edge or a corner of it meets the object at a slant, and the
        two pushes squeeze it out or turn it. Then each hand moves along the face to the place
        (its points within ``hands.landing_depth`` of the object's extent toward it) nearest the
        other hand's, both hands up or down alike (the palm's lower edge kept at ``lowest`` or
        above on a surface) until their lower or their upper fingertips are level with those
        places; the first of those two presses that holds and lies within reach is taken. Where
        neither holds, the same is tried with each hand's place the one whose face turns most
        squarely toward it (a lump's outermost places nearest each other can lie on a slanted
        flank); else the aimed press."""
        hands = self.world.physics["hands"]
        spec = self.world.hands["left"].spec
        hulls = self._press_hulls(parts)
        if self._press_holds(aimed, hulls):
            return aimed
        along = np.cross([0.0, 0.0, 1.0], left)   # level, across the press: the fingertips' length
        outward = {"left": left, "right": -left}  # from the object toward each hand
        outermost = {}
        for side, way in outward.items():
            out = points @ way
            outermost[side] = points[out >= out.max() - hands["landing_depth"]]
        plane = {side: np.column_stack([found @ along, found[:, 2]]) for side, found in outermost.items()}

        def nearest() -> dict:
            return {side: plane[side][int(np.argmin(np.linalg.norm(plane[side] - plane[other].mean(axis=0), axis=1)))]
                    for side, other in (("left", "right"), ("right", "left"))}

        def squarest() -> dict:
            return {side: plane[side][int(np.argmax(_facing(hulls, found, outward[side])))] for side, found in outermost.items()}

        tip = spec.opening / 2 + spec.finger_thickness / 2      # a fingertip's middle, off the palm's centre
        middle = float(np.mean([position[2] for position, _ in poses.values()]))
        for choose in (nearest, squarest):   # the second only where the first lands no press that holds
            aims = choose()
            level = float(np.mean([place[1] for place in aims.values()]))
            for height in sorted((level + tip, level - tip), key=lambda h: abs(h - middle)):
                if lowest is not None and height < lowest:
                    continue
                landed = self._within_h({side: (np.array([*(position + along * (aims[side][0] - float(position @ along)))[:2], height]),
                                                orientation) for side, (position, orientation) in poses.items()})
                # within reach at the face, whatever the clearance, so that every call decides alike
                at_face = {side: (position - outward[side] * clearance, orientation) for side, (position, orientation) in landed.items()}
                if all(self.world.reachable(side, *pose) for side, pose in at_face.items()) and self._press_holds(landed, hulls):
                    return landed
        return aimed

    def _press_hulls(self, parts: list[str] | None) -> list[tuple[np.ndarray, np.ndarray, float]]:
        """The convex pieces of ``parts`` (all if None) as perceived (:meth:`World.part_hulls`
        moved by the perception's offset), each with the friction of the hand's rubber on its
        material (Bullet multiplies the two): what :func:`_first_met` casts its rays against."""
        materials, rubber = self.world.physics["materials"], self.world.hands["left"].spec.friction
        return [(normals, offsets + normals @ self.perception.object_offset, rubber * materials[material]["friction"])
                for normals, offsets, material in self.world.part_hulls(parts)]

    def _press_holds(self, poses: dict, hulls: list) -> bool:
        """Whether two hands at ``poses``, coming in along their palms' normals, would first meet
        the object (:func:`_first_met`) at two places the line between which lies within the
        friction cone at both."""
        inset = self.world.physics["hands"]["landing_inset"]
        spec = self.world.hands["left"].spec
        met = {side: _first_met(hulls, spec, position, orientation, inset) for side, (position, orientation) in poses.items()}
        if met["left"] is None or met["right"] is None:
            return False
        line = met["left"][0] - met["right"][0]
        line /= max(float(np.linalg.norm(line)), 1e-9)
        return all(float(normal @ way) >= math.cos(math.atan(friction))
                   for (_, normal, friction), way in ((met["left"], line), (met["right"], -line)))

    def _handles_by_hand(self, turn: Turn) -> dict[str, str]:
        """A regrasp's handles by the hand that takes each: the one further to the robot's left
        for the left hand (chosen once, at the extension, where the handles are seen then)."""
        if not self._turn_hands:
            left = self._grasp_axis()
            first, second = sorted((turn.top, turn.free), key=lambda part: -float(self.perceived_points(part).mean(axis=0) @ left))
            self._turn_hands = {"left": first, "right": second}
        return self._turn_hands

    def _handle_pose(self, part: str, clearance: float) -> tuple[np.ndarray, list[float]]:
        """A regrasp's hold on a ring handle (Figure 3-1a: the fingers through the handles): the
        palm ``clearance`` inches in front of the ring's face on the robot's side, at the rim
        farthest from the object's centre, the U's fingers closing across the tube in the ring's
        plane, one outside the ring and one through its hole. Turned a quarter turn to bring
        this ring on top, the rim held is the ring's top and the finger in the hole is under it:
        the object hangs on that finger."""
        world = self.world
        heading = math.radians(world.base_place.facing)
        forward = np.array([math.cos(heading), math.sin(heading), 0.0])
        points = self.perceived_points(part)
        centre = points.mean(axis=0)
        axis = _ring_axis(points)
        axis = axis if float(axis @ forward) >= 0 else -axis      # from the robot's side through the hole
        outward = centre - self.perceived_points().mean(axis=0)
        outward -= axis * float(outward @ axis)
        outward /= np.linalg.norm(outward)
        tube = float(np.ptp(points @ axis)) / 2
        rim = centre + outward * (float(np.max((points - centre) @ outward)) - tube)   # on the tube's middle line
        palm_half = world.physics["hands"]["palm"][2] / 2
        position = rim - axis * (tube + palm_half + clearance)
        return position, _orientation(axis, np.cross(axis, outward))

    def _scoop_poses(self, clearance: float, under: float | None = None) -> dict[str, tuple[np.ndarray, list[float]]]:
        """A scoop's palm poses (:func:`sim_check.flat_palms.scoop_poses`) at the object as perceived."""
        hands = self.world.physics["hands"]
        points = self.perceived_points()
        return flat_palms.scoop_poses(self.world.hands, points, self._grasp_axis(), float(points[:, 2].min()), clearance,
                                      hands["scoop_tilt"], hands["support_clearance"], under)

    def _scooped(self) -> bool:
        """Whether the grasp is a scoop: the object lies on the palms, nothing holds it from the sides."""
        return isinstance(self.grasp, Grasp) and self.grasp.target == UNDER

    def _spread(self) -> float:
        """How far the palms draw apart to let what lies on them fall between them: the held
        object's half-width along the robot's left, and a hand's length."""
        points = self.world.object_points()
        along = points @ self._grasp_axis()
        spec = self.world.hands[self.hands_used[0]].spec
        return float(along.max() - along.min()) / 2 + spec.palm_height + spec.finger_length

    def _within_h(self, poses: dict[str, tuple[np.ndarray, list[float]]]) -> dict[str, tuple[np.ndarray, list[float]]]:
        """Two hands' press moved up or down, both alike, as little as the whole hands need to lie
        inside the safe range H, if that is at most ``hands.press_shift`` (else unchanged: out of
        reach); whether a press off the middle holds is left to the physics."""
        spec, reach = self.world.hands["left"].spec, self.world.reach
        shift = max((confine(spec, position, orientation, reach)[2] - position[2] for position, orientation in poses.values()),
                    key=abs)
        if abs(shift) > self.world.physics["hands"]["press_shift"]:
            return poses
        return {side: (position + [0.0, 0.0, shift], orientation) for side, (position, orientation) in poses.items()}

    def _enters_the_u(self, value) -> bool:
        """Whether two hands' press takes a hung member narrower than the U's opening both
        across the press and up and down (the fingers would straddle it, not press it)."""
        if value.target in (TOP, ENDS) or self.world.touching(self.world.support_bodies + [self.world.floor]):
            return False
        points = self.perceived_points(value.part) if value.part else self.perceived_points()
        left = self._press_axis(points) if value.part else self._grasp_axis()
        side_by_side = np.cross(left, [0.0, 0.0, 1.0])
        opening = self.world.physics["hands"]["opening"]
        return float(np.ptp(points[:, 2])) < opening and float(np.ptp(points @ side_by_side)) < opening

    def _press_axis(self, points: np.ndarray) -> np.ndarray:
        """The direction two hands press a member along (from the right hand to the left):
        across the member's run when it runs level (pressed along its run the palms would meet
        what it joins, or squeeze it lengthwise), else the robot's left."""
        left = self._grasp_axis()
        run = np.linalg.svd(points - points.mean(axis=0), full_matrices=False)[2][0]
        if abs(run[2]) > 0.7:
            return left
        across = np.array([-run[1], run[0], 0.0]) / np.linalg.norm(run[:2])
        return across if float(across @ left) >= 0 else -across

    def _one_hand(self, part: str | None) -> str:
        """The hand a one-handed grasp uses: the one whose shoulder is nearer the part."""
        centre = (self.perceived_points(part) if part else self.perceived_points()).mean(axis=0)
        return min(("right", "left"), key=lambda side: float(np.linalg.norm(self.world.shoulder(side)[:2] - centre[:2])))

    def _grab_pose(self, part: str | None, clearance: float) -> tuple[np.ndarray, list[float]]:
        """A power grab's hand pose: the U's fingers straddle the member, the palm against it.
        A rope is taken at its middle, from above when it lies on a surface, else from the
        robot's side across its run; a ring (or handle) from outside it, at the
        first of these sides where the hand is clear of the rest of the object: the robot's,
        above (not when the hand rises to it: an upward extension), the side it sticks out to,
        below. The side and the hand's orientation are chosen once (at the extension), where
        the member is seen then; later calls follow the member with them."""
        world = self.world
        heading = math.radians(world.base_place.facing)
        forward = np.array([math.cos(heading), math.sin(heading), 0.0])
        chosen = self._grab_sides.get(part)
        whole = self.perceived_points()
        points = self.perceived_points(part) if part else whole
        centre, part_centre = whole.mean(axis=0), points.mean(axis=0)
        outward = part_centre - centre
        outward[2] = 0
        side = outward / np.linalg.norm(outward) if np.linalg.norm(outward) > 1.0 else -forward
        if part in world.obj.rope_links:
            chain = [np.array(p) for p in world.part_points(part)]
            middle = len(chain) // 2
            point = chain[middle] + self.perception.object_offset
            # the rope's run: the direction its links spread along most (a hung rope sways)
            links = np.array(chain)
            axis = np.linalg.svd(links - links.mean(axis=0), full_matrices=False)[2][0]
            radius = next(r.radius for r in world.obj.model.ropes if r.part == part)
            if abs(axis[2]) < 0.7 and world.touching(world.support_bodies + [world.floor]):
                approach = np.array([0.0, 0.0, -1.0])     # lying on a surface: from above
            else:   # hanging: from the robot's side, across the run
                across = forward - axis * float(forward @ axis)
                across[2] = 0.0
                approach = across / np.linalg.norm(across) if np.linalg.norm(across) > 0.3 else -side
            if chosen is not None:
                approach, axis, _ = chosen
        elif chosen is not None:
            approach, axis, standoff = chosen
            centre_part = points.mean(axis=0)
            point = centre_part - approach * float(np.max((points - centre_part) @ -approach))
            radius = standoff
        else:
            others = [world.part_points(name, surface=True) + self.perception.object_offset
                      for name in world.obj.part_names() if name != part]
            others = np.vstack(others) if others else np.zeros((0, 3))
            rising = isinstance(self.values[1], Extend) and self.values[1].direction == "upward"
            sides = [-forward] + ([] if rising else [np.array([0.0, 0.0, 1.0])]) + [side, np.array([0.0, 0.0, -1.0])]
            room = world.physics["hands"]["palm"][0] / 2 + 0.5
            radius = 0.0  # the point is on the member's surface
            member = None if part in world.obj.model.ring_parts() else self._member_grab(points, others, sides, room)
            if member is not None:
                point, approach, axis, radius = member
            else:
                point, approach, axis = _ring_grab(points, others, sides, room)
        self._grab_sides[part] = (approach, axis, radius)
        palm_half = world.physics["hands"]["palm"][2] / 2
        position = point - approach * (palm_half + radius + clearance)
        return position, _orientation(approach, axis)

    def _member_grab(self, points: np.ndarray, others: np.ndarray, sides: list[np.ndarray], room: float):
        """Where a hand takes a member that is not a ring (a body, a rod): (the point of its
        surface the palm faces, the approach direction, the hand's z axis, how far the palm
        stays off that point), at the first of ``sides`` where the U can close on it — the
        member fits between the fingers (its least width across the approach within the
        opening), the hand's 6 in in front of it are ``room`` clear of the object's other parts,
        and the fingers stay above the surface it rests on (from above, the palm stops short so
        that they do, if they still reach ``grip_depth`` down the member) — or None."""
        world, hands = self.world, self.world.physics["hands"]
        spec = world.hands["left"].spec
        centre = points.mean(axis=0)
        resting = world.touching(world.support_bodies + [world.floor])
        floor = float(self.perceived_points()[:, 2].min()) + hands["support_clearance"] if resting else -math.inf
        for wanted in sides:
            outward = wanted / np.linalg.norm(wanted)
            approach = -outward
            closing, width = _thinnest_across(points, approach)
            if width > spec.opening - hands["support_clearance"]:
                continue
            reach = float(np.max((points - centre) @ outward))
            point = centre + outward * reach
            gap = _distance_to_segment(others, point, point + outward * 6.0) if len(others) else math.inf
            if gap < room:
                continue
            up = np.cross(approach, closing)
            orientation = _orientation(approach, up)
            palm = point - approach * (spec.palm_thickness / 2)
            low = world.hands["left"].vertical_extent(palm, orientation)[0]
            standoff = 0.0
            if low < floor:
                if approach[2] > -0.5:
                    continue   # from the side the lower finger would go into the support
                standoff = (floor - low) / -approach[2]
                if spec.finger_length - standoff < min(hands["grip_depth"], reach):
                    continue
            return point, approach, up, standoff
        return None

    def extend_to_object(self, value) -> tuple[bool, str]:
        if not isinstance(self.grasp, Grasp):
            return False, "no grasp follows"
        if self._scooped():   # hands that open flat lay their fingers flat for a scoop
            self.world.lay_flat(["left", "right"])
        contact = self._with_bias(self._grasp_poses(self.grasp, clearance=0.0))
        if not all(self.world.reachable(side, position, orientation) for side, (position, orientation) in contact.items()):
            return False, "the grasp's target lies outside the safe range H or the arms' reach"
        # clear of the fingers (they stick out of the palm), first in front of the object, level
        # with the goal (forward) or below the object (upward), then in to the goal
        world = self.world
        goals = self._with_bias(self._grasp_poses(self.grasp, clearance=3.0))
        self.hands_used = sorted(goals)
        heading = math.radians(world.base_place.facing)
        forward = np.array([math.cos(heading), math.sin(heading), 0.0])
        margin = world.physics["hands"]["palm"][2] + 3.0

        def in_front(poses, points):
            """The poses pulled back toward the robot until in front of ``points``."""
            nearest = float(np.min(points @ forward)) - margin
            return {side: (position - forward * max(0.0, float(position @ forward) - nearest), orientation)
                    for side, (position, orientation) in poses.items()}

        if value.direction != "upward":
            world.move_hands(in_front(goals, self.perceived_points()))
            world.move_hands(goals)
            return True, f"hands extended ({value})"
        # upward: the hands rise the last ``rise`` inches to the grasp: they go down in front of
        # the object and its support, in under the grasp, then up
        rise = world.physics["hands"]["rise"]
        under = {side: (position - [0, 0, rise], orientation) for side, (position, orientation) in goals.items()}
        if any(position[2] < world.reach[0] for position, _ in under.values()):
            return False, "the hands cannot rise to the grasp from inside the safe range H"
        support = world.support_points()
        for poses in (in_front(under, np.vstack([self.perceived_points(), support])), under, goals):
            world.move_hands(poses)
        blocked = max(float(np.linalg.norm(world.hand_position(side) - world.hands[side].target)) for side in goals)
        if blocked > 1.0:
            return False, f"the hands could not rise to the object: something under it stopped them {blocked:.1f} in short"
        return True, f"hands extended ({value})"

    def close_grasp(self, value) -> tuple[bool, str]:
        world = self.world
        slow = world.physics["hands"]["speed"] / 2
        if value.hands == 1:
            part, side = value.part, self.hands_used[0]
            if part is None:
                return False, f"a power grab takes a part, not the {value.target}"
            # the U goes on over the member until its palm meets it (a guarded move: Nexi feels
            # the contact in its motor currents; a tenth of an inch past where it should meet
            # it), then the fingers close
            goals = self._with_bias(self._grasp_poses(value, clearance=-0.1))
            if not world.move_hands(goals, speed=slow, guard=world.part_body_ids(part), guard_links=(PALM,)):
                return False, "the part lies outside the safe range H or the arms' reach"
            if not world.grip(side, part):
                return False, f"the fingers closed but do not grip the {part.replace('_', ' ')}: it is not between them"
            world.step(0.3)
            return True, f"the fingers grip the {part.replace('_', ' ')}"
        if value.target == UNDER:
            return self._scoop()
        if isinstance(value.target, Turn):
            return self._grip_handles(value)
        if value.target == ENDS:
            pushed, detail = self._push_across(value)
            if not pushed:
                return False, detail
        # both hands close on the object along their palms' normals until each touches it (a
        # guarded move), then press it with the press force: friction holds it between them
        if self._enters_the_u(value):
            # a hung member narrower than the U both ways would pass between the fingers (and the
            # two hands' fingertips meet before the palms reach its ends): the fingers close
            # first, and their tips press it
            world.close_fingers([world.hands[side] for side in ("left", "right")])
        goals = self._with_bias(self._grasp_poses(value, clearance=-1.0))
        guard = world.obj.all_bodies() if value.part else self._squeezable_bodies()
        reachable = world.move_hands(goals, speed=slow, guard=guard, guard_force=0.02)
        for side in ("left", "right"):
            world.hands[side].press()
        world.step(0.5)
        touched = [side for side in ("left", "right") if world.hands[side].touching(world.obj.all_bodies())]
        if len(touched) < 2:
            where = "" if reachable else " (a hand's goal lies outside the safe range H or the arm's reach)"
            return False, (f"only the {touched[0]} hand touches the object" if touched else "neither hand touches the object") + where
        return True, "both hands press the object"

    def _grip_handles(self, value) -> tuple[bool, str]:
        """A regrasp's grasp (Figure 3-1a): each hand's U goes on over its handle until the palm
        meets it (a guarded move, as a power grab's), then both hands' fingers close."""
        world = self.world
        handles = self._handles_by_hand(value.target)
        goals = self._with_bias(self._grasp_poses(value, clearance=-0.1))
        guard = [body for part in handles.values() for body in world.part_body_ids(part)]
        if not world.move_hands(goals, speed=world.physics["hands"]["speed"] / 2, guard=guard, guard_links=(PALM,)):
            return False, "a handle lies outside the safe range H or the arms' reach"
        world.close_fingers([world.hands[side] for side in handles])
        loose = [part for side, part in handles.items() if not world.hands[side].holds(world.part_body_ids(part))]
        if loose:
            return False, f"the fingers closed but do not grip the {' or the '.join(p.replace('_', ' ') for p in loose)}"
        world.step(0.3)
        return True, "each hand grips a handle"

    def _regrasp(self, turn: Turn) -> tuple[bool, str]:
        """Figure 3-1b-c: turn the object between the hands until ``turn.top`` is over its centre
        of mass, then let go of ``turn.free``; from here the hand on the top handle carries it."""
        by_part = {part: side for side, part in self._handles_by_hand(turn).items()}
        keep, free = by_part[turn.top], by_part[turn.free]
        turned, how = regrasp.turn_over(self.world, keep, free, turn.top)
        if not turned:
            return False, how
        alone, let_go = regrasp.let_one_go(self.world, keep, free)
        if not alone:
            return False, let_go
        self.hands_used = [keep]
        return True, f"{how}; {let_go}"

    def _scoop(self) -> tuple[bool, str]:
        """A scoop (Figure 4-4b): both palms slide in under the object from its two sides, low
        over its support, toward ``scoop_gap`` inches from its centre line, each stopping where
        it pushes the object harder than ``scoop_force``, then eases back ``scoop_ease`` inches (a
        scoop bears the object, it does not squeeze it): what curves up from the support rides
        up onto them, what stands flat on it stops them and stays."""
        world = self.world
        hands = world.physics["hands"]
        goals = self._with_bias(self._scoop_poses(0.0, under=hands["scoop_gap"]))
        world.move_hands(goals, speed=hands["speed"] / 2, guard=world.obj.all_bodies(), guard_force=hands["scoop_force"])
        flat_palms.part_palms(world, ["left", "right"], self._grasp_axis(), hands["scoop_ease"], speed=hands["speed"] / 4)
        world.step(0.3)
        touched = [side for side in ("left", "right") if world.hands[side].touching(world.obj.all_bodies())]
        if len(touched) < 2:
            return False, (f"only the {touched[0]} palm bears the object" if touched else
                           "neither palm bears the object: they stopped against its sides")
        if world.touching(world.support_bodies + [world.floor]):
            return True, "both palms touch the object; it still rests on its support"
        return True, "the object rests on both palms"

    def _push_across(self, value) -> tuple[bool, str]:
        """Push and Collect's push (Table 4.2: one hand pushes the object across a surface to
        the other): the left hand presses the object's end and pushes it ``push_distance``
        toward the right hand, which waits that far beyond the other end. Physics says whether
        it slid across its support (rule 6) — it may rest on none, or tip instead."""
        world = self.world
        hands = world.physics["hands"]
        push = hands["push_distance"]
        toward = -self._grasp_axis()  # from the left hand to the right
        goals = self._with_bias(self._grasp_poses(value, clearance=0.2))  # the fingertips just off the ends
        waiting = {"left": goals["left"], "right": (goals["right"][0] + toward * push, goals["right"][1])}
        world.move_hands(waiting)
        if not world.touching(world.support_bodies):
            return False, "the object rests on no surface to push it across (rule 6)"
        before_position, before_rotation = world.object_position(), world.object_rotation()
        world.hands["left"].press(normal=toward)
        world.move_hands({"left": (world.hands["left"].target + toward * (push + 0.2), None)}, speed=hands["speed"] / 2)
        world.step(0.2)
        slid = float((world.object_position() - before_position) @ toward)
        tilt = world.tipped_since(before_rotation)
        if tilt > hands["push_tilt"]:
            return False, f"pushed at its end, the object tipped {tilt:.0f} deg instead of sliding across its support"
        if slid < push / 2 or not world.touching(world.support_bodies):
            return False, f"the object did not slide across its support (it moved {slid:.1f} in)"
        return True, f"pushed {slid:.1f} in across its support"

    def retract_with_object(self, value) -> tuple[bool, str]:
        world = self.world
        lift = world.physics["robot"]["lift"]
        before = world.object_position()
        direction = -1 if world.maneuver_direction(value.maneuver) == "downward" else 1
        # the hands the maneuver moves: a one-hand retraction moves one, whatever holds the object
        moving = self.hands_used[:world.maneuver_hands(value.maneuver) or len(self.hands_used)]
        # lift (or lower) by `lift`, then on until the object clears its support, within H; a lift
        # that no point of the object followed (the table under it, a clip above it, the hands
        # sliding along it) is the last: the robot sees the object stay (motion capture), and going
        # on would only drive the hands harder against what holds it
        follows = world.physics["robot"]["retract_follow"] * lift
        clear = False
        heights = world.object_points()[:, 2]
        for _ in range(8):
            goals = {side: (world.hands[side].target + [0, 0, direction * lift], None) for side in moving}
            within = world.move_hands(goals, speed=world.physics["hands"]["speed"] / 2)
            world.step(0.3)
            clear = self._off_support()
            heights, before_lift = world.object_points()[:, 2], heights
            followed = float(np.max((heights - before_lift) * direction)) >= follows
            if clear or not within or not followed or not world.holding(self.hands_used):
                break
        moved = world.object_position() - before
        if not world.holding(self.hands_used) or not clear:
            where = (" (its support still holds it)" if world.hanging or world.touching(world.support_bodies) else
                     " (it lies on the floor)" if world.touching([world.floor]) else "")
            return False, "the object stayed behind or slipped out of the hands" + where
        if moved[2] * direction < 1.0:
            return False, f"the hands did not take the object {'down' if direction < 0 else 'up'} ({moved[2]:+.1f} in)"
        return True, f"the object came away with the hands ({moved[2]:+.1f} in)"

    def extend_to_receiver(self, value) -> tuple[bool, str]:
        world = self.world
        delivery = self.delivery
        if delivery is None:
            return False, f"the {world.receiver.name} has nothing that takes an object {self.release_mode or 'so'}"
        if isinstance(delivery, Rods):
            return self._thread_ring(value)
        # what the hands hold is brought to the goal: the rigid parts, a rope hanging from them
        parts = self._rigid_parts()
        points = world.object_points() if parts is None else np.vstack([world.part_points(part) for part in parts])
        centre = (points.min(axis=0) + points.max(axis=0)) / 2
        half_height = (points[:, 2].max() - points[:, 2].min()) / 2
        delta = delivery.goal(centre, half_height) - centre
        delta[2] = min(delta[2], self._room_above())  # within H
        delta = _clear_of_receiver(world, world.object_points(surface=True), delta)
        # up first, then across, then down: over the receiver's edges, not through them
        up, down = np.array([0, 0, max(delta[2], 0.0)]), np.array([0, 0, min(delta[2], 0.0)])
        reachable = True
        for move in (up, delta - up - down, down):
            goals = {side: (world.hands[side].target + move, None) for side in self.hands_used}
            reachable &= world.move_hands(goals)
        world.step(0.3)
        self._hold_still()
        delivery.receive(world)
        if not world.holding(self.hands_used):
            return False, "the object slipped out of the hands on the way"
        # whether the object is where it can be received is physics' to say at the release
        return True, "the object is over the receiver" if reachable else "as far toward the receiver as the arms reach"

    def _hold_still(self) -> None:
        """The hands hold the object still until it is at rest (``simulation.rest_speed``: a
        part dangling from what they hold still swings from the carry), at most
        ``robot.hold_still`` seconds — a giver waits for it before the receiver reaches."""
        world = self.world
        world.wait_for_rest(world.physics["simulation"]["rest_speed"], world.physics["robot"]["hold_still"], 0.1)

    def _thread_ring(self, value) -> tuple[bool, str]:
        """Loop a ring the hands leave free over the nearer of the receiver's rods: turn the
        wrist so the ring faces the rod, bring the hole in front of the tip, slide it on."""
        world, receiver = self.world, self.world.receiver
        ring = _free_ring(world, self.grasp)
        if ring is None:
            return False, "no free ring to hang the object by"
        front = receiver.front()
        ring_points = world.part_points(ring)
        ring_centre = ring_points.mean(axis=0)
        rod = min(receiver.rods, key=lambda r: float(np.linalg.norm(r.tip[:2] - ring_centre[:2])))
        # a ring held flat between two palms is first tilted on edge (its axis level), then turned
        axis = _tilt_level(world, self.hands_used, _ring_axis(ring_points))
        _turn_held(world, self.hands_used, axis, -front)
        # Out in front of the tip at the height carried (over or under the rods, not through
        # them), far enough that nothing held reaches past the tip's ball, then level with it;
        # then onto the rod in 1 in moves. Every move is corrected by where the ring and the
        # object are seen to be (the motion capture's closed loop): an object carried across
        # turns a little in the hands, so how far it reaches past the ring is measured again
        # before each move out in front; the hole clears the tip by little.
        def standoff() -> float:
            centre = world.part_points(ring).mean(axis=0)
            behind = float(np.max((centre - world.object_points()) @ front))  # how far it reaches toward the receiver
            return max(4.0, behind + rod.tip_radius + CLEARANCE)

        def out_in_front(height: float | None):
            out = rod.tip + front * standoff()
            if height is not None:
                out[2] = height
            return out

        carried = world.part_points(ring).mean(axis=0)[2]
        out = out_in_front(None)
        self._step_back_for(ring, [np.array([out[0], out[1], carried]), out], front)
        for goal in (lambda: out_in_front(carried), lambda: out_in_front(None)):
            if not self._move_ring(ring, goal):
                return False, "the end effector lies outside the safe range H or the arms' reach"
        reach_past = standoff()
        for inch in range(int(reach_past) + 4):
            if not self._move_ring(ring, lambda: rod.tip + front * (reach_past - 1.0 - inch)):
                return False, "the end effector lies outside the safe range H or the arms' reach"
        centre = world.part_points(ring).mean(axis=0)
        hole = _distance_to_segment(centre[None, :], rod.tip, rod.root)
        where = f"{receiver.label}'s {rod.name.replace('_', ' ')}"
        if hole > 1.0:
            return False, f"the {ring.replace('_', ' ')} did not go over {where} ({hole:.1f} in off its rod)"
        return True, f"the {ring.replace('_', ' ')} is around {where}"

    def _step_back_for(self, part: str, goals: list[np.ndarray], away: np.ndarray) -> None:
        """Drive the base back along ``away`` (horizontal) as far as it takes for the object,
        moved so that ``part``'s centre is at each of ``goals``, to clear the robot's own body
        by :data:`CLEARANCE`: what the hands hold out in front of a receiver close by would
        otherwise be pulled into the robot."""
        world = self.world
        robot = world.physics["robot"]
        centre = np.array([world.base_place.x, world.base_place.y])
        points, at = world.object_points(), world.part_points(part).mean(axis=0)
        back = max(backing_needed(points + (goal - at), centre, robot["base_radius"] + CLEARANCE,
                                   robot["base_height"] + CLEARANCE, away[:2]) for goal in goals)
        if back > 0:
            _carry(world, centre + away[:2] / np.linalg.norm(away[:2]) * back, world.base_place.facing)
            world.step(0.2)

    def _move_ring(self, ring: str, goal) -> bool:
        """Move the hands until the ring's centre is at ``goal()`` (a function: the goal is
        looked at again after each move), in at most three corrected moves; False if the
        hands would leave H or the arms' reach."""
        world = self.world
        for _ in range(3):
            delta = goal() - world.part_points(ring).mean(axis=0)
            if np.linalg.norm(delta) < 0.1:
                break
            goals = {side: (world.hands[side].target + delta, None) for side in self.hands_used}
            if not world.move_hands(goals, speed=world.physics["hands"]["speed"] / 2):
                return False
        return True

    def release(self, value) -> tuple[bool, str]:
        world = self.world
        if isinstance(self.delivery, Grasping) and isinstance(value.mode, HandOver):
            return self._hand_over(value.mode.grasp)
        taken = self.delivery.take(world) if self.delivery is not None else []
        world.let_go(self.hands_used)
        if self._scooped():   # the palms draw apart under it, or toss it first
            tossed = value.maneuver == "toss"
            (flat_palms.toss if tossed else flat_palms.part_palms)(world, self.hands_used, self._grasp_axis(), self._spread())
            done = "the palms tossed it and drew apart" if tossed else "the palms drew apart"
        else:
            self._back_off(2.5)   # the open fingers slide off what they held
            done = "the hands let go"
        world.step(0.3)
        closed = f"; the {world.receiver.label}'s hands are under it ({len(taken)})" if taken else ""
        return True, done + closed

    def _hand_over(self, grasp: Grasp) -> tuple[bool, str]:
        """A hand-over to a robot (section 7.3.2): the receiver extends its hands to the object
        where the giver holds it and closes its own grasp on it (the motions of steps 2 and 3,
        run in the scene as the receiving robot's); the giver eases its hold (presses no more,
        its hands 0.1 in back) and lets go only once the receiver's contacts bear ``bears`` of
        the object's weight; else it takes hold again and the step fails."""
        world, taker = self.world, self.delivery
        view, name = taker.view, self.world.receiver.label
        view.time = world.time
        receiving = _Runner(view, [Approach("front"), Extend("forward", grasp.hands), grasp], self.perception)
        for number, value in ((2, receiving.values[1]), (3, grasp)):
            ok, detail = receiving.run(number, value)
            world.time = view.time
            if not ok:
                return False, f"{name}'s {'extension' if number == 2 else 'grasp'} failed: {detail}"
        eased = self._ease(0.1)
        world.step(0.5)
        weight = world.object_weight()
        borne = world.support_from(taker.hand_bodies()) / weight if weight > 0 else 0.0
        if borne < taker.spec["bears"]:
            self._ease(-0.1, eased)
            return False, f"{name}'s grasp bears {100 * borne:.0f} % of the object's weight: the hands keep hold"
        world.let_go(self.hands_used)
        self._back_off(2.5)
        world.step(0.3)
        return True, f"{name}'s {grasp.maneuver.replace('_', ' ')} bears the object ({100 * borne:.0f} % of its weight); the hands let go"

    def _ease(self, distance: float, pressed: list[str] | None = None) -> list[str]:
        """The giver's hands back off ``distance`` inches along their palms' normals, pressing
        no more (negative: forward again, pressing as before the hands in ``pressed``); the
        hands that were pressing."""
        world = self.world
        if pressed is None:
            pressed = [side for side in self.hands_used if world.hands[side].pressing is not None]
            for side in pressed:
                world.hands[side].unpress()
        self._back_off(distance, speed=world.physics["hands"]["speed"] / 4)
        if distance < 0:
            for side in pressed:
                world.hands[side].press()
        return pressed

    def _back_off(self, distance: float, speed: float | None = None) -> None:
        """The hands in use move ``distance`` inches back along their palms' normals."""
        self.world.move_hands({side: (self.world.hands[side].target - self.world.hands[side].rotation()[:, 0] * distance, None)
                               for side in self.hands_used}, speed=speed)

    def withdraw(self) -> tuple[bool, str]:
        """Away from the delivered object: further apart, then up, then back to rest — a hand
        whose straight way down to rest runs into the receiver (out of a cavity whose rim is
        above the rest pose) or passes the delivered object within the hand's own reach (its
        fingers would brush it) first goes back over it, at the height it rose to."""
        world = self.world
        world.step(0.5)  # the released object settles first
        world.move_hands({side: (world.hands[side].target + self._away(side) * 3.0, None) for side in self.hands_used})
        world.move_hands({side: (world.hands[side].target + [0, 0, 8.0], None) for side in self.hands_used})
        rest = {side: world.rest_pose(side) for side in self.hands_used}
        over = {side: (np.array([pose[0][0], pose[0][1], world.hands[side].target[2]]), None)
                for side, pose in rest.items() if self._blocked(world.hands[side], pose[0])}
        if over:
            world.move_hands(over)
        world.move_hands(rest)
        if world.touching(world.robot_hands()):
            # an object larger than the reach (a 36 in ball) still leans on the hands at rest:
            # the robot backs away from it, the hands with it
            backed = _back_away(world, world.physics["robot"]["back_away"])
            return True, f"the hands are back at rest; the robot backed {backed:.0f} in away from the object"
        return True, "the hands are back at rest"

    def _away(self, side: str) -> np.ndarray:
        """The way a hand backs off what it let go: against its palm's normal, or outward from
        under it after a scoop."""
        if self._scooped():
            return -flat_palms.inward(side, self._grasp_axis())
        return -self.world.hands[side].rotation()[:, 0]

    def _blocked(self, hand, goal: np.ndarray) -> bool:
        """Whether the receiver stands in a hand's straight way to ``goal`` (rays from the palm's
        centre and from its lower edge, the palm's height below it, to the goal's), or the
        object, which the hand no longer touches, passes within the hand's reach of that way (the
        farthest point of palm and fingers from the palm's centre). A hand the object still
        lies in after the release goes its straight way: going over would carry it off."""
        reach = float(np.linalg.norm(hand.spec.outline(), axis=1).max())
        if not hand.touching(self.world.obj.all_bodies()) and \
                _distance_to_segment(self.world.object_points(surface=True), hand.target, goal) < reach:
            return True
        receiver = self.world.receiver
        if receiver is None:
            return False
        bodies = set(receiver.rigid())
        drop = np.array([0.0, 0.0, hand.spec.palm_height / 2])
        starts, ends = [hand.target, hand.target - drop], [goal, goal - drop]
        hits = pb.rayTestBatch([metres(list(p)) for p in starts], [metres(list(p)) for p in ends],
                               physicsClientId=self.world.client)
        return any(hit[0] in bodies for hit in hits)


def _clear_of_receiver(world: World, points: np.ndarray, delta: np.ndarray) -> np.ndarray:
    """The move ``delta`` of the held object, pushed out along the receiver's front until the
    object would not run into the receiver's body (what receives it — arms, palms, a cavity —
    does not count)."""
    receiver = world.receiver
    boxes = [pb.getAABB(body, physicsClientId=world.client) for body in receiver.body_bodies()]
    boxes = [(np.array(inches(list(low))) - 1.0, np.array(inches(list(high))) + 1.0) for low, high in boxes]
    front = receiver.front()
    for outward in range(0, 40):
        moved = points + delta + front * outward
        if not any(np.any(np.all((moved >= low) & (moved <= high), axis=1)) for low, high in boxes):
            return delta + front * outward
    return delta


def backing_needed(points: np.ndarray, centre: np.ndarray, radius: float, height: float, away: np.ndarray) -> float:
    """How far (inches) a cylinder of ``radius`` and ``height`` standing at ``centre`` must move
    along the horizontal ``away`` so that none of ``points`` below its top lies inside it (0 if
    none does). A point at q from the centre is inside while |q - d away| < radius, that is
    between the two roots of d^2 - 2 d (q . away) + |q|^2 - radius^2 = 0: clear beyond the larger."""
    away = np.asarray(away, float) / np.linalg.norm(away)
    low = points[points[:, 2] < height]
    if not len(low):
        return 0.0
    q = low[:, :2] - centre
    along = q @ away
    discriminant = along ** 2 - np.einsum("ij,ij->i", q, q) + radius ** 2
    inside = discriminant > 0
    if not inside.any():
        return 0.0
    return max(0.0, float(np.max(along[inside] + np.sqrt(discriminant[inside]))))


def _carry(world: World, goal_xy: np.ndarray, heading: float) -> None:
    """Move the base to a pose, and the hands and what they hold with it, as one rigid body."""
    from .world import Place

    old = world.base_place
    turn = math.radians(heading - old.facing)
    rotation = np.array([[math.cos(turn), -math.sin(turn), 0], [math.sin(turn), math.cos(turn), 0], [0, 0, 1]])
    pivot = np.array([old.x, old.y, 0.0])
    target = np.array([goal_xy[0], goal_xy[1], 0.0])
    quaternion = pb.getQuaternionFromEuler([0, 0, turn])

    def moved(position_in):
        return rotation @ (np.array(position_in) - pivot) + target

    for body in world.obj.all_bodies() + [h.body for h in world.hands.values()]:
        position, orientation = pb.getBasePositionAndOrientation(body, physicsClientId=world.client)
        new_position = moved(np.array(inches(list(position))))
        _, new_orientation = pb.multiplyTransforms([0, 0, 0], quaternion, [0, 0, 0], orientation)
        pb.resetBasePositionAndOrientation(body, metres(list(new_position)), new_orientation, physicsClientId=world.client)
        pb.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0], physicsClientId=world.client)
    for hand in world.hands.values():
        _turn_hand(hand, rotation, quaternion, moved(hand.target))
    world.base_place = Place(float(goal_xy[0]), float(goal_xy[1]), heading)
    pb.resetBasePositionAndOrientation(world.base, metres([goal_xy[0], goal_xy[1], world.physics["robot"]["base_height"] / 2]),
                                       [0, 0, 0, 1], physicsClientId=world.client)


def _back_away(world: World, most: float) -> float:
    """Drive the base straight back, 2 in at a time, until no hand touches the object or
    ``most`` inches are done; the hands keep their place relative to the base (the object is
    left where it is). How far it went (inches)."""
    from .world import Place

    heading = math.radians(world.base_place.facing)
    back = -np.array([math.cos(heading), math.sin(heading), 0.0]) * 2.0
    went = 0.0
    while went < most and world.touching(world.robot_hands()):
        place = world.base_place
        world.base_place = Place(place.x + float(back[0]), place.y + float(back[1]), place.facing)
        pb.resetBasePositionAndOrientation(world.base, metres([world.base_place.x, world.base_place.y,
                                                               world.physics["robot"]["base_height"] / 2]),
                                           [0, 0, 0, 1], physicsClientId=world.client)
        world.move_hands({side: (hand.target + back, None) for side, hand in world.hands.items()})
        went += 2.0
    return went


def _turn_held(world: World, sides: list[str], axis: np.ndarray, wanted: np.ndarray) -> None:
    """Turn the hands and what they hold about the vertical through the hands' centre so the
    horizontal ``axis`` lines up with ``wanted`` (either way along it)."""
    current = math.atan2(axis[1], axis[0])
    goal = math.atan2(wanted[1], wanted[0])
    turn = (goal - current + math.pi / 2) % math.pi - math.pi / 2
    if abs(turn) < 1e-3:
        return
    rotation = np.array([[math.cos(turn), -math.sin(turn), 0], [math.sin(turn), math.cos(turn), 0], [0, 0, 1]])
    _rotate_held(world, sides, rotation, pb.getQuaternionFromEuler([0, 0, turn]))


def _tilt_level(world: World, sides: list[str], axis: np.ndarray) -> np.ndarray:
    """Two hands pressing what they hold flat (``axis`` nearer the vertical than level) tilt
    it on edge about the line between them (both wrists pitching alike) until ``axis`` is
    level, and give the axis as it then is; otherwise (one hand, an axis along that line, or
    one already on edge) ``axis`` as it is."""
    from scipy.spatial.transform import Rotation

    if len(sides) != 2 or abs(float(axis[2])) < math.sqrt(0.5):
        return axis
    between = world.hands[sides[0]].target - world.hands[sides[1]].target
    between = between / max(float(np.linalg.norm(between)), 1e-9)
    level = np.cross([0.0, 0.0, 1.0], between)          # horizontal, across the line between the hands
    if float(np.linalg.norm(level)) < 0.5:
        return axis
    level /= np.linalg.norm(level)
    # about ``between``, +90 degrees takes ``level`` to the vertical: the axis's angle above ``level``
    elevation = math.atan2(float(np.cross(level, axis) @ between), float(level @ axis))
    tilt = -((elevation + math.pi / 2) % math.pi - math.pi / 2)   # the least tilt that levels it, either way along it
    if abs(tilt) < 1e-3:
        return axis
    turned = Rotation.from_rotvec(between * tilt)
    _rotate_held(world, sides, turned.as_matrix(), list(turned.as_quat()))
    return turned.as_matrix() @ axis


def _rotate_held(world: World, sides: list[str], rotation: np.ndarray, quaternion) -> None:
    """Turn the hands and what they hold by ``rotation`` (``quaternion``) about the hands' centre."""
    pivot = np.mean([world.hands[s].target for s in sides], axis=0)
    for body in world.obj.all_bodies() + [world.hands[s].body for s in sides]:
        position, orientation = pb.getBasePositionAndOrientation(body, physicsClientId=world.client)
        new_position = rotation @ (np.array(inches(list(position))) - pivot) + pivot
        _, new_orientation = pb.multiplyTransforms([0, 0, 0], quaternion, [0, 0, 0], orientation)
        pb.resetBasePositionAndOrientation(body, metres(list(new_position)), new_orientation, physicsClientId=world.client)
    for side in sides:
        hand = world.hands[side]
        _turn_hand(hand, rotation, quaternion, rotation @ (hand.target - pivot) + pivot)
    world.step(0.2)


def _turn_hand(hand, rotation: np.ndarray, quaternion, target: np.ndarray) -> None:
    """A hand's drive after the hand was turned by ``rotation`` (``quaternion``) and moved to
    ``target``: its orientation, and the direction it presses in, turn with it."""
    _, orientation = pb.multiplyTransforms([0, 0, 0], quaternion, [0, 0, 0], hand.orientation)
    if hand.pressing is not None:
        hand.pressing = rotation @ hand.pressing
    hand.drive_to(target, orientation)


def _orientation(normal: np.ndarray, up: np.ndarray) -> list[float]:
    """The hand orientation whose palm normal (local +x) is ``normal`` and whose local z is
    ``up`` made perpendicular to it."""
    from scipy.spatial.transform import Rotation

    x = normal / np.linalg.norm(normal)
    z = up - x * float(up @ x)
    if np.linalg.norm(z) < 1e-6:
        z = np.cross(x, [1.0, 0.0, 0.0] if abs(x[0]) < 0.9 else [0.0, 1.0, 0.0])
    z /= np.linalg.norm(z)
    y = np.cross(z, x)
    return list(Rotation.from_matrix(np.column_stack([x, y, z])).as_quat())


def _facing(hulls: list[tuple[np.ndarray, np.ndarray, float]], points: np.ndarray, toward: np.ndarray) -> np.ndarray:
    """How squarely the object's surface at each of ``points`` (on the convex ``hulls``' faces)
    turns toward ``toward``: the cosine between that and the mean outward normal of the faces
    each point lies on (of the hull whose surface it is nearest)."""
    best = np.full(len(points), -np.inf)
    nearest = np.full(len(points), np.inf)
    for normals, offsets, _ in hulls:
        gaps = np.abs(points @ normals.T - offsets[None, :])           # 0 on a face's plane
        least = gaps.min(axis=1)
        on = gaps <= least[:, None] + 1e-3
        mean = (on[:, :, None] * normals[None, :, :]).sum(axis=1)
        mean /= np.maximum(np.linalg.norm(mean, axis=1, keepdims=True), 1e-9)
        closer = least < nearest
        nearest = np.where(closer, least, nearest)
        best = np.where(closer, mean @ toward, best)
    return best


def _first_met(hulls: list[tuple[np.ndarray, np.ndarray, float]], spec, position: np.ndarray, orientation,
               inset: float) -> tuple[np.ndarray, np.ndarray, float] | None:
    """Where a hand at a pose, moved on along its palm's normal, first meets one of the convex
    ``hulls`` (normals, offsets and friction with the hand) squarely: the nearest hit of rays
    along the normal from its leading faces ``inset`` inches inside their edges
    (:meth:`HandSpec.leading_points`), as the point, the outward normal of the face it enters
    by and that friction; None if it meets none so."""
    rotation = np.array(pb.getMatrixFromQuaternion(orientation)).reshape(3, 3)
    direction = rotation[:, 0]
    # from far behind the pose: what the hand meets coming in, wherever along its way the pose is
    origins = spec.leading_points(LANDING_RAYS, inset) @ rotation.T + position - direction * LANDING_RUN
    best, found = np.inf, None
    for normals, offsets, friction in hulls:
        facing = normals @ direction                       # < 0: the ray enters through that face
        gaps = offsets[None, :] - origins @ normals.T      # > 0: the origin is inside that face's plane
        with np.errstate(divide="ignore", invalid="ignore"):
            times = gaps / facing[None, :]
        entering = np.where(facing < 0, times, -np.inf)
        face = entering.argmax(axis=1)
        enter = np.maximum(entering.max(axis=1), 0.0)
        leave = np.where(facing > 0, times, np.inf).min(axis=1)
        outside = ((facing == 0)[None, :] & (gaps < 0)).any(axis=1)
        enters = (enter <= leave) & ~outside
        if enters.any():
            ray = int(np.argmin(np.where(enters, enter, np.inf)))
            if enter[ray] < best:
                best = float(enter[ray])
                found = (origins[ray] + direction * best, normals[face[ray]], friction)
    return found


def _ring_grab(points: np.ndarray, others: np.ndarray, sides: list[np.ndarray], room: float):
    """Where a hand takes a ring: (the point of its rim's outer surface on the tube's middle
    line, the hand's approach direction, the ring's tangent there). The first of ``sides``
    (directions from the ring's centre) whose 6 in in front of the ring's rim there are at least
    ``room`` inches clear of ``others``, else the clearest."""
    ring_axis = _ring_axis(points)
    centre = points.mean(axis=0)
    best = None
    for wanted in sides:
        outward = wanted - ring_axis * float(wanted @ ring_axis)  # in the ring's plane
        if np.linalg.norm(outward) < 0.3:
            continue
        outward /= np.linalg.norm(outward)
        # on the tube's middle line (not a facet's corner): the U centres on the tube
        point = centre + outward * float(np.max((points - centre) @ outward))
        tangent = np.cross(ring_axis, point - centre)
        tangent /= np.linalg.norm(tangent) or 1.0
        gap = _distance_to_segment(others, point, point + outward * 6.0) if len(others) else math.inf
        if gap >= room:
            return point, -outward, tangent
        if best is None or gap > best[0]:
            best = (gap, point, -outward, tangent)
    return best[1:]


def _thinnest_across(points: np.ndarray, approach: np.ndarray, steps: int = 36) -> tuple[np.ndarray, float]:
    """The direction across ``approach`` along which ``points`` are narrowest, and that width."""
    first = np.cross(approach, [0.0, 0.0, 1.0] if abs(approach[2]) < 0.9 else [1.0, 0.0, 0.0])
    first /= np.linalg.norm(first)
    second = np.cross(approach, first)
    best = None
    for angle in np.linspace(0.0, math.pi, steps, endpoint=False):
        direction = math.cos(angle) * first + math.sin(angle) * second
        along = points @ direction
        width = float(along.max() - along.min())
        if best is None or width < best[1] - 1e-9:
            best = (direction, width)
    return best


def _distance_to_segment(points: np.ndarray, start: np.ndarray, end: np.ndarray) -> float:
    """The least distance from ``points`` to the segment from ``start`` to ``end``."""
    along = end - start
    share = np.clip((points - start) @ along / float(along @ along), 0.0, 1.0)
    return float(np.min(np.linalg.norm(points - (start + share[:, None] * along), axis=1)))


def _ring_axis(points: np.ndarray) -> np.ndarray:
    """The axis of a ring from its points: the direction of least spread."""
    centred = points - points.mean(axis=0)
    _, _, vt = np.linalg.svd(centred, full_matrices=False)
    return vt[-1]


def _free_ring(world: World, grasp) -> str | None:
    """The ring (or handle) the hands do not hold: the hook goes through it."""
    held = grasp.part if isinstance(grasp, Grasp) else None
    rings = world.obj.model.ring_parts()
    free = [r for r in rings if r != held]
    return free[0] if free else (held if held in rings else None)


def verdict(world: World) -> tuple[str, str]:
    """What the bodies say happened, from the simulated world alone (contacts, poses, speeds):
    ``delivered`` to one of the receiver's capabilities, ``held`` (still in the robot's hands,
    clear of its support), ``not picked up`` (at its support), ``dropped`` (where), or
    ``unstable``; and how, in words."""
    if world.unstable:
        return "unstable", world.unstable
    position = world.object_position()
    floor = world.touching([world.floor])
    on_support = floor or world.touching(world.support_bodies)
    if world.touching(world.robot_hands()):
        return ("not picked up", "at the support, in the hands' way") if on_support else ("held", "still in the robot's hands")
    found = world.receiver.delivered(world, floor) if world.receiver is not None else None
    if found is not None:
        return "delivered", found[1]
    if floor:
        return "dropped", f"on the floor at ({position[0]:.0f}, {position[1]:.0f}) in"
    if world.touching(world.support_bodies):
        return "not picked up", "on its support"
    return "dropped", f"resting at ({position[0]:.0f}, {position[1]:.0f}, {position[2]:.0f}) in"
