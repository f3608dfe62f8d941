"""Geometry of objects and supports: meshes from shape descriptors, and their metrics.

Objects and supports are described in YAML as lists of primitive parts (see
kb/descriptors).  This module turns a descriptor into a trimesh mesh (the concatenation of
its parts) and measures what the reasoning layer needs:

* per part: volume, area, extent, genus, ring diameters, flat faces, roundness, axis;
* per object: volume, bounding box, centre of mass, thickness ratio;
* per orientation (``geometry.default_orientations`` plus the descriptor's overrides):
  dimensions, footprint symmetry, whether a flexible member hangs vertically;
* per orientation and surface support: the static stability test of rule 28 of the thesis
  (Appendix F), computed on the convex hull of the object resting on the support's top region.

Units are inches, square inches, cubic inches and degrees.  Every numeric parameter is
passed in by the caller (the parsed ``geometry`` and ``reasoning`` sections of
kb/parameters.yaml); nothing here reads files except ``mesh`` parts.

Tessellation conventions, chosen so that bounding boxes come out exact:

* cylinders, half cylinders and torus tubes use circumscribed polygons whose facets face
  the four directions perpendicular to the axis, one of them straight down in the model
  frame when the axis is horizontal (so a lying cylinder rests on a facet and measures its
  true diameter both ways);
* spheres are trimesh icospheres, which have vertices on the six axis poles (exact
  bounding box; they rest on a vertex).

Flat faces: a planar facet group counts as a flat face only if it is large enough and is
bounded mostly by sharp edges, so the planar strips of a tessellated cylinder or torus are
curved surface, not flat faces.

Stability (rule 28): the object's convex hull is set with its centre of mass over the
centroid of the support's top region and lowered until it touches the region (hull vertices
over the region, and the hull's lower surface over points sampled along the region's
boundary).  It is then tilted about the rest contact nearest below the centre of mass,
settled vertically again, and the lever arm of the new contacts about the centre of mass is
measured in the tilt direction.  Orientations that pose the object identically (a
symmetric object upside down) share their stability results.
"""

from __future__ import annotations

import copy
import functools
import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import trimesh
from scipy.spatial import ConvexHull, QhullError, cKDTree
from scipy.spatial.transform import Rotation

from .descriptors import orientations_of

# Number of points sampled along the boundary of a support's top region.
BOUNDARY_SAMPLES = 360
# A planar facet that meets its neighbours at less than this many times the coarsest
# tessellation step is part of a tessellated curved surface, not a flat face.
SMOOTH_STEP_FACTOR = 1.5
# The smallest moment of inertia must be below this share of the middle one for a part
# to have a principal axis (spheres, tori and cubes have none).
AXIS_MOMENT_RATIO = 0.95
# Parts whose role is this are left out of the "body" dimensions (Scenario D).
HANDLE_ROLE = "handle"
# Relative tolerance on footprint areas for the quarter-turn symmetry test.
FOOTPRINT_AREA_TOLERANCE = 0.01
# Tipping angles are searched in steps of this many degrees, then bisected to the resolution.
TIP_SCAN_STEP = 1.0
TIP_RESOLUTION = 0.1
TIP_MAX_DEGREES = 90.0

_EPS = 1e-9
_INSIDE_TOL = 1e-6
_DOWNWARD = 1e-6          # faces with a normal z below -this face downward
_Z = np.array([0.0, 0.0, 1.0])


# --------------------------------------------------------------------------- utilities


def _unit(vector) -> np.ndarray:
    """Return ``vector`` as a float unit vector (ValueError if it is zero)."""
    v = np.asarray(vector, dtype=float)
    norm = np.linalg.norm(v)
    if norm < _EPS:
        raise ValueError(f"zero-length direction {vector!r}")
    return v / norm


def _r(value, digits: int = 4):
    """Round a float, or every float in a sequence, for JSON output."""
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_r(v, digits) for v in value]
    rounded = round(float(value), digits)
    return 0.0 if rounded == 0 else rounded


def _canonical_sign(vector: np.ndarray) -> np.ndarray:
    """Flip a direction so that its largest component is positive."""
    return vector if vector[np.argmax(np.abs(vector))] >= 0 else -vector


def _frame(axis, reference=None) -> np.ndarray:
    """Rotation whose columns are (u, v, axis): local z goes to ``axis``.

    ``u`` is ``reference`` (default: straight down) made perpendicular to the axis, or the
    model x direction (then y) when the reference is parallel to the axis.
    """
    a = _unit(axis)
    candidates = [] if reference is None else [np.asarray(reference, float)]
    candidates += [-_Z, np.array([1.0, 0, 0]), np.array([0, 1.0, 0])]
    for ref in candidates:
        u = ref - np.dot(ref, a) * a
        if np.linalg.norm(u) > 1e-6:
            u = u / np.linalg.norm(u)
            return np.column_stack([u, np.cross(a, u), a])
    raise AssertionError("unreachable")


def _place(vertices: np.ndarray, faces: np.ndarray, frame: np.ndarray, center) -> trimesh.Trimesh:
    """Mesh from local vertices rotated by ``frame`` and moved to ``center``."""
    world = vertices @ frame.T + np.asarray(center, dtype=float)
    return trimesh.Trimesh(vertices=world, faces=faces, process=True)


def _polygon_area(points: np.ndarray) -> float:
    """Area of the 2-D convex hull of ``points`` (0 when they are a point or a line)."""
    pts = np.unique(np.round(np.asarray(points, float), 9), axis=0)
    if len(pts) < 3:
        return 0.0
    spread = np.linalg.svd(pts - pts.mean(axis=0), compute_uv=False)
    if spread[1] < 1e-7 * max(spread[0], 1.0):
        return 0.0
    return float(ConvexHull(pts).volume)


def _rotation_about(axis: np.ndarray, degrees: float) -> np.ndarray:
    """Rotation matrix by ``degrees`` about the unit ``axis``."""
    return Rotation.from_rotvec(np.asarray(axis, float) * math.radians(degrees)).as_matrix()


def orientation_matrix(angles) -> np.ndarray:
    """Rotation for extrinsic x-y-z Euler angles in degrees."""
    return Rotation.from_euler("xyz", [float(a) for a in angles], degrees=True).as_matrix()


# --------------------------------------------------------------------------- primitives


def _regular_polygon(radius: float, sections: int) -> np.ndarray:
    """Polygon circumscribed about a circle, a facet centred on +x (counter-clockwise)."""
    step = 2.0 * math.pi / sections
    angles = (np.arange(sections) + 0.5) * step
    corner = radius / math.cos(step / 2.0)
    return np.column_stack([np.cos(angles), np.sin(angles)]) * corner


def _half_disc_polygon(radius: float, sections: int) -> np.ndarray:
    """Half of ``_regular_polygon`` on the +x side, cut along the y axis (counter-clockwise)."""
    step = 2.0 * math.pi / sections
    half = sections // 2
    angles = -math.pi / 2.0 + (np.arange(half) + 0.5) * step
    corner = radius / math.cos(step / 2.0)
    arc = np.column_stack([np.cos(angles), np.sin(angles)]) * corner
    return np.vstack([[0.0, -radius], arc, [0.0, radius]])


def _prism(polygon: np.ndarray, length: float) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and faces of a convex counter-clockwise polygon extruded along z, centred."""
    k = len(polygon)
    half = length / 2.0
    bottom = np.column_stack([polygon, np.full(k, -half)])
    top = np.column_stack([polygon, np.full(k, half)])
    i = np.arange(k)
    j = (i + 1) % k
    sides = np.vstack([np.column_stack([i, j, k + j]), np.column_stack([i, k + j, k + i])])
    fan = np.arange(1, k - 1)
    bottom_cap = np.column_stack([np.zeros_like(fan), fan + 1, fan])
    top_cap = np.column_stack([np.full_like(fan, k), k + fan, k + fan + 1])
    return np.vstack([bottom, top]), np.vstack([sides, bottom_cap, top_cap])


def _torus_grid(major: float, minor: float, sections) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and faces of a torus about local z.

    Around the ring the vertices lie on the major circle, one meridian on +x; the tube is a
    circumscribed polygon with facets facing outward, inward, up and down.
    """
    n_major, n_minor = int(sections[0]), int(sections[1])
    phi = np.arange(n_major) * 2.0 * math.pi / n_major
    step = 2.0 * math.pi / n_minor
    psi = (np.arange(n_minor) + 0.5) * step
    tube = minor / math.cos(step / 2.0)
    radial = major + tube * np.cos(psi)
    height = tube * np.sin(psi)
    vertices = np.column_stack([
        np.outer(np.cos(phi), radial).ravel(),
        np.outer(np.sin(phi), radial).ravel(),
        np.tile(height, n_major),
    ])
    i, j = np.meshgrid(np.arange(n_major), np.arange(n_minor), indexing="ij")
    i, j = i.ravel(), j.ravel()
    a = i * n_minor + j
    b = ((i + 1) % n_major) * n_minor + j
    c = ((i + 1) % n_major) * n_minor + (j + 1) % n_minor
    d = i * n_minor + (j + 1) % n_minor
    faces = np.vstack([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    return vertices, faces


def _box_part(part: dict, params: dict) -> trimesh.Trimesh:
    mesh = trimesh.creation.box(extents=[float(s) for s in part["size"]])
    mesh.apply_translation(part.get("center", [0, 0, 0]))
    return mesh


def _sphere_part(part: dict, params: dict) -> trimesh.Trimesh:
    mesh = trimesh.creation.icosphere(
        subdivisions=int(params["sphere_subdivisions"]), radius=float(part["radius"]))
    mesh.apply_translation(part.get("center", [0, 0, 0]))
    return mesh


def _cylinder_part(part: dict, params: dict) -> trimesh.Trimesh:
    polygon = _regular_polygon(float(part["radius"]), int(params["cylinder_sections"]))
    vertices, faces = _prism(polygon, float(part["length"]))
    return _place(vertices, faces, _frame(part.get("axis", [0, 0, 1])), part.get("center", [0, 0, 0]))


def _half_cylinder_part(part: dict, params: dict) -> trimesh.Trimesh:
    axis = _unit(part.get("axis", [0, 0, 1]))
    flat_normal = _unit(part["flat_normal"])
    if abs(np.dot(axis, flat_normal)) > 1e-6:
        raise ValueError(f"half_cylinder {part.get('name')}: flat_normal must be perpendicular to axis")
    polygon = _half_disc_polygon(float(part["radius"]), int(params["cylinder_sections"]))
    vertices, faces = _prism(polygon, float(part["length"]))
    # local +x (the solid side) points away from the flat face's outward normal
    return _place(vertices, faces, _frame(axis, reference=-flat_normal), part.get("center", [0, 0, 0]))


def _rope_part(part: dict, params: dict) -> trimesh.Trimesh:
    radius, length = float(part["radius"]), float(part["length"])
    sections = int(params["cylinder_sections"])
    mesh = trimesh.creation.capsule(height=max(length - 2.0 * radius, 0.0), radius=radius,
                                    count=[16, sections])
    # half a step about the axis puts a facet, not a vertex line, at the bottom
    half_step = trimesh.transformations.rotation_matrix(math.pi / sections, [0, 0, 1])
    mesh.apply_transform(half_step)
    return _place(mesh.vertices, mesh.faces, _frame(part.get("axis", [0, 0, 1])), part.get("center", [0, 0, 0]))


def _torus_part(part: dict, params: dict) -> trimesh.Trimesh:
    vertices, faces = _torus_grid(float(part["major_radius"]), float(part["minor_radius"]),
                                  params["torus_sections"])
    return _place(vertices, faces, _frame(part.get("axis", [0, 0, 1])), part.get("center", [0, 0, 0]))


def _mesh_file_part(part: dict, params: dict) -> trimesh.Trimesh:
    mesh = trimesh.load(part["path"], force="mesh")
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise ValueError(f"{part['path']}: no triangles could be read from the mesh file")
    if not mesh.is_volume:
        raise ValueError(f"{part['path']}: the mesh is not a closed solid (volumes and stability need one)")
    if "scale" in part:
        mesh.apply_scale(float(part["scale"]))
    mesh.apply_translation(part.get("center", [0, 0, 0]))
    return mesh


_BUILDERS: dict[str, Callable[[dict, dict], trimesh.Trimesh]] = {
    "box": _box_part,
    "sphere": _sphere_part,
    "cylinder": _cylinder_part,
    "half_cylinder": _half_cylinder_part,
    "rope": _rope_part,
    "torus": _torus_part,
    "mesh": _mesh_file_part,
}


def build_part_mesh(part: dict, params: dict) -> trimesh.Trimesh:
    """Mesh of one part descriptor in the model frame (outward normals, watertight)."""
    shape = part.get("shape")
    if shape not in _BUILDERS:
        raise ValueError(f"part {part.get('name')!r}: unknown shape {shape!r}")
    mesh = _BUILDERS[shape](part, params)
    if mesh.is_volume and mesh.volume < 0:
        mesh.invert()
    return mesh


def build_mesh(descriptor: dict, params: dict) -> trimesh.Trimesh:
    """Mesh of an object or support descriptor: the concatenation of its parts."""
    parts = descriptor.get("parts") or []
    if not parts:
        raise ValueError(f"{descriptor.get('name')!r} has no parts")
    return trimesh.util.concatenate([build_part_mesh(p, params) for p in parts])


# --------------------------------------------------------------------------- part metrics


def _genus(mesh: trimesh.Trimesh) -> int:
    """Genus of a closed surface from its Euler number (sphere 0, torus 1)."""
    return int(round((2 - mesh.euler_number) / 2.0))


def ring_metrics(mesh: trimesh.Trimesh) -> dict:
    """Diameters of a ring-shaped part, measured about its axis of largest inertia."""
    moments = mesh.principal_inertia_components
    axis = _unit(mesh.principal_inertia_vectors[int(np.argmax(moments))])
    offsets = mesh.vertices - mesh.center_mass
    radial = np.linalg.norm(offsets - np.outer(offsets @ axis, axis), axis=1)
    inner, outer = 2.0 * radial.min(), 2.0 * radial.max()
    return {
        "inner_diameter": _r(inner),
        "outer_diameter": _r(outer),
        "tube_diameter": _r((outer - inner) / 2.0),
        "axis": _r(_canonical_sign(axis)),
    }


def _smooth_angle(params: dict) -> float:
    """Dihedral angle (radians) below which two facets belong to one curved surface."""
    sections = [int(params["cylinder_sections"])] + [int(s) for s in params["torus_sections"]]
    return SMOOTH_STEP_FACTOR * 2.0 * math.pi / min(sections)


def _planar_groups(mesh: trimesh.Trimesh) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Label every face with its planar group: (labels, group areas, group normals).

    Groups are trimesh's facets plus every face that belongs to no facet.
    """
    labels = np.full(len(mesh.faces), -1, dtype=np.int64)
    normals = []
    for index, facet in enumerate(mesh.facets):
        labels[facet] = index
        normals.append(mesh.facets_normal[index])
    singles = np.flatnonzero(labels < 0)
    labels[singles] = len(normals) + np.arange(len(singles))
    normals = np.vstack(normals + [mesh.face_normals[singles]]) if len(labels) else np.zeros((0, 3))
    areas = np.bincount(labels, weights=mesh.area_faces, minlength=len(normals))
    return labels, areas, normals


def _sharp_perimeter_share(mesh: trimesh.Trimesh, labels: np.ndarray, n_groups: int,
                           smooth_angle: float) -> np.ndarray:
    """Per planar group: share of its perimeter where it meets a neighbour at a sharp edge."""
    pairs = mesh.face_adjacency
    group_a, group_b = labels[pairs[:, 0]], labels[pairs[:, 1]]
    boundary = group_a != group_b
    edges = mesh.face_adjacency_edges[boundary]
    lengths = np.linalg.norm(mesh.vertices[edges[:, 0]] - mesh.vertices[edges[:, 1]], axis=1)
    sharp = mesh.face_adjacency_angles[boundary] >= smooth_angle
    ends = np.concatenate([group_a[boundary], group_b[boundary]])
    total = np.bincount(ends, weights=np.tile(lengths, 2), minlength=n_groups)
    sharp_len = np.bincount(ends, weights=np.tile(lengths * sharp, 2), minlength=n_groups)
    share = np.ones(n_groups)
    np.divide(sharp_len, total, out=share, where=total > 0)
    return share


def _flat_faces(mesh: trimesh.Trimesh, params: dict) -> tuple[list[dict], float]:
    """Flat faces (largest first) and the share of the area that is not on a flat face.

    A flat face is a planar group of at least ``min_flat_face_area`` bounded mostly by sharp
    edges; the planar strips of a tessellated curved surface meet their neighbours at a
    small angle and so are not flat faces.
    """
    labels, areas, normals = _planar_groups(mesh)
    share = _sharp_perimeter_share(mesh, labels, len(areas), _smooth_angle(params))
    flat = (areas >= float(params["min_flat_face_area"])) & (share >= float(params["flat_face_sharp_share"]))
    order = [int(i) for i in np.argsort(-areas) if flat[i]]
    faces = [{"area": _r(areas[i]), "normal": _r(normals[i])} for i in order]
    curved = 1.0 - areas[flat].sum() / mesh.area if mesh.area > 0 else 0.0
    return faces, float(curved)


def _principal_axis(mesh: trimesh.Trimesh) -> np.ndarray | None:
    """Axis of least inertia, if it is clearly the least (None for spheres, tori, cubes)."""
    moments = np.asarray(mesh.principal_inertia_components, dtype=float)
    order = np.argsort(moments)
    if moments[order[1]] <= 0 or moments[order[0]] >= AXIS_MOMENT_RATIO * moments[order[1]]:
        return None
    return _canonical_sign(_unit(mesh.principal_inertia_vectors[order[0]]))


def part_metrics(part: dict, mesh: trimesh.Trimesh, params: dict) -> dict:
    """Metrics of one part: annotations copied from the descriptor, volume, area, extent,
    genus, ring diameters (genus >= 1), roundness, flat faces and principal axis."""
    genus = _genus(mesh)
    flat_faces, curved = _flat_faces(mesh, params)
    axis = _principal_axis(mesh)
    return {
        "shape": part["shape"],
        "role": part.get("role"),
        "flexible": bool(part.get("flexible", False)),
        "material": part.get("material"),
        "volume": _r(mesh.volume),
        "surface_area": _r(mesh.area),
        "extent": _r(mesh.extents),
        "genus": genus,
        "ring": ring_metrics(mesh) if genus >= 1 else None,
        "round": bool(curved > 0.5),
        "curved_area_fraction": _r(curved),
        "flat_faces": flat_faces,
        "axis": None if axis is None else _r(axis),
    }


# --------------------------------------------------------------------------- supports


@dataclass(frozen=True)
class TopRegion:
    """The highest upward-facing flat region of a support: a convex polygon at ``height``."""

    support: str
    height: float
    polygon: np.ndarray              # (M, 2), counter-clockwise
    samples: np.ndarray              # (K, 2), points along the boundary
    centroid: np.ndarray = field(init=False)
    area: float = field(init=False)
    lo: np.ndarray = field(init=False)   # bounding box corners
    hi: np.ndarray = field(init=False)
    _normals: np.ndarray = field(init=False, repr=False)
    _offsets: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        p, q = self.polygon, np.roll(self.polygon, -1, axis=0)
        cross = p[:, 0] * q[:, 1] - q[:, 0] * p[:, 1]
        area = cross.sum() / 2.0
        centroid = ((p + q) * cross[:, None]).sum(axis=0) / (6.0 * area)
        edge = q - p
        normals = np.column_stack([edge[:, 1], -edge[:, 0]])
        normals /= np.linalg.norm(normals, axis=1)[:, None]
        object.__setattr__(self, "area", float(area))
        object.__setattr__(self, "lo", self.polygon.min(axis=0))
        object.__setattr__(self, "hi", self.polygon.max(axis=0))
        object.__setattr__(self, "centroid", centroid)
        object.__setattr__(self, "_normals", normals)
        object.__setattr__(self, "_offsets", np.einsum("ij,ij->i", normals, p))

    def distance_inside(self, point: np.ndarray) -> float:
        """Distance from a point to the polygon's boundary (negative outside)."""
        return float((self._offsets - self._normals @ point).min())

    def contains(self, xy: np.ndarray, tol: float = _INSIDE_TOL) -> np.ndarray:
        """Boolean mask of the points (N, 2) inside the polygon (grown by ``tol``)."""
        inside = np.all((xy >= self.lo - tol) & (xy <= self.hi + tol), axis=1)
        boxed = np.flatnonzero(inside)
        if len(boxed):
            inside[boxed] = np.all(xy[boxed] @ self._normals.T <= self._offsets + tol, axis=1)
        return inside


def _boundary_samples(polygon: np.ndarray, count: int) -> np.ndarray:
    """``count`` points evenly spaced along the polygon's perimeter, plus its corners."""
    q = np.roll(polygon, -1, axis=0)
    lengths = np.linalg.norm(q - polygon, axis=1)
    cumulative = np.concatenate([[0.0], np.cumsum(lengths)])
    s = np.arange(count) * cumulative[-1] / count
    edge = np.clip(np.searchsorted(cumulative, s, side="right") - 1, 0, len(polygon) - 1)
    t = (s - cumulative[edge]) / lengths[edge]
    points = polygon[edge] + (q[edge] - polygon[edge]) * t[:, None]
    return np.vstack([points, polygon])


def support_top_region(support: dict, params: dict) -> TopRegion | None:
    """Top region of a surface support (None for hanging supports)."""
    if support.get("type") != "surface":
        return None
    mesh = build_mesh(support, params)
    up = mesh.face_normals[:, 2] > 1.0 - 1e-6
    if not up.any():
        raise ValueError(f"support {support.get('name')!r} has no upward-facing face")
    heights = mesh.triangles_center[:, 2]
    top = heights[up].max()
    faces = mesh.faces[up & (np.abs(heights - top) < 1e-6)]
    points = np.array(mesh.vertices[np.unique(faces)][:, :2], dtype=float)
    hull = ConvexHull(points)
    polygon = points[hull.vertices]            # counter-clockwise for 2-D hulls
    return TopRegion(support=support["name"], height=float(top), polygon=polygon,
                     samples=_boundary_samples(polygon, BOUNDARY_SAMPLES))


def support_top(support: dict, params: dict) -> dict | None:
    """The top region of a surface support as JSON: height, area, polygon, centroid
    (None for hanging supports)."""
    region = support_top_region(support, params)
    if region is None:
        return None
    return {
        "support": region.support,
        "height": _r(region.height),
        "area": _r(region.area),
        "centroid": _r(region.centroid),
        "polygon": [_r(point) for point in region.polygon],
    }


# --------------------------------------------------------------------------- convex hull contact


@dataclass(frozen=True)
class _Hull:
    """Convex hull of an object in some orientation, as vertices and planar facets.

    Each facet is a convex polygon: a loop of vertex indices (padded by repeating its last
    index), an outward unit normal and a plane offset (n . p = offset).
    """

    vertices: np.ndarray             # (N, 3)
    loops: np.ndarray                # (G, E) vertex indices
    sizes: np.ndarray                # (G,) number of distinct vertices in each loop
    normals: np.ndarray              # (G, 3)
    offsets: np.ndarray              # (G,)
    vertex_facets: np.ndarray        # (N, max degree) facet indices, padded with -1
    columns: np.ndarray = field(init=False, repr=False)   # vertices as a (3, N) array
    centres: np.ndarray = field(init=False, repr=False)   # facet centres as a (3, G) array
    radii: np.ndarray = field(init=False, repr=False)     # (G,) facet vertex distance from centre
    normal_columns: np.ndarray = field(init=False, repr=False)   # normals as a (3, G) array

    def __post_init__(self):
        # whole-hull products run far faster on a (3, N) layout than on (N, 3)
        object.__setattr__(self, "columns", np.ascontiguousarray(self.vertices.T))
        corners = self.vertices[self.loops]                        # (G, E, 3)
        centres = (corners.min(axis=1) + corners.max(axis=1)) / 2.0
        radii = np.linalg.norm(corners - centres[:, None, :], axis=2).max(axis=1)
        object.__setattr__(self, "centres", np.ascontiguousarray(centres.T))
        object.__setattr__(self, "radii", radii)
        object.__setattr__(self, "normal_columns", np.ascontiguousarray(self.normals.T))

    @classmethod
    def of(cls, points: np.ndarray) -> "_Hull":
        """Convex hull of a point cloud, coplanar triangles merged into facets."""
        points = np.array(points, dtype=float)        # a plain array, not a trimesh TrackedArray
        hull = ConvexHull(points)
        used = hull.vertices
        remap = np.full(len(points), -1, dtype=np.int64)
        remap[used] = np.arange(len(used))
        vertices = points[used]
        triangles = remap[hull.simplices]
        # qhull triangulates each merged facet; its triangles share the facet's plane exactly
        planes, facet_of = np.unique(hull.equations, axis=0, return_inverse=True)
        facet_of = facet_of.ravel()
        loops, sizes = _facet_loops(vertices, triangles, facet_of, planes[:, :3])
        return cls(vertices, loops, sizes, planes[:, :3].copy(), -planes[:, 3],
                   _vertex_facet_table(triangles, facet_of, len(vertices)))

    def facets_of(self, vertices: np.ndarray) -> np.ndarray:
        """Indices of the facets that use any of the given vertices."""
        used = np.zeros(len(self.loops) + 1, dtype=bool)      # the last slot absorbs padding
        used[self.vertex_facets[vertices]] = True
        return np.flatnonzero(used[:-1])

    def facets_near(self, rotation: np.ndarray, shift: np.ndarray, lo: np.ndarray,
                    hi: np.ndarray, limit: float, low_vertices: np.ndarray) -> np.ndarray:
        """Downward facets of the posed hull that may reach below ``limit`` over the box
        [lo, hi] (each facet is bounded by a ball about its centre).

        ``low_vertices`` are the posed vertices below ``limit``: any facet reaching below it
        uses one of them, which narrows the search when they are few.
        """
        if len(low_vertices) * self.vertex_facets.shape[1] < len(self.loops) // 8:
            subset = self.facets_of(low_vertices)
            centres, normals, radii = self.centres[:, subset], self.normal_columns[:, subset], self.radii[subset]
        else:
            subset, centres, normals, radii = None, self.centres, self.normal_columns, self.radii
        centres = rotation @ centres + shift[:, None]
        facing = rotation[2] @ normals
        gap_x = np.maximum(lo[0] - centres[0], 0.0) + np.maximum(centres[0] - hi[0], 0.0)
        gap_y = np.maximum(lo[1] - centres[1], 0.0) + np.maximum(centres[1] - hi[1], 0.0)
        reach = radii + _INSIDE_TOL
        found = np.flatnonzero((facing < -_DOWNWARD) & (gap_x <= reach) & (gap_y <= reach) &
                               (centres[2] - reach <= limit))
        return found if subset is None else subset[found]

    def rotated(self, rotation: np.ndarray) -> "_Hull":
        """The same hull rotated about the origin."""
        return _Hull(self.vertices @ rotation.T, self.loops, self.sizes,
                     self.normals @ rotation.T, self.offsets, self.vertex_facets)


def _facet_loops(vertices: np.ndarray, triangles: np.ndarray, facet_of: np.ndarray,
                 normals: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Vertex loops of the facets, ordered around their normals and padded to equal length
    by repeating their last vertex, with the number of distinct vertices of each."""
    n_facets = len(normals)
    counts = np.bincount(facet_of, minlength=n_facets)
    members: dict[int, np.ndarray] = {}
    for facet in np.flatnonzero(counts > 1):          # triangles need no ordering
        ids = np.unique(triangles[facet_of == facet])
        pts = vertices[ids]
        u = _frame(normals[facet])[:, 0]
        v = np.cross(normals[facet], u)
        rel = pts - pts.mean(axis=0)
        members[int(facet)] = ids[np.argsort(np.arctan2(rel @ v, rel @ u))]
    width = max([3] + [len(ids) for ids in members.values()])
    loops = np.empty((n_facets, width), dtype=np.int64)
    single = np.flatnonzero(counts == 1)
    first = np.full(n_facets, -1)
    first[facet_of[::-1]] = np.arange(len(facet_of))[::-1]
    loops[single, :3] = triangles[first[single]]
    loops[single, 3:] = loops[single, 2:3]
    sizes = np.full(n_facets, 3, dtype=np.int64)
    for facet, ids in members.items():
        loops[facet, :len(ids)] = ids
        loops[facet, len(ids):] = ids[-1]
        sizes[facet] = len(ids)
    return loops, sizes


def _vertex_facet_table(triangles: np.ndarray, facet_of: np.ndarray, n_vertices: int) -> np.ndarray:
    """For each vertex, the facets it belongs to (rows padded with -1)."""
    pairs = np.unique(np.column_stack([triangles.ravel(), np.repeat(facet_of, 3)]), axis=0)
    counts = np.bincount(pairs[:, 0], minlength=n_vertices)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    slot = np.arange(len(pairs)) - np.repeat(starts, counts)
    table = np.full((n_vertices, counts.max()), -1, dtype=np.int64)
    table[pairs[:, 0], slot] = pairs[:, 1]
    return table


def _in_polygons(points: np.ndarray, polygons: np.ndarray) -> np.ndarray:
    """Whether each point (K, 2) lies in its convex polygon (K, E, 2), edges included.

    Polygons may wind either way and repeat vertices (zero-length edges are neutral).
    """
    edges = np.roll(polygons, -1, axis=1) - polygons
    rel = points[:, None, :] - polygons
    cross = edges[..., 0] * rel[..., 1] - edges[..., 1] * rel[..., 0]
    scale = 1e-9 * (1.0 + np.abs(edges).max(axis=(1, 2)))[:, None]
    return np.all(cross >= -scale, axis=1) | np.all(cross <= scale, axis=1)


def _heights_over(points: np.ndarray, polygons: np.ndarray, sizes: np.ndarray,
                  normals: np.ndarray, offsets: np.ndarray, limit: float) -> np.ndarray:
    """Height of the hull's lower surface over each point, or -inf where these facets miss
    it or it lies above ``limit``.

    ``polygons`` (F, E, 2) are the xy projections of downward-facing hull facets (``sizes``
    distinct corners each, padded) with outward ``normals`` and plane ``offsets``.  Every
    such plane passes below the hull, so over a point in the hull's shadow the highest plane
    is that of the facet right under the point; a point is kept only if it lies in the
    projection of its highest facet.
    """
    planes = (offsets[None, :] - points @ normals[:, :2].T) / normals[None, :, 2]
    best = planes.argmax(axis=1)
    heights = planes[np.arange(len(points)), best]
    low = np.flatnonzero(heights <= limit)
    result = np.full(len(points), -np.inf)
    if len(low):
        facet = best[low]
        inside = _in_polygons(points[low], polygons[facet, :sizes[facet].max()])
        result[low[inside]] = heights[low[inside]]
    return result


def _boundary_candidates(hull: _Hull, rotation: np.ndarray, shift: np.ndarray,
                         region: TopRegion, limit: float, low_vertices: np.ndarray) -> np.ndarray:
    """Points of the hull's lower surface above the region's boundary samples, below ``limit``.

    ``low_vertices`` are the indices of the posed vertices below ``limit``.
    """
    facets = hull.facets_near(rotation, shift, region.lo, region.hi, limit, low_vertices)
    if len(facets) == 0:
        return np.zeros((0, 3))
    normals = hull.normals[facets] @ rotation.T
    offsets = hull.offsets[facets] + normals @ shift
    # keep the facets whose plane passes below the limit somewhere over the region's box
    box = np.array([region.lo, [region.hi[0], region.lo[1]], region.hi, [region.lo[0], region.hi[1]]])
    floor = ((offsets[:, None] - normals[:, :2] @ box.T) / normals[:, 2:3]).min(axis=1)
    keep = floor <= limit + _INSIDE_TOL
    if not keep.any():
        return np.zeros((0, 3))
    facets, normals, offsets = facets[keep], normals[keep], offsets[keep]
    loops = hull.loops[facets]
    polygons = (hull.vertices[loops.ravel()] @ rotation[:2].T + shift[:2]).reshape(*loops.shape, 2)
    lo, hi = polygons.min(axis=(0, 1)), polygons.max(axis=(0, 1))
    corners = np.array([lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]])
    if region.contains(corners, tol=-_INSIDE_TOL).all():
        return np.zeros((0, 3))           # the region's boundary lies outside these facets
    samples = region.samples[np.all((region.samples >= lo - _INSIDE_TOL) &
                                    (region.samples <= hi + _INSIDE_TOL), axis=1)]
    if len(samples) == 0:
        return np.zeros((0, 3))
    z = _heights_over(samples, polygons, hull.sizes[facets], normals, offsets, limit)
    below = np.isfinite(z) & (z <= limit)
    return np.column_stack([samples[below], z[below]])


def _lowest_vertex_above(hull: _Hull, rotation: np.ndarray, shift: np.ndarray, z: np.ndarray,
                         region: TopRegion, upper: float) -> float:
    """Height of the lowest posed hull vertex above the region, or ``upper`` if none is lower.

    The lowest slice of vertices is tried first (it usually holds the answer), then every
    vertex below ``upper``.
    """
    z_min = float(z.min())
    for cut in (z_min + 1e-3 * (1.0 + abs(z_min)), upper):
        low = np.flatnonzero(z <= min(cut, upper))
        inside = region.contains(hull.vertices[low] @ rotation[:2].T + shift[:2])
        if inside.any():
            return min(upper, float(z[low[inside]].min()))
    return upper


def _shadow_inside(hull: _Hull, rotation: np.ndarray, shift: np.ndarray,
                   region: TopRegion) -> bool:
    """True if the posed hull's xy bounding box lies strictly inside the region."""
    xy = rotation[:2] @ hull.columns
    lo, hi = xy.min(axis=1) + shift[:2], xy.max(axis=1) + shift[:2]
    corners = np.array([lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]])
    return bool(region.contains(corners, tol=-_INSIDE_TOL).all())


def _touch(hull: _Hull, rotation: np.ndarray, shift: np.ndarray, region: TopRegion,
           band: float, upper: float, inside: bool = False) -> tuple[float, np.ndarray]:
    """Where the posed hull (rotation, then shift) would first touch the region if lowered.

    ``upper`` is the height of some point of the posed hull known to lie above the region
    (the centre of mass over the region's centroid, or a pivot), which bounds the search.
    Returns the height of the lowest point of the hull above the region, and the contact
    points (within ``band`` of it), both in the posed (unlowered) coordinates.  Candidates
    are the hull vertices above the region and the hull's lower surface above the region's
    boundary samples (none of which is under the hull when its shadow is inside the region;
    ``inside`` says the caller knows that it is).
    """
    z = rotation[2] @ hull.columns + shift[2]
    if inside or _shadow_inside(hull, rotation, shift, region):
        lowest = z.min()
        return float(lowest), hull.vertices[z <= lowest + band] @ rotation.T + shift
    limit = _lowest_vertex_above(hull, rotation, shift, z, region, upper) + band
    near = np.flatnonzero(z <= limit)
    posed = hull.vertices[near] @ rotation.T + shift
    candidates = np.vstack([posed[region.contains(posed[:, :2])],
                            _boundary_candidates(hull, rotation, shift, region, limit, near)])
    if len(candidates) == 0:
        raise ValueError(f"object does not reach the top of {region.support}")
    lowest = candidates[:, 2].min()
    return float(lowest), candidates[candidates[:, 2] <= lowest + band]


# --------------------------------------------------------------------------- stability


@functools.lru_cache(maxsize=None)
def _tilt_directions(count: int) -> np.ndarray:
    """``count`` horizontal unit directions, evenly spaced from +x (read-only)."""
    angles = 2.0 * math.pi * np.arange(count) / count
    directions = np.column_stack([np.cos(angles), np.sin(angles)])
    directions.setflags(write=False)
    return directions


@functools.lru_cache(maxsize=65536)
def _tilt_rotation(count: int, direction: int, degrees: float) -> np.ndarray:
    """The rotation tilting an object's top toward one of ``count`` directions by ``degrees``
    (read-only): every object's scan meets the same angles, so each is computed once."""
    d = _tilt_directions(count)[direction]
    rotation = _rotation_about(np.array([-d[1], d[0], 0.0]), degrees)
    rotation.setflags(write=False)
    return rotation


@dataclass
class _Tilt:
    lever: float
    com_height: float


class _Resting:
    """An object, in one orientation, resting on one support's top region (rule 28)."""

    def __init__(self, hull: _Hull, com: np.ndarray, region: TopRegion, params: dict):
        self.hull = hull
        self.region = region
        self.band = float(params["contact_band"])
        self.directions = _tilt_directions(int(params["tilt_directions"]))
        shift = np.append(region.centroid - com[:2], 0.0)
        # the centre of mass is inside the hull, above the region's centroid
        lowest, contacts = _touch(hull, np.eye(3), shift, region, self.band, com[2])
        lift = np.array([0.0, 0.0, region.height - lowest])
        self.shift = shift + lift
        self.com = com + self.shift
        self.contacts = contacts + lift
        horizontal = np.linalg.norm(self.contacts[:, :2] - self.com[:2], axis=1)
        self.pivot = self.contacts[int(np.argmin(horizontal))]
        # tilts about the pivot keep the hull within this distance of it
        reach = np.linalg.norm(hull.vertices + self.shift - self.pivot, axis=1).max()
        self.always_inside = region.distance_inside(self.pivot[:2]) > reach + _INSIDE_TOL
        self._memo: dict[tuple[int, float], _Tilt] = {}

    @property
    def rest_height(self) -> float:
        """Height of the centre of mass above the region at rest."""
        return float(self.com[2] - self.region.height)

    @property
    def contact_area(self) -> float:
        """Area of the convex hull of the rest contact points."""
        return _polygon_area(self.contacts[:, :2])

    def tilt(self, direction: int, degrees: float) -> _Tilt:
        """Tilt the rested object so its top moves toward ``direction``, pivoting on the rest
        contact nearest below the centre of mass, let it settle vertically, and measure."""
        key = (direction, round(float(degrees), 9))
        if key not in self._memo:
            d = self.directions[direction]
            rotation = _tilt_rotation(len(self.directions), direction, degrees)
            shift = rotation @ (self.shift - self.pivot) + self.pivot
            # the pivot stays where it was, on the hull and above the region
            lowest, contacts = _touch(self.hull, rotation, shift, self.region, self.band,
                                      self.pivot[2], self.always_inside)
            drop = self.region.height - lowest
            com = rotation @ (self.com - self.pivot) + self.pivot
            lever = float((contacts[:, :2] @ d).max() - com[:2] @ d)
            self._memo[key] = _Tilt(lever, float(com[2] + drop - self.region.height))
        return self._memo[key]

    def margin(self, degrees: float) -> float:
        """Smallest restoring lever arm over the directions after a tilt of ``degrees``."""
        return min(self.tilt(i, degrees).lever for i in range(len(self.directions)))

    def tipping_angle(self, tolerance: float) -> float:
        """Smallest tilt at which some direction's lever arm drops below ``-tolerance``.

        Each direction is scanned in ``TIP_SCAN_STEP`` steps, no further than the smallest
        angle found so far, and the first failing step is bisected to ``TIP_RESOLUTION``.
        """
        best = TIP_MAX_DEGREES
        for direction in range(len(self.directions)):
            best = min(best, self._tipping_angle(direction, tolerance, best))
        return best

    def _tipping_angle(self, direction: int, tolerance: float, bound: float) -> float:
        """Tipping angle in one direction, or ``bound`` if it does not tip below it."""
        def tips(angle: float) -> bool:
            return self.tilt(direction, angle).lever < -tolerance

        lo = 0.0
        while lo < min(bound, TIP_MAX_DEGREES):
            hi = min(lo + TIP_SCAN_STEP, TIP_MAX_DEGREES)
            if tips(hi):
                while hi - lo > TIP_RESOLUTION / 2.0:
                    mid = (lo + hi) / 2.0
                    lo, hi = (lo, mid) if tips(mid) else (mid, hi)
                return (lo + hi) / 2.0
            lo = hi
        return bound

    def rolls(self, degrees: float, tolerance: float, roll_tolerance: float) -> bool:
        """True if in some direction a tilt leaves the centre of mass at the same height
        and the object still balanced (neutral equilibrium)."""
        for i in range(len(self.directions)):
            t = self.tilt(i, degrees)
            if abs(t.com_height - self.rest_height) < roll_tolerance and t.lever >= -tolerance:
                return True
        return False


def stability(hull: _Hull, com: np.ndarray, region: TopRegion, params: dict,
              reasoning: dict) -> dict:
    """Rule 28 metrics of an oriented hull (with its centre of mass) on a top region."""
    tolerance = float(reasoning["stability_tolerance"])
    rest = _Resting(hull, com, region, params)
    return {
        "stability_margin": _r(rest.margin(float(params["tilt_degrees"]))),
        "tipping_angle": _r(rest.tipping_angle(tolerance)),
        "rolls": rest.rolls(float(params["roll_tilt_degrees"]), tolerance,
                            float(reasoning["roll_tolerance"])),
        "contact_area": _r(rest.contact_area),
        "rest_height": _r(rest.rest_height),
    }


# --------------------------------------------------------------------------- orientations


def _footprint_symmetric_90(points: np.ndarray, center: np.ndarray) -> bool:
    """True if the convex footprint is unchanged by a quarter turn about ``center``."""
    xy = points[:, :2] - center[:2]
    turned = np.column_stack([-xy[:, 1], xy[:, 0]])
    area = _polygon_area(xy)
    both = _polygon_area(np.vstack([xy, turned]))
    return bool(both <= area * (1.0 + FOOTPRINT_AREA_TOLERANCE) + _EPS)


def _flexible_member_vertical(axes: list[np.ndarray], rotation: np.ndarray, degrees: float) -> bool:
    """True if some flexible member's axis, rotated, is within ``degrees`` of the vertical."""
    threshold = math.cos(math.radians(degrees))
    return any(abs((rotation @ a)[2]) >= threshold - _EPS for a in axes)


def _horizontal_extent(points: np.ndarray) -> float:
    extent = points.max(axis=0) - points.min(axis=0)
    return float(max(extent[0], extent[1]))


@dataclass
class _ObjectGeometry:
    """What the orientation metrics need from an object, computed once."""

    hull: _Hull
    com: np.ndarray
    body_points: np.ndarray          # vertices of the parts that are neither handles nor flexible
    flexible_axes: list[np.ndarray]
    flat_face_normals: np.ndarray    # outward normals of the parts' flat faces (model frame)
    part_points: dict[str, np.ndarray]  # each part's vertices (model frame)
    part_centres: dict[str, np.ndarray]  # where each part's material is: its centre of mass (model frame)


def mirror_parts(names: list[str], points: list[np.ndarray], com: np.ndarray, tol: float = 1e-6) -> list[tuple[str, str]]:
    """Pairs of parts (first name first) that are mirror images of each other through a plane
    through the centre of mass perpendicular to an axis: the left and the right of two
    identical handles."""
    pairs = []
    for i, j in ((i, j) for i in range(len(names)) for j in range(i + 1, len(names))):
        a, b = points[i], points[j]
        if len(a) != len(b) or not len(a):
            continue
        tree = cKDTree(b)
        for axis in range(3):
            reflected = a.copy()
            reflected[:, axis] = 2 * com[axis] - reflected[:, axis]
            distance, _ = tree.query(reflected, distance_upper_bound=tol)
            if np.all(np.isfinite(distance)):
                pairs.append(tuple(sorted((names[i], names[j]))))
                break
    return pairs


def _same_shape(a: _Hull, a_com: np.ndarray, b: _Hull, b_com: np.ndarray,
                tol: float = 1e-6) -> bool:
    """True if two posed hulls have the same vertices (in any order) and centre of mass."""
    if len(a.vertices) != len(b.vertices) or np.abs(a_com - b_com).max() > tol:
        return False
    distance, _ = cKDTree(b.vertices).query(a.vertices, distance_upper_bound=tol)
    return bool(np.all(np.isfinite(distance)))


def orientation_metrics(geo: _ObjectGeometry, rotation: np.ndarray, regions: list[TopRegion],
                        params: dict, reasoning: dict, known: list | None = None) -> dict:
    """Dimensions, footprint symmetry and support stability of one orientation.

    ``known`` collects (hull, centre of mass, support results) of the orientations already
    measured; an orientation that poses the object identically (say, upside down for a
    symmetric object) reuses their support results instead of recomputing them.
    """
    hull = geo.hull.rotated(rotation)
    com = rotation @ geo.com
    known = [] if known is None else known
    supports = next((copy.deepcopy(results) for other, other_com, results in known
                     if _same_shape(hull, com, other, other_com)), None)
    if supports is None:
        supports = {r.support: stability(hull, com, r, params, reasoning) for r in regions}
        known.append((hull, com, supports))
    extent = hull.vertices.max(axis=0) - hull.vertices.min(axis=0)
    body = geo.body_points @ rotation.T if len(geo.body_points) else hull.vertices
    return {
        "dimensions": _r(extent),
        "vertical_dimension": _r(extent[2]),
        "largest_horizontal_dimension": _r(max(extent[0], extent[1])),
        "body_largest_horizontal_dimension": _r(_horizontal_extent(body)),
        "footprint_symmetric_90": _footprint_symmetric_90(hull.vertices, com),
        "flexible_member_vertical": _flexible_member_vertical(geo.flexible_axes, rotation,
                                                              params["vertical_member_degrees"]),
        "rests_on_flat_face": _rests_on_flat_face(geo.flat_face_normals, rotation, params["face_down_degrees"]),
        "press_offsets": {axis: _r(press_offset(hull.vertices, index, params["press_contact_depth"]))
                          for index, axis in enumerate("xy")},
        "part_positions": _part_positions(geo.part_points, geo.part_centres, rotation, com, hull.vertices, params),
        "supports": supports,
    }


def _part_positions(part_points: dict, part_centres: dict, rotation: np.ndarray, com: np.ndarray,
                    hull_points: np.ndarray, params: dict) -> dict:
    """Where each part sits in an orientation, relative to the object's centre of mass.

    A part is where its material is: its centre of mass, not the middle of its bounding box (the
    two differ for a shape that is not symmetric, a C-shaped handle shell, an L-shaped bracket).
    ``side``: the axis (``x``, ``y`` or ``z``) and sign along which the part's centre lies
    farthest from the centre of mass, or ``centre`` when it is within ``part_centre_offset``
    of it; ``at_top``: the part reaches the object's top, ``at_bottom`` its bottom (what it
    rests on), within ``part_end_tolerance``; ``above_center_of_mass``: hung from this part, the
    object would stay as it is (the part's centre within ``hang_over_com_horizontal`` of the
    vertical through the centre of mass and at least ``hang_over_com_height`` above it);
    ``over_com_after_turn``: for each horizontal axis (``x``, ``y``) about which a quarter turn of
    the object, either way, would bring the part so above its centre of mass, the height it would
    then have above it (a regrasp that turns the object between the hands, Figure 3-1).
    """
    tolerance, off_centre = params["part_end_tolerance"], params["part_centre_offset"]
    over, above = params["hang_over_com_horizontal"], params["hang_over_com_height"]
    top, bottom = hull_points[:, 2].max(), hull_points[:, 2].min()
    result = {}
    for name, points in part_points.items():
        posed = points @ rotation.T
        offset = rotation @ part_centres[name] - com
        axis = int(np.argmax(np.abs(offset)))
        side = "centre" if np.abs(offset).max() < off_centre else f"{'+' if offset[axis] > 0 else '-'}{'xyz'[axis]}"
        result[name] = {
            "side": side,
            "at_top": bool(posed[:, 2].max() >= top - tolerance),
            "at_bottom": bool(posed[:, 2].min() <= bottom + tolerance),
            "above_center_of_mass": bool(np.hypot(*offset[:2]) <= over and offset[2] >= above),
            "over_com_after_turn": _over_com_after_turn(offset, over, above),
        }
    return result


def _over_com_after_turn(offset: np.ndarray, over: float, above: float) -> dict[str, float]:
    """The horizontal axes a quarter turn about which brings a part whose centre lies at
    ``offset`` from the centre of mass over it (as ``above_center_of_mass``), with the height
    above it the part's centre then has: about ``y`` the part's ``x`` offset turns vertical and
    its ``z`` offset horizontal, about ``x`` its ``y`` offset turns vertical."""
    turns = {}
    for about, rising in (("x", 1), ("y", 0)):
        if abs(offset[rising]) >= above and np.hypot(offset[1 - rising], offset[2]) <= over:
            turns[about] = float(abs(offset[rising]))
    return turns


def _material_centre(mesh: trimesh.Trimesh) -> np.ndarray:
    """A part's centre of mass (uniform density); for a mesh that encloses no volume, the
    centroid of its surface."""
    return np.array(mesh.center_mass if mesh.is_volume else mesh.centroid, dtype=float)


def press_offset(points: np.ndarray, axis: int, depth: float) -> float:
    """How far off the press two hands pressing ``points`` along ``axis`` meet it, as the
    tangent of the angle to the press of the straightest line between the two places they meet
    (its points within ``depth`` of its extent toward each hand; for flat palms, the hull's):
    0 when the two places face each other, as a box's faces or a ball's sides do. A press holds
    by friction only if this is within the friction cone (the antipodal grasp condition)."""
    along = points[:, axis]
    width = float(along.max() - along.min())
    if width <= 0:
        return 0.0
    across = [i for i in range(3) if i != axis]
    near = points[along >= along.max() - depth][:, across]
    far = points[along <= along.min() + depth][:, across]
    return _planar_gap(near, far) / width


def _planar_gap(a: np.ndarray, b: np.ndarray) -> float:
    """The distance between the convex hulls of two sets of plane points: the distance from the
    origin to the hull of their differences (0 when the hulls overlap). That hull is the hull of
    the differences of the two hulls' corners alone, so each set is reduced to its corners first
    (a ball's thousands of points to a few dozen: the differences of all pairs took minutes)."""
    differences, hull = _hull((_corners(a)[:, None, :] - _corners(b)[None, :, :]).reshape(-1, 2))
    if hull is None:   # one point, or the two ends of the segment the differences lie on
        return float(np.linalg.norm(differences[0])) if len(differences) == 1 else \
            _segment_distance(differences[0], differences[1])
    if np.all(hull.equations[:, 2] <= 1e-9):   # the origin is inside
        return 0.0
    return min(_segment_distance(differences[i], differences[j]) for i, j in hull.simplices)


def _corners(points: np.ndarray) -> np.ndarray:
    """The corners of the convex hull of plane points: one point, the two ends of a segment
    (points on a line), or the hull's vertices."""
    points, hull = _hull(points)
    return points if hull is None else points[hull.vertices]


def _hull(points: np.ndarray) -> tuple[np.ndarray, ConvexHull | None]:
    """Plane points without repeats and their convex hull; no hull (None) for one or two
    points, or for points on a line, which are then its two ends."""
    points = np.unique(np.round(points, 9), axis=0)
    if len(points) <= 2:
        return points, None
    try:
        return points, ConvexHull(points)
    except QhullError:   # on a line: its two ends
        direction = np.linalg.svd(points - points.mean(axis=0))[2][0]
        order = points @ direction
        return points[[np.argmin(order), np.argmax(order)]], None


def _segment_distance(p: np.ndarray, q: np.ndarray) -> float:
    """The distance from the origin to the segment from ``p`` to ``q``."""
    d = q - p
    t = float(np.clip(-(p @ d) / max(float(d @ d), 1e-18), 0.0, 1.0))
    return float(np.linalg.norm(p + t * d))


def _rests_on_flat_face(normals: np.ndarray, rotation: np.ndarray, degrees: float) -> bool:
    """True if some flat face of a part faces straight down (within ``degrees``) in this
    orientation (rule 6's flat-on-flat contact); a round side resting on the support is not a
    flat face."""
    if not len(normals):
        return False
    down = (normals @ rotation.T)[:, 2]
    return bool(np.any(down <= -np.cos(np.radians(degrees))))


# --------------------------------------------------------------------------- objects


def _flexible_axis(part: dict, mesh: trimesh.Trimesh) -> np.ndarray:
    axis = _principal_axis(mesh)
    return axis if axis is not None else _unit(part.get("axis", [0, 0, 1]))


def object_metrics(descriptor: dict, supports: list[dict], params: dict, reasoning: dict) -> dict:
    """All geometric metrics of an object descriptor (JSON-serialisable, rounded).

    ``supports`` are support descriptors (hanging ones are skipped), ``params`` the
    ``geometry`` section and ``reasoning`` the ``reasoning`` section of parameters.yaml.
    """
    parts = descriptor.get("parts") or []
    if not parts:
        raise ValueError(f"object {descriptor.get('name')!r} has no parts")
    meshes = [build_part_mesh(p, params) for p in parts]
    volumes = np.array([m.volume for m in meshes])
    com = (np.array([m.center_mass for m in meshes]) * volumes[:, None]).sum(axis=0) / volumes.sum()
    all_points = np.vstack([np.array(m.vertices) for m in meshes])
    extent = all_points.max(axis=0) - all_points.min(axis=0)
    # what can bear the object on two rods (criterion(xylo_lay_across)'s L): not its handles, nor its flexible members
    body = [np.array(m.vertices) for p, m in zip(parts, meshes) if p.get("role") != HANDLE_ROLE and not p.get("flexible")]
    part_results = {p["name"]: part_metrics(p, m, params) for p, m in zip(parts, meshes)}
    geo = _ObjectGeometry(
        hull=_Hull.of(all_points),
        com=com,
        body_points=np.vstack(body) if body else np.zeros((0, 3)),
        flexible_axes=[_flexible_axis(p, m) for p, m in zip(parts, meshes) if p.get("flexible")],
        part_points={p["name"]: np.array(m.vertices) for p, m in zip(parts, meshes)},
        part_centres={p["name"]: _material_centre(m) for p, m in zip(parts, meshes)},
        flat_face_normals=np.array(
            [face["normal"] for part in part_results.values() for face in part["flat_faces"]], dtype=float
        ).reshape(-1, 3),
    )
    regions = [r for r in (support_top_region(s, params) for s in supports) if r is not None]
    known: list = []
    orientations = {
        name: orientation_metrics(geo, orientation_matrix(angles), regions, params, reasoning, known)
        for name, angles in orientations_of(descriptor, params).items()
    }
    return {
        "object": descriptor["name"],
        "volume": _r(volumes.sum()),
        "surface_area": _r(sum(m.area for m in meshes)),
        "bounding_volume": _r(np.prod(extent)),
        "largest_dimension": _r(extent.max()),
        "center_of_mass": _r(com),
        "single_shape": parts[0]["shape"] if len(parts) == 1 else None,
        "thickness_ratio": _r(extent.min() / extent.max()),
        "parts": part_results,
        "mirror_parts": [list(pair) for pair in mirror_parts([p["name"] for p in parts],
                                                             [np.array(m.vertices) for m in meshes], com)],
        "orientations": orientations,
    }
