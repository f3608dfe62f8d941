"""Descriptors: the shipped ones load; every kind of bad input gets one clear message, exit 2."""

from __future__ import annotations

from pathlib import Path

import pytest

from engine.descriptors import load_descriptors
from engine.errors import KBError



def test_shipped_descriptors_cover_the_thesis_world(kb):
    d = kb.descriptors
    assert {e.name for e in d.agents} == {"nexi", "maddox", "xylo", "human", "bin"}
    assert {e.name for e in d.objects} == {
        "box", "flat_plate", "cylinder", "foam_ball", "ring_on_rope",
        "balls_on_rope", "box_with_handles", "half_cylinder", "inflatable_ball",
    }
    assert {e.name for e in d.supports} == {"floor", "table", "post", "hang_large", "hang_small"}
    assert {e.name for e in d.objects if e.get("set") == "training"} == {"box", "flat_plate", "cylinder", "foam_ball", "ring_on_rope"}
    nexi = kb.descriptors.by_name("nexi").data
    assert nexi["end_effectors"]["palm_area"] == 16.92 and nexi["reach"]["safe_vertical_range"] == 40.8
    assert kb.descriptors.by_name("maddox").data["end_effectors"]["palm_opens_flat"] is True


def _edit(kb_copy: Path, relative: str, old: str, new: str) -> Path:
    path = kb_copy / relative
    text = path.read_text()
    assert old in text, f"{old!r} not in {relative}"
    path.write_text(text.replace(old, new, 1))
    return path


BAD_EDITS = [
    # (file, old text, new text, words the message must contain)
    ("descriptors/objects/box.yaml", "size: [24, 18, 18]", "size: [24, 18, -1]",
     ["box.yaml", "object 'box'", "parts[0].size[2]", "greater than zero"]),
    ("descriptors/objects/box.yaml", "size: [24, 18, 18]", "size: [24, 0, 18]",
     ["object 'box'", "parts[0].size[1]", "greater than zero"]),
    ("descriptors/objects/cylinder.yaml", "radius: 3", "radius: three",
     ["cylinder.yaml", "object 'cylinder'", "parts[0].radius", "must be a number"]),
    ("descriptors/agents/nexi.yaml", "arms: 2", "arms: 2\nwings: 2",
     ["nexi.yaml", "agent 'nexi'", "field 'wings'", "unknown field"]),
    ("descriptors/agents/nexi.yaml", "height: 47\n", "",
     ["agent 'nexi'", "field 'height'", "missing required field"]),
    ("descriptors/supports/table.yaml", "type: surface", "type: floating",
     ["table.yaml", "support 'table'", "field 'type'", "must be one of"]),
    ("descriptors/objects/half_cylinder.yaml", "hybrid_of: [flat_plate, cylinder]", "hybrid_of: [flat_plate, cylindre]",
     ["half_cylinder.yaml", "hybrid_of[1]", "unknown object 'cylindre'"]),
    ("descriptors/objects/box.yaml", "name: box\n", "name: cylinder\n",
     ["object 'cylinder'", "field 'name'", "duplicate name"]),
    ("descriptors/objects/box.yaml", "approach: {side: front}", "approach: {side: behind}",
     ["object 'box'", "conventions.approach.side", "unknown approach 'behind'"]),
    ("observations/pilot_study.yaml", "alternative: bimanual_power_grab", "alternative: bimanual_power_grip",
     ["pilot_study.yaml", "alternative", "unknown maneuver 'bimanual_power_grip'"]),
    ("parameters.yaml", "tilt_degrees: 5 ", "tilt_degrees: -5 ",
     ["parameters.yaml", "geometry.tilt_degrees", "greater than zero"]),
    # a key written twice: YAML would keep the last without a word
    ("descriptors/agents/nexi.yaml", "arms: 2", "arms: 2\narms: 3",
     ["nexi.yaml:", "the key 'arms' is written twice (first on line"]),
]


@pytest.mark.parametrize("relative, old, new, expected", BAD_EDITS, ids=[e[2][:30] for e in BAD_EDITS])
def test_bad_descriptor_gives_one_message_and_exit_2(run, kb_copy, relative, old, new, expected):
    path = _edit(kb_copy, relative, old, new)
    before = path.read_text()
    code, out, err = run("scenes", "--kb", kb_copy)
    assert code == 2
    assert out == ""
    assert "Traceback" not in err
    assert len(err.strip().splitlines()) == 1, err
    for words in expected:
        assert words in err, (words, err)
    assert path.read_text() == before  # nothing stored is altered


def test_malformed_yaml_names_the_line(run, kb_copy):
    path = kb_copy / "descriptors/objects/foam_ball.yaml"
    lines = path.read_text().splitlines()
    line_number = next(i for i, line in enumerate(lines, start=1) if line.startswith("parts:"))
    lines[line_number - 1] = "parts: [unclosed"
    path.write_text("\n".join(lines) + "\n")
    code, _, err = run("scenes", "--kb", kb_copy)
    assert code == 2
    assert f"foam_ball.yaml:{line_number}:" in err or f"foam_ball.yaml:{line_number + 1}:" in err
    assert "malformed YAML" in err and "Traceback" not in err


def test_bad_extra_descriptor_file_is_named(run, tmp_path):
    extra = tmp_path / "mug.yaml"
    extra.write_text("kind: object\nname: mug\nset: experiment\nparts: []\n")
    code, _, err = run("scenes", "--descriptors", extra)
    assert code == 2
    assert "mug.yaml" in err and "object 'mug'" in err and "field 'parts'" in err and "must not be empty" in err


def test_a_list_of_entries_in_one_file(tmp_path):
    path = tmp_path / "two.yaml"
    path.write_text(
        "- {kind: support, name: shelf, type: surface, parts: [{name: top, shape: box, size: [10, 10, 1]}]}\n"
        "- {kind: support, name: hook, type: hanging, size_class: small}\n"
    )
    descriptors = load_descriptors([path])
    assert [e.name for e in descriptors.supports] == ["shelf", "hook"]
    path.write_text("- {kind: support, name: hook, type: hanging}\n")
    with pytest.raises(KBError, match=r"support 'hook', field 'size_class': missing required field"):
        load_descriptors([path])


def test_missing_mesh_file_is_reported(tmp_path):
    path = tmp_path / "thing.yaml"
    path.write_text("kind: object\nname: thing\nset: user\nparts: [{name: body, shape: mesh, path: thing.stl}]\n")
    with pytest.raises(KBError, match=r"object 'thing', field 'parts\[0\].path': no such mesh file"):
        load_descriptors([path])


def test_a_mesh_file_that_is_not_a_mesh_is_one_message(run, tmp_path):
    (tmp_path / "junk.stl").write_text("not a mesh\n")
    thing = tmp_path / "thing.yaml"
    thing.write_text("kind: object\nname: thing\nset: experiment\nparts:\n  - {name: body, shape: mesh, path: junk.stl}\n")
    code, out, err = run("scenes", "--descriptors", thing)
    assert code == 2 and out == "" and "Traceback" not in err
    assert "thing.yaml: object 'thing', field 'parts': cannot compute its geometry" in err


def test_an_object_too_large_for_clingos_integers_is_refused_with_the_limit(run, tmp_path):
    """A 130 in cube's volume, 2,197,000 in^3, is 2.2e9 in thousandths: beyond 2^31 - 1."""
    path = tmp_path / "huge_cube.yaml"
    path.write_text("kind: object\nname: huge_cube\nlabel: huge cube\nset: intake\nparts:\n"
                    "- {name: body, shape: box, size: [130, 130, 130], material: cardboard}\n")
    code, out, err = run("affordances", "huge_cube", "--descriptors", path)
    assert code == 2 and "Traceback" not in err
    assert f"{path}: object 'huge_cube': its volume, 2,197,000, is beyond the 2,147,484" in err


def test_a_yaml_file_over_the_size_limit_is_refused_unread(run, kb_copy):
    from engine.descriptors import MAX_YAML_BYTES

    path = kb_copy / "descriptors/objects/huge.yaml"
    with open(path, "wb") as handle:   # sparse: nothing is written but its size
        handle.truncate(MAX_YAML_BYTES + 1)
    code, out, err = run("scenes", "--kb", kb_copy)
    assert code == 2 and not out and "Traceback" not in err
    assert "huge.yaml" in err and f"at most {MAX_YAML_BYTES:,}" in err


@pytest.mark.parametrize("old, new, words", [
    ("cylinder_sections: 64", "cylinder_sections: 0", "'geometry.cylinder_sections': must be an integer from 3 to 1024, got 0"),
    ("sphere_subdivisions: 5", "sphere_subdivisions: 12", "'geometry.sphere_subdivisions': must be an integer from 0 to 7"),
    ("torus_sections: [64, 32]", "torus_sections: [64]", "'geometry.torus_sections': must be a list of 2, got 1"),
    ("tilt_directions: 8", "tilt_directions: 0", "'geometry.tilt_directions': must be an integer from 1 to 360"),
])
def test_mesh_resolutions_out_of_bounds_are_refused_by_field(run, kb_copy, old, new, words):
    path = kb_copy / "parameters.yaml"
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))
    code, out, err = run("scenes", "--kb", kb_copy)
    assert code == 2 and words in err and "parameters.yaml" in err and "Traceback" not in err


@pytest.mark.parametrize("mesh, words", [("not a mesh\n", "no triangles could be read"), (None, "not a closed solid")])
def test_a_support_whose_mesh_cannot_make_a_top_is_refused_by_field(run, kb_copy, mesh, words):
    import trimesh

    path = kb_copy / "descriptors" / "supports" / "top.stl"
    if mesh is None:   # a box with two of its triangles missing: open
        box = trimesh.creation.box(extents=[48, 30, 1.5])
        trimesh.Trimesh(vertices=box.vertices, faces=box.faces[:-2]).export(path)
    else:
        path.write_text(mesh)
    table = kb_copy / "descriptors" / "supports" / "table.yaml"
    text = table.read_text()
    old = "  - name: top\n    shape: box\n    size: [48, 30, 1.5]\n    center: [0, 0, 28.25]\n"
    assert old in text
    table.write_text(text.replace(old, "  - name: top\n    shape: mesh\n    path: top.stl\n"))
    code, out, err = run("scenes", "--kb", kb_copy)
    assert code == 2 and "Traceback" not in err
    assert "table.yaml: support 'table', field 'parts': cannot compute its top" in err and words in err
