"""The generalisation benchmark (issue 14, item 3, first increment): seeded procedural families
and intake meshes as scene-set `generalise`, checked against physics by `manip generalise`."""

from __future__ import annotations

import json
from collections import Counter
from pathlib import Path

import pybullet_data
import pytest
import yaml

from engine.generalise import SET, generate, plan_objects, write_object
from engine.intake import intake_params
from engine.kb import load_kb, load_parameters

from conftest import KB, copy_catalogue

MESHES = Path(pybullet_data.getDataPath())


@pytest.fixture(scope="module")
def params():
    return intake_params(load_parameters(KB / "parameters.yaml"))


def test_the_families_are_seeded_data_and_load_as_descriptors(params, tmp_path):
    first = generate(KB, tmp_path / "a", params, MESHES, seed=3, limit=6)
    again = generate(KB, tmp_path / "b", params, MESHES, seed=3, limit=6)
    assert [o.name for o in first] == [o.name for o in again] and len(first) == 6
    assert all(a.descriptor.read_text() == b.descriptor.read_text() for a, b in zip(first, again))
    other = generate(KB, tmp_path / "c", params, MESHES, seed=4, limit=6)
    assert [o.name for o in other] != [o.name for o in first]
    kb = load_kb(None, [o.descriptor for o in first])          # schema and geometry of every one
    assert {e.name for e in kb.descriptors.objects if e.get("set") == SET} == {o.name for o in first}


def test_handles_and_ropes_are_placed_against_their_body(params, tmp_path):
    """The whole benchmark's plan (every object's family and source: intake itself is tested in
    tests/test_intake.py and run whole by `manip generalise`), and two of its procedural
    objects written."""
    objects, seed = plan_objects(KB, MESHES)
    families = Counter(o.family for o in objects)
    assert families["box"] == 30 and families["random_urdfs"] == 100 and sum(families.values()) >= 200
    assert sum(1 for o in objects if o.source == "intake") >= 100
    written = lambda family: write_object(next(o for o in objects if o.family == family), KB, tmp_path, params, MESHES, seed)
    two = yaml.safe_load(written("box_with_two_handles").descriptor.read_text())
    body, left, right = two["parts"]
    half, major, minor = body["size"][0] / 2, left["major_radius"], left["minor_radius"]
    assert right["major_radius"] == major and left["center"][0] == pytest.approx(-(half + major - 0.3 * minor), abs=1e-3)
    assert right["center"][0] == pytest.approx(half + major - 0.3 * minor, abs=1e-3)
    rope = yaml.safe_load(written("ring_on_rope").descriptor.read_text())
    ring, cord = rope["parts"]
    assert cord["flexible"] and cord["center"][0] - cord["length"] / 2 < ring["major_radius"] + ring["minor_radius"]


@pytest.mark.slow
def test_manip_generalise_reports_agreement_by_source(kb_copy, tmp_path, run, catalogue_template):
    """A one-object benchmark (a foam ball) through the whole pipeline: a seeded sample of three
    of its scenes, their rank-1 strategies and at most two rejected candidates each executed in
    physics."""
    (kb_copy / "generalise" / "families.yaml").write_text(yaml.safe_dump({
        "kind": "generalise", "seed": 0, "meshes": [], "targets": {"rank1": 0.9, "rejections": 0.8, "scenes": 0.85},
        "families": [{"name": "ball", "count": 1, "parts": [{"name": "body", "shape": "sphere", "radius": 2, "material": "foam"}]}],
    }))
    plot = tmp_path / "agreement.png"
    code, out, err = run("generalise", "--kb", str(kb_copy), "--db", str(copy_catalogue(catalogue_template, tmp_path / "trials.sqlite3")), "--json",
                         "--plot", str(plot), "--scenes-per-object", "3")
    assert code == 0, err
    report = json.loads(out)
    assert report["scenes"] == 3
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for key, target in (("rank1", 0.9), ("rejections", 0.8), ("scenes", 0.85)):
        share = report["overall"][key]["share"]
        assert report["targets"][key] == {"target": target, "met": share is not None and share >= target}
    assert report["by_family"]["ball"]["source"] == "procedural"
    assert set(report) >= {"objects", "scenes", "rank1_agreement", "rejection_agreement", "scene_agreement", "disagreements"}
    assert report["objects"] == 1 and report["scenes"] > 0
    assert report["by_source"]["procedural"]["scenes"]["checked"] == report["scenes"]
    assert report["by_source"]["intake"]["scenes"]["checked"] == 0
    for value in (report["rank1_agreement"], report["scene_agreement"]):
        assert value is None or 0.0 <= value <= 1.0
    assert report["overall"]["rejections"]["checked"] <= 2 * report["scenes"]    # at most two per scene
    rejected = Counter(d["id"] for d in report["disagreements"] if d["symbolic"] == "rejected")
    assert all(count <= 2 for count in rejected.values())
    # each rank-1 check's forecast and outcome, and the reliability scored from them
    reliability = report["reliability"]
    forecasts = reliability["forecasts"]["procedural"]
    assert reliability["forecasts"]["intake"] == [] and len(forecasts) == report["overall"]["rank1"]["checked"]
    undelivered = sum(1 for d in report["disagreements"] if d["symbolic"] == "feasible")   # a rank-1 disagreement
    assert sum(delivered for _, delivered in forecasts) == len(forecasts) - undelivered
    scored = [(p, d) for p, d in forecasts if p is not None]
    assert reliability["overall"]["executions"] == len(scored) and reliability["overall"] == reliability["by_source"]["procedural"]
    if scored:
        assert reliability["overall"]["brier"] == pytest.approx(sum((p - d) ** 2 for p, d in scored) / len(scored), abs=1e-4)
    # on a local Dask cluster (the geometry, the planning and the checks on its workers): the same report
    code, out, err = run("generalise", "--kb", str(kb_copy), "--db", str(copy_catalogue(catalogue_template, tmp_path / "other.sqlite3")), "--json",
                         "--workers", "2", "--scenes-per-object", "3")
    assert code == 0, err
    assert _without_wall_clock(json.loads(out)) == _without_wall_clock(report) and "geometry [" in err


def _without_wall_clock(report: dict) -> dict:
    for check in report["disagreements"]:
        check["physics"].pop("wall_seconds")
    return report


@pytest.mark.parametrize("targets, field", [({"rank1": 1.5}, "'rank1'"), ({"rank_one": 0.9}, "'rank_one'"),
                                            ("high", "'targets'")])
def test_bad_targets_are_refused_naming_the_file_and_the_field(kb_copy, tmp_path, run, targets, field):
    families = kb_copy / "generalise" / "families.yaml"
    data = yaml.safe_load(families.read_text())
    families.write_text(yaml.safe_dump({**data, "targets": targets}))
    code, out, err = run("generalise", "--kb", str(kb_copy), "--db", str(tmp_path / "t.sqlite3"), "--limit", "1")
    assert code == 2 and str(families) in err and field in err and "Traceback" not in err, err


def test_an_unwritable_plot_is_refused_before_any_work(tmp_path, run):
    for plot, words in ((tmp_path, "is a folder"), (tmp_path / "missing" / "p.png", "no such folder")):
        code, out, err = run("generalise", "--db", str(tmp_path / "t.sqlite3"), "--limit", "1", "--plot", str(plot))
        assert code == 2 and words in err and "Traceback" not in err and "geometry" not in err, err


def test_shards_merged_give_the_whole_runs_report(kb_copy, tmp_path, run, catalogue_template):
    """Two objects run whole, and as shards 1/2 and 2/2 merged (two seeded scenes of each, the
    same ones in a shard as in the whole run): the same counts, fractions and disagreements (each scene's rejected candidates are sampled by the scene, not its catalogue
    id, so a shard samples what the whole run does)."""
    (kb_copy / "generalise" / "families.yaml").write_text(yaml.safe_dump({
        "kind": "generalise", "seed": 0, "meshes": [], "targets": {"rank1": 0.9},
        "families": [{"name": "ball", "count": 1, "parts": [{"name": "body", "shape": "sphere", "radius": 2, "material": "foam"}]},
                     {"name": "block", "count": 1, "parts": [{"name": "body", "shape": "box", "size": [6, 4, 3], "material": "cardboard"}]}],
    }))
    reports = {}
    for shard in (None, "1/2", "2/2"):
        extra = ["--shard", shard] if shard else []
        db = copy_catalogue(catalogue_template, tmp_path / f"{shard or 'all'}.sqlite3".replace("/", "-"))   # networks learned
        code, out, err = run("generalise", "--kb", str(kb_copy), "--db", str(db),
                             "--json", "--scenes-per-object", "2", *extra)
        assert code == 0, err
        reports[shard] = json.loads(out)
        (tmp_path / f"{(shard or 'all').replace('/', '-')}.json").write_text(out)
    assert reports["1/2"]["object_names"] == ["ball_001"] and reports["2/2"]["object_names"] == ["block_001"]
    code, out, err = run("generalise", "--kb", str(kb_copy), "--json", "--merge", str(tmp_path / "1-2.json"), str(tmp_path / "2-2.json"))
    assert code == 0, err
    merged, whole = json.loads(out), reports[None]
    for key in ("objects", "object_names", "scenes", "overall", "by_source", "by_family", "by_label", "targets",
                "rank1_agreement", "rejection_agreement", "scene_agreement"):
        assert merged[key] == whole[key], key
    key = lambda d: (d["scene"]["object"], d["scene"]["orientation"], d["scene"]["support"], d["scene"]["receiver"], d["steps"])
    assert sorted(map(key, merged["disagreements"])) == sorted(map(key, whole["disagreements"]))
    assert merged["reliability"]["overall"] == whole["reliability"]["overall"]
    assert merged["reliability"]["by_source"] == whole["reliability"]["by_source"]
    assert sorted(map(tuple, merged["reliability"]["forecasts"]["procedural"])) == \
        sorted(map(tuple, whole["reliability"]["forecasts"]["procedural"]))
    # a shard merged twice, another seed, and bad arguments: one message each, exit status 2
    code, _, err = run("generalise", "--kb", str(kb_copy), "--merge", str(tmp_path / "1-2.json"), str(tmp_path / "1-2.json"))
    assert code == 2 and "'ball_001' is in both" in err
    other = dict(reports["2/2"], seed=5)
    (tmp_path / "seed5.json").write_text(json.dumps(other))
    code, _, err = run("generalise", "--kb", str(kb_copy), "--merge", str(tmp_path / "1-2.json"), str(tmp_path / "seed5.json"))
    assert code == 2 and "different seeds" in err
    (tmp_path / "all_scenes.json").write_text(json.dumps(dict(reports["2/2"], scenes_per_object=None)))
    code, _, err = run("generalise", "--kb", str(kb_copy), "--merge", str(tmp_path / "1-2.json"), str(tmp_path / "all_scenes.json"))
    assert code == 2 and "different numbers of scenes per object (2, all)" in err
    assert merged["scenes_per_object"] == whole["scenes_per_object"] == 2
    (tmp_path / "junk.json").write_text("{not json")
    for args, words in ((["--merge", str(tmp_path / "junk.json")], "not JSON"), (["--shard", "3/2"], "K/N expected"),
                        (["--shard", "1/2", "--merge", str(tmp_path / "1-2.json")], "takes no --shard"),
                        (["--scenes-per-object", "0"], "--scenes-per-object must be at least 1")):
        code, _, err = run("generalise", "--kb", str(kb_copy), *args)
        assert code == 2 and words in err and "Traceback" not in err, err
