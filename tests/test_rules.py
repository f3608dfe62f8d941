"""Knowledge files: errors located as file:line:col, scripts refused, and extension by files."""

from __future__ import annotations

import json

import pytest

from engine.kb import read_labels

from conftest import KB


def test_every_appendix_f_rule_and_table_3_3_constraint_is_labelled():
    labels = read_labels(sorted(KB.rglob("*.lp")))
    for number in [n for n in range(1, 33) if n != 13]:
        assert f"rule({number})" in labels, number
        assert labels[f"rule({number})"].path.name == "rules.lp"
    for number in range(1, 6):
        assert labels[f"constraint({number})"].path.parent.name == "constraints"
    for criterion in ("grasp_capacity", "xylo_lay_across", "xylo_ring", "xylo_arm_gap"):
        assert f"criterion({criterion})" in labels


@pytest.mark.parametrize("text, location, words", [
    ("ok.\nbroken(X :- object(X).\n", "2:10", "syntax error"),                           # parsing
    ("% a rule with an unsafe variable\nhuge(O) :- object(O), X > 3.\n", "2:1", "unsafe"),  # grounding
])
def test_errors_in_a_rule_file_are_located(run, tmp_path, text, location, words):
    bad = tmp_path / "bad.lp"
    bad.write_text(text)
    code, out, err = run("query", "object(O)", "--rules", bad)
    assert code == 2 and out == "" and "Traceback" not in err
    assert f"{bad}:{location}:" in err and words in err


def _marking_script(path, marked, mode: str, text: str):
    """A rule file (its line 2 a #script block) whose ok/1 atom writes ``text`` to ``marked``
    (opened with ``mode``) when the script runs."""
    path.write_text("% runs code\n#script (python)\nimport clingo\ndef mark(path):\n"
                    f"    open(path.string, '{mode}').write('{text}')\n    return clingo.Number(1)\n#end.\n"
                    f"ok(@mark(\"{marked}\")).\n")
    return path


def test_script_blocks_are_refused_unless_allowed_and_then_run(run, tmp_path):
    marker = tmp_path / "ran.txt"
    script = _marking_script(tmp_path / "script.lp", marker, "w", "ran")
    code, _, err = run("query", "ok(X)", "--rules", script)
    assert code == 2
    assert f"{script}:2:1:" in err and "--allow-scripts" in err
    assert not marker.exists()  # refused before anything ran
    code, out, err = run("query", "ok(X)", "--rules", script, "--allow-scripts")
    assert code == 0, err
    assert "ok(1)" in out and marker.read_text() == "ran"


def test_an_allowed_script_runs_once(run, tmp_path):
    """The grounding limits' check in a child process (engine/limits.py) does not run it again."""
    log = tmp_path / "runs.txt"
    script = _marking_script(tmp_path / "count.lp", log, "a", "run\\n")
    code, out, err = run("query", "ok(X)", "--rules", script, "--allow-scripts")
    assert code == 0 and "ok(1)" in out, err
    assert log.read_text() == "run\n"


def test_a_new_rule_file_changes_a_query(run, tmp_path):
    code, out, _ = run("query", "affords(O,float_on_water)")
    assert code == 0 and "no atom matches" in out
    rule = tmp_path / "buoyancy.lp"
    rule.write_text(
        "%@ rule(33): Foam objects float on water.\n"
        "affordance(O, float_on_water, Or, S, (rule(33),)) :- config(O, Or, S), foam(O, _).\n"
    )
    code, out, err = run("query", "affords(O,float_on_water)", "--rules", rule, "--json")
    assert code == 0, err
    objects = {r["bindings"]["O"] for r in json.loads(out)}
    assert objects == {"cylinder", "foam_ball", "ring_on_rope", "balls_on_rope", "box_with_handles", "half_cylinder"}
    # and the same rule dropped into the knowledge base folder works the same
    code, out, _ = run("affordances", "foam_ball", "--orientation", "flat", "--support", "floor", "--rules", rule)
    assert "float_on_water" in out and "rule(33)" in out


MUG = """\
kind: object
name: mug
label: mug with one handle
set: experiment
catalogue_order: 5
parts:
  - name: body
    shape: cylinder
    radius: 1.6
    length: 4
    axis: [0, 0, 1]
    material: ceramic
  - name: handle
    shape: torus
    major_radius: 1.1
    minor_radius: 0.3
    axis: [0, 1, 0]
    center: [2.2, 0, 0]
    material: ceramic
    role: handle
conventions:
  orientation: {}
properties:
  is_rigid: true
  has_handles: true
  has_cavity: true
"""


def test_a_new_object_gets_facts_affordances_and_scenes(run, tmp_path):
    mug = tmp_path / "mug.yaml"
    mug.write_text(MUG)
    code, out, err = run("query", "geom_ring(mug,P,I,O,T)", "--descriptors", mug)
    assert code == 0, err
    assert "geom_ring(mug,handle," in out
    code, out, _ = run("affordances", "mug", "--orientation", "flat", "--support", "table", "--descriptors", mug, "--json")
    names = {a["name"] for r in json.loads(out) for a in r["affordances"]}
    assert {"loop_over(xylo)", "fit_in(bin)", "slide_when_pushed"} <= names
    code, out, _ = run("scenes", "--descriptors", mug, "--json")
    records = json.loads(out)
    mug_scenes = [r for r in records if r["object"] == "mug"]
    assert mug_scenes and len(records) == 60 + len(mug_scenes)
    placed = {(r["support"], r["orientation"]) for r in mug_scenes}
    assert {("floor", "flat"), ("table", "flat"), ("hang", "upright")} <= placed
    # "upright" lays the mug on its side with the handle underneath: not a stable rest (rule 28)
    assert ("floor", "upright") not in placed and ("table", "upright") not in placed
    assert not any(support == "post" for support, _ in placed)  # not a ball or a plate
    code, out, _ = run("query", "prefers_to_grab(human,mug,P)", "--descriptors", mug)
    assert "prefers_to_grab(human,mug,handle)" in out


def test_an_inconsistent_edit_names_a_minimal_set_of_conflicting_rules(run, tmp_path):
    edit = tmp_path / "all_stable.lp"
    edit.write_text("%@ user(all_stable): Every configuration is stable.\n:- unstable(O, Or, S).\n")
    code, out, err = run("scenes", "--rules", edit)
    assert code == 2 and out == "" and "Traceback" not in err
    assert "unsatisfiable" in err
    assert "rule(28) (kb/rules.lp:" in err and f"user(all_stable) ({edit}:2)" in err
    # a minimal set: nothing else is blamed (constraint 4, which uses rule 28, is not needed)
    message = next(line for line in err.splitlines() if "unsatisfiable" in line)
    assert len(message.split("cannot hold together: ")[1].split("; ")) == 2
    lone = tmp_path / "no_boxes.lp"
    lone.write_text("% no boxes\n:- desc_object(box).\n")
    code, _, err = run("query", "object(O)", "--rules", lone)
    assert code == 2 and f"an unlabelled rule ({lone}:2)" in err and "rule(" not in err


def test_an_object_from_a_mesh_file(run, tmp_path):
    import trimesh

    trimesh.creation.box(extents=[10, 8, 6]).export(tmp_path / "crate.stl")
    crate = tmp_path / "crate.yaml"
    crate.write_text("kind: object\nname: crate\nset: experiment\nparts:\n  - {name: body, shape: mesh, path: crate.stl}\n")
    code, out, err = run("query", "geom_dimensions(crate,flat,X,Y,Z)", "--descriptors", crate)
    assert code == 0, err
    assert out.strip() == "geom_dimensions(crate,flat,10000,8000,6000)"
    code, out, _ = run("plan", "--object", "crate", "--orientation", "flat", "--support", "table", "--receiver", "bin",
                       "--descriptors", crate, "--json")
    assert code == 0 and json.loads(out)


LUMPS = """kind: object
name: {name}
label: {label}
set: intake
parts:
- {part}
properties: {{is_rigid: true, is_flexible: false, is_solid: true, has_handles: false}}
"""


@pytest.mark.parametrize("name, part, slides", [
    # a torus lying flat: no face the mesh calls flat, rests on its rim's circle and does not roll
    ("lying_ring", "{name: ring, shape: torus, major_radius: 3, minor_radius: 0.5, axis: [0, 0, 1], material: foam}", True),
    # a ball rolls: no slide
    ("small_ball", "{name: body, shape: sphere, radius: 3, material: foam}", False),
])
def test_rule_6_slides_what_rests_without_rolling_not_only_flat_faces(tmp_path, run, name, part, slides):
    path = tmp_path / f"{name}.yaml"
    path.write_text(LUMPS.format(name=name, label=name.replace("_", " "), part=part))
    code, out, err = run("query", f"affordance({name},slide_when_pushed,flat,table,L)", "--descriptors", str(path),
                         "--json")
    assert code == 0, err
    labels = {r["bindings"]["L"] for r in json.loads(out)}
    assert labels == ({"(rule(6),rule(28))"} if slides else set())


def test_a_misspelt_predicate_in_a_user_rule_file_is_warned_about(run, tmp_path):
    rule = tmp_path / "typo.lp"
    rule.write_text("%@ user(heavy): objects over 20 in.\nheavy(O) :- objct(O).\n")
    code, out, err = run("query", "heavy(O)", "--rules", rule)
    assert code == 0 and "no atom matches heavy(O)" in out
    assert f"manip: warning: {rule}:2:13: objct(O) is used, but no rule, fact or #defined gives it" in err
    assert err.count("objct(O)") == 1
    code, _, err = run("query", "object(O)")
    assert "warning" not in err  # the shipped rules are not warned about


def test_a_user_rule_giving_an_engine_predicate_other_arguments_is_named(run, tmp_path):
    rule = tmp_path / "catalogue.lp"
    rule.write_text("catalogue(experiment, 5).\n")
    code, out, err = run("scenes", "--rules", rule)
    assert code == 2 and "Traceback" not in err
    assert f"catalogue/2 ({rule}:1)" in err and "the engine cannot read the answer set" in err


def test_a_conflict_among_unlabelled_rules_names_them_not_an_innocent_labelled_one(run, kb_copy):
    """An edit to the knowledge base's unlabelled plumbing (here kb/vocabulary.lp) that conflicts by
    itself is traced to the unlabelled rules, by file and line."""
    vocabulary = kb_copy / "vocabulary.lp"
    lines = vocabulary.read_text().splitlines()
    lines.append(":- object(O).   % an edit: no object may exist")
    vocabulary.write_text("\n".join(lines) + "\n")
    code, out, err = run("scenes", "--kb", kb_copy)
    assert code == 2 and "unsatisfiable" in err and "Traceback" not in err
    message = next(line for line in err.splitlines() if "unsatisfiable" in line)
    blamed = message.split("cannot hold together: ")[1].split("; ")
    assert f"an unlabelled rule (" in blamed[-1] and f"vocabulary.lp:{len(lines)})" in message
    assert not any(part.startswith(("rule(", "constraint(", "criterion(")) for part in blamed), blamed
