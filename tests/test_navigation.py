"""Navigation (section 4.7): the room descriptor, Nexi's A* routes and `manip navigate`."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import KB, ROOT
from engine.errors import KBError
from engine.strategies import plan, resolve_scene, step_record
from engine.navigation import load_room, plan_route, scene_obstacles

ROOM_FILE = "descriptors/room/lab.yaml"
SUPPORTS = ("floor", "table", "post", "hang_large", "hang_small")
RECEIVERS = ("xylo", "human", "bin")


@pytest.fixture(scope="module")
def room(kb):
    return load_room(kb)


def _edit(kb_copy: Path, relative: str, *replacements: tuple[str, str]) -> Path:
    path = kb_copy / relative
    text = path.read_text()
    for old, new in replacements:
        assert old in text, f"{old!r} not in {relative}"
        text = text.replace(old, new, 1)
    path.write_text(text)
    return path


def _direction(origin, target) -> float:
    return math.degrees(math.atan2(target[1] - origin[1], target[0] - origin[0])) % 360


def _angle_between(a: float, b: float) -> float:
    return abs((a - b + 180) % 360 - 180)


# --- the room -------------------------------------------------------------------------------

def test_the_room_places_every_support_and_receiver(room):
    assert room.size == (180, 144) and room.start == (24, 72) and room.start_heading == 0
    assert set(room.supports) == set(SUPPORTS) and set(room.receivers) == set(RECEIVERS)
    assert room.front_only == {"human"}
    # obstacles (section 4.7): the receivers, the table and the post; not the floor or the hanging supports
    # (the robots that receive with their own grasp are in the room only in their own scenes)
    assert set(room.on_call) == {"nexi", "maddox"}
    assert set(room.obstacles) == {*RECEIVERS, *room.on_call, "table", "post"}
    assert {o.name for o in scene_obstacles(room, "table")} == {*RECEIVERS, "table"}
    assert {o.name for o in scene_obstacles(room, "table", "maddox")} == {*RECEIVERS, "table", "maddox"}
    assert all(place.position[0] > 140 for name, place in room.places.items() if name in RECEIVERS)
    assert all(50 < place.position[0] < 130 for name, place in room.places.items() if name in SUPPORTS)


def test_footprints_come_from_the_descriptors(room):
    radius = room.robot_radius
    table = room.obstacles["table"]  # its 48 x 30 in top (supports/table.yaml), turned to face west
    xs, ys = zip(*table.core)
    assert (max(xs) - min(xs), max(ys) - min(ys)) == pytest.approx((30, 48))
    assert table.radius == radius
    post = room.obstacles["post"]    # its 2 in top
    assert max(math.dist(p, room.places["post"].position) for p in post.core) == pytest.approx(1, abs=0.01)
    bin_xs, bin_ys = zip(*room.obstacles["bin"].core)  # its 24 x 18 in opening (agents/bin.yaml)
    assert (max(bin_xs) - min(bin_xs), max(bin_ys) - min(bin_ys)) == pytest.approx((18, 24))
    assert room.obstacles["human"].radius == 9 + radius and room.obstacles["xylo"].radius == 12 + radius


def test_the_room_does_not_change_the_world_facts(kb, kb_copy, cache_dir):
    from engine import load_kb

    (kb_copy / ROOM_FILE).unlink()
    without = load_kb(kb_copy, cache_dir=cache_dir)
    assert without.descriptors.rooms == [] and len(kb.descriptors.rooms) == 1

    def facts(base):
        return sorted(str(fact.symbol()) for fact in base.facts())
    assert facts(without) == facts(kb)
    with pytest.raises(KBError, match="has no room"):
        load_room(without)


def test_scenes_are_unchanged_by_the_room(run, kb_copy):
    code, with_room, _ = run("scenes", "--set", "experiment", "--json")
    (kb_copy / ROOM_FILE).unlink()
    code_without, without_room, _ = run("scenes", "--set", "experiment", "--json", "--kb", kb_copy)
    assert code == code_without == 0 and with_room == without_room


# --- routes ---------------------------------------------------------------------------------

def _check_route(room, route, object_approach: str, receiver_approach: str) -> None:
    """Every segment clears every inflated obstacle and stays inside the walls; every leg ends
    at the approach distance from its target, facing it, from the asked direction."""
    start = room.start
    for leg, kind in zip(route.legs, ("object", "receiver")):
        assert leg.kind == kind and leg.waypoints[0] == pytest.approx(start) and leg.waypoints[-1] == leg.goal
        for a, b in zip(leg.waypoints, leg.waypoints[1:]):
            for obstacle in route.obstacles:
                assert obstacle.segment_clearance(a, b) >= -1e-6, (leg.target, obstacle.name, a, b)
        for x, y in leg.waypoints:
            assert room.robot_radius - 1e-6 <= x <= room.size[0] - room.robot_radius + 1e-6
            assert room.robot_radius - 1e-6 <= y <= room.size[1] - room.robot_radius + 1e-6
        target = room.places[leg.target]
        assert math.dist(leg.goal, target.position) == pytest.approx(room.approach_distance[kind])
        assert _angle_between(leg.final_heading, _direction(leg.goal, target.position)) < 1e-6
        assert leg.length == pytest.approx(sum(math.dist(a, b) for a, b in zip(leg.waypoints, leg.waypoints[1:])))
        off_facing = _angle_between(_direction(target.position, leg.goal), target.facing)
        if leg.approach == "front":
            assert off_facing < 1e-6
        elif leg.approach == "side":
            assert off_facing == pytest.approx(90)
        start = leg.goal
    assert route.legs[0].asked == object_approach and route.legs[1].asked == receiver_approach


@pytest.mark.parametrize("support", SUPPORTS)
@pytest.mark.parametrize("receiver", RECEIVERS)
def test_a_clear_route_exists_for_every_support_and_receiver(room, support, receiver):
    for object_approach in ("front", "side", "any"):
        route = plan_route(room, support, receiver, object_approach, "any")
        _check_route(room, route, object_approach, "any")
        names = {obstacle.name for obstacle in route.obstacles}
        assert names == {*RECEIVERS} | ({support} & {"table", "post"})
    _check_route(room, plan_route(room, support, receiver), "front", "front")


def test_humans_are_approached_from_the_front_whatever_is_asked(room):
    human = room.places["human"]
    for asked in ("any", "front"):
        leg = plan_route(room, "floor", "human", "front", asked).legs[1]
        assert leg.approach == "front" and leg.forced_front and leg.asked == asked
        assert leg.goal == pytest.approx(human.point(0, room.approach_distance["receiver"]))
    xylo = plan_route(room, "floor", "xylo", "front", "any").legs[1]
    assert xylo.approach == "any" and not xylo.forced_front


def test_side_differs_from_front_and_takes_the_reachable_side(room):
    table = room.places["table"]
    front, side = (plan_route(room, "table", "bin", approach, "front").legs[0] for approach in ("front", "side"))
    assert side.goal != pytest.approx(front.goal)
    # north of the table the goal would lie outside the room: the side taken is the south one
    assert side.goal == pytest.approx(table.point(90, room.approach_distance["object"]))
    assert side.goal[1] < table.position[1]


def test_any_takes_the_goal_with_the_shortest_path(room):
    for support in ("floor", "table", "post"):
        legs = {approach: plan_route(room, support, "bin", approach).legs[0] for approach in ("front", "side", "any")}
        assert legs["any"].length <= min(legs["front"].length, legs["side"].length) + room.grid_step


def test_the_table_makes_nexi_go_round_it(room):
    """Figure 4-13's kind of path: from the table's front round its south end to the human."""
    leg = plan_route(room, "table", "human").legs[1]
    assert len(leg.waypoints) > 2
    assert leg.length > math.dist(leg.waypoints[0], leg.goal) + 20
    assert min(y for _, y in leg.waypoints) < room.places["table"].position[1] - 24  # below the table


def test_bad_arguments_are_clear_errors(room):
    with pytest.raises(KBError, match="no place for support 'shelf'"):
        plan_route(room, "shelf", "human")
    with pytest.raises(KBError, match="no place for receiver 'nobody'"):
        plan_route(room, "table", "nobody")
    with pytest.raises(KBError, match="approach to the receiver must be one of front, any, got 'side'"):
        plan_route(room, "table", "xylo", "front", "side")


def test_navigation_imports_neither_pybullet_nor_matplotlib():
    code = ("import sys, engine.navigation; "
            "heavy = [m for m in ('pybullet', 'matplotlib') if m in sys.modules]; print(heavy); sys.exit(1 if heavy else 0)")
    done = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr


# --- unreachable goals ----------------------------------------------------------------------

WALLED_IN_HUMAN = [  # Xylo (grown) and the bin wall off the room's east end, where the human stands
    ("human:      {position: [156, 116]", "human:      {position: [156, 90]"),
    ("xylo:       {position: [156, 72]", "xylo:       {position: [100, 40]"),
    ("bin:        {position: [156, 28]", "bin:        {position: [100, 112]"),
    ("xylo: 12 ", "xylo: 40 "),
]


def test_a_walled_in_human_is_a_clear_error(run, kb_copy, cache_dir):
    from engine import load_kb

    _edit(kb_copy, ROOM_FILE, *WALLED_IN_HUMAN)
    room = load_room(load_kb(kb_copy, cache_dir=cache_dir))
    with pytest.raises(KBError, match=r"lab.yaml: room 'lab', field 'places.human': no path from .* to the goal "
                                      r"\(124, 90\) of the front approach to the human"):
        plan_route(room, "floor", "human")
    plan_route(room, "floor", "bin", "front", "any")  # the bin is still in reach, from its west side
    code, out, err = run("navigate", "--kb", kb_copy, "--support", "floor", "--receiver", "human",
                         "--approach-object", "front", "--approach-receiver", "any")
    assert code == 2 and out == "" and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1 and "no path" in err and "human" in err


@pytest.mark.parametrize("replacements, support, expected", [
    ([("xylo: 12 ", "xylo: 45 ")], "floor", ["places.human", "no free goal for the front approach to the human",
                                           "(124, 116): it lies inside the inflated xylo"]),
    ([("object: 40 ", "object: 20 ")], "table", ["places.table", "no free goal", "inside the inflated table"]),
    ([("position: [24, 72]", "position: [80, 100]")], "table", ["robot_start.position", "Nexi cannot start at (80, 100)",
                                                                 "inside the inflated table"]),
    ([("robot_radius: 12 ", "robot_radius: 100 ")], "floor", ["navigation.robot_radius", "does not fit"]),
], ids=["goal-in-xylo", "goal-in-table", "start-in-table", "robot-too-big"])
def test_unreachable_goals_exit_2(run, kb_copy, replacements, support, expected):
    _edit(kb_copy, ROOM_FILE, *replacements)
    code, out, err = run("navigate", "--kb", kb_copy, "--support", support, "--receiver", "human",
                         "--approach-object", "front", "--approach-receiver", "front")
    assert code == 2 and out == "" and "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    for words in ["lab.yaml", "room 'lab'", *expected]:
        assert words in err, (words, err)


# --- bad room files -------------------------------------------------------------------------

BAD_ROOMS = [
    # (old text, new text, words the message must contain)
    ("places:\n", "places:\n  garage: {position: [10, 10], facing: 0}\n",
     ["field 'places.garage'", "unknown support or receiver 'garage'"]),
    ("  xylo: 12 ", "  robbie: 12 ", ["field 'footprints.robbie'", "unknown agent 'robbie'"]),
    ("  human: 9 ", "  # human: 9 ", ["field 'footprints.human'", "has a place but no footprint"]),
    ("size: [180, 144]", "size: [180, -144]", ["field 'size[1]'", "greater than zero"]),
    ("size: [180, 144]", "size: [180]", ["field 'size'", "must be a list of 2 numbers"]),
    ("human:      {position: [156, 116]", "human:      {position: [256, 116]",
     ["field 'places.human.position'", "outside the 180 x 144 in room"]),
    ("human:      {position: [156, 116], facing: 180}", "human:      {position: [156, 116], facing: west}",
     ["field 'places.human.facing'", "must be a number"]),
    ("robot_start: {position: [24, 72], heading: 0}", "robot_start: {position: [24, 72]}",
     ["field 'robot_start.heading'", "missing required field"]),
    ("grid_step: 3 ", "grid_step: 0.05 ", ["field 'navigation.grid_step'", "too fine"]),
    ("grid_step: 3 ", "grid_step: 3\n  speed: 10", ["field 'navigation.speed'", "unknown field"]),
    ("    receiver: 32 ", "    receiver: -32 ", ["field 'navigation.approach_distance.receiver'", "greater than zero"]),
]


@pytest.mark.parametrize("old, new, expected", BAD_ROOMS, ids=[e[1][:32] for e in BAD_ROOMS])
def test_bad_room_file_gives_one_message_and_exit_2(run, kb_copy, old, new, expected):
    path = _edit(kb_copy, ROOM_FILE, (old, new))
    for command in (["navigate", "--support", "table", "--receiver", "human", "--approach-object", "front",
                     "--approach-receiver", "front"], ["scenes"]):
        code, out, err = run(*command, "--kb", kb_copy)
        assert code == 2 and out == "" and "Traceback" not in err, err
        assert len(err.strip().splitlines()) == 1, err
        for words in [str(path), "room 'lab'", *expected]:
            assert words in err, (words, err)


def test_two_rooms_need_a_name(run, kb_copy):
    second = kb_copy / "descriptors/room/annex.yaml"
    second.write_text((KB / ROOM_FILE).read_text().replace("name: lab", "name: annex"))
    options = ["--kb", kb_copy, "--support", "floor", "--receiver", "bin", "--approach-object", "any", "--approach-receiver", "any"]
    code, _, err = run("navigate", *options)
    assert code == 2 and "2 rooms (annex, lab): name one" in err
    code, out, _ = run("navigate", *options, "--room", "annex", "--json")
    assert code == 0 and json.loads(out)["scene"]["room"] == "annex"
    code, _, err = run("navigate", *options, "--room", "garage")
    assert code == 2 and "unknown room 'garage'" in err


# --- the command ----------------------------------------------------------------------------

SCENE = ["--object", "box_with_handles", "--orientation", "flat", "--support", "table", "--receiver", "human"]


def test_navigate_text(run):
    code, out, err = run("navigate", *SCENE)
    assert code == 0, err
    lines = out.splitlines()
    legs = [line for line in lines if line.startswith("leg ")]
    assert len(legs) == 2
    assert legs[0].startswith("leg 1 to the object on the table, from the front: ")
    assert legs[1].startswith("leg 2 to the receiver (human), from the front (a human always is)")
    for leg in legs:
        assert " in (" in leg and " ft); waypoints (" in leg and "final heading" in leg
    assert "obstacles, inflated by Nexi's 12 in radius: bin, human, xylo, table" in out
    assert lines[-1].startswith("total ")


def test_navigate_json_shape(run, reasoner, room):
    code, out, err = run("navigate", *SCENE, "--json")
    assert code == 0, err
    payload = json.loads(out)
    assert set(payload) == {"scene", "legs", "obstacles"}
    assert payload["scene"]["object"] == "box_with_handles" and payload["scene"]["support"] == "table"
    assert payload["scene"]["approach_defaults"].startswith("strategy 1 of ")
    assert {"goal", "waypoints", "length", "final_heading", "forced_front"} <= set(payload["legs"][0])
    assert [leg["target"] for leg in payload["legs"]] == ["table", "human"]
    assert payload["legs"][1]["forced_front"] is True and payload["legs"][0]["forced_front"] is False
    assert [o["name"] for o in payload["obstacles"]] == ["bin", "human", "xylo", "table"]
    assert all({"core", "radius"} <= set(o) for o in payload["obstacles"])
    route = plan_route(room, "table", "human", payload["scene"]["object_approach"], payload["scene"]["receiver_approach"])
    assert payload["legs"][1]["length"] == pytest.approx(route.legs[1].length, abs=0.01)


@pytest.mark.parametrize("scene", [("box_with_handles", "flat", "table", "bin"), ("cylinder", "upright", "floor", "bin")])
def test_navigate_defaults_are_steps_1_and_5_of_the_first_strategy(run, reasoner, scene):
    first = plan(reasoner, resolve_scene(reasoner, *scene)).strategies[0]
    options = [f"--{key}={value}" for key, value in zip(("object", "orientation", "support", "receiver"), scene)]
    code, out, _ = run("navigate", *options, "--json")
    payload = json.loads(out)["scene"]
    assert code == 0
    assert payload["object_approach"] == step_record(first.value(1))["direction"]
    assert payload["receiver_approach"] == step_record(first.value(5))["direction"] == "any"
    code, out, _ = run("navigate", *options, "--approach-object", "side", "--json")
    assert json.loads(out)["scene"]["object_approach"] == "side"


def test_navigate_png_is_a_top_view(run, tmp_path):
    from matplotlib.image import imread

    target = tmp_path / "route.png"
    code, out, err = run("navigate", *SCENE, "--png", target)
    assert code == 0, err
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    pixels = imread(target)
    assert pixels.shape[0] > 300 and pixels.shape[1] > 300
    assert pixels.reshape(-1, pixels.shape[2]).std(axis=0).max() > 0.05  # not blank
    code, _, err = run("navigate", *SCENE, "--png", tmp_path / "missing" / "route.png")
    assert code == 2 and "--png: cannot write" in err


def test_an_impossible_scene_navigates_only_with_the_approaches_given(run):
    scenario_d = ["--object", "box_with_handles", "--orientation", "flat", "--support", "hang", "--receiver", "xylo"]
    code, out, err = run("navigate", *scenario_d)
    assert code == 2 and out == "" and "is impossible" in err and "--approach-object" in err
    code, out, err = run("navigate", *scenario_d, "--approach-object", "front", "--approach-receiver", "any", "--json")
    assert code == 0, err
    payload = json.loads(out)
    assert payload["scene"]["support"].startswith("hang_") and payload["scene"]["approach_defaults"] is None


def test_navigate_needs_a_scene(run):
    code, _, err = run("navigate", "--support", "table")
    assert code == 2 and "navigate needs --object, --orientation, --receiver" in err
    code, _, err = run("navigate", "--support", "hang", "--receiver", "bin", "--approach-object", "any", "--approach-receiver", "any")
    assert code == 2 and "--object (to choose the hanging support)" in err
    code, _, err = run("navigate", *SCENE, "--approach-object", "behind")
    assert code == 2 and "invalid choice" in err
