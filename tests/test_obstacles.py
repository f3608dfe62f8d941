"""Issue 15, item 4: obstacles around objects and agents (thesis 7.3.1). A box in the room's
way, given as ``--obstacle`` or in the room descriptor, is avoided by the route planner, rejects
the approaches it leaves Nexi nowhere to stand for or stands across (criterion(approach_blocked),
explained), and is a body in the simulation, which judges the approaches from the bodies."""

from __future__ import annotations

import json

import pytest

from engine.navigation import Block, blocked_approaches, load_room, parse_block

SCENE = ["--object", "half_cylinder", "--orientation", "flat", "--support", "table", "--receiver", "bin"]
#: 30 in west of the table's centre, across the way Nexi reaches it from the front (the table
#: faces west, its front edge 15 in from its centre; Nexi stands 40 in out)
IN_FRONT = "crate:30x12x30@58,106"
#: with the walls 14 in north of the table, these three leave it no side to come from
BOXED_IN = [IN_FRONT, "crate_south:30x12x30@88,70,90", "crate_east:30x12x30@118,106"]
FRONT_STEPS = ("approach(front) | extend(forward,2) | grasp(bimanual_power_grab,lateral(front),2) | "
               "retract(bimanual_retract_upward) | approach(any) | extend(outward,2) | "
               "release(open_fingers,into_receptacle) | retract(bimanual_outward_retract)")


def _obstacles(boxes) -> list[str]:
    return [argument for box in boxes for argument in ("--obstacle", box)]


def _approaches(run, catalogue, *extra) -> list[str]:
    code, out, err = run("plan", *SCENE, "--db", catalogue, "--json", *extra)
    assert code == 0, err
    return [strategy["steps"][0]["term"] for strategy in json.loads(out)]


def test_the_thesis_room_blocks_no_approach(kb):
    """Every scene of the thesis keeps its approaches: the rule only speaks where something is in the way."""
    assert blocked_approaches(load_room(kb)) == []


def test_an_obstacle_in_front_of_the_table_leaves_only_the_side_approach(run, catalogue):
    assert _approaches(run, catalogue)[0] == "approach(front)"
    approaches = _approaches(run, catalogue, "--obstacle", IN_FRONT)
    assert approaches and set(approaches) == {"approach(side)"}
    code, out, err = run("explain", *SCENE, "--db", catalogue, "--obstacle", IN_FRONT)
    assert code == 0, err
    line, = [line for line in out.splitlines() if "Approach object from the front" in line]
    assert "criterion(approach_blocked)" in line and "kb/constraints/navigation.lp" in line and line.endswith("blocked by crate")


def test_physics_agrees_the_side_is_free_and_the_front_is_not(run, catalogue):
    code, out, err = run("simcheck", *SCENE, "--db", catalogue, "--obstacle", IN_FRONT, "--json")
    record = json.loads(out)
    assert code == 0 and record["agrees"] and record["physics"]["delivered"], record["physics"]
    assert record["steps"][0] == "approach(side)"
    code, out, err = run("simcheck", *SCENE, "--db", catalogue, "--obstacle", IN_FRONT, "--steps", FRONT_STEPS, "--json")
    record = json.loads(out)
    assert code == 0 and record["symbolic"] == "rejected" and record["agrees"], record
    step = record["physics"]["steps"][0]
    assert not step["ok"] and step["detail"].endswith("its base runs into crate")
    # without the box the same front approach is taken and delivered
    code, out, err = run("simcheck", *SCENE, "--db", catalogue, "--steps", FRONT_STEPS, "--json")
    assert json.loads(out)["physics"]["delivered"]


def test_an_object_boxed_in_is_impossible_and_explained(run, catalogue):
    assert _approaches(run, catalogue, *_obstacles(BOXED_IN)) == []
    code, out, err = run("explain", *SCENE, "--db", catalogue, *_obstacles(BOXED_IN), "--json")
    assert code == 0, err
    summary = json.loads(out)["summary"]
    assert summary["impossible_steps"][0] == 1
    blocked = {r["terms"][0]: r["detail"] for r in summary["no_option"] if r["label"] == "criterion(approach_blocked)"}
    assert set(blocked) == {"approach(front)", "approach(side)", "approach(any)"}
    assert blocked["approach(front)"] == "blocked by crate"
    assert blocked["approach(side)"] == "blocked by crate south; blocked by walls"


def test_a_box_in_front_of_the_human_leaves_no_way_to_hand_over(run, catalogue):
    """Humans are approached from the front only (section 4.6.2): a box there makes step 5 impossible."""
    scene = SCENE[:-1] + ["human"]
    code, out, err = run("explain", *scene, "--db", catalogue, "--obstacle", "screen:30x6x60@128,116", "--json")
    assert code == 0, err
    summary = json.loads(out)["summary"]
    assert summary["impossible_steps"] == [5]
    assert {(r["terms"][0], r["label"], r["detail"]) for r in summary["no_option"]} >= {
        ("approach(front)", "criterion(approach_blocked)", "blocked by screen")}


def test_obstacles_in_the_room_descriptor_act_as_the_command_lines(run, kb_copy, catalogue):
    room = kb_copy / "descriptors" / "room" / "lab.yaml"
    room.write_text(room.read_text() + "\nobstacles:\n  crate: {box: [30, 12, 30], position: [58, 106]}\n")
    code, out, err = run("plan", *SCENE, "--kb", kb_copy, "--db", catalogue, "--json")
    assert code == 0, err
    assert {strategy["steps"][0]["term"] for strategy in json.loads(out)} == {"approach(side)"}


def test_the_route_goes_round_an_obstacle(run):
    def route(*extra):
        code, out, err = run("navigate", *SCENE, "--json", *extra)
        assert code == 0, err
        return json.loads(out)

    free, blocked = route(), route("--obstacle", "pillar:20x20x80@56,80")
    assert "pillar" in {o["name"] for o in blocked["obstacles"]}
    assert blocked["legs"][0]["length"] > free["legs"][0]["length"]


@pytest.mark.parametrize("text, message", [
    ("crate", "expected NAME:WIDTHxDEPTHxHEIGHT@X,Y"),
    ("crate:30x12@58,106", "three positive sizes"),
    ("crate:30x0x30@58,106", "three positive sizes"),
    ("crate:30x12x30@58,nan", "three positive sizes"),
    ("crate:axbxc@1,2", "expected numbers"),
    ("Crate:30x12x30@58,106", "expected NAME"),
])
def test_a_bad_obstacle_is_refused_with_its_syntax(run, text, message):
    code, out, err = run("plan", *SCENE, "--obstacle", text)
    assert code == 2 and message in err and "--obstacle" in err and "Traceback" not in err


def test_an_obstacle_named_like_a_place_is_refused(run):
    code, out, err = run("plan", *SCENE, "--obstacle", "table:30x12x30@58,106")
    assert code == 2 and "obstacles.table" in err and "lab.yaml" in err


def test_parse_block_reads_facing_and_base():
    assert parse_block("box:10x8x6@50,60,90+30") == Block("box", (10.0, 8.0, 6.0), (50.0, 60.0), 90.0, 30.0)


def test_the_blocked_approaches_are_cached_by_everything_the_room_is_built_from(cache_dir, tmp_path):
    """A cache hit gives what the navigation code computes; another obstacle is another key,
    and so is a change to the navigation code (its bytes are in the key)."""
    from engine import geometry_cache
    from engine.kb import load_kb

    kb = load_kb(cache_dir=cache_dir)   # its geometry from the session's cache; the room's cached in tmp_path
    computed = blocked_approaches(load_room(kb))
    assert geometry_cache.cached_blocked_approaches(kb, tmp_path) == computed     # a miss: computed, stored
    stored = set((tmp_path / "geometry").glob("*.json"))
    assert geometry_cache.cached_blocked_approaches(kb, tmp_path) == computed     # a hit
    assert set((tmp_path / "geometry").glob("*.json")) == stored
    kb.blocks = [parse_block("crate:30x30x30@60,70")]
    blocked = geometry_cache.cached_blocked_approaches(kb, tmp_path)
    assert blocked == blocked_approaches(load_room(kb)) and len(set((tmp_path / "geometry").glob("*.json"))) == len(stored) + 1
    code = tmp_path / "navigation.py"
    code.write_text(geometry_cache._NAVIGATION_CODE.read_text() + "\n# changed\n")
    geometry_cache._NAVIGATION_CODE, shipped = code, geometry_cache._NAVIGATION_CODE
    try:
        geometry_cache.cached_blocked_approaches(kb, tmp_path)
    finally:
        geometry_cache._NAVIGATION_CODE = shipped
    assert len(set((tmp_path / "geometry").glob("*.json"))) == len(stored) + 2
