"""The eight networks: structure from kb/, factors from ASP, BDeu parameters from trials."""

from __future__ import annotations

import itertools

import pytest

from engine.errors import KBError
from engine.scenes import Scene
from engine.networks import factor_domains, learn, load_structure, read_network, scene_factors, training_rows, write_network
from engine.trials import Trial

from conftest import KB, ROOT

GRASP = ("approach(front)", "extend(forward,2)", "grasp(bimanual_power_grab,lateral(front),2)",
         "retract(bimanual_retract_upward)", "approach(any)", "extend(upward,2)", "release(open_fingers,into_receptacle)",
         "retract(bimanual_outward_retract)")
ONE_HAND = GRASP[:1] + ("extend(forward,1)", "grasp(unimanual_power_grab,part(body),1)") + GRASP[3:]
PUSH = "push_and_collect"


def test_the_structure_is_eight_checked_networks():
    specs = load_structure(KB)
    assert [s.step for s in specs] == list(range(1, 9))
    assert all({"value", "success"} <= set(s.nodes) for s in specs)
    grasp = specs[2]
    assert ("value", "success") in grasp.edges and ("target", "success") in grasp.edges


def test_a_bad_structure_is_refused(kb_copy):
    path = kb_copy / "bn" / "structure.yaml"
    path.write_text(path.read_text().replace("[[value, success], [receiver, success]]}", "[[value]]}", 1))
    with pytest.raises(KBError, match=r"networks\[4\]\.edges.*\[parent, child\]"):
        load_structure(kb_copy)


def test_scene_factors_come_from_the_asp_layer(reasoner):
    box = scene_factors(reasoner, Scene("box_with_handles", "flat", "table", receiver="human"))
    assert box == {"shape": "other", "round": "yes", "handles": "yes", "flexible": "no", "orientation": "flat",
                   "posture": "lying", "support": "surface", "receiver": "human"}
    standing = scene_factors(reasoner, Scene("cylinder", "upright", "floor", approach="front"))
    assert standing["posture"] == "standing"  # 48 in tall on its 6 in end
    ball = scene_factors(reasoner, Scene("foam_ball", "flat", "post", approach="front"))  # a training scene: no receiver
    assert ball["shape"] == "sphere" and ball["support"] == "pedestal" and ball["receiver"] == "none"


def _trial(steps, score, obj="box", support="floor"):
    """A training trial: what a training scene tries of ``steps`` (the pick-up, steps 2-4)."""
    tried = tuple(value if n in (2, 3, 4) else "-" for n, value in enumerate(steps, start=1))
    return Trial(Scene(obj, "flat", support, approach="front"), tried, "score", "training", score=score)


def test_learned_success_table_matches_hand_counted_bdeu_frequencies(reasoner, tmp_path):
    spec = load_structure(KB)[2]  # the grasp network
    trials = [_trial(GRASP, 2), _trial(GRASP, 2), _trial(GRASP, 1), _trial(ONE_HAND, 0), _trial(ONE_HAND, 0),
              _trial(ONE_HAND, 0), _trial(GRASP, 2, obj="cylinder")]
    rows = training_rows(reasoner, trials, spec)
    assert rows[0]["value"] == "bimanual_power_grab" and rows[0]["target"] == "lateral"
    assert rows[0]["success"] == "2" and rows[0]["round"] == "no" and "shape" not in rows[0]
    assert rows[3]["value"] == "unimanual_power_grab" and rows[3]["target"] == "compact_part"
    domains = factor_domains(reasoner)
    values = ["bimanual_power_grab", PUSH, "unimanual_power_grab"]
    model = learn(spec, rows, domains, values, equivalent_sample_size=6)
    cpd = model.get_cpds("success")
    parents = cpd.variables[1:]
    # BDeu by hand: alpha = ESS / (parent configurations x success states) in every cell
    configurations = 1
    for parent in parents:
        configurations *= len(cpd.state_names[parent])
    alpha = 6 / (configurations * 3)
    box_on_floor = {"round": "no", "support": "surface"}
    target = {"bimanual_power_grab": "lateral", "unimanual_power_grab": "compact_part", PUSH: "ends"}

    def probability(value, success):
        evidence = {**box_on_floor, "value": value, "target": target[value]}
        counts = [sum(1 for r in rows if all(r[k] == v for k, v in evidence.items()) and r["success"] == s) for s in "012"]
        return (counts[int(success)] + alpha) / (sum(counts) + 3 * alpha)

    def learned(value, success):
        index = [cpd.state_names["success"].index(success)] + [
            cpd.state_names[p].index({**box_on_floor, "value": value, "target": target[value]}[p]) for p in parents]
        return float(cpd.values[tuple(index)])

    for value, success in itertools.product(values, "012"):
        assert learned(value, success) == pytest.approx(probability(value, success))
    assert learned("bimanual_power_grab", "2") > learned("unimanual_power_grab", "2")
    assert learned(PUSH, "2") > 0  # never tried: not zero
    # XMLBIF round trip
    path = tmp_path / "grasp.xml"
    write_network(model, path)
    again = read_network(path).get_cpds("success")
    assert again.values.flatten().tolist() == pytest.approx(cpd.values.flatten().tolist())


def test_commands_that_do_not_rank_do_not_import_pgmpy():
    import subprocess
    import sys

    code = ("import sys; from engine.cli import main; "
            "main(['scenes', '--set', 'experiment']); assert 'pgmpy' not in sys.modules, 'pgmpy imported'")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr


def test_a_cached_knowledge_base_is_answered_without_the_numerical_libraries(run, cache_dir):
    """With the geometry and the room's blocked approaches in the cache, a command that does
    not simulate imports neither numpy, scipy, trimesh, networkx nor pgmpy (docs/performance.md:
    they were most of a cold command's second)."""
    import os
    import subprocess
    import sys

    assert run("scenes", "--set", "experiment", "--cache-dir", cache_dir)[0] == 0   # the cache filled
    heavy = ("numpy", "scipy", "trimesh", "networkx", "pgmpy")
    code = ("import sys; from engine.cli import main; status = main(['scenes', '--set', 'experiment', '--quiet']); "
            f"print(status, [name for name in {heavy!r} if name in sys.modules])")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT,   # this checkout's engine
                            env={**os.environ, "MANIP_CACHE_DIR": str(cache_dir)})
    assert result.stdout.strip().splitlines()[-1] == "0 []", result.stdout + result.stderr


def test_bn_show_cli(run, tmp_path):
    from engine.trials import TrialStore

    db = tmp_path / "t.sqlite3"
    TrialStore(db).close()  # empty: a catalogue made by `manip` would start with the training data
    code, out, err = run("bn", "show", "3", "--db", db)
    assert code == 0, err
    assert "value -> success" in out and "no trial is catalogued" in out
    store = TrialStore(db)
    store.record_all([_trial(GRASP, 2), _trial(ONE_HAND, 0)])
    store.close()
    code, out, _ = run("bn", "show", "3", "--db", db, "--json")
    import json

    payload = json.loads(out)
    assert payload["trials"] == 2 and payload["name"] == "grasp"
    seen = [r for r in payload["success"] if r["given"]["value"] == "bimanual_power_grab" and r["given"]["target"] == "lateral" and r["given"]["round"] == "no"
            and r["given"]["support"] == "surface"]
    assert seen and seen[0]["p"]["2"] > 0.9 and abs(sum(seen[0]["p"].values()) - 1) < 1e-3
    code, out, _ = run("bn", "show", "3", "--db", db, "--format", "dot")
    assert out.startswith("digraph network {") and '"value" -> "success";' in out
