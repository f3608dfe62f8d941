"""Training data, ranking (Table 4.3), feedback, the console and learning from failures."""

from __future__ import annotations

import csv
import io
import json
import math
import re
import subprocess
import sys
from collections import Counter

import pytest

from engine.protocol import retry_pending
from engine.ranking import network_tables, rank_plan, strategy_terms
from engine.strategies import plan, resolve_scene
from engine.answers import read_training_labels
from engine.catalogue import derive_catalogue
from engine.training import (TRIALS_PER_SET, author_trials, dataset_path, open_catalogue, physics_digest,
                             shipped_trials, simulated_manifest, simulated_trials_shipped)
from engine.trials import UNTRIED, TrialStore, read_csv, write_csv

from conftest import KB, ROOT, read_csv as read_reference

# Table 4.3: (a) one hand at the rope, (b) two at the rope, (c) one at the ring, (d) two at the ring
TABLE_4_3 = {"a": "grasp(unimanual_power_grab,part(rope),1)", "b": "grasp(bimanual_power_grab,part(rope),2)",
             "c": "grasp(unimanual_power_grab,part(ring),1)", "d": "grasp(bimanual_power_grab,part(ring),2)"}
BOX_WITH_HANDLES = ("box_with_handles", "flat", "table", "human")


@pytest.fixture(scope="module")
def authored(reasoner):
    return author_trials(reasoner)


def test_the_shipped_training_dataset_is_what_the_label_rules_give(authored):
    buffer = io.StringIO()
    write_csv(authored, buffer)
    with open(dataset_path(KB), newline="", encoding="utf-8") as shipped:
        assert shipped.read() == buffer.getvalue(), "the label rules changed: run `manip trials author`"


def test_training_covers_every_appendix_a_scene_and_tried_value_three_times(authored, reasoner):
    scenes = read_reference("appendix_a_training_scenes.csv")
    tried = {(t.scene.object, t.scene.orientation, t.scene.approach) for t in authored}
    assert tried == {(s["object"], s["orientation"], s["approach"]) for s in scenes} and len(scenes) == 34
    sets = Counter((t.scene, t.steps) for t in authored)
    assert set(sets.values()) == {TRIALS_PER_SET}
    for trial in authored:
        tried_steps = [n for n, v in enumerate(trial.steps, start=1) if v != UNTRIED]
        assert len(tried_steps) == 1 and tried_steps[0] in (2, 3, 4)
        label = trial.note.split(";")[0]
        assert reasoner.kb.label(label) is not None, label  # provenance: a labelled rule with its text
        assert trial.source == "training" and trial.outcome == "score"
        assert label != "training(ruled_out)"               # no authored label only restates a rejection


def _box_labels(reasoner) -> dict:
    scene = next(e.scene for e in derive_catalogue(reasoner, "training").scenes
                 if e.scene.object == "box" and e.scene.support == "table")
    return {str(l.value): l for l in read_training_labels(reasoner.solve(scene.scope())) if l.step == 3}


def test_figure_4_20_box_labels(authored, reasoner):
    box = {t.steps[2]: t.score for t in authored if t.scene.object == "box" and t.scene.support == "table" and t.steps[2] != UNTRIED}
    assert box["grasp(bimanual_power_grab,top,2)"] == 1           # (b) two hands, few contact points
    assert box["grasp(bimanual_power_grab,lateral(any),2)"] == 2  # (c) two hands, more contact
    # (a) one hand cannot pick it up: the label rules expect S = 0, as criterion(grasp_capacity)
    # already says; no trial is authored with it (physics tries it, test_exploration.py)
    one_hand = _box_labels(reasoner)["grasp(unimanual_power_grab,part(body),1)"]
    assert (one_hand.score, one_hand.label, one_hand.authored) == (0, "training(ruled_out)", False)
    assert "grasp(unimanual_power_grab,part(body),1)" not in box


def test_the_shipped_simulated_trials_come_from_the_physics_as_it_is(kb_copy):
    manifest = simulated_manifest(KB)
    assert manifest is not None, "no shipped simulated trials: run `manip train --sim --ship`"
    assert manifest["physics_sha256"] == physics_digest(KB), \
        "kb/sim/physics.yaml changed since the shipped simulated trials: run `manip train --sim --ship`"
    trials = simulated_trials_shipped(KB)
    assert len(trials) == manifest["trials"] == manifest["pick_up_trials"] + manifest["delivery_trials"]
    assert all(t.source == "simulation" and t.outcome == "score" and re.search(r"; seed \d+$", t.note) for t in trials)
    assert {n for t in trials for n, v in enumerate(t.steps, start=1) if v != UNTRIED} == set(range(1, 9))  # every step
    deliveries = [t for t in trials if t.scene.receiver is not None]
    assert len(deliveries) == manifest["delivery_trials"] and {t.scene.receiver for t in deliveries} == {"human", "xylo", "bin"}
    assert {t.scene.object for t in deliveries} <= {t.scene.object for t in read_csv(dataset_path(KB))}  # training objects
    physics = kb_copy / "sim" / "physics.yaml"
    physics.write_text(physics.read_text() + "\n# an edit\n")
    assert physics_digest(kb_copy) != manifest["physics_sha256"]       # what this test then catches


def test_no_experiment_rank_1_strategy_has_a_step_without_trials(reasoner, catalogue):
    store = TrialStore(catalogue)
    tables = network_tables(reasoner, store)
    ranked_scenes = 0
    for entry in derive_catalogue(reasoner, "experiment").scenes:
        result = plan(reasoner, entry.scene)
        if not result.strategies:
            continue
        best = rank_plan(reasoner, result, store, tables)[0]
        assert best.untrained_steps == [] and min(best.step_trials) > 0, (entry.id, best.step_trials)
        ranked_scenes += 1
    assert ranked_scenes == 31   # the feasible experiment scenes (29 impossible)


def test_a_new_catalogue_starts_with_the_training_data_once(tmp_path):
    path = tmp_path / "trials.sqlite3"
    store = open_catalogue(KB, path)
    assert store.created and store.count() == len(shipped_trials(KB)) > len(read_csv(dataset_path(KB)))
    store.record_all([])
    store.close()
    again = open_catalogue(KB, path)
    assert not again.created and again.count() == len(shipped_trials(KB))
    again.close()
    assert TrialStore(tmp_path / "plain.sqlite3").count() == 0  # the library's store is not seeded


def _best_rank_by_grasp(ranked) -> dict[str, int]:
    best: dict[str, int] = {}
    for r in ranked:
        best.setdefault(str(r.strategy.value(3).value), r.rank)
    return best


@pytest.mark.parametrize("receiver", ["xylo", "bin", "human"])
def test_table_4_3_rankings(reasoner, catalogue, receiver):
    expected = {row["strategy"]: row[receiver] for row in read_reference("table_4_3_rankings.csv")}
    store = TrialStore(catalogue)
    ranked = rank_plan(reasoner, plan(reasoner, resolve_scene(reasoner, "ring_on_rope", "upright", "hang", receiver)), store)
    best = _best_rank_by_grasp(ranked)
    offered = {letter: best[grasp] for letter, grasp in TABLE_4_3.items() if grasp in best}
    assert {letter for letter, rank in expected.items() if rank == "invalid"} == set(TABLE_4_3) - set(offered)
    order = sorted(offered, key=offered.get)
    assert order == sorted((l for l in expected if expected[l] != "invalid"), key=lambda l: int(expected[l]))


def test_xylo_ranks_last_the_grasps_that_leave_no_part_of_the_ring_free(reasoner, catalogue):
    """ranking(xylo_hookable)'s last value is the fact Constraint 5 rejects for a human (Table 4.3 d:
    "it does not leave any part of the handle free"), applied to Xylo, who hooks the ring."""
    human = plan(reasoner, resolve_scene(reasoner, "ring_on_rope", "upright", "hang", "human"))
    no_part_free = {str(r.value) for r in human.rejections if r.step == 3 and r.reason.label == "constraint(5)"}
    assert no_part_free == {TABLE_4_3["d"]}
    ranked = rank_plan(reasoner, plan(reasoner, resolve_scene(reasoner, "ring_on_rope", "upright", "hang", "xylo")),
                       TrialStore(catalogue))
    hook = {r.rank: next(k.value for k in r.keys if k.label == "ranking(xylo_hookable)") for r in ranked}
    last = {str(r.strategy.value(3).value) for r in ranked if hook[r.rank] == 2}
    assert last == no_part_free and max(hook.values()) == 2


def test_rank_reasons_name_their_rules(reasoner, catalogue):
    store = TrialStore(catalogue)
    ranked = rank_plan(reasoner, plan(reasoner, resolve_scene(reasoner, "ring_on_rope", "upright", "hang", "xylo")), store)
    hook = lambda r: next(k.value for k in r.keys if k.label == "ranking(xylo_hookable)")
    first_harder = next(r for r in ranked if hook(r) != hook(ranked[0]))
    assert f"behind rank {first_harder.rank - 1} by ranking(xylo_hookable)" in first_harder.reason
    assert reasoner.kb.label("ranking(xylo_hookable)").location().startswith("kb/ranking/keys.lp:")
    bin_ranked = rank_plan(reasoner, plan(reasoner, resolve_scene(reasoner, "ring_on_rope", "upright", "hang", "bin")), store)
    one_at_ring = next(r for r in bin_ranked if str(r.strategy.value(3).value) == TABLE_4_3["c"])
    # (c) after (a) for the bin: only the success rate differs, or, where the simulated trials give
    # the two the same within their resolution, a tie criterion, which the reason names
    decided = re.search(r"by (the networks|tie\([a-z_]+\))", one_at_ring.reason)
    assert decided, one_at_ring.reason
    if decided.group(1) != "the networks":
        assert reasoner.kb.label(decided.group(1)).location().startswith("kb/ranking/ties.lp:")


def test_success_table_lookup_is_pgmpy_inference(reasoner, catalogue):
    from pgmpy.inference import VariableElimination

    from engine.networks import factor_domains, learn, load_structure, training_rows

    store = TrialStore(catalogue)
    tables = network_tables(reasoner, store)
    spec = load_structure(KB)[2]
    model = learn(spec, training_rows(reasoner, store.trials(), spec), factor_domains(reasoner), [],
                  equivalent_sample_size=reasoner.kb.parameters["ranking"]["equivalent_sample_size"])
    inference = VariableElimination(model)
    for nodes in list(tables[3].columns)[:5]:
        evidence = dict(zip(tables[3].parents, nodes))
        query = inference.query(["success"], evidence=evidence, show_progress=False)
        expected = [float(query.values[query.state_names["success"].index(s)]) for s in "012"]
        assert tables[3].distribution(evidence) == pytest.approx(expected)


def test_networks_learned_from_the_same_rows_are_taken_not_learned_again(reasoner, catalogue, kb_copy, cache_dir):
    """A knowledge base that changed but leaves every training row as it was (here the tie
    draw's seed; a rule file of a request's own that only rejects, in the service) takes the
    networks learned from the same rows, without pgmpy; a prior of another size learns anew."""
    from engine import Reasoner, load_kb

    store = TrialStore(catalogue)
    shipped = network_tables(reasoner, store)
    parameters = kb_copy / "parameters.yaml"

    def tables_of(old: str, new: str):
        parameters.write_text(parameters.read_text().replace(old, new))
        said: list[str] = []
        tables = network_tables(Reasoner(load_kb(kb_copy, cache_dir=cache_dir)), store, progress=said.append)
        return tables, said

    reseeded, said = tables_of("tie_seed: 0", "tie_seed: 7")
    assert said == [] and reseeded == shipped
    assert len(list((catalogue.parent / f"{catalogue.name}.networks").iterdir())) == 2   # kept under the new key too
    weaker, said = tables_of("equivalent_sample_size: 5", "equivalent_sample_size: 2")
    assert len(said) == 1 and said[0].startswith("learning the eight networks") and weaker != shipped


def test_no_tie_is_left_for_the_seeded_draw(reasoner, catalogue, kb_copy, cache_dir):
    """The tie criteria and the merged variants leave the draw nothing to order: another
    tie_seed ranks every strategy of a scene the same."""
    from engine import Reasoner, load_kb

    scene = ("box_with_handles", "flat", "table", "bin")
    store = TrialStore(catalogue)
    first = rank_plan(reasoner, plan(reasoner, resolve_scene(reasoner, *scene)), store)
    assert not any(r.tied for r in first)
    parameters = kb_copy / "parameters.yaml"
    parameters.write_text(parameters.read_text().replace("tie_seed: 0", "tie_seed: 7"))
    other = Reasoner(load_kb(kb_copy, cache_dir=cache_dir))
    reseeded = rank_plan(other, plan(other, resolve_scene(other, *scene)), store)
    assert [strategy_terms(r.strategy) for r in reseeded] == [strategy_terms(r.strategy) for r in first]


def test_mirror_image_grasps_are_one_strategy_with_its_variant(reasoner, run, catalogue):
    """The left and the right handle of the box with handles are mirror images: a strategy on
    the right one is the variant of the same strategy on the left one."""
    scene = ("box_with_handles", "flat", "table", "bin")
    result = plan(reasoner, resolve_scene(reasoner, *scene))
    grasps = [str(s.value(3).value) for s in result.strategies]
    assert "grasp(bimanual_power_grab,part(handle_left),2)" in grasps
    assert "grasp(bimanual_power_grab,part(handle_right),2)" not in grasps
    on_left = [s for s in result.strategies if str(s.value(3).value).endswith("part(handle_left),2)")]
    for strategy in on_left:
        assert [str(v.value(3).value) for v in strategy.variants] == ["grasp(bimanual_power_grab,part(handle_right),2)"]
        assert [str(x) for x in strategy.variants[0].values()][3:] == [str(x) for x in strategy.values()][3:]
    assert all(not s.variants for s in result.strategies if s not in on_left)
    records = json.loads(run("plan", "--object", scene[0], "--orientation", scene[1], "--support", scene[2],
                             "--receiver", scene[3], "--db", catalogue, "--json")[1])
    with_variant = [r for r in records if r["variants"]]
    assert len(with_variant) == len(on_left)
    assert with_variant[0]["variants"][0]["steps"][2]["grasp_target"] == "part(handle_right)"


THESIS_RANK_1 = {"table_4_1": None, "scenario_a": "both", "scenario_b": None, "scenario_c": "none"}


@pytest.mark.parametrize("key", sorted(THESIS_RANK_1))
def test_rank_1_is_the_thesis_strategy_for_every_tie_seed(reasoner, catalogue, monkeypatch, key):
    """Table 4.1 and Scenarios A-C: rank 1 is the thesis's strategy in all eight steps, whatever
    the seed of the random draw (no tie is left at rank 1); A presses the faces with the
    handles, C the faces without them."""
    import yaml

    from conftest import DATA

    from test_strategies import thesis_wording

    expected = yaml.safe_load((DATA / "expected_strategies.yaml").read_text())[key]
    scene = expected["scene"]
    wording = [thesis_wording(int(k.split("_")[0]), v) for k, v in sorted(expected["steps"].items())]
    store = TrialStore(catalogue)
    tables = network_tables(reasoner, store)
    scene_plan = plan(reasoner, resolve_scene(reasoner, scene["object"], scene["orientation"], scene["support"], scene["receiver"]))
    from engine.ranking import rank

    answer = reasoner.solve(scene_plan.scene.scope())
    for seed in range(10):
        monkeypatch.setitem(reasoner.kb.parameters["ranking"], "tie_seed", seed)
        best = rank(reasoner, scene_plan, tables, store.executions(scene_plan.scene))[0]
        assert best.rank == 1 and not best.tied
        assert [step.text for step in best.strategy.steps] == wording, f"tie seed {seed}"
        grasp = best.strategy.value(3).value
        if THESIS_RANK_1[key] is not None:
            covered = {str(part) for value, part in answer.rows("covers", 2) if str(value) == str(grasp)}
            assert str(grasp.target).startswith("lateral(")  # two faces pressed
            assert covered == ({"handle_left", "handle_right"} if THESIS_RANK_1[key] == "both" else set())


def test_a_difference_one_trial_could_undo_is_no_difference(reasoner, catalogue):
    from engine.ranking import resolution

    store = TrialStore(catalogue)
    # Scenario B: outwards, then upwards at step 6, a thousandth apart on the networks
    ranked = rank_plan(reasoner, plan(reasoner, resolve_scene(reasoner, "box_with_handles", "upright", "hang_small", "xylo")),
                       store)
    first, second = ranked[:2]
    differing = [n for n in range(1, 9) if first.strategy.value(n).value != second.strategy.value(n).value]
    assert differing == [6]
    thinnest = min(first.step_trials[5], second.step_trials[5])
    assert resolution(first, second) == pytest.approx(1 / (thinnest + 1)) and thinnest > 0
    assert 0 < abs(first.ranking_probability - second.ranking_probability) < resolution(first, second) * second.ranking_probability
    assert "within the trials' resolution" in first.reason and "by tie(delivery_extension)" in first.reason
    # Table 4.1: upwards, then outwards at step 6, equal; Push and Collect after them, resolved by the networks
    ranked = rank_plan(reasoner, plan(reasoner, resolve_scene(reasoner, "cylinder", "upright", "floor", "bin")), store)
    first, second, third = ranked[:3]
    assert [n for n in range(1, 9) if first.strategy.value(n).value != second.strategy.value(n).value] == [6]
    assert "by tie(delivery_extension)" in first.reason
    assert third.ranking_probability < first.ranking_probability * (1 - resolution(first, third))
    assert third.reason.startswith("behind rank 2 by the networks")


def test_a_strategy_that_keeps_failing_drops_in_rank(reasoner, catalogue, run):
    scene = ["--object", "box_with_handles", "--orientation", "flat", "--support", "table", "--receiver", "human"]
    before = json.loads(run("plan", *scene, "--db", catalogue, "--json")[1])
    top = before[0]
    code, out, err = run("feedback", *scene, "--rank", "1", "--outcome", "poor-strategy", "--db", catalogue, "--json")
    assert code == 0, err
    move = json.loads(out)["next"]
    assert move["action"] == "next_rank" and move["rank"] == 2  # section 4.10.4: try R = 2 next
    assert move["steps"] == [s["term"] for s in before[1]["steps"]]
    after = json.loads(run("plan", *scene, "--db", catalogue, "--json")[1])
    moved = next(r for r in after if [s["term"] for s in r["steps"]] == [s["term"] for s in top["steps"]])
    assert moved["rank"] == len(after) and moved["unfit"] and "recorded unfit" in moved["reason"]
    assert after[0]["steps"] != top["steps"]  # ranked again, the unfit strategy is not tried first
    # the networks learned from it too: the same step values are less likely to succeed
    assert moved["probability"] < top["probability"]
    code, out, err = run("feedback", *scene, "--rank", str(len(after)), "--outcome", "success", "--db", catalogue, "--json")
    code, out, err = run("feedback", *scene, "--rank", str(len(after)), "--outcome", "success", "--db", catalogue, "--json")
    again = json.loads(run("plan", *scene, "--db", catalogue, "--json")[1])
    back = next(r for r in again if [s["term"] for s in r["steps"]] == [s["term"] for s in top["steps"]])
    assert not back["unfit"] and back["rank"] < len(again)  # successes since: fit again


def test_feedback_follows_the_error_correction_protocol(catalogue, run):
    scene = ["--object", "ring_on_rope", "--orientation", "upright", "--support", "hang", "--receiver", "bin", "--db", catalogue]
    start = TrialStore(catalogue).count()
    actions = []
    for outcome in ("sensor-error", "sensor-error", "sensor-error", "success"):
        code, out, err = run("feedback", *scene, "--outcome", outcome, "--json")
        assert code == 0, err
        actions.append(json.loads(out)["next"]["action"])
    assert actions == ["retry", "sensor_failure", "retry", "done"]
    assert TrialStore(catalogue).count() == start + 4  # every attempt is recorded
    code, _, err = run("feedback", *scene, "--rank", "999", "--outcome", "success")
    assert code == 2 and "--rank" in err


def test_retry_pending_counts_runs_of_sensor_errors():
    s, t = ("a",) * 8, ("b",) * 8
    assert retry_pending([(s, "sensor_error")], s) and not retry_pending([(s, "sensor_error")] * 2, s)
    assert not retry_pending([(s, "sensor_error"), (t, "success")], s)


def test_console_driven_through_standard_input(catalogue):
    verdicts = "e\ne\nmaybe\np\ns\n"  # retry, sensor failure; next scene: a bad word, poor strategy, success
    result = subprocess.run([sys.executable, "-m", "engine", "console", "--random", "2", "--seed", "3", "--db", str(catalogue),
                             "--json"], input=verdicts, capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert result.returncode == 0, result.stderr
    rows = json.loads(result.stdout)
    assert [r["result"] for r in rows] in (["sensor_failure", "done"], ["impossible", "sensor_failure"],
                                           ["sensor_failure", "impossible"])
    attempts = [a["outcome"] for r in rows for a in r["attempts"]]
    assert attempts[:2] == ["sensor-error", "sensor-error"]
    assert "not a choice: 'maybe'" in result.stderr and "retry the same strategy" in result.stderr
    store = TrialStore(catalogue)
    recorded = [t for t in store.trials() if t.source == "experiment"]
    assert len(recorded) == len(attempts) and all("console" in t.note for t in recorded)


def test_plan_probability_is_over_the_steps_with_evidence_and_names_the_others(run, catalogue, tmp_path):
    scene = ["--object", "box_with_handles", "--orientation", "flat", "--support", "table", "--receiver", "human"]
    authored = tmp_path / "authored.sqlite3"           # the authored trials alone: steps 1 and 5-8 have none
    TrialStore(authored, seed=lambda: read_csv(dataset_path(KB))).close()
    records = json.loads(run("plan", *scene, "--db", authored, "--json")[1])
    assert all(r["untrained_steps"] == [1, 5, 6, 7, 8] for r in records)
    assert all(r["step_trials"][n - 1] > 0 for r in json.loads(run("plan", *scene, "--db", catalogue, "--json")[1])[:1]
               for n in range(1, 9))                  # the shipped catalogue: every step of rank 1 has trials
    for r in records:
        assert len(r["step_trials"]) == len(r["step_probabilities"]) == 8
        without = [n for n, count in enumerate(r["step_trials"], start=1) if count == 0]
        assert r["untrained_steps"] == without
        assert all((p is None) == (n in without) for n, p in enumerate(r["step_probabilities"], start=1))
        informed = [p for p in r["step_probabilities"] if p is not None]
        assert r["probability"] == pytest.approx(math.prod(informed), abs=1e-5)   # no 0.5 multiplied in
        assert r["ranking_probability"] == pytest.approx(r["probability"] * 0.5 ** len(without), abs=1e-5)
    code, out, err = run("plan", *scene, "--db", authored)
    assert code == 0, err
    header = next(line for line in out.splitlines() if line.startswith("rank "))
    assert header.split() == ["rank", "P", "trials", "at", "steps", "1-8", "no", "evidence", "strategy", "why"]
    rows = [line for line in out.splitlines() if re.match(r"^\d+ ", line)]
    assert len(rows) == len(records) and "MANIPULATION SEQUENCE" not in out      # one line per strategy
    first = rows[0].split()
    assert first[:3] == ["1", f"{records[0]['probability']:.3f}", "/".join(map(str, records[0]["step_trials"]))]
    assert records[0]["reason"][:40] in rows[0] and " 1, 5-8 " in rows[0]      # the steps without evidence, named
    detail = run("plan", *scene, "--db", authored, "--detail")[1]
    assert detail.count("MANIPULATION SEQUENCE") == len(records) and "trials behind steps 1-8" in detail


def test_plan_shows_rank_probability_and_reason(run, catalogue):
    scene = ["--object", "ring_on_rope", "--orientation", "upright", "--support", "hang", "--receiver", "xylo"]
    code, out, err = run("plan", *scene, "--db", catalogue, "--top", "2")
    assert code == 0, err
    first = json.loads(run("plan", *scene, "--db", catalogue, "--top", "1", "--json")[1])[0]
    assert re.search(r"by tie\((\w+)\)", first["reason"])        # rank 1 over rank 2: a stated tie criterion
    assert "rank 1, probability of success" in out and first["reason"] in out and "more (drop --top" in out
    assert len(json.loads(run("plan", *scene, "--db", catalogue, "--top", "2", "--json")[1])) == 2   # --top limits --json too
    code, out, err = run("plan", *scene, "--db", catalogue, "--top", "0")
    assert code == 2 and "--top must be at least 1" in err and not out
    code, out, err = run("plan", *scene, "--db", catalogue, "--top", "13")
    assert "rank 13, probability of success" in out and "behind rank 12 by ranking(xylo_hookable)" in out
    records = json.loads(run("plan", *scene, "--db", catalogue, "--json")[1])
    assert [r["rank"] for r in records] == list(range(1, len(records) + 1))
    assert all(0 < r["probability"] <= 1 and len(r["step_probabilities"]) == 8 for r in records)
    assert records[0]["keys"][0]["label"] == "ranking(xylo_hookable)" and records[0]["keys"][0]["location"]
    # one hand on the ring: no two-hand contact to compare
    assert [k["label"] for k in records[0]["tie_keys"]] == ["tie(front_approach)", "tie(forward_extension)", "tie(delivery_extension)"]
    ties = f"{(ROOT / 'kb' / 'ranking' / 'ties.lp').resolve()}:"   # JSON paths are absolute (docs/cli.md)
    assert all(k["location"].startswith(ties) for k in records[0]["tie_keys"])
    unranked = json.loads(run("plan", *scene, "--no-rank", "--json")[1])
    assert all(r["rank"] is None for r in unranked) and len(unranked) == len(records)


def test_ranking_from_cached_tables_does_not_import_pgmpy(catalogue):
    code = ("import sys; from engine.cli import main; "
            f"main(['plan', '--object', 'cylinder', '--orientation', 'flat', '--support', 'table', '--receiver', 'bin', "
            f"'--db', {str(catalogue)!r}, '--top', '1']); assert 'pgmpy' not in sys.modules, 'pgmpy imported'")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert result.returncode == 0, result.stderr


def test_trials_author_writes_the_dataset(run, tmp_path, authored):
    target = tmp_path / "authored.csv"
    code, out, err = run("trials", "author", target, "--json")
    assert code == 0, err
    assert json.loads(out)["trials"] == len(authored) and len(list(csv.DictReader(target.open()))) == len(authored)


def test_console_scenes_are_catalogue_ids_as_in_every_command(catalogue, run):
    result = subprocess.run([sys.executable, "-m", "engine", "console", "--scenes", "10", "--db", str(catalogue), "--json"],
                            input="s\n", capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert result.returncode == 0, result.stderr
    assert [row["id"] for row in json.loads(result.stdout)] == [10]
    code, _, err = run("console", "--random", "2", "--scenes", "10", "--db", catalogue)
    assert code == 2 and "give --random N or --scenes IDS, not both" in err
