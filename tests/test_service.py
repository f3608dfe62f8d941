"""Issue 18, items 1-4 and 7 (first increment): `manip serve`, the reasoner as an HTTP JSON
service. Every route answers what the matching command prints with --json (the same parser,
the same command functions, the knowledge base loaded once); bad requests get the CLI's
message as JSON with 400/404/422, never a traceback; concurrent requests are safe; the typed
client and the `manip serve` command work over real HTTP."""

from __future__ import annotations

import json
from concurrent.futures import ThreadPoolExecutor

import pytest

fastapi = pytest.importorskip("fastapi")
from fastapi.testclient import TestClient  # noqa: E402

from engine.client import ServiceError  # noqa: E402
from engine.service import MAX_BODY_BYTES, Settings, create_app  # noqa: E402
from conftest import command_answer  # noqa: E402

pytestmark = pytest.mark.xdist_group("served")   # the `manip serve` process they share is started by one worker (make test: --dist loadgroup)


@pytest.fixture(scope="module")
def service(catalogue_template, cache_dir):
    """The service on the seeded catalogue, in process."""
    return TestClient(create_app(Settings(db=catalogue_template, cache_dir=cache_dir)))


def _scenes(run):
    code, out, err = run("scenes", "--set", "experiment", "--json")
    assert code == 0, err
    return json.loads(out)


def _scene_body(scene: dict) -> dict:
    return {"object": scene["object"], "orientation": scene["orientation"], "support": scene["support"],
            "receiver": scene["receiver"]}


def _cli(run, command: str, body: dict, catalogue, *extra) -> object:
    words = [f"--{k}={v}" for k, v in body.items()]
    code, out, err = run(command, *words, "--db", catalogue, "--json", *extra)
    assert code == 0, err
    return json.loads(out)


def test_plan_and_explain_answer_as_the_cli_does_for_every_experiment_scene(run, reasoner, service, catalogue_template):
    """Every scene's plan is the one the command gives (what `manip ... --json` prints), and
    so is the explanation of a scene of each object and each receiver (the same code answers
    the others: explaining all sixty on both sides was most of the test's 11 s); for a scene of each
    receiver, through `manip` itself (its own knowledge base loaded and grounded afresh each
    time)."""
    scenes = _scenes(run)
    assert len(scenes) == 60
    through_manip = {next(s["id"] for s in scenes if s["receiver"] == receiver) for receiver in ("bin", "human", "xylo")}
    explained = through_manip | {next(s["id"] for s in scenes if s["object"] == obj) for obj in {s["object"] for s in scenes}}
    for scene in scenes:
        body = _scene_body(scene)
        for command in ("plan", "explain") if scene["id"] in explained else ("plan",):
            served = service.post(f"/v1/{command}", json=body)
            if scene["id"] in through_manip:
                expected = _cli(run, command, body, catalogue_template)
            else:
                expected = command_answer(reasoner, command, *(f"--{k}={v}" for k, v in body.items()),
                                          "--db", catalogue_template, "--json")["json"]
            assert served.status_code == 200 and served.json() == expected, (scene["id"], command)


def test_the_catalogue_routes_answer_as_the_cli_does(run, service):
    assert service.get("/v1/scenes").json() == _scenes(run)
    code, out, _ = run("repertoire", "--agent", "maddox", "--explain", "--json")
    assert service.get("/v1/repertoire", params={"agent": "maddox", "explain": "true"}).json() == json.loads(out)
    code, out, _ = run("affordances", "ring_on_rope", "--orientation", "upright", "--json")
    assert service.get("/v1/affordances/ring_on_rope", params={"orientation": "upright"}).json() == json.loads(out)
    objects = {o["name"] for o in service.get("/v1/objects").json()}
    agents = {a["name"]: a["roles"] for a in service.get("/v1/agents").json()}
    assert {"box_with_handles", "ring_on_rope", "cylinder"} <= objects and agents["nexi"] == ["manipulator", "receiver"]
    schema = service.get("/v1/openapi.json").json()
    assert {"/v1/plan", "/v1/explain", "/v1/scenes", "/v1/repertoire", "/v1/affordances/{object}", "/v1/objects",
            "/v1/agents"} <= set(schema["paths"])


def test_bad_requests_get_the_clis_message_as_json(run, service):
    scene = {"object": "box", "orientation": "flat", "support": "table", "receiver": "human"}
    unknown = service.post("/v1/plan", json={**scene, "object": "teapot"})
    code, _, err = run("plan", "--object", "teapot", "--orientation", "flat", "--support", "table", "--receiver", "human")
    assert unknown.status_code == 404 and code == 2 and unknown.json()["error"] in err
    assert service.get("/v1/affordances/teapot").status_code == 404
    missing = service.post("/v1/plan", json={k: v for k, v in scene.items() if k != "receiver"})
    assert missing.status_code == 422 and "receiver" in missing.json()["error"]
    # no request sets the service's own options, and no value passes for an option
    smuggled = service.post("/v1/plan", json={**scene, "rules": "/etc/passwd.lp"})
    assert smuggled.status_code == 422 and "rules" in smuggled.json()["error"]
    flag = service.post("/v1/plan", json={**scene, "object": "--allow-scripts"})
    assert flag.status_code == 404 and "unknown object '--allow-scripts'" in flag.json()["error"]
    bad_step = service.post("/v1/explain", json={**scene, "step": 9})
    assert bad_step.status_code == 422
    wrong = service.post("/v1/explain", json={**scene, "strategy": "approach(front) | nonsense"})
    assert wrong.status_code in (400, 422) and wrong.json()["error"]
    big = service.post("/v1/plan", content=b"{" + b" " * (MAX_BODY_BYTES + 1) + b"}",
                       headers={"content-type": "application/json"})
    assert big.status_code == 413 and str(MAX_BODY_BYTES) in big.json()["error"]
    for response in (unknown, missing, smuggled, flag, bad_step, wrong, big):
        assert "Traceback" not in response.text


def test_concurrent_requests_get_the_same_answers(service):
    bodies = [{"object": o, "orientation": "flat", "support": "table", "receiver": r}
              for o in ("box_with_handles", "cylinder", "ring_on_rope") for r in ("human", "bin")]
    alone = [service.post("/v1/plan", json=body).json() for body in bodies]
    with ThreadPoolExecutor(max_workers=8) as pool:
        together = list(pool.map(lambda body: service.post("/v1/plan", json=body), bodies * 3))
    assert all(r.status_code == 200 for r in together)
    assert [r.json() for r in together] == alone * 3


def test_every_answer_says_how_long_the_service_took(service):
    import re

    for response in (service.post("/v1/plan", json={"object": "cylinder", "orientation": "flat", "support": "table",
                                                    "receiver": "bin"}),
                     service.get("/v1/objects"), service.post("/v1/plan", json={"object": "teapot"})):
        timing = re.fullmatch(r"app;dur=(\d+\.\d\d)", response.headers["server-timing"])
        assert timing and 0 < float(timing.group(1)) < 60_000, response.headers


def test_manip_serve_listens_on_localhost_and_the_client_asks_it(run, served, catalogue_template):
    where, client = served
    assert where["url"].startswith("http://127.0.0.1:") and where["openapi"].endswith("/v1/openapi.json")
    body = {"object": "box_with_handles", "orientation": "flat", "support": "table", "receiver": "human"}
    assert client.plan(*body.values(), top=1) == _cli(run, "plan", body, catalogue_template, "--top", "1")
    scenario_d = client.explain("box_with_handles", "flat", "hang", "xylo")
    assert scenario_d["summary"]["impossible_steps"] == [7]
    assert len(client.scenes()) == 60 and "/v1/plan" in client.openapi()["paths"]
    with pytest.raises(ServiceError) as refused:
        client.plan("teapot", "flat", "table", "human")
    assert refused.value.status == 404 and "unknown object 'teapot'" in refused.value.message



def test_the_client_keeps_one_connection_per_thread_and_opens_a_dropped_one_anew(served):
    import socket

    from engine.client import Client

    where, _ = served
    client = Client(where["url"].rsplit("/v1/", 1)[0])
    agents = client.agents()
    connection = client._local.connection
    local = connection.sock.getsockname()
    assert client.objects() and client._local.connection.sock.getsockname() == local   # kept alive
    with ThreadPoolExecutor(max_workers=1) as pool:   # another thread: a connection of its own
        assert pool.submit(lambda: client._local.connection.sock.getsockname() if client.agents() else None).result() != local
    connection.sock.shutdown(socket.SHUT_RDWR)   # as if the service had closed it while idle
    assert client.agents() == agents and client._local.connection.sock.getsockname() != local
    with pytest.raises(ServiceError) as refused:   # an error keeps the connection
        client.affordances("teapot")
    assert refused.value.status == 404 and client.agents() == agents


def test_the_simulation_check_runs_as_a_job_and_serves_its_snapshots(run, service, catalogue_template):
    import time

    body = {"object": "box_with_handles", "orientation": "flat", "support": "table", "receiver": "human"}
    started = service.post("/v1/simcheck", json=body)
    assert started.status_code == 202 and started.json()["state"] in ("queued", "running")
    job = started.json()["id"]
    deadline = time.monotonic() + 240
    while (state := service.get(f"/v1/jobs/{job}").json())["state"] in ("queued", "running"):
        assert time.monotonic() < deadline, state
        time.sleep(0.5)
    assert state["state"] == "done", state["error"]
    cli = _cli(run, "simcheck", body, catalogue_template)
    for key in ("steps", "symbolic", "agrees"):
        assert state["result"][key] == cli[key], key
    assert state["result"]["physics"]["verdict"] == cli["physics"]["verdict"] == "delivered"
    names = [url.rsplit("/", 1)[1] for url in state["snapshots"]]
    assert names[0] == "start-scene.png" and names[-1] == "final.png" and len(names) == 10, names
    picture = service.get(state["snapshots"][1])
    assert picture.status_code == 200 and picture.headers["content-type"] == "image/png" and picture.content[:4] == b"\x89PNG"
    assert service.get("/v1/jobs/nothing").status_code == 404
    assert service.get(f"/v1/jobs/{job}/snapshots/..%2F..%2Fetc%2Fpasswd").status_code == 404
    assert service.post("/v1/simcheck", json={**body, "strategy": 0}).status_code == 422


def test_the_jobs_folder_is_made_with_the_first_job_and_removed_with_the_service(tmp_path, monkeypatch):
    """The jobs' snapshots go in a temporary folder that a service without jobs never makes and
    that goes with the service (for `manip serve`, at its exit: the ``served`` fixture checks
    that), so the tests' hundreds of services and a server's restarts leave nothing behind."""
    import gc
    import subprocess
    import sys
    import tempfile

    from engine.service import Jobs

    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    jobs = Jobs(answers=None)
    assert list(tmp_path.iterdir()) == []
    folder = jobs.root
    assert folder.parent == tmp_path and folder.name.startswith("manip-serve-jobs-") and jobs.root == folder
    (folder / "job").mkdir()
    (folder / "job" / "final.png").write_bytes(b"\x89PNG")
    del jobs
    gc.collect()
    assert list(tmp_path.iterdir()) == []
    # the service's shutdown (its lifespan's end) stops a job still running and removes the folder
    jobs = Jobs(answers=None)
    folder = jobs.root
    running = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    jobs.children.add(running)
    jobs.close()
    assert running.poll() is not None and not folder.exists()


def test_feedback_records_the_outcome_and_says_what_to_do_next_as_the_cli_does(run, catalogue, tmp_path, cache_dir):
    import shutil

    ours = tmp_path / "served.sqlite3"   # the service's catalogue and the CLI's start the same
    shutil.copy(catalogue, ours)
    served = TestClient(create_app(Settings(db=ours, cache_dir=cache_dir)))
    scene = {"object": "cylinder", "orientation": "upright", "support": "floor", "receiver": "bin"}
    answered = served.post("/v1/feedback", json={**scene, "outcome": "poor-strategy"})
    cli = _cli(run, "feedback", {**scene, "outcome": "poor-strategy"}, catalogue)
    assert answered.status_code == 200
    assert answered.json()["next"] == cli["next"] and cli["next"]["action"] == "next_rank" and cli["next"]["rank"] == 2
    assert answered.json()["recorded"]["outcome"] == "poor-strategy"
    # the recorded failure is the catalogue's: the next plan from the service ranks it lower
    again = served.post("/v1/feedback", json={**scene, "rank": 2, "outcome": "success"}).json()
    assert again["next"]["action"] == "done"
    assert served.post("/v1/feedback", json={**scene, "outcome": "fine"}).status_code == 422


def test_navigate_answers_as_the_cli_does(run, service):
    scene = {"object": "cylinder", "orientation": "upright", "support": "floor", "receiver": "bin"}
    code, out, err = run("navigate", *[f"--{k}={v}" for k, v in scene.items()], "--json")
    assert code == 0, err
    assert service.post("/v1/navigate", json=scene).json() == json.loads(out)


def test_kept_answers_are_keyed_by_the_catalogues_state_and_feedback_invalidates_them(run, catalogue, cache_dir):
    from engine import service as module

    served = TestClient(create_app(Settings(db=catalogue, cache_dir=cache_dir)))
    scene = {"object": "cylinder", "orientation": "upright", "support": "floor", "receiver": "bin"}
    first = served.post("/v1/plan", json=scene).json()
    assert served.post("/v1/plan", json=scene).json() == first
    # a poor strategy recorded through the service: rank 1 is another strategy at once
    served.post("/v1/feedback", json={**scene, "outcome": "poor-strategy"})
    after = served.post("/v1/plan", json=scene).json()
    assert after[0]["steps"] != first[0]["steps"]
    # ... and one recorded by another process (the CLI) changes the catalogue the key includes
    code, _, err = run("feedback", *[f"--{k}={v}" for k, v in scene.items()], "--outcome", "poor-strategy", "--db", catalogue)
    assert code == 0, err
    later = served.post("/v1/plan", json=scene).json()
    assert later[0]["steps"] not in (first[0]["steps"], after[0]["steps"])
    fresh = TestClient(create_app(Settings(db=catalogue, cache_dir=cache_dir, cache=False)))
    assert fresh.post("/v1/plan", json=scene).json() == later
    assert {"plan", "explain"} <= module.CACHED and "feedback" not in module.CACHED
