"""The scene catalogues derived from raw products reproduce Appendices A and E exactly."""

from __future__ import annotations

import json
from collections import Counter
from pathlib import Path

from engine import derive_catalogue, draw

from conftest import read_csv


def _rows(records, factor):
    return {(r["object"], r["support"], r["orientation"], r[factor]) for r in records}


def test_experiment_catalogue_is_appendix_e_in_order(reasoner):
    catalogue = derive_catalogue(reasoner, "experiment")
    assert len(catalogue.raw) == 180  # Table 5.1 with the two hanging supports counted apart
    assert len(catalogue.scenes) == 60
    expected = read_csv("appendix_e_experiment_scenes.csv")
    from engine.catalogue import scene_record

    got = [scene_record(reasoner, catalogue, e) for e in catalogue.scenes]
    assert [(g["id"], g["object"], g["support"], g["orientation"], g["receiver"]) for g in got] == [
        (int(r["id"]), r["object"], r["support"], r["orientation"], r["receiver"]) for r in expected
    ]


def test_training_catalogue_is_appendix_a_in_order(reasoner):
    catalogue = derive_catalogue(reasoner, "training")
    assert len(catalogue.raw) == 5 * 3 * 5 * 2
    from engine.catalogue import scene_record

    got = [scene_record(reasoner, catalogue, e) for e in catalogue.scenes]
    expected = read_csv("appendix_a_training_scenes.csv")
    assert len(catalogue.scenes) == 34
    assert [(g["id"], g["object"], g["support"], g["orientation"], g["approach"]) for g in got] == [
        (int(r["id"]), r["object"], r["support"], r["orientation"], r["approach"]) for r in expected
    ]


def test_a_listed_approach_order_is_followed_and_others_stay_alphabetical(tmp_path):
    """catalogue_approach_order is data: an object without it lists front before side."""
    import shutil

    from engine import Reasoner, load_kb

    root = tmp_path / "kb"
    shutil.copytree(Path(__file__).resolve().parents[1] / "kb", root)
    descriptor = root / "descriptors" / "objects" / "ring_on_rope.yaml"
    descriptor.write_text(descriptor.read_text().replace("flat: [side, front]", "flat: [front, side]"))
    flat_plate = root / "descriptors" / "objects" / "flat_plate.yaml"
    flat_plate.write_text(flat_plate.read_text().replace("catalogue_order: 3\n", "catalogue_order: 3\ncatalogue_approach_order: {flat: [side, front]}\n"))
    scenes = derive_catalogue(Reasoner(load_kb(root)), "training").scenes
    listed = [(e.scene.object, e.scene.support, e.scene.factor) for e in scenes if e.scene.orientation == "flat"]
    assert listed[listed.index(("ring_on_rope", "floor", "front")) + 1] == ("ring_on_rope", "floor", "side")
    assert listed[listed.index(("flat_plate", "floor", "side")) + 1] == ("flat_plate", "floor", "front")
    assert listed[listed.index(("cylinder", "floor", "front")) + 1] == ("cylinder", "floor", "side")


def test_each_object_hangs_from_exactly_one_hanging_support(reasoner):
    for set_name in ("experiment", "training"):
        catalogue = derive_catalogue(reasoner, set_name)
        hanging = {}
        for entry in catalogue.scenes:
            if entry.scene.support.startswith("hang"):
                hanging.setdefault(entry.scene.object, set()).add(entry.scene.support)
        assert all(len(s) == 1 for s in hanging.values()), hanging
    experiment = derive_catalogue(reasoner, "experiment")
    supports = {e.scene.object: e.scene.support for e in experiment.scenes if e.scene.support.startswith("hang")}
    assert supports == {"half_cylinder": "hang_small", "balls_on_rope": "hang_small",
                        "box_with_handles": "hang_small", "inflatable_ball": "hang_large"}


def test_every_dropped_combination_has_a_labelled_reason(reasoner):
    for set_name in ("experiment", "training"):
        catalogue = derive_catalogue(reasoner, set_name)
        assert len(catalogue.dropped) + len(catalogue.scenes) == len(catalogue.raw)
        for scene, reasons in catalogue.dropped:
            assert reasons, scene
            for reason in reasons:
                label = reasoner.kb.label(reason.label)
                assert label is not None, f"{reason.label} has no %@ annotation"
                assert label.path.suffix == ".lp" and label.line > 0


def _reasons(catalogue, obj, orientation, support):
    return {r.label for s, rs in catalogue.dropped for r in rs
            if (s.object, s.orientation, s.support) == (obj, orientation, support)}


def test_the_reductions_come_from_the_right_rules(reasoner):
    experiment = derive_catalogue(reasoner, "experiment")
    # Figure 5-2: balls on rope upside-down is the same as flat (Appendix B)
    assert "appendix_b(orientation)" in _reasons(experiment, "balls_on_rope", "upside_down", "floor")
    # a flexible object stands only when hung (section 5.2)
    assert _reasons(experiment, "balls_on_rope", "upright", "floor") >= {"convention(flexible_stands_only_when_hung)"}
    # the box with handles upright rests on a foam-ring handle: unstable (rule 28, constraint 4)
    assert "constraint(4)" in _reasons(experiment, "box_with_handles", "upright", "table")
    # the 36 in ball rolls off the narrow post (constraint 4), even though the post holds balls
    assert _reasons(experiment, "inflatable_ball", "flat", "post") == {"constraint(4)"}
    assert "convention(pedestal_holds_balls_and_plates)" in _reasons(experiment, "half_cylinder", "flat", "post")
    assert _reasons(experiment, "inflatable_ball", "flat", "hang_small") == {"convention(hanging_support_size)"}
    training = derive_catalogue(reasoner, "training")
    # a thin plate on its edge falls; the foam ball stays on the post
    assert "constraint(4)" in _reasons(training, "flat_plate", "upright", "floor")
    kept = {(e.scene.object, e.scene.orientation, e.scene.support, e.scene.factor) for e in training.scenes}
    assert ("foam_ball", "flat", "post", "front") in kept
    assert _reasons(training, "foam_ball", "flat", "post") == {"appendix_b(approach)", "convention(symmetric_plan)"}
    # the upright cylinder is the same from the side: its plan is a circle
    side = [rs for s, rs in training.dropped if (s.object, s.orientation, s.support, s.factor) == ("cylinder", "upright", "floor", "side")]
    assert side and {r.label for r in side[0]} == {"convention(symmetric_plan)"}


def test_scenes_cli_json_and_explain(run):
    code, out, err = run("scenes", "--set", "experiment", "--json")
    assert code == 0, err
    records = json.loads(out)
    assert len(records) == 60
    assert set(records[0]) >= {"object", "support", "orientation", "receiver"}
    assert Counter(r["object"] for r in records) == {"half_cylinder": 27, "balls_on_rope": 12, "box_with_handles": 12, "inflatable_ball": 9}
    code, out, _ = run("scenes", "--set", "training", "--json")
    assert code == 0 and len(json.loads(out)) == 34 and "approach" in json.loads(out)[0]
    code, out, _ = run("scenes", "--set", "experiment", "--explain")
    assert code == 0
    assert "180 raw combinations, 120 dropped, 60 kept" in out
    assert "constraint(4) (kb/constraints/table_3_3.lp:" in out or "constraint(4) (" in out
    code, out, _ = run("scenes", "--set", "experiment", "--explain", "--json")
    explained = json.loads(out)
    assert explained["raw"] == 180 and explained["kept"] == 60 and len(explained["dropped"]) == 120
    assert all(d["reasons"] and d["reasons"][0]["location"] for d in explained["dropped"])


def test_random_draws_are_seeded_and_distinct(reasoner, run):
    catalogue = derive_catalogue(reasoner, "experiment")
    first = draw(catalogue, 12, seed=7)
    assert first == draw(catalogue, 12, seed=7)
    assert len({e.id for e in first}) == 12
    assert first != draw(catalogue, 12, seed=8)
    code, out, _ = run("scenes", "--random", "12", "--seed", "7", "--json")
    assert code == 0 and [r["id"] for r in json.loads(out)] == [e.id for e in first]
    code, _, err = run("scenes", "--random", "61")
    assert code == 2 and "between 1 and 60" in err


def test_unknown_set_is_refused(run):
    code, _, err = run("scenes", "--set", "kitchen")
    assert code == 2 and "unknown scene set 'kitchen'" in err
