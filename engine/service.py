"""``manip serve``: the reasoner as an HTTP JSON service for robot runtimes (issue 18), on
FastAPI (an ASGI application) served by uvicorn.

Every route answers what the matching ``manip`` command prints with ``--json``, and by the same
code: a request becomes that command's arguments (each field as ``--flag=value``, so a value can
never pass for another option; the service's own ``--kb`` and ``--db`` added), parsed by the
CLI's own parser (its defaults, its checks), and answered by the CLI's own command function
with the knowledge base this process loaded and grounded once. Bad input gets the CLI's
message as JSON: 422 for a request the parser refuses, 404 for an unknown name, 400 for the rest.

Concurrency: a clingo control is never used by two threads at once — the endpoints are plain
functions FastAPI runs on a thread pool, and every answer is computed under one lock per
process; ``--workers N`` runs N processes (uvicorn), each with its own knowledge base.

A request that changes the knowledge base — rule files, descriptors and meshes of its own
(only under ``--allow-user-rules``), or a rule pack — and a mesh sent to ``/v1/intake`` are
answered afresh in a child process under the ``limits`` of kb/parameters.yaml (engine/limits.py),
without the lock: one over a limit gets 503 while the others are served.
"""

from __future__ import annotations

import contextlib
import gc
import io
import json
import os
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field
from starlette.requests import Request   # here, not in create_app: FastAPI reads the routes' annotations by name
from starlette.responses import Response

from .errors import KBError
from .request_files import SUFFIXES, RequestFiles

API_VERSION = "v1"
#: Request bodies larger than this are refused (413): a scene query is a few hundred bytes.
MAX_BODY_BYTES = 64 * 1024
#: ... but a mesh sent to /v1/intake, or a request's own files, may be as large as this.
MAX_UPLOAD_BYTES = 16 * 1024 * 1024
#: How many requests are answered in child processes at once (the others wait their turn).
CHILDREN = 2
#: What the children's fork server imports once for all of them (engine/limits.py): a request
#: answered as the CLI answers it, ranked, or a mesh taken in; and pgmpy's learning, which a
#: request's new rule files need (3 s of imports in each such child otherwise).
CHILD_IMPORTS = ("engine.cli", "engine.ranking", "engine.cli.intake", "pgmpy.estimators", "pgmpy.models", "pgmpy.readwrite")
#: The commands whose answers are kept (they only read the catalogue), and how many answers.
CACHED = frozenset({"scenes", "repertoire", "affordances", "plan", "explain", "navigate"})
CACHE_SIZE = 2048
#: The commands that read or write the trial catalogue (they get the service's ``--db``).
WITH_CATALOGUE = frozenset({"plan", "explain", "feedback", "simcheck"})


class ServiceError(Exception):
    """A request the service answers with an error: its HTTP status and the CLI's message."""

    def __init__(self, status: int, message: str):
        super().__init__(message)
        self.status = status
        self.message = message


@dataclass(frozen=True)
class Settings:
    """What the service serves: the knowledge base folder (None: the shipped one), the trial
    catalogue (None: the CLI's default) and the geometry cache."""

    kb: Path | None = None
    db: Path | None = None
    cache_dir: Path | None = None
    cache: bool = True      # keep answers, keyed by the request and the catalogue's state
    user_rules: bool = False   # requests may bring rule files, descriptors and meshes of their own

    @classmethod
    def from_environment(cls) -> "Settings":
        """The settings ``manip serve`` hands its worker processes (``MANIP_SERVE_*``)."""
        value = lambda name: Path(os.environ[name]) if os.environ.get(name) else None
        return cls(value("MANIP_SERVE_KB"), value("MANIP_SERVE_DB"), value("MANIP_SERVE_CACHE_DIR"),
                   os.environ.get("MANIP_SERVE_NO_CACHE") != "1", os.environ.get("MANIP_SERVE_USER_RULES") == "1")

    def environment(self) -> dict[str, str]:
        paths = {name: str(path) for name, path in (("MANIP_SERVE_KB", self.kb), ("MANIP_SERVE_DB", self.db),
                                                    ("MANIP_SERVE_CACHE_DIR", self.cache_dir)) if path is not None}
        return (paths | ({} if self.cache else {"MANIP_SERVE_NO_CACHE": "1"})
                | ({"MANIP_SERVE_USER_RULES": "1"} if self.user_rules else {}))


class Answers:
    """The knowledge base and reasoner of one process, and the CLI's commands run on them."""

    def __init__(self, settings: Settings):
        from .kb import load_kb
        from .limits import ground_within_limits
        from .parser import get_parser
        from .reasoner import Reasoner

        self.settings = settings
        self.kb = load_kb(settings.kb, cache_dir=settings.cache_dir)
        ground_within_limits(self.kb, False)
        self.reasoner = Reasoner(self.kb)
        self.lock = threading.Lock()
        self.children = threading.Semaphore(CHILDREN)   # requests answered in child processes
        self.answered: dict[tuple, bytes] = {}   # the cache: (command line, catalogue state) -> answer
        self.parser = get_parser()   # built once; used under the lock

    def command(self, name: str, options: dict[str, Any], positional: list[str] = (),
                files: RequestFiles = RequestFiles()) -> bytes:
        """What ``manip NAME [positional] --option=value ... --json`` prints, as JSON text
        (encoded once: the answer kept is the text sent); with ``files`` of the request's own
        or a rule pack, as it prints with them given as ``--rules`` and ``--descriptors``."""
        from .cli import answer
        from .kb import absolute_paths
        from .trials import kept_open

        if files or options.get("pack"):
            return self._afresh(name, options, files)
        argv = self.argv(name, options, positional)
        with self.lock:
            key = (tuple(argv), self._catalogue_state())
            if self.settings.cache and name in CACHED and key in self.answered:
                return self.answered[key]
            args = _parsed(argv, self.parser)
            absolute_paths(True)
            try:
                with kept_open():   # the catalogue, opened at nearly every request
                    text = json.dumps(answer(self.reasoner, args)["json"]).encode("utf-8")
            except KBError as error:
                raise _refusal(error) from None
            finally:
                absolute_paths(False)
            if name not in CACHED:   # it wrote the catalogue (feedback): what was kept may be stale
                self.answered.clear()
            elif self.settings.cache:
                if len(self.answered) >= CACHE_SIZE:
                    self.answered.pop(next(iter(self.answered)))
                self.answered[key] = text
            return text

    def _afresh(self, name: str, options: dict[str, Any], files: RequestFiles) -> bytes:
        """The answer of a knowledge base changed by the request, grounded afresh in a child
        process under the knowledge base's limits: 503 over one of them."""
        import tempfile

        if files and not self.settings.user_rules:
            raise ServiceError(403, "rule files, descriptors and meshes in a request need the service started "
                                    "with manip serve --allow-user-rules")
        try:
            files.check()
        except KBError as error:
            raise ServiceError(400, str(error)) from None
        with self.children, tempfile.TemporaryDirectory(prefix="manip-request-") as folder:
            rules, descriptors = files.write(Path(folder))
            argv = (self.argv(name, options) + [f"--rules={path}" for path in rules]
                    + [f"--descriptors={path}" for path in descriptors])
            _parsed(argv, self.parser)   # refused now (422), not in the child
            doing = f"answering with the request's files {files.names()}" if files else "answering with the rule packs"
            return _in_child(_answer_request, (argv, Path(folder), descriptors), self.kb.parameters, doing, folder)

    def intake(self, mesh: bytes, file_name: str, options: dict[str, Any]) -> bytes:
        """What ``manip intake MESH --json`` says of a mesh sent as bytes, with the descriptor
        it writes (``descriptor_yaml``) and its part meshes (``meshes``, base64): what
        ``/v1/plan`` takes as a request's ``descriptors`` and ``meshes``."""
        import tempfile

        from .request_files import FILE_NAME

        if not FILE_NAME.match(file_name) or not file_name.endswith(SUFFIXES["meshes"]):
            raise ServiceError(400, f"filename {file_name!r}: a file name without a folder, ending in "
                                    f"{' or '.join(SUFFIXES['meshes'])} (a URDF needs its mesh: send the mesh)")
        with self.children, tempfile.TemporaryDirectory(prefix="manip-intake-request-") as folder:
            source = Path(folder) / "mesh" / file_name
            source.parent.mkdir()
            source.write_bytes(mesh)
            argv = self.argv("intake", options, [str(source)])
            _parsed(argv, self.parser)
            return _in_child(_intake_request, (argv, Path(folder) / "out"), self.kb.parameters,
                             f"the intake of {file_name}", folder)

    def _catalogue_state(self) -> tuple:
        """The catalogue file's and its write-ahead log's identity, size and time of change:
        another process's write changes the key (a commit lands in the log first)."""
        from .trials import default_path

        state = []
        path = Path(self.settings.db or default_path())
        for file in (path, path.with_name(path.name + "-wal")):
            try:
                stat = file.stat()
            except OSError:
                state.append(None)
                continue
            state.append((stat.st_ino, stat.st_size, stat.st_mtime_ns))
        return tuple(state)

    def argv(self, name: str, options: dict[str, Any], positional: list[str] = ()) -> list[str]:
        """The command line of ``manip NAME ... --json`` for a request: each option as
        ``--flag=value`` (a list repeats it, True is the bare flag), the service's own after."""
        argv = [name, *positional, "--json"] + self._own(name)
        for option, value in options.items():
            flag = "--" + option.replace("_", "-")
            for one in value if isinstance(value, list) else [value]:
                if one is True:
                    argv.append(flag)
                elif one not in (None, False):
                    argv.append(f"{flag}={one}")
        return argv

    def _own(self, name: str) -> list[str]:
        """The service's own options, which no request can set: its knowledge base, geometry
        cache and, for the commands that use one, its catalogue."""
        own = [f"--db={self.settings.db}"] if self.settings.db is not None and name in WITH_CATALOGUE else []
        if self.settings.kb is not None:
            own.append(f"--kb={self.settings.kb}")
        if self.settings.cache_dir is not None:
            own.append(f"--cache-dir={self.settings.cache_dir}")
        return own


    def choices(self) -> dict[str, list[str]]:
        """What a scene can be made of, for the viewer's menus: the objects, the orientations of
        the parameters, the surface supports and ``hang`` (the hanging support that suits the
        object, as the CLI's ``--support hang``), the manipulators and the receivers."""
        agents = self.kb.descriptors.agents
        return {"objects": [e.name for e in self.kb.descriptors.objects],
                "orientations": list(self.kb.parameters["geometry"]["default_orientations"]),
                "supports": [e.name for e in self.kb.descriptors.supports if e.get("type") == "surface"] + ["hang"],
                "manipulators": [e.name for e in agents if "manipulator" in e.get("roles", [])],
                "receivers": [e.name for e in agents if "receiver" in e.get("roles", [])]}

    def descriptors(self, kind: str) -> list[dict]:
        """The knowledge base's objects or agents: name, label and what the descriptor says of it."""
        entries = self.kb.descriptors.objects if kind == "objects" else self.kb.descriptors.agents
        return [{"name": e.name, "label": e.get("label", e.name), "file": str(e.path),
                 **({"roles": list(e.get("roles", []))} if kind == "agents" else {"set": e.get("set")})} for e in entries]


def _refusal(error: KBError, folder: str | None = None) -> ServiceError:
    """The service's answer to bad input: 503 over a limit, 404 for an unknown name, 400 for
    the rest; a request's own folder left out of the message (its files go by their names)."""
    from .limits import LimitExceeded

    message = str(error).replace(f"{folder}/", "") if folder else str(error)
    status = 503 if isinstance(error, LimitExceeded) else 404 if message.startswith("unknown") else 400
    return ServiceError(status, message)


def _in_child(function, arguments: tuple, parameters: dict, doing: str, folder: str) -> bytes:
    """``function(*arguments)``'s JSON text from a child process within the limits."""
    from .limits import call_within_limits, limits_of

    try:
        return call_within_limits(function, arguments, *limits_of(parameters), doing=doing, preload=CHILD_IMPORTS)
    except KBError as error:
        raise _refusal(error, folder) from None


def _answer_request(argv: list[str], folder: Path, descriptors: list[Path]) -> bytes:
    """In the child: the request's meshes confined to its folder, the knowledge base loaded
    with its files, the command answered as the CLI answers it (the folder left out of paths)."""
    from .cli import answer, reasoner_for
    from .kb import absolute_paths
    from .progress import set_quiet
    from .request_files import confine_meshes

    set_quiet(True)
    confine_meshes(descriptors, folder)
    args = _parsed(argv)
    absolute_paths(True)
    return json.dumps(answer(reasoner_for(args, ground_first=False), args)["json"]).replace(f"{folder}/", "").encode("utf-8")


def _intake_request(argv: list[str], out: Path) -> bytes:
    """In the child: ``manip intake`` of the mesh, writing into ``out``; its report (file names,
    not paths), the descriptor's text and the part meshes in base64."""
    import base64

    from .cli.intake import cmd_intake
    from .progress import set_quiet

    set_quiet(True)
    out.mkdir()
    os.chdir(out)   # the child's own: intake writes NAME.yaml and its part meshes here
    report = cmd_intake(_parsed(argv))["json"]
    descriptor, files = Path(report["descriptor"]).name, [Path(name).name for name in report["files"]]
    report |= {"descriptor": descriptor, "files": files, "source": Path(report["source"]).name,
               "descriptor_yaml": (out / descriptor).read_text(encoding="utf-8"),
               "meshes": {name: base64.b64encode((out / name).read_bytes()).decode("ascii")
                          for name in files if name != descriptor}}
    return json.dumps(report).encode("utf-8")


def _parsed(argv: list[str], parser=None):
    """``argv`` parsed by the CLI's parser (``parser``, or a new one); a :class:`ServiceError`
    (422) with its message if refused."""
    from .parser import get_parser

    refused = io.StringIO()
    try:
        with contextlib.redirect_stderr(refused):
            return (parser or get_parser()).parse_args(argv)
    except SystemExit:
        lines = [line for line in refused.getvalue().splitlines() if line.strip()]
        message = lines[-1].split("error: ", 1)[-1] if lines else "the request's options were refused"
        raise ServiceError(422, message) from None


@dataclass
class Job:
    """A simulation check run as ``manip simcheck ... --json --render DIR`` in a process of its
    own (so the service's lock is not held for the seconds it takes): its state, the command's
    JSON when done, its snapshots' folder."""

    id: str
    folder: Path
    state: str = "queued"          # queued, running, done, failed
    result: Any = None
    error: str | None = None

    def record(self, base: str) -> dict:
        # in the order they were taken: the scene, each step, the end
        order = lambda name: (0 if name.startswith("start") else 2 if name.startswith("final") else 1, name)
        snapshots = sorted((p.name for p in self.folder.glob("*.png")), key=order) if self.state == "done" else []
        return {"id": self.id, "state": self.state, "result": self.result, "error": self.error,
                "snapshots": [f"{base}/jobs/{self.id}/snapshots/{name}" for name in snapshots]}


class Jobs:
    """The service's simulation-check jobs: at most ``running`` at once, each in a child process.
    Their snapshots live in a temporary folder, made with the first job and removed with the
    service (when it exits, or when an application made in process is collected)."""

    def __init__(self, answers: Answers, running: int = 2):
        self.answers = answers
        self._folder: Path | None = None
        self.jobs: dict[str, Job] = {}
        self.slots = threading.Semaphore(running)
        self.children: set = set()   # the running jobs' processes (subprocess.Popen)

    @property
    def root(self) -> Path:
        """The jobs' folder, made on first use."""
        if self._folder is None:
            import shutil
            import tempfile
            import weakref

            self._folder = Path(tempfile.mkdtemp(prefix="manip-serve-jobs-"))
            self._remove = weakref.finalize(self, shutil.rmtree, self._folder, ignore_errors=True)
        return self._folder

    def close(self) -> None:
        """Stop the jobs still running and remove their folder, if one was made (the service's
        shutdown: uvicorn ends a process it stopped by re-raising SIGTERM, so exit handlers
        would not run)."""
        for child in list(self.children):
            child.kill()
            child.wait()
        if self._folder is not None:
            self._remove()

    def start(self, options: dict[str, Any]) -> Job:
        import uuid

        name = uuid.uuid4().hex[:12]
        job = Job(name, self.root / name)
        argv = self.answers.argv("simcheck", {**options, "render": job.folder})
        _parsed(argv)   # refused now (422), not in the child
        self.jobs[job.id] = job
        threading.Thread(target=self._run, args=(job, argv), daemon=True).start()
        return job

    def _run(self, job: Job, argv: list[str]) -> None:
        import subprocess
        import sys

        with self.slots:
            job.state = "running"
            child = subprocess.Popen([sys.executable, "-m", "engine", *argv], stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE, text=True, cwd=Path(__file__).resolve().parents[1])
            self.children.add(child)
            try:
                stdout, stderr = child.communicate()
            finally:
                self.children.discard(child)
        if child.returncode in (0, 1) and stdout.strip():   # simcheck: 1 when physics disagrees
            job.result, job.state = json.loads(stdout), "done"
        else:
            lines = [line for line in stderr.splitlines() if line.strip()]
            job.error, job.state = (lines[-1].removeprefix("manip: error: ") if lines else f"exit status {child.returncode}"), "failed"


def create_app(settings: Settings | None = None):
    """The service's ASGI application, its knowledge base loaded once."""
    from fastapi import Body, FastAPI, Query
    from fastapi.exceptions import RequestValidationError
    from fastapi.responses import FileResponse, JSONResponse
    from fastapi.staticfiles import StaticFiles

    from .parser import version

    answers = Answers(settings or Settings())
    gc.collect()
    gc.freeze()   # the loaded knowledge base and its groundings: never traversed by the collector again (fewer long pauses)
    jobs = Jobs(answers)

    @contextlib.asynccontextmanager
    async def lifespan(_app):
        yield
        jobs.close()

    app = FastAPI(title="manip", version=version(), docs_url=None, redoc_url=None, lifespan=lifespan,
                  openapi_url=f"/{API_VERSION}/openapi.json",
                  description="Physics-, social- and capability-based reasoning for robotic manipulation: "
                              "the answers of `manip ... --json` over HTTP (docs/service.md).")

    uploads = {f"/{API_VERSION}/intake"} | ({f"/{API_VERSION}/plan", f"/{API_VERSION}/explain"}
                                            if answers.settings.user_rules else set())
    app.add_middleware(BodyLimit, limit=lambda path: MAX_UPLOAD_BYTES if path in uploads else MAX_BODY_BYTES)
    app.add_middleware(ServerTiming)

    @app.exception_handler(ServiceError)
    async def service_error(_request, error: ServiceError):
        return JSONResponse({"error": error.message}, status_code=error.status)

    @app.exception_handler(RequestValidationError)
    async def invalid(_request, error: RequestValidationError):
        problems = "; ".join(f"{'.'.join(str(p) for p in e['loc'][1:]) or 'body'}: {e['msg']}" for e in error.errors())
        return JSONResponse({"error": f"invalid request: {problems}"}, status_code=422)

    @app.exception_handler(Exception)
    async def unexpected(_request, error: Exception):   # a bug: said plainly, never a traceback
        return JSONResponse({"error": f"internal error: {type(error).__name__}: {error}"}, status_code=500)

    v = f"/{API_VERSION}"

    @app.get(f"{v}/scenes", summary="a scene catalogue (Appendices A and E): manip scenes --json")
    def scenes(set: str = "experiment"):
        return _json(answers.command("scenes", {"set": set}))

    @app.get(f"{v}/repertoire", summary="a manipulator's repertoire (Figure 4-5): manip repertoire --explain --json")
    def repertoire(agent: str = "nexi", explain: bool = False):
        return _json(answers.command("repertoire", {"agent": agent, "explain": explain}))

    @app.get(v + "/affordances/{object}", summary="an object's affordances: manip affordances OBJECT --json")
    def affordances(object: str, orientation: str | None = None, support: str | None = None):
        return _json(answers.command("affordances", {"orientation": orientation, "support": support}, [object]))

    @app.get(f"{v}/objects", summary="the knowledge base's objects")
    def objects():
        return answers.descriptors("objects")

    @app.get(f"{v}/agents", summary="the knowledge base's agents (manipulators and receivers)")
    def agents():
        return answers.descriptors("agents")

    @app.post(f"{v}/feedback", summary="record how an executed strategy fared (section 4.10.4): manip feedback --json")
    def feedback(report: FeedbackReport = Body(...)):
        return _json(answers.command("feedback", report.options()))

    @app.post(f"{v}/navigate", summary="Nexi's A* route to the object, then to the receiver: manip navigate --json")
    def navigate(query: NavigateQuery = Body(...)):
        return _json(answers.command("navigate", query.options()))

    @app.post(f"{v}/simcheck", status_code=202,
              summary="start the simulation check of a strategy (manip simcheck --json --render): a job")
    def simcheck(query: SimcheckQuery = Body(...)):
        return jobs.start(query.options()).record(v)

    @app.get(v + "/jobs/{job}", summary="a simulation-check job: its state, and when done its result and snapshots")
    def job_state(job: str):
        if job not in jobs.jobs:
            raise ServiceError(404, f"unknown job {job!r}")
        return jobs.jobs[job].record(v)

    @app.get(v + "/jobs/{job}/snapshots/{name}", summary="a snapshot of a finished simulation check (PNG)")
    def snapshot(job: str, name: str):
        found = jobs.jobs.get(job)
        path = found.folder / name if found is not None else None
        if path is None or name != Path(name).name or not name.endswith(".png") or not path.is_file():
            raise ServiceError(404, f"job {job!r} has no snapshot {name!r}")
        return FileResponse(path, media_type="image/png")

    @app.get(f"{v}/choices", summary="what a scene can be made of: objects, orientations, supports, agents")
    def choices():
        return answers.choices()

    static = Path(__file__).parent / "static"

    @app.get("/", include_in_schema=False)
    def viewer():   # the browser viewer: one page and its script and style, all in the repository
        return FileResponse(static / "index.html")

    app.mount("/static", StaticFiles(directory=static), name="static")

    @app.post(f"{v}/plan", summary="every feasible strategy of a scene, ranked: manip plan --json")
    def plan(query: PlanQuery = Body(...)):
        return _json(answers.command("plan", query.options(), files=query.files()))

    @app.post(f"{v}/explain", summary="why step values are rejected and scenes impossible: manip explain --json")
    def explain(query: ExplainQuery = Body(...)):
        return _json(answers.command("explain", query.options(), files=query.files()))

    @app.post(f"{v}/intake", summary="an object descriptor derived from a mesh (the body): manip intake --json")
    async def intake(request: Request, filename: str, name: str | None = None, units: str | None = None,
                     scale: float | None = None, material: str | None = None, flexible: list[str] = Query([])):
        from starlette.concurrency import run_in_threadpool

        mesh = await request.body()
        options = {"name": name, "units": units, "scale": scale, "material": material, "flexible": flexible}
        return _json(await run_in_threadpool(answers.intake, mesh, filename, options))

    return app


class ServerTiming:
    """ASGI middleware: every response says how long the service took to answer, from the
    request read to the answer's first byte, as the standard ``Server-Timing`` header
    (``app;dur=MILLISECONDS``): a runtime can tell the reasoner's time from the network's."""

    def __init__(self, app):
        self.app = app

    async def __call__(self, scope, receive, send):
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        start = time.perf_counter()

        async def timed(message):
            if message["type"] == "http.response.start":
                took = f"app;dur={(time.perf_counter() - start) * 1000:.2f}".encode()
                message = {**message, "headers": [*message.get("headers", []), (b"server-timing", took)]}
            await send(message)

        return await self.app(scope, receive, timed)


class BodyLimit:
    """ASGI middleware: a request body over ``limit(path)`` bytes gets 413, whether it says its
    length (refused before it is read) or comes in chunks (read up to the limit, then refused)."""

    def __init__(self, app, limit):
        self.app, self.limit = app, limit

    async def __call__(self, scope, receive, send):
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        limit = self.limit(scope["path"])
        length = dict(scope["headers"]).get(b"content-length", b"")
        if length.isdigit() and int(length) > limit:
            return await self._refuse(send, f"the request body is {int(length)} bytes: at most {limit}")
        messages, size = [], 0
        while True:   # the body read whole, within the limit, then given to the application
            message = await receive()
            messages.append(message)
            size += len(message.get("body", b""))
            if size > limit:
                return await self._refuse(send, f"the request body is over {limit} bytes")
            if message["type"] != "http.request" or not message.get("more_body"):
                break

        async def replay():
            return messages.pop(0) if messages else await receive()

        return await self.app(scope, replay, send)

    @staticmethod
    async def _refuse(send, message: str) -> None:
        body = json.dumps({"error": message}).encode("utf-8")
        await send({"type": "http.response.start", "status": 413,
                    "headers": [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode())]})
        await send({"type": "http.response.body", "body": body})


def _json(text: bytes) -> Response:
    return Response(content=text, media_type="application/json")


def app_from_environment():
    """The application of a ``manip serve`` worker process (uvicorn's factory)."""
    return create_app(Settings.from_environment())


# --- the request bodies --------------------------------------------------------------------------

class SceneQuery(BaseModel):
    """A scene, as the CLI's scene options give it."""

    model_config = ConfigDict(extra="forbid")
    object: str = Field(description="object, e.g. box_with_handles")
    orientation: str = Field(description="flat, upright or upside_down")
    support: str = Field(description="floor, table, post or hang")
    receiver: str = Field(description="xylo, human, bin, or a robot that takes it with its own grasp")
    manipulator: str = "nexi"
    human_attentive: str = Field("yes", pattern="^(yes|no)$")
    obstacle: list[str] = Field(default_factory=list, description="boxes in the room's way, as --obstacle takes them")

    def options(self) -> dict[str, Any]:
        return self.model_dump()


class KnowledgeQuery(SceneQuery):
    """A scene asked of the knowledge base as the request changes it: rule packs of kb/packs/,
    and (under ``manip serve --allow-user-rules``) rule files, descriptors and meshes of its own,
    as ``--pack``, ``--rules`` and ``--descriptors`` give them."""

    pack: list[str] = Field(default_factory=list, description="rule packs of kb/packs/, e.g. japan_gifts")
    rules: dict[str, str] = Field(default_factory=dict, description="rule files: name (NAME.lp) -> text")
    descriptors: dict[str, str] = Field(default_factory=dict, description="descriptor files: name (NAME.yaml) -> YAML text")
    meshes: dict[str, str] = Field(default_factory=dict, description="the descriptors' meshes: name -> base64 of the file")

    def options(self) -> dict[str, Any]:
        return self.model_dump(exclude={"rules", "descriptors", "meshes"})

    def files(self) -> RequestFiles:
        try:
            return RequestFiles.from_request(self.rules, self.descriptors, self.meshes)
        except KBError as error:
            raise ServiceError(400, str(error)) from None


class PlanQuery(KnowledgeQuery):
    """``manip plan`` of one scene."""

    top: int | None = Field(None, ge=1)
    detail: bool = False
    no_rank: bool = False


class ExplainQuery(KnowledgeQuery):
    """``manip explain`` of one scene: every rejection, or one step or value, or one strategy."""

    step: int | None = Field(None, ge=1, le=8)
    value: str | None = None
    strategy: str | None = Field(None, description="its 8 step values (wording or term) separated by '|'")
    full: bool = False


class SimcheckQuery(SceneQuery):
    """``manip simcheck`` of one strategy of a scene: the rank-R one, or 8 step values."""

    strategy: int = Field(1, ge=1)
    steps: str | None = Field(None, description="its 8 step values (wording or term) separated by '|'")
    noisy: bool = False
    seed: int = 0


class FeedbackReport(SceneQuery):
    """What the observer saw when the rank-R strategy was executed (``manip feedback``)."""

    rank: int = Field(1, ge=1)
    outcome: str = Field(pattern="^(success|sensor-error|poor-strategy)$")


class NavigateQuery(SceneQuery):
    """``manip navigate``: the route to the object, then to the receiver."""

    approach_object: str | None = Field(None, pattern="^(front|side|any)$")
    approach_receiver: str | None = Field(None, pattern="^(front|any)$")
