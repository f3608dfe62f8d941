"""On-disk cache of engine.geometry.object_metrics results.

This module is on the command line's fast path, so it imports neither trimesh, numpy nor
scipy: it hashes the inputs and returns the stored JSON when there is one, and only on a
miss imports engine.geometry to compute the metrics.

The key is the SHA-256 of the canonical JSON (sorted keys) of every input — the object
descriptor, the support descriptors, the ``geometry`` parameters, the two ``reasoning``
parameters the geometry reads (GEOMETRY_REASONING) and the GEOMETRY_VERSION below; a part
read from a mesh file enters it as the file's suffix (which tells the loader its format) and
a hash of its bytes, not its path, so a copied or moved knowledge base finds its entries.
Files live in ``<cache dir>/geometry/<key>.json``; a process computing one holds
``<key>.lock``, so that processes sharing the cache compute each entry once.  Support top
regions (height, area, polygon) are cached the same way by cached_support_top, and the room's
blocked approaches by cached_blocked_approaches (keyed by the room's inputs and
engine/navigation.py's bytes).
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import tempfile
from pathlib import Path
from typing import Callable, Iterator

try:
    import fcntl
except ImportError:   # not on this system: the cache is shared without locks
    fcntl = None

GEOMETRY_VERSION = "10"   # bump when the computation in engine/geometry.py changes

_CACHE_SUBDIR = "geometry"

#: The ``reasoning`` parameters engine/geometry.py reads (rule 28's tolerances): only these
#: reach the computation and its key, so a threshold of the rules alone (``min_press_height``)
#: leaves the geometry cached; a read of any other is a KeyError, never a stale entry.
GEOMETRY_REASONING = ("stability_tolerance", "roll_tolerance")


def default_cache_dir() -> Path:
    """$MANIP_CACHE_DIR, else $XDG_CACHE_HOME/manip, else ~/.cache/manip."""
    explicit = os.environ.get("MANIP_CACHE_DIR")
    if explicit:
        return Path(explicit)
    xdg = os.environ.get("XDG_CACHE_HOME")
    if xdg:
        return Path(xdg) / "manip"
    return Path.home() / ".cache" / "manip"


def _file_digest(path: str) -> str:
    """SHA-256 of a file's bytes (or a marker if it cannot be read)."""
    digest = hashlib.sha256()
    try:
        with open(path, "rb") as handle:
            for block in iter(lambda: handle.read(1 << 20), b""):
                digest.update(block)
    except OSError as error:
        return f"unreadable:{type(error).__name__}"
    return digest.hexdigest()


def _located_by_content(descriptor: dict) -> dict:
    """The descriptor with each mesh part's ``path`` replaced by what the computation reads
    of it: the file's suffix and the hash of its bytes."""
    parts = descriptor.get("parts")
    if not isinstance(parts, list):
        return descriptor
    located = []
    for part in parts:
        if isinstance(part, dict) and part.get("shape") == "mesh" and "path" in part:
            path = str(part["path"])
            part = {**part, "path": {"suffix": Path(path).suffix.lower(), "sha256": _file_digest(path)}}
        located.append(part)
    return {**descriptor, "parts": located}


def _read_by_geometry(reasoning: dict) -> dict:
    """The reasoning parameters the geometry reads (GEOMETRY_REASONING)."""
    return {key: reasoning[key] for key in GEOMETRY_REASONING}


def _digest(payload: dict) -> str:
    """SHA-256 hex digest of the payload's canonical JSON (sorted keys)."""
    text = json.dumps(payload, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def cache_key(descriptor: dict, supports: list[dict], params: dict, reasoning: dict) -> str:
    """SHA-256 hex digest identifying one object_metrics computation."""
    return _digest({
        "version": GEOMETRY_VERSION,
        "descriptor": _located_by_content(descriptor),
        "supports": [_located_by_content(support) for support in supports],
        "params": params,
        "reasoning": _read_by_geometry(reasoning),
    })


def support_top_key(support: dict, params: dict) -> str:
    """SHA-256 hex digest identifying one support_top computation."""
    return _digest({
        "version": GEOMETRY_VERSION,
        "kind": "support_top",
        "support": _located_by_content(support),
        "params": params,
    })


def _read(path: Path, field: str, name: str) -> dict | None:
    """The cached JSON object at ``path``, or None if missing, unreadable or if its
    ``field`` is not ``name``."""
    try:
        with open(path, encoding="utf-8") as handle:
            data = json.load(handle)
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get(field) != name:
        return None
    return data


def _write_atomically(path: Path, data: dict) -> None:
    """Write JSON to a temporary file in the same folder, then rename it over ``path``."""
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "w", encoding="utf-8") as stream:
            json.dump(data, stream, sort_keys=True)
        os.replace(temporary, path)
    except BaseException:
        try:
            os.unlink(temporary)
        except OSError:
            pass
        raise


@contextlib.contextmanager
def _computing(path: Path, wait: bool) -> Iterator[bool]:
    """Hold the entry's lock file while it is computed, so that two processes sharing the
    cache do not compute one entry twice: True once held; False, without waiting, if another
    process holds it and ``wait`` is false. A cache folder that cannot hold a lock file (read
    only, no ``fcntl`` on this system, a file system without locks) is not locked: True."""
    lock = path.with_suffix(".lock")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        handle = open(lock, "a")
    except OSError:
        yield True
        return
    with handle:
        if fcntl is not None:
            try:
                fcntl.flock(handle, fcntl.LOCK_EX | (0 if wait else fcntl.LOCK_NB))
            except BlockingIOError:
                yield False
                return
            except OSError:
                pass   # a file system without locks (some network ones): computed unlocked
        try:
            yield True
        finally:
            try:
                os.unlink(lock)   # one who waited on it reads the entry written meanwhile
            except OSError:
                pass


def _cached(path: Path, kind: str, name: str, compute: Callable[[], dict],
            skip_busy: bool = False) -> dict | None:
    """The JSON at ``path`` if it is a valid cache entry, else ``compute()`` stored there; None
    if ``skip_busy`` and another process is computing it right now."""
    cached = _read(path, kind, name)
    if cached is not None:
        return cached
    with _computing(path, wait=not skip_busy) as held:
        if not held:
            return None
        cached = _read(path, kind, name)   # written while this process waited for the lock
        if cached is not None:
            return cached
        result = compute()
        try:
            _write_atomically(path, result)
        except OSError:
            pass  # a cache that cannot be written is skipped
        return result


def cached_object_metrics(descriptor: dict, supports: list[dict], params: dict, reasoning: dict,
                          cache_dir: Path | None = None,
                          on_compute: Callable[[str], None] | None = None,
                          skip_busy: bool = False) -> dict | None:
    """object_metrics(descriptor, supports, params, reasoning), cached on disk: of
    ``reasoning``, only the GEOMETRY_REASONING parameters are passed on and keyed.

    ``on_compute(name)`` is called just before a metrics computation (on a cache miss).  A
    corrupt cache file is ignored and overwritten; a cache that cannot be written is skipped.
    An entry another process is computing is waited for, or with ``skip_busy`` left to it:
    None.
    """
    name = descriptor.get("name")
    reasoning = _read_by_geometry(reasoning)
    root = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    path = root / _CACHE_SUBDIR / f"{cache_key(descriptor, supports, params, reasoning)}.json"

    def compute() -> dict:
        if on_compute is not None:
            on_compute(name)
        from engine.geometry import object_metrics   # heavy imports only on a miss

        return object_metrics(descriptor, supports, params, reasoning)

    return _cached(path, "object", name, compute, skip_busy)


def cached_support_top(support: dict, params: dict, cache_dir: Path | None = None) -> dict | None:
    """support_top(support, params) (height, area, polygon, centroid), cached on disk.

    Hanging supports have no top region: None, without touching the cache.
    """
    if support.get("type") != "surface":
        return None
    root = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    path = root / _CACHE_SUBDIR / f"{support_top_key(support, params)}.json"

    def compute() -> dict:
        from engine.geometry import support_top   # heavy imports only on a miss

        return support_top(support, params)

    return _cached(path, "support", support.get("name"), compute)


#: The module whose code computes the blocked approaches: its bytes are part of their key.
_NAVIGATION_CODE = Path(__file__).with_name("navigation.py")


def cached_blocked_approaches(kb, cache_dir: Path | None = None) -> list[tuple[str, str, str, tuple[str, ...]]]:
    """engine.navigation.blocked_approaches of a knowledge base's only room, cached on disk (in
    ``cache_dir``, else the knowledge base's own cache folder).

    The key is everything the room is built from — its descriptor, the supports' names and
    tops, the agents' descriptors, the extra boxes of ``kb.blocks`` (``--obstacle``) — and
    engine/navigation.py's own bytes, so a change to the code is a miss. A hit skips numpy
    and networkx altogether (they are imported only to compute); a room the navigation code
    refuses is never stored, so it is refused again.
    """
    room = kb.descriptors.rooms[0]
    payload = {
        "kind": "blocked_approaches",
        "code": _file_digest(str(_NAVIGATION_CODE)),
        "room": [room.name, room.data],
        "supports": [entry.name for entry in kb.descriptors.supports],
        "tops": kb.support_tops,
        "agents": [[entry.name, entry.data] for entry in kb.descriptors.agents],
        "blocks": [repr(block) for block in kb.blocks],
    }
    folder = cache_dir if cache_dir is not None else kb.cache_dir
    root = Path(folder) if folder is not None else default_cache_dir()
    path = root / _CACHE_SUBDIR / f"{_digest(payload)}.json"

    def compute() -> dict:
        from engine.navigation import blocked_approaches, load_room   # numpy and networkx: only on a miss

        return {"room": room.name, "blocked": [[target, support, approach, list(blockers)]
                                               for target, support, approach, blockers in blocked_approaches(load_room(kb))]}

    data = _cached(path, "room", room.name, compute)
    return [(target, support, approach, tuple(blockers)) for target, support, approach, blockers in data["blocked"]]
