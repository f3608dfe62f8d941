"""A typed Python client of ``manip serve`` (engine/service.py): the same questions as the
CLI's commands, over HTTP, with the standard library alone.

    from engine.client import Client
    manip = Client("http://127.0.0.1:8765")
    strategies = manip.plan("box_with_handles", "flat", "table", "human", top=1)
    print(strategies[0]["steps"][2]["value"])        # Bimanual Smash

    # an object of one's own (a service started with --allow-user-rules): its mesh taken in,
    # then planned with the descriptor the service derived
    torus = manip.intake("torus.obj", units="m")
    manip.plan("torus", "flat", "table", "human", **request_files("my_rules.lp", intake=torus))
"""

from __future__ import annotations

import base64
import http.client
import json
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.parse
from dataclasses import dataclass
from pathlib import Path
from typing import Any


class ServiceError(Exception):
    """The service refused a request: its HTTP status and the CLI's message."""

    def __init__(self, status: int, message: str):
        super().__init__(f"{status}: {message}")
        self.status = status
        self.message = message


@dataclass(frozen=True)
class Exchange:
    """One HTTP request's answer as received: status, headers (lower-case names) and body."""

    status: int
    headers: dict[str, str]
    body: bytes


#: What a kept-alive connection the service closed while idle raises at its next request.
_STALE = (http.client.RemoteDisconnected, ConnectionResetError, BrokenPipeError, http.client.CannotSendRequest)


class Client:
    """``manip serve`` at ``url`` (its root, e.g. ``http://127.0.0.1:8765``). Each thread
    that uses a client keeps one connection to the service alive between its requests (HTTP
    keep-alive: no new connection per question, as a robot runtime asking many times a second
    wants); a connection the service closed while idle is opened anew, once."""

    def __init__(self, url: str, timeout: float = 60.0):
        self.base = url.rstrip("/") + "/v1"
        self.timeout = timeout
        where = urllib.parse.urlsplit(url)
        self._path = where.path.rstrip("/") + "/v1"
        self._server = (http.client.HTTPSConnection if where.scheme == "https" else http.client.HTTPConnection,
                        where.hostname, where.port)
        self._local = threading.local()

    # -- the routes ---------------------------------------------------------------------------
    def scenes(self, set: str = "experiment") -> list[dict]:
        """The scene catalogue (``manip scenes --json``)."""
        return self._get("/scenes", {"set": set})

    def repertoire(self, agent: str = "nexi", explain: bool = False) -> dict | list:
        """A manipulator's repertoire (``manip repertoire --json``)."""
        return self._get("/repertoire", {"agent": agent, "explain": explain})

    def affordances(self, obj: str, orientation: str | None = None, support: str | None = None) -> list[dict]:
        """An object's affordances (``manip affordances OBJECT --json``)."""
        return self._get(f"/affordances/{urllib.parse.quote(obj)}", {"orientation": orientation, "support": support})

    def objects(self) -> list[dict]:
        return self._get("/objects")

    def agents(self) -> list[dict]:
        return self._get("/agents")

    def plan(self, obj: str, orientation: str, support: str, receiver: str, **options: Any) -> list[dict]:
        """Every feasible strategy of the scene, ranked (``manip plan --json``); options:
        ``manipulator``, ``human_attentive``, ``obstacle`` (a list), ``top``, ``detail``, ``no_rank``,
        and the knowledge the request brings: ``pack`` (a list), ``rules``, ``descriptors`` and
        ``meshes`` (see :func:`request_files`)."""
        return self._post("/plan", _scene(obj, orientation, support, receiver, options))

    def explain(self, obj: str, orientation: str, support: str, receiver: str, **options: Any) -> dict:
        """Why values are rejected and the scene is (im)possible (``manip explain --json``);
        options as :meth:`plan`'s scene ones, and ``step``, ``value``, ``strategy``, ``full``."""
        return self._post("/explain", _scene(obj, orientation, support, receiver, options))

    def intake(self, mesh: str | Path, **options: Any) -> dict:
        """The descriptor derived from a mesh file (``manip intake MESH --json``), with its text
        (``descriptor_yaml``) and part meshes (``meshes``, base64); options: ``name``, ``units``,
        ``scale``, ``material``, ``flexible`` (a list)."""
        mesh = Path(mesh)
        query = urllib.parse.urlencode({"filename": mesh.name, **{k: v for k, v in options.items() if v is not None}},
                                       doseq=True)
        return self._send("POST", f"/intake?{query}", mesh.read_bytes(), "application/octet-stream")

    def openapi(self) -> dict:
        return self._get("/openapi.json")

    # -- HTTP ---------------------------------------------------------------------------------
    def exchange(self, method: str, path: str, body: bytes | None = None,
                 content_type: str = "application/json") -> Exchange:
        """One request to ``/v1`` + ``path`` (with its query) on this thread's connection, and
        the answer as received, whatever its status (the routes' methods raise on errors)."""
        headers = {"Content-Type": content_type} if body is not None else {}
        for reused in (True, False):
            connection = getattr(self._local, "connection", None)
            if connection is None:
                kind, host, port = self._server
                connection = self._local.connection = kind(host, port, timeout=self.timeout)
                reused = False
            elif connection.sock is not None:
                connection.sock.settimeout(self.timeout)
            try:
                connection.request(method, self._path + path, body=body, headers=headers)
                response = connection.getresponse()
                data = response.read()
            except _STALE:
                connection.close()
                self._local.connection = None
                if reused:   # closed by the service while idle, before it read this request: once more
                    continue
                raise
            except OSError:
                connection.close()
                self._local.connection = None
                raise
            if response.will_close:
                connection.close()
                self._local.connection = None
            return Exchange(response.status, {k.lower(): v for k, v in response.getheaders()}, data)
        raise AssertionError("unreachable")

    def _get(self, path: str, query: dict | None = None) -> Any:
        pairs = {k: (str(v).lower() if isinstance(v, bool) else v) for k, v in (query or {}).items() if v is not None}
        return self._send("GET", path + (f"?{urllib.parse.urlencode(pairs)}" if pairs else ""))

    def _post(self, path: str, body: dict) -> Any:
        return self._send("POST", path, json.dumps(body).encode("utf-8"))

    def _send(self, method: str, path: str, body: bytes | None = None, content_type: str = "application/json") -> Any:
        answer = self.exchange(method, path, body, content_type)
        if answer.status >= 400:
            try:
                message = json.loads(answer.body).get("error", "")
            except ValueError:
                message = ""
            raise ServiceError(answer.status, message or http.client.responses.get(answer.status, "error"))
        return json.loads(answer.body)


def request_files(*paths: str | Path, intake: dict | None = None) -> dict[str, dict[str, str]]:
    """Local rule files (.lp), descriptors (.yaml) and meshes, and the descriptor and meshes
    of what :meth:`Client.intake` answered, as a request's ``rules``, ``descriptors`` and
    ``meshes`` (by file name; meshes in base64)."""
    from .request_files import SUFFIXES

    files: dict[str, dict[str, str]] = {kind: {} for kind in SUFFIXES}
    for path in map(Path, paths):
        kind = next((kind for kind, suffixes in SUFFIXES.items() if path.name.endswith(suffixes)), None)
        if kind is None:
            raise ValueError(f"{path}: not a rule file, descriptor or mesh (a request takes "
                             f"{', '.join(s for suffixes in SUFFIXES.values() for s in suffixes)})")
        files[kind][path.name] = (base64.b64encode(path.read_bytes()).decode("ascii") if kind == "meshes"
                                  else path.read_text(encoding="utf-8"))
    if intake is not None:
        files["descriptors"][intake["descriptor"]] = intake["descriptor_yaml"]
        files["meshes"].update(intake["meshes"])
    return files


def _scene(obj: str, orientation: str, support: str, receiver: str, options: dict) -> dict:
    return {"object": obj, "orientation": orientation, "support": support, "receiver": receiver,
            **{k: v for k, v in options.items() if v is not None}}


def start_service(*options: str, timeout: float = 120.0, **popen) -> tuple[subprocess.Popen, Client, dict]:
    """``manip serve --json OPTIONS`` in a child process, on a free port of the loopback address
    unless ``--port`` is among OPTIONS; waits until it answers. The process (``terminate()`` it),
    a client of it, and where it says it serves (``{"url", "openapi", "workers"}``)."""
    if "--port" not in options:
        with socket.socket() as probe:
            probe.bind(("127.0.0.1", 0))
            options = (*options, "--port", str(probe.getsockname()[1]))
    said = tempfile.TemporaryFile("w+")   # its standard error: a file, so that it never blocks on a full pipe
    process = subprocess.Popen([sys.executable, "-m", "engine", "serve", "--json", *options], stdout=subprocess.PIPE,
                               stderr=said, text=True, **popen)

    def stderr() -> str:
        said.seek(0)
        return said.read().strip()

    where = json.loads(process.stdout.readline() or "{}")
    if not where:
        raise RuntimeError(f"manip serve did not start: {stderr()}")
    client = Client(where["url"].rsplit("/v1/", 1)[0])
    deadline = time.monotonic() + timeout
    while True:
        try:
            client.objects()
            return process, client, where
        except OSError:
            if process.poll() is not None or time.monotonic() > deadline:
                process.kill()
                raise RuntimeError(f"manip serve did not answer: {stderr()}") from None
            time.sleep(0.05)
