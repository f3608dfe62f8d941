"""Nexi's U-shaped hand, holding by contact, friction and force only.

A hand is one PyBullet multibody: a palm plate (the base) and two fingers on prismatic joints
that slide across the U's opening. The fingers are position-controlled motors whose force is
capped (the finger force) and whose target moves at the finger speed; a gear constraint (ratio
-1 in joint space: both fingers close by the same amount) keeps them centred on the palm. The
hand's base is held by a fixed constraint to the world whose target is moved along a path and
whose force is capped (the arm's drive): a press is that drive aiming the palm (or fingertips)
past a face with its force capped at the press force. The fingers and palm are rubber: friction
(Bullet multiplies it by the object's), a torsional friction and a compliant contact. Nothing
ever joins the hand to the object it holds: an object comes away only if the contact forces,
inside their friction cones, carry it.

The hand's frame: origin at the palm's centre, +x the palm's normal (the U's fingers point that
way), +y across the opening (the fingers close along it), +z along the palm's height. Lengths
are inches and forces pounds-force here; :mod:`sim_check.units` converts them once.

The hand's geometry: the palm is ``palm[0]`` wide (y) and ``palm[1]`` tall (z); each finger is
``finger_height`` tall (z), at the palm's middle, and ``(palm width - opening) / 2`` thick, so
fully open the fingers' outer faces are flush with the palm's sides and the outline with the
fingers spread (thesis Figure 4-17) is the palm's rectangle of area P.

A hand that opens flat (a manipulator whose descriptor has ``palm_opens_flat``, Maddox's) can
lay its fingers flat, straight on from the palm's top edge (+z): it is then one plate, the palm
``finger_length`` longer, with nothing to close — what a scoop and a toss use (Figure 4-4a-b).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ._pybullet import pb
from .units import inches, metres, newtons

#: The hand's links: the palm (the multibody's base) and the two fingers.
PALM, FINGER_LEFT, FINGER_RIGHT = -1, 0, 1
FINGERS = (FINGER_LEFT, FINGER_RIGHT)
#: The sign of each finger joint's travel that closes it: each joint's axis points into the U
#: (the left finger's along -y, the right one's along +y), so positive travel closes either.
CLOSING = (1, 1)
#: How far (inches) a finger's position target may run ahead of a blocked finger, and the
#: position gain: together they set how hard a blocked finger pushes (up to its force cap).
FINGER_LEAD = 0.25
FINGER_GAIN = 0.3
#: While the fingers close the arm yields beyond this many times the finger force (it still
#: carries the hand's own weight).
COMPLY = 0.3
#: A press aims this far (inches) beyond the face it meets: far enough that the capped drive
#: pushes with its whole press force while the face holds, near enough that a hand whose object
#: gives way (squirts out, slips) does not chase it.
PRESS_DEPTH = 0.5
#: PyBullet's gear constraint holds qdot_left + ratio * qdot_right = 0: with the axes facing
#: each other, ratio -1 makes the fingers close by the same amount (measured: +1 makes them
#: drift together to one side).
GEAR_RATIO = -1


@dataclass(frozen=True)
class HandSpec:
    """The numbers of a hand, from ``physics["hands"]`` (rolling friction and restitution from
    ``physics["materials"]["hand"]``)."""

    palm_width: float        # y, in
    palm_height: float       # z, in
    finger_height: float     # z, in: each finger's width along the palm's height, at its middle
    palm_thickness: float    # x, in
    opening: float           # the gap between the finger pads fully open, in
    finger_length: float     # x, from the palm's face to the fingertips, in
    finger_force: float      # lbf each finger's motor may push with
    finger_speed: float      # in/s the fingers close and open at
    drive_force: float       # lbf the arm's drive may exert on the hand
    press_force: float       # lbf a palm presses a face with
    palm_mass: float         # lb
    finger_mass: float       # lb each
    friction: float          # the rubber's lateral friction (Bullet multiplies it by the object's)
    spinning_friction: float  # in (a torsional friction length)
    rolling_friction: float   # in
    restitution: float
    gear_erp: float          # how strongly the gear constraint pulls drift back each step
    contact_stiffness: float  # N/m: the rubber pads' contact stiffness
    contact_damping: float    # N s/m
    flat: bool = False       # the fingers laid flat: the hand is one plate (nothing closes)

    @property
    def finger_thickness(self) -> float:
        return (self.palm_width - self.opening) / 2

    @classmethod
    def from_physics(cls, physics: dict) -> "HandSpec":
        hands, material = physics["hands"], physics["materials"]["hand"]
        width, height, thickness = hands["palm"]
        return cls(width, height, hands["finger_height"], thickness, hands["opening"], hands["finger_length"], hands["finger_force"],
                   hands["finger_speed"], hands["drive_force"], hands["press_force"], hands["palm_mass"],
                   hands["finger_mass"], hands["friction"], hands["spinning_friction"], material["rolling_friction"],
                   material["restitution"], hands["gear_erp"], hands["contact_stiffness"], hands["contact_damping"])

    def outline(self) -> np.ndarray:
        """The corners of the hand's boxes with the fingers spread (hand frame, inches)."""
        corners = []
        for low, high in self.boxes(self.opening):
            for x in (low[0], high[0]):
                for y in (low[1], high[1]):
                    for z in (low[2], high[2]):
                        corners.append((x, y, z))
        return np.array(corners)

    def boxes(self, opening: float) -> list[tuple[np.ndarray, np.ndarray]]:
        """The palm's and the fingers' boxes (low and high corners, hand frame) at an opening."""
        t, w, h, length, f = self.palm_thickness, self.palm_width, self.palm_height, self.finger_length, self.finger_thickness
        fh = self.finger_height
        if self.flat:   # the fingers straight on from the palm's top edge
            return [(np.array([-t / 2, -w / 2, -h / 2]), np.array([t / 2, w / 2, h / 2 + length]))]
        palm = (np.array([-t / 2, -w / 2, -h / 2]), np.array([t / 2, w / 2, h / 2]))
        left = (np.array([t / 2, opening / 2, -fh / 2]), np.array([t / 2 + length, opening / 2 + f, fh / 2]))
        right = (np.array([t / 2, -opening / 2 - f, -fh / 2]), np.array([t / 2 + length, -opening / 2, fh / 2]))
        return [palm, left, right]

    def leading_points(self, spacing: float, inset: float = 0.0) -> np.ndarray:
        """A grid of points (hand frame, at most ``spacing`` apart) over the faces that lead
        when the open hand moves along its palm's normal: the fingertips' ends and the palm's
        face beside them, each kept ``inset`` inches inside its edges. Each point's ray along +x
        meets first what the hand meets there."""
        t, w, h, length, f = self.palm_thickness, self.palm_width, self.palm_height, self.finger_length, self.finger_thickness
        ys = np.linspace(-w / 2, w / 2, int(np.ceil(w / spacing)) + 1)
        zs = np.linspace(-h / 2, h / 2, int(np.ceil(h / spacing)) + 1)
        y, z = (grid.ravel() for grid in np.meshgrid(ys, zs))
        if self.flat:
            keep = (np.abs(y) <= w / 2 - inset) & (np.abs(z) <= h / 2 - inset)
            return np.column_stack([np.full(int(keep.sum()), t / 2), y[keep], z[keep]])
        finger = (np.abs(z) <= self.finger_height / 2) & (np.abs(y) >= self.opening / 2) & (np.abs(y) <= self.opening / 2 + f)
        on_tip = (np.abs(z) <= self.finger_height / 2 - inset) & (np.abs(y) >= self.opening / 2 + inset) \
            & (np.abs(y) <= self.opening / 2 + f - inset)
        on_palm = ~finger & (np.abs(y) <= w / 2 - inset) & (np.abs(z) <= h / 2 - inset)
        keep = on_tip | on_palm
        return np.column_stack([np.where(on_tip, t / 2 + length, t / 2)[keep], y[keep], z[keep]])

    def end_offset(self, rotation: np.ndarray) -> np.ndarray:
        """From the palm's centre to the end of the hand (inches, world) at a rotation: the
        fingertips, along the palm's normal, or straight on from the palm when laid flat."""
        if self.flat:
            return rotation[:, 2] * (self.palm_height / 2 + self.finger_length)
        return rotation[:, 0] * (self.palm_thickness / 2 + self.finger_length)


@dataclass
class Contact:
    """A contact point between the hand and another body (inches, lbf)."""

    hand_link: int           # PALM, FINGER_LEFT or FINGER_RIGHT
    body: int
    link: int
    position: np.ndarray     # on the other body, world frame
    normal: np.ndarray       # from the other body towards the hand
    normal_force: float      # lbf
    friction_force: float    # lbf, the tangential force's magnitude


@dataclass(eq=False)
class Hand:
    """A hand in a PyBullet world."""

    client: int
    spec: HandSpec
    body: int
    drive: int
    gear: int
    target: np.ndarray                       # where the drive holds the palm's centre (inches)
    orientation: list[float]                 # and its orientation (quaternion)
    drive_force: float                       # lbf the drive may exert now
    closing: bool = False
    finger_force: float = 0.0
    targets: list[float] = field(default_factory=lambda: [0.0, 0.0])   # how far each finger's target has closed (in)
    pressing: np.ndarray | None = None        # the press direction (world) while pressing
    history: list[float] = field(default_factory=list)   # recent openings, for stall detection
    _closed: tuple[float, float] | None = None  # the fingers' closing read since the last physics step
    _sent: tuple | None = None                  # the finger motors' last command (PyBullet keeps it)

    # --- the arm's drive ----------------------------------------------------------------------
    def drive_to(self, position, orientation=None, force: float | None = None) -> None:
        """Drive the palm's centre to ``position`` (inches) and ``orientation``; the drive pushes
        with at most ``force`` lbf (the drive force unless given). While pressing, ``position``
        is the path's point and the drive aims PRESS_DEPTH inches beyond it along the press
        direction."""
        self.target = np.array(position, float)
        if orientation is not None:
            self.orientation = list(orientation)
        if force is not None:
            self.drive_force = force
        goal = self.target if self.pressing is None else self.target + self.pressing * PRESS_DEPTH
        pb.changeConstraint(self.drive, metres(goal), jointChildFrameOrientation=self.orientation,
                            maxForce=newtons(self.drive_force), physicsClientId=self.client)

    def press(self, force: float | None = None, normal=None) -> None:
        """Press along ``normal`` (world; the palm's normal unless given) with at most ``force``
        lbf (the press force): from where the hand is, its drive aims PRESS_DEPTH inches further
        along the normal with its force capped at the press force, as an arm whose motors'
        current is limited pushes a palm into a face; the cap holds in every direction (the
        arm yields to any larger load). A palm (or the fingertips) driven into a face presses
        it with that force, and friction does the rest."""
        self.pressing = self.rotation()[:, 0] if normal is None else np.array(normal, float) / np.linalg.norm(normal)
        self.drive_to(self.pose()[0], force=self.spec.press_force if force is None else force)

    def unpress(self) -> None:
        """Stop pressing: the drive holds the hand where it is with its full force again."""
        self.pressing = None
        self.drive_to(self.pose()[0], force=self.spec.drive_force)

    # --- the fingers --------------------------------------------------------------------------
    def close(self, force: float | None = None, comply: bool = True) -> None:
        """Close the fingers at the finger speed, each pushing with at most ``force`` lbf: they
        stop where they meet something (and squeeze it with that force) or fully closed. With
        ``comply`` the arm yields while they close (its drive's force capped at COMPLY times
        the finger force, from where the hand is): the fingers close by the same amount (the
        gear), so on a member that cannot move and is not exactly centred in the U the first
        finger to touch pulls the hand across until the other touches too; a rigid arm would
        instead drive the second finger into it. Call :meth:`hold` once they have stalled.
        Fingers laid flat do not close."""
        if self.spec.flat:
            return
        self.closing, self.finger_force = True, self.spec.finger_force if force is None else force
        if comply and self.pressing is None:
            self.drive_to(self.pose()[0], force=COMPLY * self.finger_force)

    def hold(self) -> None:
        """The arm holds the hand where it is now with its full drive force."""
        if self.pressing is None:
            self.drive_to(self.pose()[0], force=self.spec.drive_force)

    def open(self) -> None:
        """Open the fingers fully at the finger speed (the release)."""
        self.closing = False

    def update(self, dt: float) -> None:
        """Once a step: move the fingers' position target on at the finger speed, towards
        closed or open, never more than ``FINGER_LEAD`` inches ahead of where the fingers are.

        Position control with a target that moves, not a target far away or a velocity motor:
        PyBullet's solver adds at most (finger mass x the motor's velocity error) of impulse
        per iteration, so a motor asked for only the finger speed squeezes with a fraction of
        its force cap (0.7 N of 8.9 N at 50 iterations, measured); a target that runs ahead of
        a blocked finger raises the velocity error and the squeeze reaches the cap within a
        few steps, while a free finger still moves at the finger speed. (And a velocity motor
        against the joint limit pushes through it: PyBullet's multibody joint limits give
        way under a few newtons.)"""
        if self.spec.flat:
            return  # no fingers to move
        if not self.closing and self.targets == [0.0, 0.0] and self._sent == (0.0, 0.0, newtons(self.spec.finger_force)):
            return  # fully open and told so: nothing moves the targets, nothing to send
        travel = self.spec.opening / 2
        closed = self._closed_by()
        step = self.spec.finger_speed / 2 * dt
        for index, (joint, sign) in enumerate(zip(FINGERS, CLOSING)):
            if self.closing:
                target = min(travel, self.targets[index] + step, closed[index] + FINGER_LEAD)
            else:
                target = max(0.0, min(self.targets[index], closed[index] + step) - step)
            self.targets[index] = target
        force = newtons(self.finger_force if self.closing else self.spec.finger_force)
        command = (*self.targets, force)
        if command == self._sent:   # a motor keeps its last command: resending it changes nothing
            return
        self._sent = command
        pb.setJointMotorControlArray(self.body, list(FINGERS), pb.POSITION_CONTROL,
                                     targetPositions=[sign * metres(t) for t, sign in zip(self.targets, CLOSING)],
                                     forces=[force, force], positionGains=[FINGER_GAIN, FINGER_GAIN],
                                     physicsClientId=self.client)

    def stepped(self) -> None:
        """The physics has stepped: the fingers' positions must be read anew."""
        self._closed = None

    def _closed_by(self) -> tuple[float, float]:
        """How far each finger has closed from fully open (inches); read once per physics step."""
        if self.spec.flat:
            return (0.0, 0.0)
        if self._closed is None:
            states = pb.getJointStates(self.body, list(FINGERS), physicsClientId=self.client)
            self._closed = tuple(inches(sign * state[0]) for state, sign in zip(states, CLOSING))
        return self._closed

    def opening(self) -> float:
        """The gap between the finger pads now (inches)."""
        return self.spec.opening - sum(self._closed_by())

    def finger_offset(self) -> float:
        """How far the fingers' midpoint has drifted off the palm's centre (inches; the gear
        keeps it near zero)."""
        left, right = self._closed_by()
        return (left - right) / 2

    def fully_closed(self) -> bool:
        return self.opening() < 0.02

    def fully_open(self) -> bool:
        return self.opening() > self.spec.opening - 0.02

    def observe(self) -> None:
        """Record the opening while the fingers close (call once a step): what
        :meth:`stalled` looks at, cleared by each closing."""
        if not self.closing:
            return
        self.history.append(self.opening())
        del self.history[:-12]

    def stalled(self, tolerance: float = 0.002) -> bool:
        """The fingers have stopped: their opening changed less than ``tolerance`` inches over
        the last observations."""
        return len(self.history) >= 12 and max(self.history) - min(self.history) < tolerance

    # --- where the hand is --------------------------------------------------------------------
    def pose(self) -> tuple[np.ndarray, list[float]]:
        """The palm's centre (inches) and orientation as simulated."""
        position, orientation = pb.getBasePositionAndOrientation(self.body, physicsClientId=self.client)
        return np.array(inches(list(position))), list(orientation)

    def rotation(self) -> np.ndarray:
        return np.array(pb.getMatrixFromQuaternion(self.pose()[1])).reshape(3, 3)

    def to_hand(self, points) -> np.ndarray:
        """World points (inches) in the hand's frame."""
        position, orientation = self.pose()
        rotation = np.array(pb.getMatrixFromQuaternion(orientation)).reshape(3, 3)
        return (np.atleast_2d(np.array(points, float)) - position) @ rotation

    def vertical_extent(self, position=None, orientation=None) -> tuple[float, float]:
        """The lowest and highest point of the hand (fingers spread) at a pose (inches)."""
        position = self.target if position is None else np.array(position, float)
        orientation = self.orientation if orientation is None else orientation
        return vertical_extent(self.spec, position, orientation)

    # --- contacts -----------------------------------------------------------------------------
    def contacts(self, bodies) -> list[Contact]:
        """The contact points between the hand and ``bodies`` now."""
        found = []
        for other in bodies:
            for point in pb.getContactPoints(self.body, other, physicsClientId=self.client):
                friction = math.hypot(point[10], point[12])
                found.append(Contact(point[3], other, point[4], np.array(inches(list(point[6]))), np.array(point[7]),
                                     point[9] / newtons(1.0), friction / newtons(1.0)))
        return found

    def touching(self, bodies, least: float = 0.0) -> set[int]:
        """The hand's links that press ``bodies`` with more than ``least`` lbf in all."""
        force: dict[int, float] = {}
        for contact in self.contacts(bodies):
            force[contact.hand_link] = force.get(contact.hand_link, 0.0) + contact.normal_force
        return {link for link, total in force.items() if total > least}

    def holds(self, bodies, least: float = 0.001) -> bool:
        """The fingers grip ``bodies``: both fingers press them (the two sides of the U in
        opposition), each with more than ``least`` lbf."""
        links = self.touching(bodies, least)
        return FINGER_LEFT in links and FINGER_RIGHT in links


def vertical_extent(spec: HandSpec, position, orientation) -> tuple[float, float]:
    """The lowest and highest point (inches) of a hand with its fingers spread at a pose."""
    rotation = np.array(pb.getMatrixFromQuaternion(list(orientation))).reshape(3, 3)
    z = (spec.outline() @ rotation.T)[:, 2] + float(np.asarray(position, float)[2])
    return float(z.min()), float(z.max())


def confine(spec: HandSpec, position, orientation, reach: tuple[float, float]) -> np.ndarray:
    """``position`` moved up or down as little as needed for the whole hand (fingers spread) to
    lie inside the safe vertical range ``reach`` = (low, high), inches."""
    position = np.array(position, float)
    low, high = vertical_extent(spec, position, orientation)
    if low < reach[0]:
        position[2] += reach[0] - low
    elif high > reach[1]:
        position[2] -= high - reach[1]
    return position


def build_hand(client: int, physics: dict, position, orientation, flat: bool = False) -> Hand:
    """A hand with its palm's centre at ``position`` (inches) and ``orientation``, fingers open
    (laid flat with ``flat``), held there by its drive."""
    spec = replace(HandSpec.from_physics(physics), flat=flat)
    if flat:
        return _flat_hand(client, spec, position, orientation)
    boxes = spec.boxes(spec.opening)
    centres = [(low + high) / 2 for low, high in boxes]
    halves = [(high - low) / 2 for low, high in boxes]
    shapes = [pb.createCollisionShape(pb.GEOM_BOX, halfExtents=metres(list(half)), physicsClientId=client) for half in halves]
    visuals = [pb.createVisualShape(pb.GEOM_BOX, halfExtents=metres(list(half)), rgbaColor=colour, physicsClientId=client)
               for half, colour in zip(halves, ([0.3, 0.3, 0.35, 1], [0.15, 0.15, 0.15, 1], [0.15, 0.15, 0.15, 1]))]
    kg = 0.45359237
    body = pb.createMultiBody(
        baseMass=spec.palm_mass * kg, baseCollisionShapeIndex=shapes[0], baseVisualShapeIndex=visuals[0],
        basePosition=metres(list(np.array(position, float))), baseOrientation=list(orientation),
        linkMasses=[spec.finger_mass * kg] * 2, linkCollisionShapeIndices=shapes[1:], linkVisualShapeIndices=visuals[1:],
        linkPositions=[metres(list(centres[1])), metres(list(centres[2]))], linkOrientations=[[0, 0, 0, 1]] * 2,
        linkInertialFramePositions=[[0, 0, 0]] * 2, linkInertialFrameOrientations=[[0, 0, 0, 1]] * 2,
        linkParentIndices=[0, 0], linkJointTypes=[pb.JOINT_PRISMATIC] * 2,
        linkJointAxis=[[0, -1, 0], [0, 1, 0]],
        physicsClientId=client)
    travel = metres(spec.opening / 2)
    for link in (PALM, *FINGERS):
        pb.changeDynamics(body, link, lateralFriction=spec.friction, spinningFriction=metres(spec.spinning_friction),
                          rollingFriction=metres(spec.rolling_friction), restitution=spec.restitution, frictionAnchor=1,
                          contactStiffness=spec.contact_stiffness, contactDamping=spec.contact_damping, physicsClientId=client)
    for joint, sign in zip(FINGERS, CLOSING):   # joints have no limits until these are set
        pb.changeDynamics(body, joint, jointLowerLimit=min(0.0, sign * travel), jointUpperLimit=max(0.0, sign * travel),
                          jointLimitForce=newtons(20 * spec.finger_force), physicsClientId=client)
    # the fingers close by the same amount: they stay centred on the palm
    gear = pb.createConstraint(body, FINGER_LEFT, body, FINGER_RIGHT, pb.JOINT_GEAR, [0, 1, 0], [0, 0, 0], [0, 0, 0],
                               physicsClientId=client)
    pb.changeConstraint(gear, gearRatio=GEAR_RATIO, erp=spec.gear_erp, maxForce=newtons(10 * spec.finger_force + 1),
                        physicsClientId=client)
    hand = _driven(client, spec, body, gear, position, orientation)
    hand.open()
    hand.update(0.0)
    return hand


def _flat_hand(client: int, spec: HandSpec, position, orientation) -> Hand:
    """A hand with its fingers laid flat: one rubber plate, its frame the palm's (the plate
    runs on past the palm's top edge by the fingers' length)."""
    (low, high), = spec.boxes(spec.opening)
    half, centre = metres(list((high - low) / 2)), metres(list((high + low) / 2))
    shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, collisionFramePosition=centre, physicsClientId=client)
    visual = pb.createVisualShape(pb.GEOM_BOX, halfExtents=half, visualFramePosition=centre, rgbaColor=[0.3, 0.3, 0.35, 1],
                                  physicsClientId=client)
    body = pb.createMultiBody(baseMass=(spec.palm_mass + 2 * spec.finger_mass) * 0.45359237, baseCollisionShapeIndex=shape,
                              baseVisualShapeIndex=visual, basePosition=metres(list(np.array(position, float))),
                              baseOrientation=list(orientation), physicsClientId=client)
    pb.changeDynamics(body, PALM, lateralFriction=spec.friction, spinningFriction=metres(spec.spinning_friction),
                      rollingFriction=metres(spec.rolling_friction), restitution=spec.restitution, frictionAnchor=1,
                      contactStiffness=spec.contact_stiffness, contactDamping=spec.contact_damping, physicsClientId=client)
    return _driven(client, spec, body, -1, position, orientation)


def _driven(client: int, spec: HandSpec, body: int, gear: int, position, orientation) -> Hand:
    """A hand body held at a pose by its drive (the arm): a fixed constraint to the world."""
    drive = pb.createConstraint(body, -1, -1, -1, pb.JOINT_FIXED, [0, 0, 0], [0, 0, 0], metres(list(np.array(position, float))),
                                childFrameOrientation=list(orientation), physicsClientId=client)
    hand = Hand(client, spec, body, drive, gear, np.array(position, float), list(orientation), spec.drive_force)
    hand.drive_to(position, orientation)
    return hand


def orientation_from(normal, across) -> list[float]:
    """The hand orientation whose palm normal (+x) is ``normal`` and whose closing axis (+y) is
    ``across`` (made perpendicular to the normal)."""
    x = np.array(normal, float)
    x /= np.linalg.norm(x)
    y = np.array(across, float)
    y = y - x * float(y @ x)
    y /= np.linalg.norm(y)
    z = np.cross(x, y)
    return rotation_quaternion(np.column_stack([x, y, z]))


def rotation_quaternion(matrix: np.ndarray) -> list[float]:
    """A rotation matrix as a quaternion (x, y, z, w)."""
    m = np.asarray(matrix, float)
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0:
        s = math.sqrt(trace + 1.0) * 2
        q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2]) * 2
        q = [0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s]
    elif m[1, 1] > m[2, 2]:
        s = math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2]) * 2
        q = [(m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s]
    else:
        s = math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1]) * 2
        q = [(m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s, (m[1, 0] - m[0, 1]) / s]
    q = np.array(q)
    return list(q / np.linalg.norm(q))


# --- moving hands along paths ---------------------------------------------------------------

def smooth_share(t: float) -> float:
    """A motion's share done at time fraction ``t``: zero velocity at both ends (a minimum-jerk
    profile), so the hand starts and stops gently."""
    t = min(max(t, 0.0), 1.0)
    return t * t * t * (10 - 15 * t + 6 * t * t)


def motion_duration(distance: float, speed: float, acceleration: float) -> float:
    """Seconds a minimum-jerk move of ``distance`` inches takes whose peak speed is at most
    ``speed`` in/s and peak acceleration at most ``acceleration`` in/s^2."""
    if distance <= 0:
        return 0.0
    # minimum jerk: peak speed 1.875 d/T, peak acceleration 5.77 d/T^2
    return max(1.875 * distance / speed, math.sqrt(5.774 * distance / acceleration))


def slerp(q0, q1, share: float) -> list[float]:
    """The orientation ``share`` of the way from quaternion ``q0`` to ``q1`` (the shorter arc).
    On plain floats: numpy's dot and norm may sum in another order on another CPU, and a
    simulation's marginal outcome can flip on the last bit; Python's arithmetic is the same
    everywhere."""
    dot = q0[0] * q1[0] + q0[1] * q1[1] + q0[2] * q1[2] + q0[3] * q1[3]
    if dot < 0:
        q1, dot = [-b for b in q1], -dot
    if dot > 0.9995:
        q = [a + share * (b - a) for a, b in zip(q0, q1)]
    else:
        angle = math.acos(dot)
        wa, wb = math.sin((1 - share) * angle) / math.sin(angle), math.sin(share * angle) / math.sin(angle)
        q = [wa * a + wb * b for a, b in zip(q0, q1)]
    norm = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    return [float(v / norm) for v in q]
