"""Pictures of a simulated run (``--render DIR``): one PNG before the strategy, one after each
of its steps and one at the end, drawn by PyBullet's CPU renderer (``ER_TINY_RENDERER``, which
works in DIRECT mode) with a caption below the image.

The camera looks from an elevated oblique angle, from the side of the line between the object
and the receiver away from the robot, at distance enough to frame every body of the scene — the
support, the object, the receiver, the robot's base and hands — computed from their bounding
boxes. It keeps its direction for the whole run and only ever moves back (when a body leaves
the frame: the robot driving to the receiver, a dropped object), so consecutive pictures compare.

Rendering changes only the bodies' colours, never the physics. World positions are inches;
PyBullet's camera gets metres through :mod:`sim_check.units`. matplotlib (Agg, no pyplot) writes
the PNGs.
"""

from __future__ import annotations

import math
import re
import textwrap
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ._pybullet import pb
from .units import inches, metres

#: The colours (RGBA, 0-1) of the scene's bodies in the pictures.
COLOURS = {
    "floor": (0.86, 0.86, 0.84, 1.0),
    "support": (0.55, 0.50, 0.45, 1.0),     # a desaturated grey-brown
    "object": (1.0, 0.50, 0.05, 1.0),       # orange: the only saturated warm colour
    "receiver": (0.20, 0.40, 0.85, 1.0),    # blue
    "base": (0.30, 0.30, 0.33, 1.0),        # dark grey
    "hand": (0.15, 0.65, 0.30, 1.0),        # green: the palm
    "finger": (0.55, 0.85, 0.35, 1.0),      # light green: the fingers (a hand's links)
}
#: Where a hand touches the object, drawn over the picture.
CONTACT_COLOUR = "#d01c8b"

#: The camera's elevation above the horizontal (degrees) and vertical field of view (degrees).
ELEVATION = 55.0
FIELD_OF_VIEW = 45.0
#: The share of the image's half-width (and half-height) the framed bodies may fill.
FILL = 0.9
#: Bodies farther than this from the first framed box (inches) are left out of the frame (an
#: unstable simulation's bodies fly off).
FRAME_LIMIT = 240.0
#: The caption strip below the image (pixels): at least this, more for a long caption.
CAPTION_HEIGHT = 52
#: Pixels a caption line takes.
LINE_HEIGHT = 15


@dataclass(frozen=True)
class Camera:
    """Where the camera is and what it looks at (metres), its vertical field of view (degrees)
    and its clipping planes (metres)."""

    eye: tuple[float, float, float]
    target: tuple[float, float, float]
    fov: float = FIELD_OF_VIEW
    near: float = 0.05
    far: float = 30.0

    def matrices(self, width: int, height: int) -> tuple[list[float], list[float]]:
        """PyBullet's view and projection matrices for an image of ``width`` × ``height``."""
        view = pb.computeViewMatrix(list(self.eye), list(self.target), [0, 0, 1])
        projection = pb.computeProjectionMatrixFOV(self.fov, width / height, self.near, self.far)
        return view, projection

    def pixels(self, points_in, width: int, height: int) -> np.ndarray:
        """Where world points (inches, n × 3) fall in the image: (column, row) pixels."""
        view, projection = (np.array(m).reshape(4, 4).T for m in self.matrices(width, height))
        points = np.asarray(points_in, float).reshape(-1, 3) * metres(1.0)
        clip = (projection @ view @ np.c_[points, np.ones(len(points))].T).T
        ndc = clip[:, :2] / clip[:, 3:]
        return np.c_[(ndc[:, 0] + 1) / 2 * width, (1 - ndc[:, 1]) / 2 * height]


def colour_bodies(world) -> None:
    """Give the scene's bodies the colours of :data:`COLOURS` (every link of a multibody); the
    floor loses its checker texture. Only the look changes, never the physics."""
    client = world.client
    groups = [("floor", [world.floor]), ("support", world.support_bodies), ("object", world.obj.all_bodies()),
              ("base", [world.base]), ("hand", [hand.body for hand in world.hands.values()])]
    if world.receiver is not None:
        groups.append(("receiver", list(world.receiver.bodies.values())))
    for name, bodies in groups:
        for body in bodies:
            for link in range(-1, pb.getNumJoints(body, physicsClientId=client)):
                options = {"textureUniqueId": -1} if name == "floor" else {}
                colour = COLOURS["finger" if name == "hand" and link >= 0 else name]
                pb.changeVisualShape(body, link, rgbaColor=list(colour), physicsClientId=client, **options)


def hand_contacts(world) -> np.ndarray:
    """Where the robot's hands touch the object now (inches, n × 3)."""
    points = [contact[5] for hand in world.hands.values() for body in world.obj.all_bodies()
              for contact in pb.getContactPoints(hand.body, body, physicsClientId=world.client)]
    return np.array([inches(list(p)) for p in points]) if points else np.zeros((0, 3))


def legend(world) -> list[tuple[str, tuple]]:
    """What each colour of a picture is, in words."""
    entries = [(f"object: {world.obj.model.name.replace('_', ' ')}", COLOURS["object"])]
    if world.support_bodies:
        entries.append((f"support: {world.support.replace('_', ' ')}", COLOURS["support"]))
    if world.receiver is not None:
        entries.append((f"receiver: {world.receiver.label}", COLOURS["receiver"]))
    robot = world.manipulator_label
    entries += [(f"{robot} (base)", COLOURS["base"]), (f"{robot}'s hands: palm", COLOURS["hand"]), ("fingers", COLOURS["finger"])]
    return entries


def scene_points(world) -> np.ndarray:
    """The corners (inches, n × 3) of the bounding boxes of every body but the floor: the
    support, the object, the receiver, the robot's base and hands (each link of a multibody)."""
    client = world.client
    bodies = [*world.support_bodies, *world.obj.all_bodies(), world.base, *(hand.body for hand in world.hands.values())]
    if world.receiver is not None:
        bodies += list(world.receiver.bodies.values())
    corners = []
    for body in bodies:
        for link in range(-1, pb.getNumJoints(body, physicsClientId=client)):
            low, high = (np.array(inches(list(c))) for c in pb.getAABB(body, link, physicsClientId=client))
            corners += [np.where(pick, high, low) for pick in np.ndindex(2, 2, 2)]
    corners = np.array(corners, float)
    return corners[np.all(np.isfinite(corners), axis=1)]


def view_direction(world, elevation: float = ELEVATION) -> np.ndarray:
    """The unit vector from the scene to the camera: perpendicular (horizontally) to the line
    from the object to the receiver, on the side away from the robot's base, ``elevation``
    degrees above the horizontal."""
    obj = world.object_position()
    towards = (world.receiver.target() if world.receiver is not None else obj + [1.0, 0, 0])[:2] - obj[:2]
    if np.linalg.norm(towards) < 1e-6:
        towards = np.array([1.0, 0.0])
    towards = towards / np.linalg.norm(towards)
    side = np.array([-towards[1], towards[0]])
    base = np.array([world.base_place.x, world.base_place.y]) - obj[:2]
    if float(side @ base) > 0:
        side = -side
    rise = math.radians(elevation)
    return np.array([side[0] * math.cos(rise), side[1] * math.cos(rise), math.sin(rise)])


def frame(points, direction, aspect: float, fov: float = FIELD_OF_VIEW, fill: float = FILL) -> Camera:
    """A camera looking along ``-direction`` at the middle of ``points`` (inches, n × 3) as
    seen from that direction, just far enough that all of them fall within ``fill`` of the
    image's half-width and half-height (``aspect`` is width / height)."""
    points = np.asarray(points, float)
    forward = -np.asarray(direction, float) / np.linalg.norm(direction)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    axes = np.stack([right, up, forward])
    local = points @ axes.T                       # (across, up, along the view) of each point
    middle = (local.min(axis=0) + local.max(axis=0)) / 2
    centre = middle @ axes
    local -= middle
    tan_v = math.tan(math.radians(fov) / 2) * fill
    tan_h = tan_v * aspect
    distance = float(max(1.0, np.max(np.abs(local[:, 0]) / tan_h - local[:, 2]),
                         np.max(np.abs(local[:, 1]) / tan_v - local[:, 2])))
    eye = centre - forward * distance
    depth = float(np.max(np.abs(local[:, 2])))
    return Camera(tuple(metres(list(eye))), tuple(metres(list(centre))), fov,
                  near=metres(max(1.0, distance - depth - 12.0)), far=metres(distance + depth + 1000.0))


def render(world, camera: Camera, size: tuple[int, int] = (640, 480), shadows: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """The scene seen by ``camera`` in an image of ``size`` (width, height): an RGB image
    (height × width × 3, uint8) and PyBullet's segmentation mask (height × width, the body id
    of each pixel, -1 where there is none). Shadows cost about half the rendering time."""
    width, height = size
    view, projection = camera.matrices(width, height)
    _, _, rgba, _, segmentation = pb.getCameraImage(
        width, height, view, projection, renderer=pb.ER_TINY_RENDERER, shadow=int(shadows), lightDirection=[-1.0, -0.6, 2.0],
        physicsClientId=world.client)
    rgb = np.asarray(rgba, np.uint8).reshape(height, width, 4)[:, :, :3]
    mask = np.asarray(segmentation, np.int64).reshape(height, width)
    mask = np.where(mask >= 0, mask & ((1 << 24) - 1), -1)   # the body id (the link is in the high bits)
    return rgb, mask


def step_name(step) -> str:
    """The file name (without .png) of a step's picture: ``step-3-grasp`` for step 3 whose value
    is ``grasp(bimanual_power_grab,lateral(front),2)`` (the value's functor)."""
    match = re.match(r"\s*([a-z][A-Za-z0-9_]*)", str(step.value))
    return f"step-{step.step}-{match.group(1) if match else 'value'}"


def save_png(path: Path, rgb: np.ndarray, lines: list[tuple[str, str]], key: list[tuple[str, tuple]] | None = None,
             contacts: np.ndarray | None = None, inset: tuple[np.ndarray, np.ndarray] | None = None) -> None:
    """Write ``rgb`` to ``path`` as a PNG with a caption strip below it: ``lines`` are (text,
    colour) pairs, each wrapped to the picture's width and shown whole. ``key`` (label,
    colour) pairs become a legend in the picture's corner; ``contacts`` (pixels, n × 2) are
    marked where a hand touches the object; ``inset`` (an image and its contacts' pixels) is
    a close-up of the hands drawn in the lower right corner."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    height, width = rgb.shape[:2]
    dpi = 100
    wrapped = [(part, colour) for text, colour in lines for part in _wrap(text, width)]
    strip = max(CAPTION_HEIGHT, 10 + LINE_HEIGHT * len(wrapped)) if wrapped else 0
    # a hundredth of a pixel more: 2.05 in at 100 dpi is 204.99999 pixels and would lose a row
    figure = Figure(figsize=(width / dpi, (height + strip + 0.01) / dpi), dpi=dpi, facecolor="white")
    FigureCanvasAgg(figure)
    figure.figimage(rgb, xo=0, yo=strip, origin="upper")
    for index, (text, colour) in enumerate(wrapped):
        figure.text(6 / width, (strip - 6 - LINE_HEIGHT * index) / (height + strip), text, color=colour,
                    fontsize=9, family="DejaVu Sans", va="top", ha="left")
    if key or (contacts is not None and len(contacts)):
        axes = figure.add_axes((0, strip / (height + strip), 1, height / (height + strip)))
        axes.set_xlim(0, width)
        axes.set_ylim(height, 0)
        axes.set_axis_off()
        axes.patch.set_alpha(0)
        axes.set_zorder(2)  # above the picture (a figure image)
        handles = [Patch(facecolor=colour, edgecolor="black", linewidth=0.4, label=label) for label, colour in key or []]
        if contacts is not None and len(contacts):
            axes.scatter(contacts[:, 0], contacts[:, 1], s=14, marker="o", facecolor="white", edgecolor=CONTACT_COLOUR,
                         linewidth=1.4, zorder=3)
            handles.append(Line2D([], [], marker="o", linestyle="", markerfacecolor="white", markeredgecolor=CONTACT_COLOUR,
                                  label=f"hand on object ({len(contacts)} contacts)"))
        if handles and width >= 320:
            axes.legend(handles=handles, loc="upper left", fontsize=7, framealpha=0.85, borderpad=0.4, handlelength=1.2)
    if inset is not None:
        close, marks = inset
        tall, wide = close.shape[:2]
        box = figure.add_axes((1 - wide / width - 0.01, (strip + 4) / (height + strip), wide / width, tall / (height + strip)))
        box.imshow(close, extent=(0, wide, tall, 0))
        box.set_xlim(0, wide)
        box.set_ylim(tall, 0)
        box.set_xticks([])
        box.set_yticks([])
        box.set_zorder(3)
        if len(marks):
            box.scatter(marks[:, 0], marks[:, 1], s=18, marker="o", facecolor="white", edgecolor=CONTACT_COLOUR, linewidth=1.4)
        box.set_title("close-up of the hands", fontsize=7, pad=2)
    figure.savefig(path, dpi=dpi)


def _wrap(text: str, width: int) -> list[str]:
    """A caption line wrapped to the picture's width (about 7 pixels a character at 9 pt)."""
    return textwrap.wrap(text, max(10, (width - 12) // 7)) or [""]


class Snapshots:
    """Pictures of one simulated run, usable as ``simulate(..., on_step=snapshots)``.

    ``start(world)`` writes ``start-scene.png`` (before the first step), each call
    ``snapshots(world, step_result)`` writes ``step-<n>-<functor>.png``, and
    ``final(outcome, world=None)`` writes ``final.png`` with the outcome. ``paths`` lists the
    files written, in order; ``timings`` the seconds each picture took (render and PNG)."""

    def __init__(self, directory, size: tuple[int, int] = (640, 480), caption: bool = True, shadows: bool = True):
        """Pictures of ``size`` (width, height) pixels into ``directory`` (created if missing);
        ``caption=False`` leaves out the strip of text (:data:`CAPTION_HEIGHT` pixels) below
        each image, ``shadows=False`` draws faster without shadows."""
        self.directory = Path(directory)
        self.directory.mkdir(parents=True, exist_ok=True)
        self.size = (int(size[0]), int(size[1]))
        self.caption = caption
        self.shadows = shadows
        self.paths: list[Path] = []
        self.timings: list[float] = []
        self._direction: np.ndarray | None = None
        self._points: np.ndarray | None = None                      # the points framed so far (inches)
        self._limits: tuple[np.ndarray, np.ndarray] | None = None  # the box they may grow to
        self._last: tuple | None = None          # the last picture: its image, contacts and close-up
        self._key: list[tuple[str, tuple]] | None = None
        self._scene = ""

    # --- the three kinds of picture -----------------------------------------------------------
    def start(self, world, title: str | None = None) -> Path:
        """Write ``start-scene.png``: the scene before the first step (``title`` is its caption,
        by default the object, the support and the receiver)."""
        receiver = world.receiver.name if world.receiver is not None else "no receiver"
        self._scene = f"{world.obj.model.name} on the {world.support} → {receiver}"
        return self._picture(world, "start-scene", [(title or f"start: {self._scene}", "black")])

    def __call__(self, world, step) -> Path:
        """Write the picture of a step just executed (the ``on_step`` callback of
        :func:`sim_check.simulate.simulate`): ``step-<n>-<functor>.png``, captioned with the
        step, its value, whether it succeeded and what was seen."""
        verdict, colour = ("ok", "darkgreen") if step.ok else ("FAILED", "firebrick")
        return self._picture(world, step_name(step),
                             [(f"step {step.step}: {step.value} — {verdict}", colour), (str(step.detail), "black")])

    def final(self, outcome, world=None) -> Path:
        """Write ``final.png`` with the outcome (delivered, dropped, ...; its detail and the step
        that failed). With ``world`` (still connected: before ``world.close()``) the scene is
        drawn as it ended; without it, the last picture's image is reused."""
        colour = "darkgreen" if outcome.final == "delivered" else "firebrick"
        failed = f", step {outcome.failed_step} failed" if outcome.failed_step else ""
        lines = [(f"final: {outcome.final} — {outcome.detail}{failed}", colour),
                 (f"expected: {outcome.expected}; {outcome.simulated_seconds:g} s simulated"
                  + (f"; {self._scene}" if self._scene else ""), "black")]
        if world is not None:
            return self._picture(world, "final", lines)
        if self._last is None:
            raise ValueError("no picture to reuse: pass the world to final() or take a picture first")
        started = time.perf_counter()
        path = self.directory / "final.png"
        rgb, contacts, inset = self._last
        save_png(path, rgb, lines if self.caption else [], self._key if self.caption else None, contacts, inset)
        self._written(path, started)
        return path

    # --- drawing ---------------------------------------------------------------------------------
    def camera(self, world) -> Camera:
        """The camera for the next picture: the first picture fixes its direction; what it frames
        is every body's box in this picture and all earlier ones (within :data:`FRAME_LIMIT`
        of the first), so the camera only ever moves back."""
        points = scene_points(world)
        if self._direction is None:
            self._direction = view_direction(world)
            self._limits = (points.min(axis=0) - FRAME_LIMIT, points.max(axis=0) + FRAME_LIMIT)
            self._points = points
        else:
            inside = np.all((points >= self._limits[0]) & (points <= self._limits[1]), axis=1)
            self._points = np.unique(np.vstack([self._points, points[inside]]).round(1), axis=0)
        return frame(self._points, self._direction, self.size[0] / self.size[1])

    def _picture(self, world, name: str, lines: list[tuple[str, str]]) -> Path:
        started = time.perf_counter()
        colour_bodies(world)
        camera = self.camera(world)
        rgb, _ = render(world, camera, self.size, self.shadows)
        self._key = legend(world)
        path = self.directory / f"{name}.png"
        touching = hand_contacts(world)
        contacts = camera.pixels(touching, *self.size)
        inset = self._close_up(world, touching) if self.caption else None
        self._last = (rgb, contacts, inset)
        save_png(path, rgb, lines if self.caption else [], self._key if self.caption else None, contacts, inset)
        self._written(path, started)
        return path

    def _close_up(self, world, touching: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        """A close-up of the hands and the object while a hand touches it (None otherwise):
        the fingers and where they touch are hard to see in the whole scene."""
        if not len(touching):
            return None
        client = world.client
        hands = [hand.body for hand in world.hands.values()   # only the hands that touch it
                 if any(pb.getContactPoints(hand.body, body, physicsClientId=client) for body in world.obj.all_bodies())]
        bodies = hands + world.obj.all_bodies()
        corners = []
        for body in bodies:
            for link in range(-1, pb.getNumJoints(body, physicsClientId=client)):
                low, high = (np.array(inches(list(c))) for c in pb.getAABB(body, link, physicsClientId=client))
                corners += [np.where(pick, high, low) for pick in np.ndindex(2, 2, 2)]
        size = (max(64, int(self.size[0] * 0.4)), max(48, int(self.size[1] * 0.4)))
        camera = frame(np.array(corners), self._direction, size[0] / size[1], fill=0.85)
        image, _ = render(world, camera, size, shadows=False)
        return image, camera.pixels(touching, *size)

    def _written(self, path: Path, started: float) -> None:
        self.paths.append(path)
        self.timings.append(round(time.perf_counter() - started, 3))
