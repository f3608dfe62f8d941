"""Self-exploration (`manip train --sim`, issue 5 item 5): the Appendix A training done in
PyBullet, labelled by physics, catalogued with source `simulation`, and the networks learned
from it; and the comparison of rankings learned from two catalogues."""

from __future__ import annotations

import json

import pytest

from engine.comparison import compare_rankings, kendall_tau
from engine.ranking import network_tables
from engine.training import dataset_path, simulated_trials_shipped
from engine.trials import UNTRIED, TrialStore, read_csv
from engine.answers import parse_step
from engine.scenes import Scene
from sim_check.exploration import PlannedTrial, catalogue_trials, explore, label, plan_trials
from sim_check.execute import PickUp, StepResult

from conftest import KB, one_trial_each

TRAINING = {"slip_distance": 0.75, "slip_angle": 10}


@pytest.fixture(scope="module")
def planned(reasoner):
    return plan_trials(reasoner, seed=0)


def test_every_value_the_label_rules_try_is_tried_three_times(planned):
    authored = read_csv(dataset_path(KB))
    key = lambda scene, step, value: (scene.object, scene.orientation, scene.support, scene.approach, step, value)
    tried = sorted(key(p.scene, p.step, str(p.value)) for p in planned)
    shipped = sorted((*t.scene.where(), n, v)
                     for t in authored for n, v in enumerate(t.steps, start=1) if v != UNTRIED)
    unauthored = ("training(ruled_out)", "training(few_contact_points)", "training(lever_in_one_hand)")
    restating = sorted(key(p.scene, p.step, str(p.value)) for p in planned if p.rule.startswith(unauthored))
    # physics tries what the authored trials have and the values of the labels that author no trial
    # (a rejection restated, a threshold fitted to a table)
    assert tried == sorted(shipped + restating) and len(planned) == 1296 and len(restating) == 597 + 18 + 12
    assert len({p.seed for p in planned}) == len(planned)  # each trial its own noise
    # every repertoire grasp is tried on each scene (close fingers ends a power grab)
    repertoire = {"push_and_collect", "bimanual_power_grab", "unimanual_power_grab"}
    for scene in {p.scene for p in planned}:
        assert {str(p.value).split("(")[1].split(",")[0] for p in planned if p.scene == scene and p.step == 3} == repertoire


def test_the_trained_value_is_executed_with_companions_of_the_same_hands(planned):
    for p in planned:
        assert str(p.steps[0]) == f"approach({p.scene.approach})" and p.steps[p.step - 1] == p.value
        hands = {value.hands for value in p.steps[1:3]}
        assert len(hands) == 1, p  # extension and grasp with the same number of hands
        retract_hands = 1 if "unimanual" in p.steps[3].maneuver else 2
        assert hands == {retract_hands}, p


def test_companions_the_reasoner_accepts_come_first(planned):
    # the flat plate on the table: the only grasp no criterion rejects is Push and Collect
    plate = [p for p in planned if p.scene.object == "flat_plate" and p.scene.support == "table"
             and p.scene.approach == "front" and p.step == 2 and str(p.value) == "extend(forward,2)"]
    assert plate and all(str(p.steps[2]) == "grasp(push_and_collect,ends,2)" for p in plate)
    assert all(str(p.steps[3]) == "retract(bimanual_retract_upward)" for p in plate)  # downward is rejected off a table


def _pick_up(steps_ok=4, held=True, slip=0.0, turn=0.0, unstable=None) -> PickUp:
    steps = [StepResult(n, "v", n <= steps_ok, "detail") for n in range(1, min(steps_ok + 1, 4) + 1)]
    return PickUp(steps, held, slip, turn, unstable, 1.0, 0.1)


def test_the_thesis_labelling_rule():
    assert label(_pick_up(steps_ok=2), TRAINING).score == 0       # a step failed: S = 0
    assert label(_pick_up(held=False), TRAINING).score == 0       # dropped during the hold
    assert label(_pick_up(slip=1.0), TRAINING).score == 1         # possible but unstable
    assert label(_pick_up(turn=15.0), TRAINING).score == 1
    assert label(_pick_up(slip=0.2, turn=2.0), TRAINING).score == 2
    unstable = label(_pick_up(unstable="a pose became NaN"), TRAINING)
    assert unstable.score is None and "unstable" in unstable.why


def _chosen(planned, obj, support, step, value):
    return [p for p in planned if p.scene.object == obj and p.scene.support == support and p.scene.approach == "front"
            and p.step == step and str(p.value) == value]


def test_physics_labels_a_pick_up(kb, planned):
    from sim_check.simulate import simulate_pick_up

    push = _chosen(planned, "flat_plate", "table", 3, "grasp(push_and_collect,ends,2)")[0]
    held = label(simulate_pick_up(kb, push.scene, push.steps), TRAINING)  # without perception noise
    assert held.score in (1, 2), held  # pushed across the table to the other hand, then lifted
    lowered = _chosen(planned, "flat_plate", "table", 4, "retract(bimanual_retract_downward)")[0]
    stays = simulate_pick_up(kb, lowered.scene, lowered.steps)
    assert label(stays, TRAINING).score == 0 and stays.failed_step == 4, stays.steps  # lowered into the table: it stays


def test_same_seed_same_labels_whatever_ran_before(kb, planned):
    """Each trial is seeded by itself: run in the opposite order, every trial is labelled as
    before (so workers that take the trials in any order agree; on a cluster against a serial
    run: tests/test_workers.py)."""
    sample = _chosen(planned, "flat_plate", "table", 3, "grasp(push_and_collect,ends,2)") + \
        _chosen(planned, "box", "table", 3, "grasp(bimanual_power_grab,lateral(any),2)")
    forward = explore(kb, sample)
    backward = explore(kb, sample[::-1])[::-1]
    assert [(r.label, r.slip, r.turn) for r in forward] == [(r.label, r.slip, r.turn) for r in backward]


def test_catalogued_trials_carry_only_the_trained_value_and_skip_unstable_ones():
    scene = Scene("flat_plate", "flat", "table", approach="front")
    steps = tuple(parse_step(t) for t in ("approach(front)", "extend(forward,2)", "grasp(push_and_collect,ends,2)",
                                          "retract(bimanual_retract_upward)"))
    plan = PlannedTrial(0, 20, scene, 3, steps[2], steps, 1, 7, 2)
    from sim_check.exploration import ExploredTrial, Label

    good = ExploredTrial(plan, Label(2, "held steadily"), None, 0.1, 1.0, 2.0, 0.2)
    unstable = ExploredTrial(plan, Label(None, "the simulation became unstable"), None, 0.0, 0.0, 1.0, 0.1)
    [trial] = catalogue_trials([good, unstable], when="2026-12-12T00:00:00+00:00")
    assert trial.steps == ("-", "-", "grasp(push_and_collect,ends,2)", "-", "-", "-", "-", "-")
    assert (trial.source, trial.outcome, trial.score, trial.scene.approach) == ("simulation", "score", 2, "front")
    assert "extend(forward,2)" in trial.note and "seed 7" in trial.note


def test_manip_train_sim_catalogues_the_trials_and_learns_from_them(run, tmp_path, kb_copy):
    """Self-exploration of scene 20 with each value tried once (three times each is counted
    above: test_every_value_the_label_rules_try_is_tried_three_times)."""
    db = tmp_path / "sim.sqlite3"
    code, out, err = run("train", "--sim", "--kb", one_trial_each(kb_copy), "--scenes", "20", "--simulation-only", "--db", db,
                         "--json")
    assert code == 0, err
    record = json.loads(out)
    sim = record["simulation"]
    assert sim["scenes"] == 1 and sim["trials"] == 12 and sum(sim["by_score"].values()) + sim["unstable"] == 12
    delivery = sim["delivery"]
    assert sim["catalogued"] == sum(sim["by_score"].values()) + delivery["trials"] and "self-exploration" in err  # progress
    assert record["by_source"] == {"simulation": sim["catalogued"]} and record["networks"] == 8
    # the deliveries: scene 20 with each receiver that can take it, every value of steps 1, 5-8 tried
    # (the bin takes no flat plate: it has no feasible strategy there)
    assert {r["receiver"] for r in delivery["results"]} == {"human", "xylo"} and delivery["trials"] > 0
    for result in delivery["results"]:
        labelled = [int(step) for step in result["labels"]]
        assert labelled == [n for n in (1, 5, 6, 7, 8) if result["failed_step"] is None or n <= result["failed_step"]] \
            or result["final"] == "unstable"
        assert all(score == (0 if int(step) == result["failed_step"] else 2) for step, score in result["labels"].items())
    # agreement with the label rules, by rule: every labelled trial counted once, under its rule
    by_rule = sim["by_label_rule"]
    assert sum(c["trials"] for c in by_rule.values()) == sum(sim["by_score"].values())
    assert sum(c["agree"] for c in by_rule.values()) == sim["agree_with_label_rules"]
    assert all(sum(c["physics_S"].values()) == c["trials"] for c in by_rule.values())
    ruled_out = {r["label_rule"] for r in sim["results"] if r["label_rules"] == 0}
    assert ruled_out and all(rule.startswith("training(ruled_out) by ") for rule in ruled_out)
    store = TrialStore(db)
    try:
        trials = store.trials()
    finally:
        store.close()
    assert len(trials) == sim["catalogued"] and {t.source for t in trials} == {"simulation"}
    assert all(sum(v != UNTRIED for v in t.steps) == 1 for t in trials)
    delivered = [t for t in trials if t.scene.receiver is not None]
    assert len(delivered) == delivery["trials"] and all(t.steps[1:4] == (UNTRIED,) * 3 for t in delivered)
    assert {(t.steps[3], t.score) for t in trials if t.steps[3] == "retract(bimanual_retract_downward)"} == \
        {("retract(bimanual_retract_downward)", 0)}


def test_manip_train_text_and_bad_input(run, tmp_path, catalogue):
    code, out, err = run("train", "--db", catalogue)
    assert code == 0, err
    # the shipped catalogue: authored and simulated trials
    assert f"(simulation {len(simulated_trials_shipped(KB))}, training {len(read_csv(dataset_path(KB)))})" in out
    code, _, err = run("train", "--sim", "--simulation-only", "--db", catalogue)
    assert code == 2 and "--simulation-only makes a new catalogue" in err and "exists" in err
    code, _, err = run("train", "--sim", "--scenes", "999", "--db", tmp_path / "x.sqlite3")
    assert code == 2 and "no training scene has these ids" in err
    code, _, err = run("train", "--sim", "--workers", "0", "--db", tmp_path / "y.sqlite3")
    assert code == 2 and "--workers must be at least 1" in err
    code, _, err = run("train", "--sim", "--scenes", "2O", "--db", tmp_path / "z.sqlite3")
    assert code == 2 and "--scenes must be catalogue ids" in err
    code, _, err = run("train", "--ship", "--db", tmp_path / "w.sqlite3")
    assert code == 2 and "give --sim too" in err
    code, _, err = run("train", "--sim", "--ship", "--scenes", "20", "--db", tmp_path / "v.sqlite3")
    assert code == 2 and "drop --scenes" in err


def test_kendall_tau():
    assert kendall_tau(list("abcd"), list("abcd")) == 1.0
    assert kendall_tau(list("abcd"), list("dcba")) == -1.0
    assert kendall_tau(list("abc"), list("bac")) == pytest.approx(1 / 3)
    assert kendall_tau(["a"], ["a"]) is None


def test_rankings_compared_with_themselves_are_the_same(reasoner, catalogue):
    store = TrialStore(catalogue)
    try:
        tables = network_tables(reasoner, store)
    finally:
        store.close()
    compared = compare_rankings(reasoner, tables, tables)
    assert len(compared) == 31 and all(c.same_rank_1 and c.moved == 0 for c in compared)  # the feasible experiment scenes
    assert all(c.kendall_tau in (None, 1.0) for c in compared)


def test_the_shipped_deliveries_are_the_ones_the_knowledge_base_plans(reasoner):
    """The shipped simulated deliveries are what `manip train --sim --ship` plans from this
    knowledge base (each execution's seed names its scene, receiver, strategy and trial): a
    change to the rules, the descriptors or the authored trials that changes the plan fails here."""
    import re

    from engine.ranking import rank
    from engine.training import authored_tables, simulated_manifest
    from sim_check.exploration import plan_deliveries

    manifest = simulated_manifest(KB)
    tables = authored_tables(reasoner)
    planned = plan_deliveries(reasoner, manifest["seed"], order=lambda p: [r.strategy for r in rank(reasoner, p, tables, {})])
    shipped = [t for t in simulated_trials_shipped(KB) if t.scene.receiver is not None]
    seeds = {int(re.search(r"; seed (\d+)$", t.note).group(1)) for t in shipped}
    assert seeds == {p.seed for p in planned}, "the deliveries the knowledge base plans changed: run `manip train --sim --ship`"
