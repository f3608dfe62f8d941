"""`manip intake` (issue 14, item 1): descriptors derived from meshes nobody here wrote
(pybullet_data's) and from generated ones whose answers are known."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pybullet_data
import pytest
import trimesh

from engine.intake import UNITS, intake, intake_params
from engine.kb import load_parameters

from conftest import KB

DATA = Path(pybullet_data.getDataPath())


@pytest.fixture(scope="module")
def params():
    return intake_params(load_parameters(KB / "parameters.yaml"))


def _roles(result) -> dict[str, str]:
    return {part.name: part.role for part in result.parts}


def test_the_mugs_open_handle_shell_is_a_handle_on_its_body(params):
    """Merged, the mug is a closed cup and an open handle shell whose two ends meet the cup:
    capped and bridged into the cup, the handle is a loop of genus 1 whose hole is measured."""
    result = intake(DATA / "objects" / "mug.urdf", params)
    assert _roles(result) == {"body": "body", "handle": "handle"}
    handle = next(p for p in result.parts if p.role == "handle")
    assert "2 open ends meet the body" in handle.found
    assert handle.mesh.is_volume and (2 - handle.mesh.euler_number) // 2 == 1
    from engine.geometry import ring_metrics
    hole = ring_metrics(handle.mesh)["inner_diameter"]
    assert params["finger_thickness"] <= hole < max(handle.mesh.extents)   # a finger goes through; inside the handle
    assert any("units: metres" in note for note in result.review)        # from the URDF, said so


def test_the_torus_is_one_ring_with_its_hole_measured(params, tmp_path, run):
    code, out, err = run("intake", str(DATA / "torus" / "torus_textured.obj"), "--units", "in", "--scale", "4",
                         "--material", "foam", "--out", str(tmp_path / "torus.yaml"), "--json")
    assert code == 0, err
    report = json.loads(out)
    assert [(p["name"], p["role"], p["genus"]) for p in report["parts"]] == [("ring", "ring", 1)]
    ring = report["parts"][0]["ring"]
    assert 0 < ring["inner_diameter"] < ring["outer_diameter"]
    assert set(report) >= {"object", "descriptor", "files", "parts", "orientations", "review"}
    assert all(Path(f).is_file() for f in report["files"])


def test_the_block_has_no_hole_and_its_poses_follow_the_stated_rule(params):
    """jenga.urdf: a unit cube scaled 0.15 x 0.05 x 0.03 m. Flat is its most probable rest (on
    its largest face), upright the stable pose with the largest vertical dimension (on its end)."""
    result = intake(DATA / "jenga" / "jenga.urdf", params)
    assert _roles(result) == {"body": "body"}
    mesh = result.parts[0].mesh
    assert mesh.is_volume and int(round((2 - mesh.euler_number) / 2)) == 0
    inches = np.array([0.15, 0.05, 0.03]) * UNITS["m"]
    assert np.allclose(sorted(mesh.extents), sorted(inches), atol=1e-6)
    assert mesh.extents[2] == pytest.approx(inches.min())              # flat: the thinnest side vertical
    from engine.geometry import orientation_matrix
    upright = mesh.vertices @ orientation_matrix(result.orientations["upright"]).T
    assert np.ptp(upright[:, 2]) == pytest.approx(inches.max())        # upright: stands on its end


@pytest.mark.parametrize("urdf", ["lego/lego.urdf", "teddy_vhacd.urdf"])
def test_many_shelled_meshes_go_through_intake_as_one_body(params, urdf):
    """The lego brick (its studs and tubes separate shells) and the teddy (15 VHACD hulls): their
    closed pieces become one body, the union counted once."""
    result = intake(DATA / urdf, params)
    body = next(p for p in result.parts if p.role == "body")
    assert body.mesh.is_volume
    pieces = trimesh.load(str(DATA / urdf.replace("lego.urdf", "lego.obj").replace("teddy_vhacd.urdf", "teddy2_VHACD_CHs.obj")),
                          force="mesh")
    assert len(pieces.split(only_watertight=False)) > 10
    assert any("union of" in note for note in result.review)
    assert "rod" not in _roles(result).values()  # the brick's 1.1 in inner ribs are shorter than a palm


def test_a_generated_box_with_a_ring_handle_has_known_parts(params, tmp_path):
    """A 6 x 4 x 3 in box with a torus (1.5 in major, 0.4 in minor radius) sunk into one end:
    a body and a handle with a 2.2 in hole; a small 0.3 in ring elsewhere is too small for a
    finger and joins the body."""
    box = trimesh.creation.box([6, 4, 3])
    handle = trimesh.creation.torus(1.5, 0.4, major_sections=48, minor_sections=16)
    handle.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [1, 0, 0]))
    handle.apply_translation([3 + 1.5 - 0.3, 0, 0])
    small = trimesh.creation.torus(0.3, 0.1)
    small.apply_translation([0, 0, 1.5 + 0.05])
    path = tmp_path / "box_with_ring.stl"
    trimesh.util.concatenate([box, handle, small]).export(path)
    result = intake(path, params, units="in")
    assert sorted(_roles(result).values()) == ["body", "handle"]
    from engine.geometry import ring_metrics
    hole = ring_metrics(next(p for p in result.parts if p.role == "handle").mesh)["inner_diameter"]
    assert hole == pytest.approx(2 * (1.5 - 0.4), abs=0.05)


def _box_with_rod(tmp_path, gap: float) -> Path:
    """A 6 x 4 x 3 in box and a 0.8 in thick rod 6 in long along x, running 0.5 in into the box's
    end (``gap`` < 0) or standing ``gap`` in clear of it."""
    box = trimesh.creation.box([6, 4, 3])
    rod = trimesh.creation.cylinder(radius=0.4, height=6.0)
    rod.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))
    rod.apply_translation([3 + 3 + gap, 0, 0])
    path = tmp_path / f"box_with_rod_{gap:g}.stl"
    trimesh.util.concatenate([box, rod]).export(path)
    return path


@pytest.mark.parametrize("gap, where", [(-0.5, "attached to the body"), (1.0, "apart from the body")])
def test_a_separate_long_thin_shell_is_a_rod(params, tmp_path, gap, where):
    result = intake(_box_with_rod(tmp_path, gap), params, units="in")
    assert _roles(result) == {"body": "body", "rod": "rod"}
    rod = next(p for p in result.parts if p.role == "rod")
    assert "6.00 in long and 0.80 in thick (a rod)" in rod.found and rod.found.endswith(where)


def test_a_rod_moulded_into_the_bodys_shell_is_cut_off_where_it_widens(params, tmp_path):
    """The box and rod of the test above fused into one closed shell (a pan's handle): the cross-
    sections from the rod's end stay one 0.8 in curve for 5.5 in and widen at the box's face,
    where the cut is; both halves closed, their volumes adding up to the shell's."""
    box, rod = trimesh.load(_box_with_rod(tmp_path, -0.5)).split(only_watertight=True)[:2]
    fused = trimesh.boolean.union([box, rod], engine="manifold")
    path = tmp_path / "pan.stl"
    fused.export(path)
    result = intake(path, params, units="in")
    assert _roles(result) == {"body": "body", "rod": "rod"}
    body, rod = (next(p for p in result.parts if p.role == role) for role in ("body", "rod"))
    assert "5.50 in long and 0.80 in thick" in rod.found
    assert body.mesh.extents == pytest.approx([6, 4, 3], abs=0.01) and rod.mesh.is_watertight and body.mesh.is_watertight
    assert body.mesh.volume + rod.mesh.volume == pytest.approx(fused.volume, rel=1e-4)


@pytest.mark.parametrize("shape", ["plate", "lone rod", "short peg", "moulded short peg"])
def test_shells_that_are_not_rods_stay_in_the_body(params, tmp_path, shape):
    """A plate is thin but wide; a rod alone is the whole object (its body); a peg 2 in long is
    shorter than a palm is wide, as a brick's inner ribs are, apart or moulded in: none is split off."""
    if shape == "plate":
        mesh = trimesh.creation.box([8, 8, 0.3])
    elif shape == "lone rod":
        mesh = trimesh.creation.cylinder(radius=0.4, height=10.0)
    else:
        peg = trimesh.creation.cylinder(radius=0.2, height=2.0)
        peg.apply_translation([0, 0, 1.5 + 0.9])
        parts = [trimesh.creation.box([6, 4, 3]), peg]
        mesh = trimesh.util.concatenate(parts) if shape == "short peg" else trimesh.boolean.union(parts, engine="manifold")
    path = tmp_path / "shape.stl"
    mesh.export(path)
    assert set(_roles(intake(path, params, units="in")).values()) == {"body"}


def test_the_reasoner_takes_a_rod_as_a_thin_member(tmp_path, run):
    """Held by one hand at the rod, the hand carries the whole rigid object: the grasp is measured
    by the object's surface (about 120 in^2 against Nexi's 16.92 in^2 palm), not the rod's own
    (15 in^2, which one hand would hold) — as for the box with handles and the mug."""
    code, _, err = run("intake", str(_box_with_rod(tmp_path, -0.5)), "--units", "in", "--material", "cardboard",
                       "--name", "box_with_rod", "--out", str(tmp_path / "box_with_rod.yaml"))
    assert code == 0, err
    code, out, err = run("explain", "--descriptors", str(tmp_path / "box_with_rod.yaml"), "--object", "box_with_rod",
                         "--orientation", "flat", "--support", "table", "--receiver", "bin", "--step", "3", "--json")
    assert code == 0, err
    rejected = {(r["term"], r["label"]) for r in json.loads(out)["rejected"]}
    assert ("grasp(unimanual_power_grab,part(rod),1)", "criterion(grasp_capacity)") in rejected


def test_an_intake_descriptor_is_planned_by_the_reasoner(tmp_path, run):
    code, out, err = run("intake", str(DATA / "objects" / "mug.urdf"), "--material", "cardboard",
                         "--out", str(tmp_path / "mug.yaml"))
    assert code == 0, err
    assert "handle     handle" in out and "review:" in out
    code, out, err = run("plan", "--descriptors", str(tmp_path / "mug.yaml"), "--object", "mug", "--orientation", "flat",
                         "--support", "table", "--receiver", "human", "--no-rank", "--json")
    assert code == 0, err
    strategies = json.loads(out)
    assert strategies and all(len(s["steps"]) == 8 for s in strategies)
    # the reasoner treats the handle intake found as a handle: two hands on it leave a human none
    # (Constraint 5), and one hand on a rigid object's member is measured by its whole surface
    code, out, err = run("explain", "--descriptors", str(tmp_path / "mug.yaml"), "--object", "mug", "--orientation", "flat",
                         "--support", "table", "--receiver", "human", "--step", "3", "--json")
    assert code == 0, err
    rejected = {(r["term"], r["label"]) for r in json.loads(out)["rejected"]}
    assert ("grasp(bimanual_power_grab,part(handle),2)", "constraint(5)") in rejected
    assert ("grasp(unimanual_power_grab,part(handle),1)", "criterion(grasp_capacity)") in rejected
    # and physics executes the rank-1 strategy on the mesh's own parts: two hands carry it into the bin
    code, out, err = run("simcheck", "--descriptors", str(tmp_path / "mug.yaml"), "--object", "mug", "--orientation", "flat",
                         "--support", "table", "--receiver", "bin", "--db", str(tmp_path / "trials.sqlite3"), "--json")
    assert code == 0, err
    record = json.loads(out)
    assert record["symbolic"] == "feasible" and record["physics"]["verdict"] == "delivered" and record["agrees"]


def test_what_a_mesh_cannot_tell_is_asked_for(tmp_path, run):
    """An .obj has no units: refused, naming the file and the flag; an existing --out is never
    overwritten; an unknown material is refused; nothing is written by a refused intake."""
    code, _, err = run("intake", str(DATA / "torus" / "torus_textured.obj"), "--out", str(tmp_path / "t.yaml"))
    assert code == 2 and "torus_textured.obj" in err and "--units" in err and "Traceback" not in err
    assert not list(tmp_path.iterdir())
    kept = tmp_path / "t.yaml"
    kept.write_text("mine\n")
    code, _, err = run("intake", str(DATA / "torus" / "torus_textured.obj"), "--units", "in", "--out", str(kept))
    assert code == 2 and "already exists" in err and kept.read_text() == "mine\n"
    code, _, err = run("intake", str(DATA / "jenga" / "jenga.urdf"), "--material", "cheese", "--out", str(tmp_path / "j.yaml"))
    assert code == 2 and "cheese" in err and not (tmp_path / "j.yaml").exists()


@pytest.mark.parametrize("case", ["negative scale", "missing mesh", "taken name", "unwritable out", "corrupt mesh"])
def test_bad_intake_input_is_one_message_and_writes_nothing(tmp_path, run, case):
    jenga = str(DATA / "jenga" / "jenga.urdf")
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    (tmp_path / "lost.urdf").write_text("<robot><link><visual><geometry><mesh filename='gone.obj'/></geometry></visual></link></robot>")
    (tmp_path / "junk.stl").write_bytes(bytes(range(256)) * 4)
    args, expected = {
        "negative scale": ([jenga, "--scale", "-1"], "--scale"),
        "missing mesh": ([str(tmp_path / "lost.urdf")], "gone.obj"),
        "taken name": ([jenga, "--name", "cylinder"], "duplicate name"),
        "unwritable out": ([jenga, "--out", str(blocker / "j.yaml")], "cannot be written"),
        "corrupt mesh": ([str(tmp_path / "junk.stl"), "--units", "in"], "junk.stl"),
    }[case]
    if "--out" not in args:
        args = args + ["--out", str(tmp_path / "out" / "x.yaml")]
    before = sorted(p.name for p in tmp_path.rglob("*"))
    code, _, err = run("intake", *args)
    assert code == 2 and expected in err and "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert sorted(p.name for p in tmp_path.rglob("*")) == before
