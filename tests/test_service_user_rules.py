"""Issue 18, items 1 and 3: a request that brings rule files, descriptors and meshes of its own
(only under `manip serve --allow-user-rules`), or names a rule pack, is answered as the CLI
answers with --rules, --descriptors and --pack, grounded afresh in a child process within the
knowledge base's limits: #script refused, #include and meshes kept to the request's own files,
503 over a limit while the others are served; /v1/intake turns a mesh into the descriptor
`manip intake` writes, which /v1/plan then takes."""

from __future__ import annotations

import base64
import json
import threading
import time
from pathlib import Path

import pytest

fastapi = pytest.importorskip("fastapi")
from fastapi.testclient import TestClient  # noqa: E402

from engine.limits import LimitExceeded, call_within_limits  # noqa: E402
from engine.service import MAX_BODY_BYTES, Settings, create_app  # noqa: E402

SCENE = {"object": "balls_on_rope", "orientation": "upright", "support": "hang", "receiver": "human"}
#: A rule of one's own: a person is handed things with both hands (as the japan_gifts pack says).
RESPECT = ("%@ user(both_hands_to_people): People are handed things with both hands.\n"
           "rejected(N, V, user(both_hands_to_people), (receiver(R),)) :-\n"
           "    candidate(N, V), N = (2; 6), V = extend(_, 1), sc(_, _, _, R, _), human(R).\n")
TORUS = Path(__import__("pybullet_data").getDataPath()) / "torus" / "torus_textured.obj"


def _service(catalogue, cache_dir, **settings) -> TestClient:
    return TestClient(create_app(Settings(db=catalogue, cache_dir=cache_dir, **settings)))


def _cli(run, command: str, body: dict, *extra) -> object:
    code, out, err = run(command, *[f"--{k}={v}" for k, v in body.items()], "--json", *extra)
    assert code == 0, err
    return json.loads(out)


@pytest.fixture(scope="module")
def open_service(catalogue_template, cache_dir):
    return _service(catalogue_template, cache_dir, user_rules=True)


def test_without_allow_user_rules_a_requests_files_are_refused_but_packs_answer_as_the_cli(run, catalogue_template, cache_dir):
    service = _service(catalogue_template, cache_dir)
    refused = service.post("/v1/plan", json={**SCENE, "rules": {"respect.lp": RESPECT}})
    assert refused.status_code == 403 and "--allow-user-rules" in refused.json()["error"]
    packed = service.post("/v1/plan", json={**SCENE, "pack": ["japan_gifts"]})
    assert packed.status_code == 200
    assert packed.json() == _cli(run, "plan", SCENE, "--pack", "japan_gifts", "--db", catalogue_template)
    assert packed.json() != service.post("/v1/plan", json=SCENE).json()   # the pack changed the answer
    unknown = service.post("/v1/plan", json={**SCENE, "pack": ["nope"]})
    assert unknown.status_code == 404 and "unknown rule pack 'nope'" in unknown.json()["error"]


def test_a_requests_rule_file_is_answered_as_the_cli_answers_with_rules(run, open_service, catalogue_template, tmp_path):
    rules = tmp_path / "respect.lp"
    rules.write_text(RESPECT)
    planned = open_service.post("/v1/plan", json={**SCENE, "rules": {"respect.lp": RESPECT}})
    assert planned.status_code == 200, planned.text
    assert planned.json() == _cli(run, "plan", SCENE, "--rules", rules, "--db", catalogue_template)
    explained = open_service.post("/v1/explain", json={**SCENE, "step": 2, "rules": {"respect.lp": RESPECT}})
    cli = json.dumps(_cli(run, "explain", {**SCENE, "step": 2}, "--rules", rules, "--db", catalogue_template))
    assert explained.json() == json.loads(cli.replace(f"{tmp_path}/", ""))   # the file by its name, not the server's path
    assert "user(both_hands_to_people)" in explained.text and '"location": "respect.lp:2"' in explained.text


def test_a_requests_files_may_include_one_another_and_nothing_else(run, open_service, catalogue_template, tmp_path):
    """A request's file includes another of its files (beside an include of another file
    commented out, which is no include); an include of anything else is refused."""
    files = {"main.lp": '%* #include "/etc/passwd". *%\n#include "respect.lp".\n', "respect.lp": RESPECT}
    included = open_service.post("/v1/plan", json={**SCENE, "rules": files})
    (tmp_path / "respect.lp").write_text(RESPECT)
    assert included.status_code == 200 and included.json() == _cli(run, "plan", SCENE, "--rules", tmp_path / "respect.lp",
                                                                   "--db", catalogue_template)
    for target in ('"/etc/passwd"', '"../kb/rules.lp"', "<incmode>"):
        escaped = open_service.post("/v1/plan", json={**SCENE, "rules": {"a.lp": f"a.\n% {target}\n  #include {target}.\n"}})
        assert escaped.status_code == 400 and escaped.json()["error"].startswith(f"a.lp:3:3: #include {target} is not one of")


@pytest.mark.parametrize("files, status, words", [
    ({"rules": {"s.lp": "#script (python)\nimport os\n#end.\n"}}, 400, "s.lp:1:1: a #script block runs code"),
    ({"rules": {"bad.lp": "p(X :- q.\n"}}, 400, "bad.lp:1:5:"),
    ({"rules": {"../up.lp": "a.\n"}}, 400, "rules '../up.lp': a file name without a folder"),
    ({"descriptors": {"mug.txt": "kind: object\n"}}, 400, "descriptors 'mug.txt': a file name without a folder"),
    ({"descriptors": {"d.yaml": "kind: object\nname: d\nparts:\n- {name: a, shape: mesh, path: ../../etc/passwd}\n"}},
     400, "d.yaml: entry 1, field 'parts[0].path': '../../etc/passwd' is not one of the request's meshes"),
    ({"meshes": {"a.stl": "not base64!"}}, 400, "meshes 'a.stl': not base64 text"),
])
def test_a_requests_bad_files_get_one_message_naming_the_file(open_service, files, status, words):
    refused = open_service.post("/v1/plan", json={**SCENE, **files})
    assert refused.status_code == status and refused.json()["error"].startswith(words), refused.text
    assert "/tmp/" not in refused.json()["error"]   # the server's folders are not said


def test_a_request_over_the_memory_limit_gets_503_while_others_are_served(kb_copy, catalogue, cache_dir):
    from tests.test_limits import BLOW_UP, _limited

    _limited(kb_copy, 120, 400)
    service = TestClient(create_app(Settings(kb=kb_copy, db=catalogue, cache_dir=cache_dir, user_rules=True)))
    assert service.post("/v1/plan", json=SCENE).status_code == 200   # its networks learned, before the clock starts
    answers: dict = {}

    def blow_up():
        answers["huge"] = service.post("/v1/plan", json={**SCENE, "rules": {"huge.lp": BLOW_UP}})
        answers["huge_at"] = time.monotonic()

    thread = threading.Thread(target=blow_up)
    thread.start()
    time.sleep(0.5)
    others = [service.post("/v1/explain", json={**SCENE, "receiver": receiver}) for receiver in ("bin", "xylo")]
    others_at = time.monotonic()
    thread.join(120)
    huge = answers["huge"]
    assert huge.status_code == 503 and "Traceback" not in huge.text
    assert huge.json()["error"].startswith("answering with the request's files huge.lp needs more than 400 MB")
    assert all(other.status_code == 200 for other in others) and others_at < answers["huge_at"]
    assert service.post("/v1/plan", json=SCENE).status_code == 200   # and it still serves


def test_work_past_the_time_limit_is_stopped():
    start = time.monotonic()
    with pytest.raises(LimitExceeded, match=r"^sleeping took longer than 1 s") as stopped:
        call_within_limits(time.sleep, (60,), 1, 1000, doing="sleeping")
    assert stopped.value.kind == "time" and time.monotonic() - start < 30
    assert call_within_limits(sorted, ([3, 1, 2],), 30, 1000, doing="sorting") == [1, 2, 3]
    with pytest.raises(ValueError, match="invalid literal"):   # an error in the child is raised here
        call_within_limits(int, ("x",), 30, 1000, doing="reading")


@pytest.mark.skipif(not TORUS.is_file(), reason="pybullet_data's torus is not installed")
def test_intake_of_a_mesh_gives_the_descriptor_that_plan_then_takes(run, open_service, catalogue_template, tmp_path):
    taken = open_service.post("/v1/intake", params={"filename": "torus.obj", "units": "m"}, content=TORUS.read_bytes())
    assert taken.status_code == 200, taken.text
    report = taken.json()
    code, out, err = run("intake", TORUS, "--units", "m", "--name", "torus", "--out", tmp_path / "torus.yaml", "--json")
    cli = json.loads(out)
    assert code == 0, err
    assert {k: v for k, v in report.items() if k not in ("descriptor", "files", "source", "descriptor_yaml", "meshes")} \
        == {k: v for k, v in cli.items() if k not in ("descriptor", "files", "source")}
    assert report["files"] == [Path(p).name for p in cli["files"]] and report["descriptor"] == "torus.yaml"
    assert report["descriptor_yaml"].split("\n", 1)[1] == (tmp_path / "torus.yaml").read_text().split("\n", 1)[1]
    assert base64.b64decode(report["meshes"]["torus_ring.stl"]) == (tmp_path / "torus_ring.stl").read_bytes()
    scene = {**SCENE, "object": "torus", "orientation": "flat", "support": "table"}
    planned = open_service.post("/v1/plan", json={**scene, "descriptors": {"torus.yaml": report["descriptor_yaml"]},
                                                  "meshes": report["meshes"]})
    assert planned.status_code == 200, planned.text
    assert planned.json() == _cli(run, "plan", scene, "--descriptors", tmp_path / "torus.yaml", "--db", catalogue_template)
    urdf = open_service.post("/v1/intake", params={"filename": "torus.urdf"}, content=b"<robot/>")
    assert urdf.status_code == 400 and "a URDF needs its mesh" in urdf.json()["error"]
    junk = open_service.post("/v1/intake", params={"filename": "junk.stl"}, content=b"solid junk\nendsolid\n")
    assert junk.status_code == 400 and "Traceback" not in junk.text


def test_bodies_over_the_limit_are_refused_whether_they_say_their_length_or_not(catalogue_template, cache_dir):
    closed = _service(catalogue_template, cache_dir)
    big = b"x" * (MAX_BODY_BYTES + 1)
    assert closed.post("/v1/plan", content=big).status_code == 413
    chunked = closed.post("/v1/plan", content=iter([big[:40000], big[40000:]]))
    assert chunked.status_code == 413 and "over" in chunked.json()["error"]
    # a request's files may be larger, but only where they are allowed
    files = {**SCENE, "rules": {"big.lp": "% " + "x" * (2 * MAX_BODY_BYTES) + "\n"}}
    assert closed.post("/v1/plan", json=files).status_code == 413
    # (explained, which ranks nothing: a plan would learn the networks anew for the new file)
    assert _service(catalogue_template, cache_dir, user_rules=True).post("/v1/explain", json=files).status_code == 200


@pytest.mark.skipif(not TORUS.is_file(), reason="pybullet_data's torus is not installed")
def test_the_client_brings_a_mesh_and_a_rule_file_to_manip_serve_allow_user_rules(run, catalogue_template, cache_dir, tmp_path):
    import os

    from engine.client import request_files, start_service

    root = Path(__file__).resolve().parents[1]
    import shutil
    import tempfile

    # the service's own temporary folder, where the fork server that grounds the rules makes its
    # own (short: a Unix socket's path there must fit in 108 bytes, which tmp_path's may not)
    temporary = Path(tempfile.mkdtemp(prefix="serve-"))
    process, client, _ = start_service("--allow-user-rules", "--db", str(catalogue_template), "--cache-dir", str(cache_dir),
                                       cwd=root, env={**os.environ, "PYTHONPATH": str(root), "TMPDIR": str(temporary)})
    try:
        torus = client.intake(TORUS, units="m", name="torus")
        assert torus["object"] == "torus" and set(torus["meshes"]) == {"torus_ring.stl"}
        (tmp_path / "respect.lp").write_text(RESPECT)
        scene = ("torus", "flat", "table", "human")
        planned = client.plan(*scene, top=2, **request_files(tmp_path / "respect.lp", intake=torus))
        (tmp_path / "torus.yaml").write_text(torus["descriptor_yaml"])
        (tmp_path / "torus_ring.stl").write_bytes(base64.b64decode(torus["meshes"]["torus_ring.stl"]))
        code, out, err = run("plan", "--object=torus", "--orientation=flat", "--support=table", "--receiver=human", "--top=2",
                             "--descriptors", tmp_path / "torus.yaml", "--rules", tmp_path / "respect.lp",
                             "--db", catalogue_template, "--json")
        assert code == 0 and planned == json.loads(out), err
    finally:
        process.terminate()
        status = process.wait(timeout=30)
    # terminated, it exits as a shell reports it (128 + SIGTERM) having run its exit handlers, which
    # remove the fork server's folder: it used to die by the signal and leave it behind
    left = sorted(p.name for p in temporary.iterdir())
    shutil.rmtree(temporary)
    assert status == 143 and left == []
