"""Tests of engine.geometry (meshes, metrics, rule 28 stability) and engine.geometry_cache."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from engine import geometry, geometry_cache

KB = Path(__file__).resolve().parents[1] / "kb"
REPO = KB.parent


def _load(path: Path) -> dict:
    return yaml.safe_load(path.read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def parameters() -> dict:
    return _load(KB / "parameters.yaml")


@pytest.fixture(scope="module")
def params(parameters) -> dict:
    return parameters["geometry"]


@pytest.fixture(scope="module")
def reasoning(parameters) -> dict:
    return parameters["reasoning"]


@pytest.fixture(scope="module")
def supports() -> list[dict]:
    return [_load(p) for p in sorted((KB / "descriptors" / "supports").glob("*.yaml"))]


@pytest.fixture(scope="module")
def objects() -> dict[str, dict]:
    found = [_load(p) for p in sorted((KB / "descriptors" / "objects").glob("*.yaml"))]
    return {d["name"]: d for d in found}


@pytest.fixture(scope="module")
def metrics(objects, supports, params, reasoning, cache_dir):
    """Metrics of an object by name, each computed once for the test run: object_metrics on
    the surface supports, as the knowledge base computes them, through the run's geometry cache
    (which starts empty, so every entry is this code's)."""
    surfaces = [support for support in supports if support.get("type") == "surface"]
    computed: dict[str, dict] = {}

    def get(name: str) -> dict:
        if name not in computed:
            computed[name] = geometry_cache.cached_object_metrics(objects[name], surfaces, params, reasoning, cache_dir)
        return computed[name]

    return get


def _support(metrics, name, orientation, support):
    return metrics(name)["orientations"][orientation]["supports"][support]


# ----------------------------------------------------------------------------- meshes


def _analytic_volume(part: dict) -> float:
    shape = part["shape"]
    if shape == "box":
        return math.prod(part["size"])
    if shape == "sphere":
        return 4.0 / 3.0 * math.pi * part["radius"] ** 3
    if shape == "cylinder":
        return math.pi * part["radius"] ** 2 * part["length"]
    if shape == "half_cylinder":
        return math.pi * part["radius"] ** 2 * part["length"] / 2.0
    if shape == "torus":
        return 2.0 * math.pi ** 2 * part["major_radius"] * part["minor_radius"] ** 2
    if shape == "rope":
        r, length = part["radius"], part["length"]
        return math.pi * r ** 2 * (length - 2 * r) + 4.0 / 3.0 * math.pi * r ** 3
    raise AssertionError(shape)


def test_every_part_mesh_is_a_closed_outward_solid(objects, supports, params):
    for descriptor in [*objects.values(), *(s for s in supports if s.get("parts"))]:
        for part in descriptor["parts"]:
            mesh = geometry.build_part_mesh(part, params)
            assert mesh.is_watertight, (descriptor["name"], part["name"])
            assert mesh.is_winding_consistent, (descriptor["name"], part["name"])
            assert mesh.volume > 0, (descriptor["name"], part["name"])


def test_build_mesh_concatenates_parts(objects, params):
    descriptor = objects["balls_on_rope"]
    mesh = geometry.build_mesh(descriptor, params)
    parts = [geometry.build_part_mesh(p, params) for p in descriptor["parts"]]
    assert len(mesh.faces) == sum(len(p.faces) for p in parts)
    assert mesh.volume == pytest.approx(sum(p.volume for p in parts))


def test_part_volumes_match_analytic_values(objects, metrics):
    for name, descriptor in objects.items():
        result = metrics(name)
        total = 0.0
        for part in descriptor["parts"]:
            expected = _analytic_volume(part)
            total += expected
            assert result["parts"][part["name"]]["volume"] == pytest.approx(expected, rel=0.02), \
                (name, part["name"])
        assert result["volume"] == pytest.approx(total, rel=0.02), name


def test_round_primitives_measure_their_true_extents(metrics):
    assert metrics("cylinder")["parts"]["body"]["extent"] == pytest.approx([48, 6, 6], abs=1e-4)
    assert metrics("foam_ball")["parts"]["ball"]["extent"] == pytest.approx([6, 6, 6], abs=1e-4)
    assert metrics("half_cylinder")["parts"]["body"]["extent"] == pytest.approx([18, 6, 3], abs=1e-4)
    assert metrics("ring_on_rope")["parts"]["ring"]["extent"] == pytest.approx([12, 12, 2], abs=1e-4)


def test_mesh_part_is_loaded_scaled_and_placed(tmp_path, params):
    import trimesh

    path = tmp_path / "cube.stl"
    trimesh.creation.box(extents=[1, 2, 3]).export(path)
    part = {"name": "m", "shape": "mesh", "path": str(path), "scale": 2, "center": [5, 0, 0]}
    mesh = geometry.build_part_mesh(part, params)
    assert mesh.extents == pytest.approx([2, 4, 6])
    assert mesh.volume == pytest.approx(48)
    assert mesh.bounds[:, 0] == pytest.approx([4, 6])


def test_unknown_shape_is_rejected(params):
    with pytest.raises(ValueError):
        geometry.build_part_mesh({"name": "x", "shape": "cone"}, params)


# ----------------------------------------------------------------------------- object and part metrics


def test_output_is_json_serialisable_and_rounded(metrics):
    result = metrics("half_cylinder")
    assert json.loads(json.dumps(result)) == result
    assert result["center_of_mass"][2] == round(result["center_of_mass"][2], 4)
    assert set(result) >= {"object", "volume", "surface_area", "bounding_volume", "largest_dimension",
                           "center_of_mass", "single_shape", "thickness_ratio", "parts", "orientations"}
    assert set(result["orientations"]) == {"flat", "upright", "upside_down"}
    assert set(result["orientations"]["flat"]["supports"]) == {"floor", "table", "post"}


def test_object_level_metrics(metrics):
    box = metrics("box")
    assert box["bounding_volume"] == pytest.approx(24 * 18 * 18)
    assert box["largest_dimension"] == pytest.approx(24)
    assert box["single_shape"] == "box"
    assert box["surface_area"] == pytest.approx(2 * (24 * 18 + 24 * 18 + 18 * 18))
    assert metrics("flat_plate")["thickness_ratio"] == pytest.approx(0.25 / 30, abs=1e-4)
    assert metrics("ring_on_rope")["single_shape"] is None
    half = metrics("half_cylinder")["center_of_mass"]
    assert half[2] == pytest.approx(4 * 3 / (3 * math.pi), rel=0.01)   # centroid of a half disc
    assert metrics("ring_on_rope")["center_of_mass"][0] > 0.1          # pulled toward the rope


def test_genus_and_ring_diameters(objects, metrics):
    ring = metrics("ring_on_rope")["parts"]["ring"]
    assert ring["genus"] == 1
    assert ring["ring"]["inner_diameter"] == pytest.approx(8, abs=0.05)
    assert ring["ring"]["outer_diameter"] == pytest.approx(12, abs=0.05)
    assert ring["ring"]["tube_diameter"] == pytest.approx(2, abs=0.05)
    assert [abs(c) for c in ring["ring"]["axis"]] == pytest.approx([0, 0, 1], abs=1e-6)
    assert metrics("ring_on_rope")["parts"]["rope"]["genus"] == 0

    handles = metrics("box_with_handles")["parts"]
    assert handles["body"]["genus"] == 0 and handles["body"]["ring"] is None
    for part in objects["box_with_handles"]["parts"]:
        if part.get("role") != "handle":
            continue
        measured = handles[part["name"]]
        big, small = part["major_radius"], part["minor_radius"]
        assert measured["genus"] == 1
        assert measured["ring"]["inner_diameter"] == pytest.approx(2 * (big - small), abs=0.05)
        assert measured["ring"]["outer_diameter"] == pytest.approx(2 * (big + small), abs=0.05)
        assert [abs(c) for c in measured["ring"]["axis"]] == pytest.approx([0, 1, 0], abs=1e-6)


def test_flat_faces_and_roundness(metrics):
    box = metrics("box")["parts"]["body"]
    assert not box["round"] and box["curved_area_fraction"] == pytest.approx(0)
    assert [f["area"] for f in box["flat_faces"]] == pytest.approx([432] * 4 + [324] * 2)

    cylinder = metrics("cylinder")["parts"]["body"]
    assert cylinder["round"] and cylinder["curved_area_fraction"] > 0.9
    assert len(cylinder["flat_faces"]) == 2                       # the end caps, not the side strips
    assert [abs(c) for c in cylinder["flat_faces"][0]["normal"]] == pytest.approx([1, 0, 0], abs=1e-6)
    assert cylinder["flat_faces"][0]["area"] == pytest.approx(math.pi * 9, rel=0.01)

    half = metrics("half_cylinder")["parts"]["body"]
    assert half["round"]
    areas = [f["area"] for f in half["flat_faces"]]
    assert areas == pytest.approx([108, math.pi * 9 / 2, math.pi * 9 / 2], rel=0.01)
    assert half["flat_faces"][0]["normal"] == pytest.approx([0, 0, -1], abs=1e-6)

    ball = metrics("inflatable_ball")["parts"]["ball"]
    assert ball["round"] and ball["flat_faces"] == []
    assert metrics("ring_on_rope")["parts"]["ring"]["flat_faces"] == []
    assert not metrics("flat_plate")["parts"]["plate"]["round"]


def test_principal_axes(metrics):
    assert metrics("cylinder")["parts"]["body"]["axis"] == pytest.approx([1, 0, 0], abs=1e-6)
    assert metrics("balls_on_rope")["parts"]["rope"]["axis"] == pytest.approx([1, 0, 0], abs=1e-6)
    assert metrics("half_cylinder")["parts"]["body"]["axis"] == pytest.approx([1, 0, 0], abs=1e-6)
    assert metrics("foam_ball")["parts"]["ball"]["axis"] is None
    assert metrics("inflatable_ball")["parts"]["ball"]["axis"] is None


def test_part_annotations_are_copied(metrics):
    parts = metrics("ring_on_rope")["parts"]
    assert parts["ring"]["role"] == "ring" and parts["ring"]["material"] == "foam"
    assert parts["rope"]["flexible"] is True and parts["ring"]["flexible"] is False
    assert metrics("box")["parts"]["body"]["role"] is None


# ----------------------------------------------------------------------------- orientations


def test_orientation_dimensions(objects, metrics):
    orientations = metrics("cylinder")["orientations"]
    assert orientations["flat"]["vertical_dimension"] == pytest.approx(6)
    assert orientations["upright"]["dimensions"] == pytest.approx([6, 6, 48])
    assert metrics("ring_on_rope")["orientations"]["flat"]["vertical_dimension"] == pytest.approx(2)
    box = metrics("box")["orientations"]
    assert box["flat"]["largest_horizontal_dimension"] == pytest.approx(24)
    assert box["upright"]["dimensions"] == pytest.approx([18, 18, 24])


def test_a_rope_is_left_out_of_the_length_that_spans_xylos_arms(metrics):
    """A flexible member bears nothing on two rods (it drapes over one), as foam handles do not:
    the ring on rope lying flat spans Xylo's arms with its 12 in ring, not its 29.5 in with the rope."""
    flat = metrics("ring_on_rope")["orientations"]["flat"]
    assert flat["largest_horizontal_dimension"] == pytest.approx(29.5)
    assert flat["body_largest_horizontal_dimension"] == pytest.approx(12)
    assert metrics("balls_on_rope")["orientations"]["flat"]["body_largest_horizontal_dimension"] == pytest.approx(18)  # its balls are at the rope's ends


def test_box_with_handles_body_dimension_leaves_out_handles(objects, metrics):
    flat = metrics("box_with_handles")["orientations"]["flat"]
    assert flat["body_largest_horizontal_dimension"] == pytest.approx(14)
    # the handles stick out beyond the 14 in body: the overall length comes from the descriptor
    handle = next(p for p in objects["box_with_handles"]["parts"] if p.get("role") == "handle")
    reach = abs(handle["center"][0]) + handle["major_radius"] + handle["minor_radius"]
    assert flat["largest_horizontal_dimension"] == pytest.approx(2 * reach)
    assert flat["largest_horizontal_dimension"] > 14


def test_descriptor_orientation_overrides_defaults(metrics):
    # ring on rope hangs by its rope: upright is [0, -90, 0], the rope above the ring
    upright = metrics("ring_on_rope")["orientations"]["upright"]
    assert upright["dimensions"] == pytest.approx([2, 12, 29.5], abs=1e-3)
    assert upright["supports"]["floor"]["rest_height"] < 29.5 / 2   # the heavy ring is at the bottom


@pytest.mark.parametrize("name, orientation, expected", [
    ("cylinder", "upright", True),
    ("foam_ball", "flat", True),
    ("box", "flat", False),
    ("box", "upright", True),
    ("half_cylinder", "upright", False),
    ("ring_on_rope", "flat", False),
])
def test_footprint_quarter_turn_symmetry(metrics, name, orientation, expected):
    assert metrics(name)["orientations"][orientation]["footprint_symmetric_90"] is expected


@pytest.mark.parametrize("name, orientation, expected", [
    ("balls_on_rope", "upright", True),
    ("balls_on_rope", "flat", False),
    ("ring_on_rope", "upright", True),
    ("ring_on_rope", "flat", False),
    ("cylinder", "upright", False),                 # rigid: no flexible member
])
def test_flexible_member_vertical(metrics, name, orientation, expected):
    assert metrics(name)["orientations"][orientation]["flexible_member_vertical"] is expected


# ----------------------------------------------------------------------------- supports


def test_support_top_regions(supports, params):
    regions = {s["name"]: geometry.support_top_region(s, params) for s in supports}
    assert regions["hang_large"] is None and regions["hang_small"] is None
    assert regions["floor"].height == pytest.approx(0)
    assert regions["floor"].area == pytest.approx(180 * 144)
    assert regions["table"].height == pytest.approx(29)
    assert regions["table"].area == pytest.approx(48 * 30)
    assert regions["post"].height == pytest.approx(36)
    assert regions["post"].area == pytest.approx(math.pi, rel=0.01)
    assert regions["post"].centroid == pytest.approx([0, 0], abs=1e-9)


# ----------------------------------------------------------------------------- stability (rule 28)

STABLE = [
    ("box", "flat", "floor"), ("box", "flat", "table"),
    ("cylinder", "flat", "floor"), ("cylinder", "flat", "table"),
    ("cylinder", "upright", "floor"), ("cylinder", "upright", "table"),
    ("half_cylinder", "flat", "floor"), ("half_cylinder", "flat", "table"),
    ("half_cylinder", "upright", "floor"), ("half_cylinder", "upright", "table"),
    ("half_cylinder", "upside_down", "floor"), ("half_cylinder", "upside_down", "table"),
    ("box_with_handles", "flat", "floor"), ("box_with_handles", "flat", "table"),
    ("flat_plate", "flat", "floor"), ("flat_plate", "flat", "table"), ("flat_plate", "flat", "post"),
    ("foam_ball", "flat", "floor"), ("foam_ball", "flat", "table"), ("foam_ball", "flat", "post"),
    ("balls_on_rope", "flat", "floor"), ("balls_on_rope", "flat", "table"),
    ("ring_on_rope", "flat", "floor"), ("ring_on_rope", "flat", "table"),
]
NEUTRAL = [("inflatable_ball", "flat", "floor"), ("inflatable_ball", "flat", "table")]
UNSTABLE = [
    ("box_with_handles", "upright", "floor"), ("box_with_handles", "upright", "table"),
    ("flat_plate", "upright", "floor"), ("flat_plate", "upright", "table"),
    ("flat_plate", "upright", "post"),
    ("inflatable_ball", "flat", "post"),
]


@pytest.mark.parametrize("name, orientation, support", STABLE)
def test_stable_rests(metrics, name, orientation, support):
    assert _support(metrics, name, orientation, support)["stability_margin"] > 0.01


@pytest.mark.parametrize("name, orientation, support", NEUTRAL)
def test_neutral_rests(metrics, name, orientation, support):
    assert _support(metrics, name, orientation, support)["stability_margin"] >= -0.01


@pytest.mark.parametrize("name, orientation, support", UNSTABLE)
def test_unstable_rests(metrics, name, orientation, support):
    assert _support(metrics, name, orientation, support)["stability_margin"] < -0.01


def test_inflatable_ball_rolls_off_the_post_edge(metrics):
    # after a 5 degree tilt its lowest point is 18 sin 5 = 1.57 in off centre, beyond the
    # 1 in radius of the post: it rests on the edge with the centre of mass outside
    margin = _support(metrics, "inflatable_ball", "flat", "post")["stability_margin"]
    assert margin == pytest.approx(1 - 18 * math.sin(math.radians(5)), abs=0.05)


def test_tipping_angles(metrics):
    cylinder = _support(metrics, "cylinder", "upright", "floor")["tipping_angle"]
    assert cylinder == pytest.approx(math.degrees(math.atan(3 / 24)), abs=0.15)        # 7.1
    half = _support(metrics, "half_cylinder", "upright", "floor")["tipping_angle"]
    assert half == pytest.approx(math.degrees(math.atan(4 / math.pi / 9)), abs=0.15)   # 8.05
    # box flat (24 x 18 x 18): it tips first across its 18 in width, atan(9 / 9) = 45 degrees
    box = _support(metrics, "box", "flat", "floor")["tipping_angle"]
    assert box == pytest.approx(45, abs=0.15)
    assert _support(metrics, "foam_ball", "flat", "floor")["tipping_angle"] == 90


def test_box_tipping_along_its_length(objects, supports, params, reasoning):
    # along the 24 in length (direction 0, +x) the box tips at atan(12 / 9) = 53.1 degrees
    mesh = geometry.build_mesh(objects["box"], params)
    hull = geometry._Hull.of(mesh.vertices)
    floor = geometry.support_top_region(next(s for s in supports if s["name"] == "floor"), params)
    rest = geometry._Resting(hull, mesh.center_mass, floor, params)
    angle = rest._tipping_angle(0, reasoning["stability_tolerance"], 90.0)
    assert angle == pytest.approx(math.degrees(math.atan(12 / 9)), abs=0.15)


@pytest.mark.parametrize("name, orientation, support, expected", [
    ("cylinder", "flat", "floor", True),
    ("cylinder", "upright", "floor", False),
    ("foam_ball", "flat", "floor", True),
    ("inflatable_ball", "flat", "floor", True),
    ("box", "flat", "floor", False),
    ("half_cylinder", "upside_down", "floor", False),      # rocks: its centre of mass rises
    ("half_cylinder", "flat", "floor", False),
])
def test_rolling(metrics, name, orientation, support, expected):
    assert _support(metrics, name, orientation, support)["rolls"] is expected


def test_rest_heights_and_contact_areas(metrics):
    box = _support(metrics, "box", "flat", "floor")
    assert box["rest_height"] == pytest.approx(9)
    assert box["contact_area"] == pytest.approx(24 * 18)
    upright = _support(metrics, "cylinder", "upright", "table")
    assert upright["rest_height"] == pytest.approx(24)
    assert upright["contact_area"] == pytest.approx(math.pi * 9, rel=0.01)
    on_post = _support(metrics, "flat_plate", "flat", "post")
    assert on_post["contact_area"] == pytest.approx(math.pi, rel=0.01)    # the whole post top
    assert _support(metrics, "half_cylinder", "upside_down", "floor")["rest_height"] == \
        pytest.approx(3 - 4 / math.pi, abs=0.01)


# ----------------------------------------------------------------------------- cache


def test_cache_module_does_not_import_heavy_packages():
    code = ("import sys, engine.geometry_cache; "
            "heavy = [m for m in ('trimesh', 'numpy', 'scipy', 'engine.geometry') if m in sys.modules]; "
            "print(heavy); sys.exit(1 if heavy else 0)")
    done = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True,
                          env={"PYTHONPATH": str(REPO), "PATH": ""})
    assert done.returncode == 0, done.stdout + done.stderr


def test_second_cached_call_does_not_recompute(tmp_path, objects, supports, params, reasoning):
    computed = []
    first = geometry_cache.cached_object_metrics(objects["box"], supports, params, reasoning,
                                                 cache_dir=tmp_path, on_compute=computed.append)
    second = geometry_cache.cached_object_metrics(objects["box"], supports, params, reasoning,
                                                  cache_dir=tmp_path, on_compute=computed.append)
    assert computed == ["box"]
    assert first == second
    assert len(list((tmp_path / "geometry").glob("*.json"))) == 1
    assert not list((tmp_path / "geometry").glob("*.tmp"))


def test_corrupt_cache_file_is_recomputed(tmp_path, objects, supports, params, reasoning):
    key = geometry_cache.cache_key(objects["box"], supports, params, reasoning)
    path = tmp_path / "geometry" / f"{key}.json"
    path.parent.mkdir(parents=True)
    path.write_text("{not json", encoding="utf-8")
    computed = []
    result = geometry_cache.cached_object_metrics(objects["box"], supports, params, reasoning,
                                                  cache_dir=tmp_path, on_compute=computed.append)
    assert computed == ["box"]
    assert result["object"] == "box"
    assert json.loads(path.read_text(encoding="utf-8")) == result


def test_a_threshold_of_the_rules_alone_leaves_the_geometry_cached(tmp_path, objects, supports, params, reasoning):
    """Only rule 28's tolerances of the reasoning parameters reach the geometry (the computation
    is given no others, so reading one would fail, not be stale); a rule's threshold is not a miss."""
    computed = []
    for changed in (reasoning, {**reasoning, "min_press_height": 0.4}, {**reasoning, "roll_tolerance": 0.03}):
        geometry_cache.cached_object_metrics(objects["box"], supports, params, changed, cache_dir=tmp_path,
                                             on_compute=computed.append)
    assert computed == ["box", "box"]


def test_key_depends_on_every_input(objects, supports, params, reasoning):
    base = geometry_cache.cache_key(objects["box"], supports, params, reasoning)
    assert base == geometry_cache.cache_key(json.loads(json.dumps(objects["box"])), supports,
                                            params, reasoning)
    changed = json.loads(json.dumps(objects["box"]))
    changed["parts"][0]["size"][0] = 25
    assert geometry_cache.cache_key(changed, supports, params, reasoning) != base
    assert geometry_cache.cache_key(objects["box"], supports[:1], params, reasoning) != base
    assert geometry_cache.cache_key(objects["box"], supports, {**params, "tilt_degrees": 6},
                                    reasoning) != base
    assert geometry_cache.cache_key(objects["box"], supports, params,
                                    {**reasoning, "stability_tolerance": 0.02}) != base
    assert len(base) == 64


def test_key_hashes_mesh_file_contents(tmp_path, supports, params, reasoning):
    path = tmp_path / "shape.obj"
    path.write_text("v 0 0 0\n", encoding="utf-8")
    descriptor = {"name": "thing", "parts": [{"name": "m", "shape": "mesh", "path": str(path)}]}
    before = geometry_cache.cache_key(descriptor, supports, params, reasoning)
    path.write_text("v 1 0 0\n", encoding="utf-8")
    assert geometry_cache.cache_key(descriptor, supports, params, reasoning) != before


def test_key_is_the_mesh_files_content_not_its_place(tmp_path, supports, params, reasoning):
    """A copied or moved knowledge base finds its geometry: the key holds a mesh file's bytes and
    its suffix (the loader's format), not its path."""
    def key(path: Path) -> str:
        descriptor = {"name": "thing", "parts": [{"name": "m", "shape": "mesh", "path": str(path)}]}
        return geometry_cache.cache_key(descriptor, supports, params, reasoning)

    here, there, other_format = tmp_path / "a" / "shape.obj", tmp_path / "b" / "shape.obj", tmp_path / "shape.stl"
    for path in (here, there, other_format):
        path.parent.mkdir(exist_ok=True)
        path.write_text("v 0 0 0\n", encoding="utf-8")
    assert key(here) == key(there)
    assert key(here) != key(other_format)


def test_an_entry_another_process_computes_is_left_to_it_or_waited_for(tmp_path, objects, supports, params, reasoning):
    import fcntl
    import threading

    key = geometry_cache.cache_key(objects["box"], supports, params, reasoning)
    (tmp_path / "geometry").mkdir()
    computed = []
    with open(tmp_path / "geometry" / f"{key}.lock", "a") as held:   # as another process would
        fcntl.flock(held, fcntl.LOCK_EX)
        assert geometry_cache.cached_object_metrics(objects["box"], supports, params, reasoning, cache_dir=tmp_path,
                                                    on_compute=computed.append, skip_busy=True) is None
        assert computed == []
        waited = []
        waiter = threading.Thread(target=lambda: waited.append(geometry_cache.cached_object_metrics(
            objects["box"], supports, params, reasoning, cache_dir=tmp_path, on_compute=computed.append)))
        waiter.start()
        waiter.join(0.5)
        assert waiter.is_alive() and computed == []   # it waits for the lock ...
    waiter.join()
    assert computed == ["box"] and waited[0]["object"] == "box"   # ... and, the entry still missing, computes it
    assert not list((tmp_path / "geometry").glob("*.lock"))


def test_default_cache_dir_follows_environment(monkeypatch, tmp_path):
    monkeypatch.setenv("MANIP_CACHE_DIR", str(tmp_path / "explicit"))
    assert geometry_cache.default_cache_dir() == tmp_path / "explicit"
    monkeypatch.delenv("MANIP_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert geometry_cache.default_cache_dir() == tmp_path / "xdg" / "manip"
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert geometry_cache.default_cache_dir() == tmp_path / "home" / ".cache" / "manip"


def test_cache_dir_from_environment_is_used(monkeypatch, tmp_path, objects, supports, params,
                                            reasoning):
    monkeypatch.setenv("MANIP_CACHE_DIR", str(tmp_path))
    geometry_cache.cached_object_metrics(objects["flat_plate"], supports, params, reasoning)
    assert len(list((tmp_path / "geometry").glob("*.json"))) == 1


def test_support_top_is_cached(tmp_path, supports, params):
    table = next(s for s in supports if s["name"] == "table")
    top = geometry_cache.cached_support_top(table, params, cache_dir=tmp_path)
    assert top["support"] == "table"
    assert top["height"] == pytest.approx(29) and top["area"] == pytest.approx(48 * 30)
    assert len(top["polygon"]) == 4
    files = list((tmp_path / "geometry").glob("*.json"))
    assert len(files) == 1
    assert geometry_cache.cached_support_top(table, params, cache_dir=tmp_path) == top
    hanging = next(s for s in supports if s["type"] == "hanging")
    assert geometry_cache.cached_support_top(hanging, params, cache_dir=tmp_path) is None
    assert len(list((tmp_path / "geometry").glob("*.json"))) == 1


def test_a_part_is_where_its_material_is_not_where_its_bounding_box_is(tmp_path, params, reasoning):
    """A 9 in wedge (a right-triangle prism, thick at -x) as the only part: its bounding box's
    middle lies 1.5 in from its centre of mass (a sixth of its length), beyond the 1 in
    part_centre_offset, but a single part is the whole object and sits at its centre; a block set
    on its thin end sits on that side."""
    import trimesh

    wedge = trimesh.Trimesh(vertices=[[0, 0, 0], [9, 0, 0], [0, 0, 3], [0, 2, 0], [9, 2, 0], [0, 2, 3]],
                            faces=[[0, 2, 1], [3, 4, 5], [0, 1, 4], [0, 4, 3], [0, 3, 5], [0, 5, 2], [1, 2, 5], [1, 5, 4]])
    wedge.fix_normals()
    assert wedge.is_volume
    path = tmp_path / "wedge.stl"
    wedge.export(path)
    alone = {"name": "wedge", "parts": [{"name": "body", "shape": "mesh", "path": str(path)}]}
    positions = geometry.object_metrics(alone, [], params, reasoning)["orientations"]["flat"]["part_positions"]
    assert positions["body"]["side"] == "centre"
    with_box = {"name": "wedge_and_box", "parts": [
        {"name": "body", "shape": "mesh", "path": str(path)},
        {"name": "block", "shape": "box", "size": [2, 2, 1], "center": [8, 1, 0.5]}]}
    positions = geometry.object_metrics(with_box, [], params, reasoning)["orientations"]["flat"]["part_positions"]
    assert positions["block"]["side"] == "+x"
