"""Mesh intake: an object descriptor derived from a mesh file alone (issue 14, item 1).

A user brings a mesh (``.obj``, ``.stl``, ``.ply``, ``.glb``/``.gltf``, or a ``.urdf`` whose
mesh and scale are read); trimesh repairs what it can and the shells become the parts the
rules reason about:

* **repair**: vertices merged (texture and normal seams included), degenerate and duplicate
  faces dropped, the mesh split into shells, holes filled where trimesh can;
* **rings**: a closed shell of genus 1 or more (a hole through it);
* **handles**: a ring attached to the body, or an open thin shell attached to the body at two
  separate places (a mug's handle surface ending on the cup's wall) — a loop a hand could go
  through, found from the mesh's topology, never from a name;
* **rods**: a closed genus-0 shell other than the largest that is long and thin — a hand closes
  round it (both small sides of its oriented box at most ``intake.rod_max_thickness``) and it
  is at least ``intake.rod_min_aspect`` times as long as thick, and ``intake.rod_min_length``
  long (about a palm's width): a part of its own (role
  ``rod``, a thin member to the rules), attached to the body or not. A rod moulded into one end
  of the body's own shell is cut off where its cross-section widens (``_moulded_rod``);
* **body**: the largest closed shell of genus 0; several closed genus-0 shells (the convex
  pieces of a VHACD decomposition, a brick's studs) are one body, their exact union
  (manifold3d) so volumes and areas are not counted twice;
* **orientations** by a stated rule: ``flat`` is the most probable resting pose (the model
  frame of the written descriptor, z up), ``upside_down`` is flat turned over, ``upright`` the
  stable pose with the largest vertical dimension, and the other stable poses ``pose_N``, most
  probable first — a pose counts as stable when rule 28's tilt (``geometry.tilt_degrees``) does
  not tip it over.

What a mesh cannot tell is asked for with a flag or marked for review in the descriptor's
header: units (a ``.obj``/``.stl``/``.ply`` has none; URDF and glTF are in metres by their
specifications), the material and which parts are flexible.
"""

from __future__ import annotations

import math
import warnings
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass, field
from pathlib import Path

import networkx as nx
import numpy as np
import trimesh
import yaml
from scipy.spatial import ConvexHull, cKDTree
from scipy.spatial.transform import Rotation

from .errors import KBError
from .geometry import ring_metrics

#: Inches per unit.
UNITS = {"m": 39.37007874, "cm": 0.3937007874, "mm": 0.03937007874, "in": 1.0, "ft": 12.0}
MESH_SUFFIXES = (".obj", ".stl", ".ply", ".glb", ".gltf", ".off")
#: Formats whose specification fixes the unit (metres).
METRES_BY_SPECIFICATION = (".urdf", ".glb", ".gltf")


@dataclass
class IntakePart:
    """One part of the derived descriptor: its mesh (inches, model frame) and how it was found."""

    name: str
    role: str
    mesh: trimesh.Trimesh
    found: str                      # how intake derived it, in words
    flexible: bool = False


@dataclass
class Intake:
    """What intake derived from a mesh: the parts, the named orientations and what to review."""

    name: str
    source: Path
    inches_per_unit: np.ndarray
    parts: list[IntakePart]
    orientations: dict[str, list[float]]
    review: list[str] = field(default_factory=list)
    material: str | None = None


def intake_params(parameters: dict) -> dict:
    """What intake reads of kb/parameters.yaml: its own section, and the values it shares with
    the rules (a finger's thickness, rule 28's tilt and contact band)."""
    if "intake" not in parameters:
        raise KBError("kb/parameters.yaml: no 'intake' section (manip intake's parameters)")
    return {**parameters["intake"], "finger_thickness": parameters["reasoning"]["finger_thickness"],
            "tilt_degrees": parameters["geometry"]["tilt_degrees"], "contact_band": parameters["geometry"]["contact_band"]}


def intake(path: Path, params: dict, name: str | None = None, units: str | None = None,
           scale: float | None = None, material: str | None = None, flexible: tuple[str, ...] = ()) -> Intake:
    """Derive an object from the mesh at ``path``. ``params``: :func:`intake_params`."""
    path = Path(path)
    mesh, per_unit, review = _read(path, units, scale)
    mesh = _repair(mesh)
    parts = _parts(_shells(mesh), params, review)
    orientations = _orient(parts, params)
    for part in parts:
        part.flexible = part.name in flexible or part.role in flexible
    unknown = set(flexible) - {p.name for p in parts} - {p.role for p in parts}
    if unknown:
        raise KBError(f"{path}: --flexible {sorted(unknown)[0]!r}: no such part (found: {', '.join(p.name for p in parts)})")
    if not flexible:
        review.append("flexibility: every part is taken as rigid (a mesh cannot tell); pass --flexible PART for one that is not")
    if material is None:
        review.append("material: not given (--material): no part has one, so the simulation builds it of foam, its default")
    object_name = name or _name_of(path)
    return Intake(object_name, path, per_unit, parts, orientations, review, material)


# --- reading -----------------------------------------------------------------------------------

def _read(path: Path, units: str | None, scale: float | None) -> tuple[trimesh.Trimesh, np.ndarray, list[str]]:
    """The mesh in inches and the inches per file unit along each axis."""
    if not path.is_file():
        raise KBError(f"{path}: no such mesh file")
    suffix = path.suffix.lower()
    if suffix not in MESH_SUFFIXES + (".urdf",):
        raise KBError(f"{path}: not a mesh file this intake reads ({', '.join(MESH_SUFFIXES + ('.urdf',))})")
    if units is not None and units not in UNITS:
        raise KBError(f"--units {units!r}: not a unit (known: {', '.join(UNITS)})")
    if scale is not None and not (scale > 0 and math.isfinite(scale)):
        raise KBError(f"--scale {scale:g}: must be a positive number of inches per unit (a mirror image is another object)")
    review: list[str] = []
    file_scale = np.ones(3)
    mesh_path = path
    if suffix == ".urdf":
        mesh_path, file_scale = _urdf_mesh(path)
    if units is None and scale is None and suffix not in METRES_BY_SPECIFICATION:
        raise KBError(f"{path}: a {suffix} file has no units: give --units ({', '.join(UNITS)}) or --scale (inches per unit)")
    per_unit = file_scale * (UNITS[units] if units else UNITS["m"] if scale is None else 1.0) * (scale or 1.0)
    try:
        loaded = trimesh.load(str(mesh_path), force="mesh", process=False)
    except Exception as error:  # trimesh raises many kinds for unreadable files
        # (an ImportError names the optional parser trimesh tried, not what is wrong with the file)
        why = f"not a {mesh_path.suffix} mesh trimesh can parse" if isinstance(error, ImportError) else str(error)
        raise KBError(f"{mesh_path}: the mesh cannot be read ({why})") from None
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise KBError(f"{mesh_path}: no triangles could be read from the mesh file")
    loaded.apply_transform(np.diag([*per_unit, 1.0]))
    if suffix in METRES_BY_SPECIFICATION and units is None and scale is None:
        review.append(f"units: metres, as {suffix} files are by their specification")
    return loaded, per_unit, review


def _urdf_mesh(path: Path) -> tuple[Path, np.ndarray]:
    """The first link's visual mesh (else its collision mesh) of a URDF and its scale."""
    try:
        root = ElementTree.parse(path).getroot()
    except (ElementTree.ParseError, OSError) as error:
        raise KBError(f"{path}: not a readable URDF ({error})") from None
    for kind in ("visual", "collision"):
        for element in root.iter(kind):
            mesh = element.find(".//mesh")
            if mesh is None:
                continue
            filename = mesh.get("filename", "")
            if filename.startswith("package://"):
                filename = filename.split("/", 3)[-1]
            scale = [float(v) for v in (mesh.get("scale") or "1 1 1").split()]
            if len(scale) == 1:
                scale *= 3
            if len(scale) != 3 or min(scale) <= 0:
                raise KBError(f"{path}: mesh {filename!r}: field 'scale': three positive numbers expected")
            mesh_path = path.parent / filename
            if not mesh_path.is_file():
                raise KBError(f"{path}: mesh {filename!r}: no such file ({mesh_path})")
            return mesh_path, np.array(scale)
    raise KBError(f"{path}: no <mesh> in a <visual> or <collision> element")


def _name_of(path: Path) -> str:
    stem = "".join(c if c.isalnum() else "_" for c in path.stem.lower()).strip("_")
    return stem if stem and stem[0].isalpha() else f"mesh_{stem}"


# --- repair and shells -------------------------------------------------------------------------

def _repair(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    """Merge vertices across texture and normal seams; drop degenerate and duplicate faces."""
    mesh.merge_vertices(merge_tex=True, merge_norm=True)
    mesh.update_faces(mesh.nondegenerate_faces())
    mesh.update_faces(mesh.unique_faces())
    mesh.remove_unreferenced_vertices()
    return mesh


@dataclass
class _Shell:
    mesh: trimesh.Trimesh
    closed: bool
    genus: int


def _shells(mesh: trimesh.Trimesh) -> list[_Shell]:
    """The connected shells, holes filled where trimesh can, largest first."""
    shells = []
    for piece in mesh.split(only_watertight=False):
        if len(piece.faces) < 4 or float(np.prod(piece.extents)) <= 0.0:
            continue  # a stray sheet or sliver: no volume to hold
        if not piece.is_watertight:
            trimesh.repair.fill_holes(piece)
        closed = bool(piece.is_watertight)
        if closed:
            trimesh.repair.fix_normals(piece)
        genus = (2 - int(piece.euler_number)) // 2 if closed else 0
        shells.append(_Shell(piece, closed, genus))
    return sorted(shells, key=lambda s: (-float(np.prod(s.mesh.extents)), -float(s.mesh.area)))


# --- parts ---------------------------------------------------------------------------------------

def _parts(shells: list[_Shell], params: dict, review: list[str]) -> list[IntakePart]:
    """Body, rings and handles from the shells (module docstring)."""
    # a loop is a ring or handle only if a finger goes through it; a smaller hole is the body's
    loops = [s for s in shells if s.closed and s.genus >= 1
             and ring_metrics(s.mesh)["inner_diameter"] >= params["finger_thickness"]]
    solids = [s for s in shells if s.closed and s not in loops]
    rods = {id(s): (s, sides) for s in solids[1:] if (sides := _rod_sides(s.mesh, params))}  # the largest is the body
    solids = [s for s in solids if id(s) not in rods]
    open_shells = [s for s in shells if not s.closed]
    if not solids and not loops:   # nothing closed: the whole surface's hull is the body
        solids, open_shells = open_shells, []
        review.append("body: no closed shell in the mesh; the body is the convex hull of its surface")
    body = _body(solids, review) if solids else None
    parts = [IntakePart("body", "body", body[0], body[1])] if body is not None else []
    moulded = _moulded_rod(body[0], params) if body is not None and not rods else None   # it takes closed bodies only
    if moulded is not None:
        rest, rod, thickness, length = moulded
        body = (rest, body[1])
        parts = [IntakePart("body", "body", rest, body[1] + ", its moulded rod cut off")]
        parts.append(IntakePart("rod", "rod", rod, f"moulded into the body's shell, {length:.2f} in long and "
                                                   f"{thickness:.2f} in thick: cut off where its cross-section widens (a rod)"))
        review.append("rod: cut off the body where its cross-section grows wider than rod_max_thickness; check the cut")
    tolerance = params["attachment_tolerance"]
    surface = _surface_of(body[0], tolerance) if body is not None and (loops or open_shells or rods) else None
    for shell in loops:
        attached = surface is not None and _attachments(shell.mesh, surface, tolerance) >= 1
        parts.append(IntakePart("handle" if attached else "ring", "handle" if attached else "ring", shell.mesh,
                                f"a closed shell of genus {shell.genus}" + (", attached to the body" if attached else "")))
    for shell, (thickness, length) in rods.values():
        attached = surface is not None and (_attachments(shell.mesh, surface, tolerance) >= 1
                                            or _overlap(shell.mesh, body[0]) > 0.0)  # runs into it
        parts.append(IntakePart("rod", "rod", shell.mesh,
                                f"a closed shell {length:.2f} in long and {thickness:.2f} in thick (a rod)"
                                + (", attached to the body" if attached else ", apart from the body")))
    if rods:
        review.append(f"rods: {len(rods)} separate shell(s) kept as parts of their own; where one runs into the body, "
                      "the overlap is counted in both (areas, volume)")
    for shell in open_shells:
        ends = _attachments(shell.mesh, surface, tolerance) if surface is not None else 0
        if ends >= 2:
            loop = _closed_loop(shell.mesh, body[0])
            if loop is not None:
                parts.append(IntakePart("handle", "handle", loop,
                                        f"an open shell whose {ends} open ends meet the body (a loop a hand can go through); "
                                        "its ends capped and bridged into the body, a loop of genus 1 whose hole is measured"))
            else:
                parts.append(IntakePart("handle", "handle", shell.mesh.convex_hull,
                                        f"an open shell whose {ends} open ends meet the body (a loop a hand can go through); "
                                        "closed by its convex hull, so its hole is not measured and no ring size is derived"))
        else:
            review.append(f"an open shell of {len(shell.mesh.faces)} faces meeting the body at {ends} place(s) was left "
                          "out: not a loop, and not closed")
    _number(parts)
    return parts


def _moulded_rod(body: trimesh.Trimesh, params: dict) -> tuple[trimesh.Trimesh, trimesh.Trimesh, float, float] | None:
    """(the body without it, the rod, its thickness, its length) when a rod is moulded into one
    end of a closed body (a pan's handle, a hammer's shaft): along one axis of the body's oriented
    box, a run of cross-sections from that end, every ``rod_slice_step`` inches, each one closed
    curve no wider either way than ``rod_max_thickness``, long enough to be a rod (``_rod_sides``'
    aspect and length), and ending where the body widens. The cut is exact (manifold3d), both
    halves closed; else None."""
    if not body.is_watertight:
        return None
    step, widest = params["rod_slice_step"], params["rod_max_thickness"]
    axes = np.asarray(body.bounding_box_oriented.primitive.transform)[:3, :3].T
    for axis in sorted(axes, key=lambda a: -float(np.ptp(body.vertices @ a))):
        along = body.vertices @ axis
        others = [a for a in axes if a is not axis]
        ends = [end for end in (along.max(), along.min())       # a quick look first: is an end thin?
                if _spread(body.vertices[np.abs(along - end) <= params["rod_min_length"]], others) <= widest * math.sqrt(2)]
        heights = np.arange(along.min() + step / 2, along.max(), step)
        if not ends or len(heights) < 3:
            continue
        sections, _, _ = trimesh.intersections.mesh_multiplane(body, np.zeros(3), axis, heights)
        widths = [_section_width(segments) for segments in sections]   # None: not one thin closed curve
        for sign, order in ((1.0, range(len(heights) - 1, -1, -1)), (-1.0, range(len(heights)))):
            run = []
            for index in order:
                if widths[index] is None or widths[index] > widest:
                    break
                run.append(index)
            if not run or len(run) == len(heights):
                continue   # no thin end, or the whole body is thin (a rod-shaped object: not cut)
            thickness = max(widths[i] for i in run)
            cut = float(heights[run[-1]] - sign * step / 2)    # between the last thin section and the first wide one
            length = float(sign * ((along.max() if sign > 0 else along.min()) - cut))
            if length < params["rod_min_length"] or length < params["rod_min_aspect"] * thickness:
                continue
            rest, rod = _split(body, sign * axis, sign * cut)
            if rest is not None:
                return rest, rod, thickness, length
    return None


def _spread(points: np.ndarray, axes: list[np.ndarray]) -> float:
    """How far ``points`` spread along the widest of ``axes``."""
    return max(float(np.ptp(points @ a)) for a in axes) if len(points) else math.inf


def _section_width(segments: np.ndarray) -> float | None:
    """The larger side of a cross-section's narrowest bounding rectangle (inches, angles sampled
    every 5 degrees), when the section is one closed curve; else None."""
    if not len(segments):
        return None
    ends = np.round(segments.reshape(-1, 2), 6)
    _, labels = np.unique(ends, axis=0, return_inverse=True)
    graph = nx.Graph()
    graph.add_edges_from(labels.reshape(-1, 2).tolist())
    if nx.number_connected_components(graph) != 1:
        return None
    best = None
    for angle in np.radians(np.arange(0, 90, 5)):
        direction = np.array([np.cos(angle), np.sin(angle)])
        across = np.array([-direction[1], direction[0]])
        sides = (float(np.ptp(ends @ direction)), float(np.ptp(ends @ across)))
        if best is None or min(sides) < min(best):
            best = sides
    return max(best)


def _split(mesh: trimesh.Trimesh, normal: np.ndarray, offset: float) -> tuple[trimesh.Trimesh | None, trimesh.Trimesh | None]:
    """``mesh`` cut by the plane ``normal . x = offset``: (the part behind it, the part beyond
    it), both closed (manifold3d); (None, None) if either is empty or not closed."""
    import manifold3d

    solid = manifold3d.Manifold(manifold3d.Mesh(vert_properties=np.asarray(mesh.vertices, np.float32),
                                                tri_verts=np.asarray(mesh.faces, np.uint32)))
    beyond, behind = solid.split_by_plane(tuple(float(v) for v in normal), float(offset))
    halves = []
    for half in (behind, beyond):
        out = half.to_mesh()
        part = trimesh.Trimesh(np.asarray(out.vert_properties)[:, :3], np.asarray(out.tri_verts))
        if not len(part.faces) or not part.is_watertight:
            return None, None
        halves.append(part)
    return halves[0], halves[1]


def _overlap(mesh: trimesh.Trimesh, body: trimesh.Trimesh) -> float:
    """The volume (in^3) two closed shells share (an exact intersection, manifold3d)."""
    try:
        return float(trimesh.boolean.intersection([mesh, body], engine="manifold").volume)
    except Exception:  # manifold3d refuses inputs it cannot make manifold: no overlap measured
        return 0.0


def _rod_sides(mesh: trimesh.Trimesh, params: dict) -> tuple[float, float] | None:
    """(thickness, length) of a shell that is long and thin enough to be a rod, else None:
    its oriented box's two smaller sides at most ``rod_max_thickness``, its longest at least
    ``rod_min_aspect`` times the larger of them and at least ``rod_min_length``."""
    sides = np.sort(mesh.bounding_box_oriented.primitive.extents)
    thickness, length = float(sides[1]), float(sides[2])
    if (thickness <= params["rod_max_thickness"] and length >= params["rod_min_aspect"] * thickness
            and length >= params["rod_min_length"]):
        return thickness, length
    return None


def _closed_loop(shell: trimesh.Trimesh, body: trimesh.Trimesh) -> trimesh.Trimesh | None:
    """The closed loop an open handle shell makes with the body: its open ends capped, joined
    by a bridge from one end to the other sunk into the body as deep as the handle is thick
    (the body's material the hand's loop closes on). None when that is not a genus-1 solid."""
    loops = _boundary_loops(shell)
    try:
        capped = _capped(shell, loops)
        ends = np.vstack([shell.vertices[loop] for loop in loops])
        centre = ends.mean(axis=0)
        normal = np.linalg.svd(ends - centre, full_matrices=False)[2][-1]
        if float(np.dot(body.center_mass - centre, normal)) < 0:
            normal = -normal
        bridge = trimesh.convex.convex_hull(np.vstack([ends, ends + normal * float(min(shell.extents))]))
        loop = trimesh.boolean.union([capped, bridge], engine="manifold")
    except Exception:  # a boundary that is not a simple loop, or a union manifold3d refuses
        return None
    if not loop.is_volume or (2 - int(loop.euler_number)) // 2 != 1:
        return None
    return loop


def _boundary_loops(mesh: trimesh.Trimesh) -> list[list[int]]:
    """Each loop of an open mesh's boundary edges, its vertices in order round it."""
    neighbours: dict[int, list[int]] = {}
    for a, b in _boundary_edges(mesh):
        neighbours.setdefault(int(a), []).append(int(b))
        neighbours.setdefault(int(b), []).append(int(a))
    loops, seen = [], set()
    for start in neighbours:
        if start in seen:
            continue
        order, previous, current = [start], None, start
        while True:
            following = [n for n in neighbours[current] if n != previous]
            if len(neighbours[current]) != 2 or not following:
                raise ValueError("the boundary is not a set of simple loops")
            previous, current = current, following[0]
            if current == start:
                break
            order.append(current)
        seen.update(order)
        loops.append(order)
    return loops


def _capped(mesh: trimesh.Trimesh, loops: list[list[int]]) -> trimesh.Trimesh:
    """``mesh`` with each boundary loop closed by a fan of triangles from its centroid."""
    vertices, faces = list(mesh.vertices), list(mesh.faces)
    for loop in loops:
        vertices.append(mesh.vertices[loop].mean(axis=0))
        faces.extend([loop[i], loop[(i + 1) % len(loop)], len(vertices) - 1] for i in range(len(loop)))
    capped = trimesh.Trimesh(np.array(vertices), np.array(faces), process=True)
    trimesh.repair.fix_normals(capped)
    if not capped.is_volume:
        raise ValueError("the capped shell is not a closed solid")
    return capped


def _number(parts: list[IntakePart]) -> None:
    """Parts of a role that occurs more than once are numbered: handle_1, handle_2."""
    for role in {p.role for p in parts}:
        same = [p for p in parts if p.role == role]
        if len(same) > 1:
            for number, part in enumerate(same, start=1):
                part.name = f"{role}_{number}"


def _body(shells: list[_Shell], review: list[str]) -> tuple[trimesh.Trimesh, str]:
    """One body from its shells: the closed shell itself, the exact union of several closed
    ones, or the convex hull of open ones (a surface with no inside to join)."""
    if not all(s.closed for s in shells):
        return trimesh.util.concatenate([s.mesh for s in shells]).convex_hull, "the convex hull of an open surface"
    if len(shells) == 1:
        return shells[0].mesh, "the largest closed shell of genus 0"
    try:
        union = trimesh.boolean.union([s.mesh for s in shells], engine="manifold")
    except Exception as error:  # manifold3d refuses inputs it cannot make manifold
        raise KBError(f"the body's {len(shells)} shells cannot be joined into one solid ({error})") from None
    review.append(f"body: the union of {len(shells)} closed shells (overlapping pieces counted once)")
    return union, f"the union of {len(shells)} closed shells (manifold3d)"


def _attachments(mesh: trimesh.Trimesh, surface: cKDTree, tolerance: float) -> int:
    """At how many separate places ``mesh`` meets the body (``surface``: :func:`_surface_of`). An
    open shell meets it at its open ends: the loops of its boundary edges that lie within
    ``tolerance`` inches of the body's surface (a handle's surface ending on a cup's wall); a
    closed one, where clusters of its vertices come that close."""
    distance, _ = surface.query(mesh.vertices)
    boundary = _boundary_edges(mesh)
    if len(boundary):
        loops = trimesh.graph.connected_components(boundary, min_len=1)
        return sum(float(np.median(distance[loop])) <= tolerance for loop in loops)
    near = np.flatnonzero(distance <= tolerance)
    if len(near) == 0:
        return 0
    edges = mesh.edges_unique
    keep = np.isin(edges[:, 0], near) & np.isin(edges[:, 1], near)
    return len(trimesh.graph.connected_components(edges[keep], nodes=near, min_len=1))


def _surface_of(body: trimesh.Trimesh, tolerance: float) -> cKDTree:
    """Points all over the body's surface, finely enough to tell ``tolerance``, for distances to it."""
    spacing = tolerance / 2
    count = int(min(400_000, max(2_000, body.area / spacing ** 2)))
    samples, _ = trimesh.sample.sample_surface_even(body, count, radius=spacing / 2, seed=0)
    return cKDTree(np.vstack([samples, body.vertices]))


def _boundary_edges(mesh: trimesh.Trimesh) -> np.ndarray:
    """The edges only one face has: where an open mesh ends."""
    unique, counts = np.unique(mesh.edges_sorted, axis=0, return_counts=True)
    return unique[counts == 1]


# --- orientations ------------------------------------------------------------------------------

def _orient(parts: list[IntakePart], params: dict) -> dict[str, list[float]]:
    """Turn the parts into the most probable resting pose (the model frame: flat) and name the
    other stable poses by the stated rule."""
    whole = trimesh.util.concatenate([p.mesh for p in parts])
    centre = whole.center_mass if whole.is_volume else whole.bounds.mean(axis=0)
    transforms, probabilities = trimesh.poses.compute_stable_poses(whole.convex_hull, center_mass=centre)
    flat = transforms[int(np.argmax(probabilities))][:3, :3]
    for part in parts:
        part.mesh.apply_transform(_homogeneous(flat))
    turned = trimesh.util.concatenate([p.mesh for p in parts])
    turned_centre = flat @ centre
    low, high = turned.bounds
    shift = -np.array([(low[0] + high[0]) / 2, (low[1] + high[1]) / 2, (low[2] + high[2]) / 2])
    for part in parts:
        part.mesh.apply_translation(shift)
    orientations = {"flat": [0.0, 0.0, 0.0], "upside_down": [180.0, 0.0, 0.0]}
    flat_inverse = flat.T
    named = [np.eye(3), np.diag([1.0, -1.0, -1.0])]
    candidates = []
    for rotation, probability in zip(transforms, probabilities):
        relative = rotation[:3, :3] @ flat_inverse
        posed = (turned.vertices + shift) @ relative.T
        if _tipping_angle(posed, relative @ (turned_centre + shift), params["contact_band"]) < params["tilt_degrees"] \
                or any(_same_pose(relative, other) for other in named):
            continue   # a pose that a tilt of rule 28's few degrees tips over is not one it rests in
        height = float(np.ptp(posed[:, 2]))
        candidates.append((height, probability, relative))
    if candidates:
        tallest = max(candidates, key=lambda c: c[0])
        orientations["upright"] = _angles(tallest[2])
        named.append(tallest[2])
        number = 1
        for _, probability, relative in sorted(candidates, key=lambda c: -c[1]):
            if not any(_same_pose(relative, other) for other in named):
                orientations[f"pose_{number}"] = _angles(relative)
                named.append(relative)
                number += 1
    return orientations


def _tipping_angle(vertices: np.ndarray, centre: np.ndarray, band: float) -> float:
    """How far (degrees) the object resting on its lowest points can tilt before its centre
    of mass passes the edge of their convex hull."""
    low = vertices[:, 2].min()
    contact = vertices[vertices[:, 2] <= low + band][:, :2]
    try:
        hull = ConvexHull(contact)
    except Exception:   # fewer than three contacts not on one line: it balances on an edge
        return 0.0
    margin = float(np.min(-(hull.equations[:, :2] @ centre[:2] + hull.equations[:, 2])))
    return math.degrees(math.atan2(max(margin, 0.0), max(float(centre[2] - low), 1e-9)))


def _homogeneous(rotation: np.ndarray) -> np.ndarray:
    matrix = np.eye(4)
    matrix[:3, :3] = rotation
    return matrix


def _same_pose(a: np.ndarray, b: np.ndarray) -> bool:
    """Two rotations rest the object the same way up to a turn about the vertical."""
    return float(np.dot(a[2], b[2])) > math.cos(math.radians(1.0))


def _angles(rotation: np.ndarray) -> list[float]:
    """Extrinsic x-y-z Euler angles in degrees (engine.geometry.orientation_matrix's)."""
    with warnings.catch_warnings():   # a pose a quarter turn about y has no unique x and z angles
        warnings.simplefilter("ignore", UserWarning)
        angles = Rotation.from_matrix(rotation).as_euler("xyz", degrees=True)
    return [round(float(a), 3) + 0.0 for a in angles]


# --- writing -------------------------------------------------------------------------------------

def write_descriptor(result: Intake, out: Path, set_name: str = "intake") -> list[Path]:
    """Write the descriptor YAML at ``out`` (of the scene set ``set_name``) and each part's mesh
    (STL, inches) beside it; the files written."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    written = []
    parts = []
    for part in result.parts:
        mesh_file = out.with_name(f"{out.stem}_{part.name}.stl")
        part.mesh.export(mesh_file)
        written.append(mesh_file)
        entry = {"name": part.name, "shape": "mesh", "path": mesh_file.name, "role": part.role}
        if result.material:
            entry["material"] = result.material
        if part.flexible:
            entry["flexible"] = True
        parts.append(entry)
    rigid = not any(p.flexible for p in result.parts)
    data = {"kind": "object", "name": result.name, "label": result.name.replace("_", " "), "set": set_name,
            "parts": parts, "orientations": {k: v for k, v in result.orientations.items() if k not in ("flat", "upside_down")},
            "properties": {"is_rigid": rigid, "is_flexible": not rigid, "is_solid": True,
                           "has_handles": any(p.role == "handle" for p in result.parts)}}
    header = [f"# Derived by `manip intake` from {result.source.name} (inches per file unit: "
              f"{', '.join(f'{v:g}' for v in result.inches_per_unit)}).",
              "# Parts, roles and orientations come from the mesh alone (engine/intake.py); review:"]
    header += [f"#  - {note}" for note in result.review] or ["#  - nothing"]
    for part in result.parts:
        header.append(f"# {part.name}: {part.found}")
    out.write_text("\n".join(header) + "\n" + yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return [out] + written
