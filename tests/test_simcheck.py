"""`manip simcheck` and Figure 4-18 in physics: verdicts from the simulation, compared with the
reasoner's (issue 5, items 3 and 4)."""

from __future__ import annotations

import json

import pytest

from engine.answers import parse_step
from engine.strategies import plan, resolve_scene
from sim_check.simulate import simulate
from conftest import command_answer

# one worker runs the serial simcheck --all of scenes 10 and 44 that tests/test_workers.py reads too (make test: --dist loadgroup)
pytestmark = pytest.mark.xdist_group("simcheck")

ONTO_ARMS = ("approach(front)|extend(forward,2)|grasp(bimanual_power_grab,lateral(front),2)|retract(bimanual_retract_upward)|"
             "approach(front)|extend(outward,2)|release(open_fingers,onto_arms)|retract(bimanual_outward_retract)")
BOX_TO_HUMAN = ("--object", "box_with_handles", "--orientation", "flat", "--support", "table", "--receiver", "human")


def test_figure_4_18b_the_flat_cylinder_rests_across_xylos_arms(kb, reasoner):
    scene = resolve_scene(reasoner, "cylinder", "flat", "table", "xylo")
    outcome = simulate(kb, scene, [parse_step(term) for term in ONTO_ARMS.split("|")])
    assert outcome.success and outcome.detail == "resting across Xylo's arms", (outcome.final, outcome.detail, outcome.steps)


def test_the_hands_go_back_over_the_ball_laid_across_xylos_arms_not_through_it(kb, reasoner):
    """The 36 in ball hung from the large support, pressed by two hands, carried to Xylo and laid
    across its arms (the scene's rank 1): the hands' straight way back to rest passes within a
    hand's reach of the ball's flank, so they go back over it; brushed, the ball rolled off the
    arms to the floor."""
    scene = resolve_scene(reasoner, "inflatable_ball", "flat", "hang_large", "xylo")
    steps = ("approach(any)|extend(forward,2)|grasp(bimanual_power_grab,lateral(any),2)|retract(bimanual_retract_downward)|"
             "approach(front)|extend(upward,2)|release(open_fingers,onto_arms)|retract(bimanual_outward_retract)")
    outcome = simulate(kb, scene, [parse_step(term) for term in steps.split("|")])
    assert outcome.success and outcome.detail == "resting across Xylo's arms", (outcome.final, outcome.detail, outcome.steps)


def test_the_giver_holds_the_dangling_balls_still_before_the_person_takes_them(kb, reasoner):
    """The balls on rope hung flat from the small clip, taken off by one hand at the rope and
    handed to a person: the balls dangle from the hand and still swing from the carry, and palms
    closing where they were a moment before closed on nothing; the hands now hold still until
    the balls are at rest (`robot.hold_still`), and the person's palms take them."""
    scene = resolve_scene(reasoner, "balls_on_rope", "flat", "hang_small", "human")
    steps = ("approach(front)|extend(forward,1)|grasp(unimanual_power_grab,part(rope),1)|retract(unimanual_retract_downward)|"
             "approach(front)|extend(upward,1)|release(open_fingers,into_hands)|retract(unimanual_retract_upward)")
    outcome = simulate(kb, scene, [parse_step(term) for term in steps.split("|")])
    assert outcome.success and outcome.detail == "held at the human's hands", (outcome.final, outcome.detail, outcome.steps)


@pytest.mark.xfail(strict=False, reason="open (docs/sim-check.md, 'Not done yet'): once the clip lets go, the rope dangles from "
                   "the ring Nexi holds by its rim and the ring can turn out of the 1 lbf grip before it is hooked; with the "
                   "clip's jaws (stop 47) it is hooked with the noise off, but in 1 of 6 noisy runs: no margin")
def test_figure_4_18c_the_ring_on_rope_hangs_on_an_end_effector(kb, reasoner):
    result = plan(reasoner, resolve_scene(reasoner, "ring_on_rope", "upright", "hang", "xylo"))
    strategy = next(s for s in result.strategies if str(s.value(3).value) == "grasp(unimanual_power_grab,part(ring),1)")
    outcome = simulate(kb, result.scene, strategy.values())
    assert outcome.success and outcome.detail == "looped over Xylo's end effector", (outcome.final, outcome.detail, outcome.steps)


def test_simcheck_reports_each_step_and_the_physical_verdict(reasoner, catalogue):
    """The command's answer (computed once) holds the JSON that --json prints and the text."""
    output = command_answer(reasoner, "simcheck", *BOX_TO_HUMAN, "--db", catalogue)
    assert output["status"] == 0
    record = output["json"]
    assert set(record) >= {"scene", "steps", "symbolic", "rank", "physics", "agrees", "pictures"}
    assert record["rank"] == 1 and record["symbolic"] == "feasible"
    physics = record["physics"]
    assert [s["step"] for s in physics["steps"]] == list(range(1, 9)) and all(s["ok"] for s in physics["steps"])
    assert physics["verdict"] == "delivered" and physics["detail"] == "held at the human's hands"
    assert record["agrees"] is True and physics["simulated_seconds"] > physics["wall_seconds"]
    text = output["text"]
    assert "agrees with the reasoner" in text and "8) retract(bimanual_outward_retract)" in text


def test_a_rejected_strategy_fails_in_physics_too(run):
    """Figure 4-18a: the reasoner rejects laying the upright cylinder across Xylo's arms (the L
    criterion); executed anyway, it is not delivered, so physics agrees."""
    code, out, err = run("simcheck", "--object", "cylinder", "--orientation", "upright", "--support", "floor",
                         "--receiver", "xylo", "--steps", ONTO_ARMS, "--json")
    assert code == 0, err
    record = json.loads(out)
    assert record["symbolic"] == "rejected" and "criterion(xylo_lay_across)" in record["reasons"]
    assert record["physics"]["delivered"] is False and record["agrees"] is True


def test_simcheck_all_checks_every_rejected_value_and_reports_by_label(run, simcheck_scenes_10_44):
    """The command's answer, computed once, holds the JSON that --json prints and the text
    printed without it. (On a cluster, the same checks: tests/test_workers.py.)"""
    output, err, catalogue = (simcheck_scenes_10_44[key] for key in ("output", "stderr", "db"))
    report = output["json"]
    assert output["status"] == 0, err  # every check agrees: exit status 0
    assert report["feasible"]["checked"] == 2 and report["feasible"]["share"] == 1.0
    rejected = [c for c in report["checks"] if c["symbolic"] == "rejected"]
    assert len(rejected) == report["rejected"]["checked"] >= 6
    for check in rejected:  # the lifted value is in the strategy executed, every other step is an option
        assert check["changed_step"] and check["reasons"] and check["steps"][check["changed_step"] - 1]
    by_label = report["by_label"]
    assert sum(v["checked"] for v in by_label.values()) >= len(rejected)
    assert {"criterion(grasp_capacity)", "criterion(retract_direction)"} <= set(by_label), by_label
    assert report["unjudged"]["constraint(5)"]["why"].startswith("a social criterion")  # the human scene, 44
    assert "rank-1 strategies" not in err and "checks" in err  # the progress bar
    # each rank-1 check's forecast is the probability `manip plan` gives its strategy, scored against physics
    feasible = [c for c in report["checks"] if c["symbolic"] == "feasible"]
    for check in feasible:
        scene = check["scene"]
        planned = json.loads(run("plan", "--object", scene["object"], "--orientation", scene["orientation"], "--support",
                                 scene["support"], "--receiver", scene["receiver"], "--top", "1", "--db", catalogue, "--json")[1])
        assert [s["term"] for s in planned[0]["steps"]] == check["steps"]
        assert check["probability"] == pytest.approx(planned[0]["probability"], abs=5e-4)
    reliability = report["reliability"]
    assert reliability["executions"] == len(feasible) and reliability["delivered_share"] == 1.0 and reliability["auc"] is None
    assert reliability["brier"] == pytest.approx(sum((1 - c["probability"]) ** 2 for c in feasible) / len(feasible), abs=1e-4)
    text = output["text"]
    assert "2 of 2 agree (100.0 %)" in text and "not judged by physics" in text
    assert "the ranking's probability of success against the rank-1 checks: Brier score" in text


def test_simcheck_exits_1_when_physics_disagrees(reasoner, catalogue):
    """Scene 31, the balls on rope flat on the table: one hand wrapping the rope, rejected by
    constraint(3) (the fingers would pass under it, touching the table), is picked up in
    simulation, the pads pinching the rope clear of the table (docs/sim-check.md): the check
    disagrees and the command ends 1. (`--all` ends 1 on any disagreement by the same rule; its
    run of scenes 10 and 44 above, where all agree, ends 0.)"""
    steps = ("approach(front)|extend(forward,1)|grasp(unimanual_power_grab,part(rope),1)|retract(unimanual_retract_upward)|"
             "approach(any)|extend(outward,1)|release(open_fingers,into_receptacle)|retract(unimanual_retract_upward)")
    answer = command_answer(reasoner, "simcheck", "--object", "balls_on_rope", "--orientation", "flat", "--support", "table",
                            "--receiver", "bin", "--steps", steps, "--db", catalogue, "--json")
    record = answer["json"]
    assert answer["status"] == 1 and record["symbolic"] == "rejected" and "constraint(3)" in record["reasons"]
    assert record["physics"]["delivered"] is True and record["agrees"] is False
    assert "DISAGREES with the reasoner" in answer["text"]


def test_simcheck_renders_the_run(run, catalogue, tmp_path):
    code, out, err = run("simcheck", *BOX_TO_HUMAN, "--db", catalogue, "--render", tmp_path / "pictures", "--json")
    assert code == 0, err
    pictures = json.loads(out)["pictures"]
    assert len(pictures) == 10 and all((tmp_path / "pictures" / name).exists() for name in
                                       ("start-scene.png", "step-3-grasp.png", "final.png"))


@pytest.mark.parametrize("extra, message", [
    (("--strategy", "99"), "--strategy: the scene has strategies ranked 1 to"),
    (("--steps", "approach(front)|nonsense"), "--steps needs the 8 step values"),
    (("--steps", ONTO_ARMS.replace("extend(forward,2)", "extend(sideways,9)")), "step 2: 'extend(sideways,9)' names no value"),
])
def test_bad_simcheck_input_is_one_clear_message(run, catalogue, extra, message):
    code, out, err = run("simcheck", *BOX_TO_HUMAN, "--db", catalogue, *extra)
    assert code == 2 and message in err and "Traceback" not in err, err


def test_bad_scene_ids_and_render_directory(run, catalogue, tmp_path):
    code, _, err = run("simcheck", "--all", "--scenes", "4,x", "--db", catalogue)
    assert code == 2 and "--scenes must be catalogue ids" in err
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    code, _, err = run("simcheck", *BOX_TO_HUMAN, "--db", catalogue, "--render", blocker)
    assert code == 2 and "--render: cannot write" in err


def test_simcheck_tap_compares_figure_4_7_with_the_rules(run):
    code, out, err = run("simcheck", "--tap", "--object", "cylinder", "--json")
    assert code == 0, err
    checks = {(c["orientation"], c["support"]): c for c in json.loads(out)}
    assert checks[("upright", "floor")]["physics"]["toppled"] and checks[("upright", "floor")]["rules"] == ["topple_when_tapped"]
    assert checks[("flat", "floor")]["physics"]["rolled"] and checks[("flat", "floor")]["rules"] == ["roll_when_tapped"]
    assert all(c["agrees"] for c in checks.values())
    code, _, err = run("simcheck", "--tap", "--object", "teapot")
    assert code == 2 and "unknown object 'teapot'" in err


def test_json_output_stays_parseable_despite_pybullets_banner(cache_dir, data_dir):
    """pybullet prints its build time on standard output when imported (at the C level, which
    an in-process redirect does not catch): a real process's --json must still parse."""
    import subprocess
    import sys

    from conftest import ROOT

    done = subprocess.run([sys.executable, "-m", "engine", "simcheck", "--tap", "--object", "half_cylinder", "--json",
                           "--cache-dir", str(cache_dir)], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert {c["object"] for c in json.loads(done.stdout)} == {"half_cylinder"}


def test_a_material_physics_has_no_numbers_for_is_refused_by_its_descriptor_field(run, tmp_path):
    """A wooden broom handle built as foam would fly off: the simulation refuses to guess."""
    path = tmp_path / "broom_handle.yaml"
    path.write_text("kind: object\nname: broom_handle\nlabel: broom handle\nset: intake\nparts:\n"
                    "- {name: body, shape: cylinder, radius: 0.6, length: 20, axis: [1, 0, 0], material: wood}\n"
                    "properties: {is_rigid: true, is_flexible: false, is_solid: true, has_handles: false}\n")
    code, _, err = run("simcheck", "--descriptors", path, "--object", "broom_handle", "--orientation", "flat",
                       "--support", "table", "--receiver", "bin", "--db", tmp_path / "trials.sqlite3")
    assert code == 2 and "Traceback" not in err
    assert (f"{path}: object 'broom_handle', part 'body', field 'material': the simulation has no numbers for 'wood'"
            in err.replace(str(path.resolve()), str(path)))
