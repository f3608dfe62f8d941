"""A knowledge base on disk: where its files are, and loading them into facts.

A knowledge base is a folder (``kb/`` of this repository by default) holding
``parameters.yaml``, YAML descriptors under ``descriptors/`` and ``observations/``, how
explanations present it (``explain/presentation.yaml``, optional), and
logic programs (``rules.lp`` and every other ``*.lp`` file below it). Users add more with
``extra_descriptors`` and ``extra_rules`` (the CLI's ``--descriptors`` and ``--rules``).
"""

from __future__ import annotations

import functools
import os
import re
from dataclasses import dataclass, field
from pathlib import Path

from . import facts as F
from .descriptors import Descriptors, load_descriptors, read_yaml
from .errors import KBError
from .presentation import Presentation, load_presentation
from .schema import SCHEMAS, Validator

def _shipped_kb() -> Path:
    """The knowledge base shipped with the project: kb/ beside the package in a source checkout,
    else the installed package's data (``manip_kb``, pyproject.toml)."""
    beside = Path(__file__).resolve().parents[1] / "kb"
    if (beside / "rules.lp").is_file():
        return beside
    from importlib.util import find_spec

    spec = find_spec("manip_kb")  # a folder of data, so a namespace package: its one location
    locations = list(spec.submodule_search_locations or []) if spec else []
    return Path(locations[0]) if locations else beside  # neither: load_kb says there is no such folder


#: The knowledge base shipped with the project.
DEFAULT_KB = _shipped_kb()

#: ``%@ label: text`` annotates the rule below it with its source label.
LABEL_LINE = re.compile(r"^\s*%@\s*(?P<label>[a-z][A-Za-z0-9_(),\s]*?)\s*:\s*(?P<text>.*)$")


@dataclass(frozen=True)
class Label:
    """Where a labelled rule lives and what it says."""

    label: str
    path: Path
    line: int
    text: str
    rule_lines: tuple[int, ...] = ()  # first lines of every rule the annotation covers

    def location(self) -> str:
        """``file:line`` of the rule, relative to the working directory when possible."""
        return f"{display_path(self.path)}:{self.line}"


@dataclass
class KnowledgeBase:
    """The loaded descriptors, parameters, rule files and computed geometry of a KB."""

    root: Path
    parameters: dict
    descriptors: Descriptors
    rule_files: list[Path]
    metrics: dict[str, dict] = field(default_factory=dict)
    support_tops: dict[str, dict] = field(default_factory=dict)
    labels: dict[str, Label] = field(default_factory=dict)
    presentation: Presentation = field(default_factory=Presentation)  # how explanations show it
    blocks: list = field(default_factory=list)  # boxes in the room's way besides its descriptor's (--obstacle)
    cache_dir: Path | None = None  # where its geometry is cached (None: the default folder)
    _digest: str | None = field(default=None, repr=False, compare=False)

    def content_digest(self) -> str:
        """A digest of the folder's YAML files and the rule files, by place and content (a copy
        elsewhere is the same knowledge), read once: the knowledge base as this process has it."""
        if self._digest is None:
            import hashlib

            root = self.root.resolve()
            files = sorted(root.rglob("*.yaml"), key=str) + [Path(p).resolve() for p in self.rule_files]
            digest = hashlib.sha256()
            for path in files:
                digest.update(str(path.relative_to(root) if root in path.parents else path.name).encode())
                digest.update(path.read_bytes())
            self._digest = digest.hexdigest()
        return self._digest

    def facts(self) -> list[F.Fact]:
        """Every input fact: descriptors, observations, parameters and geometry."""
        result = self.world_facts()
        for entry in self.descriptors.objects:
            result.extend(self.object_facts(entry.name))
        return result

    def world_facts(self) -> list[F.Fact]:
        """The facts about everything but the objects: agents, supports, observations, parameters."""
        result = list(F.world_facts(self.descriptors))
        result.extend(F.parameter_facts(self.parameters["reasoning"]))
        for name, top in self.support_tops.items():
            result.extend(F.support_geometry_facts(name, top))
        if len(self.descriptors.rooms) == 1:  # scenes name no room: with several, which one is the scene's is the route's
            from .geometry_cache import cached_blocked_approaches

            result.extend(F.navigation_facts(cached_blocked_approaches(self)))
        return result

    def object_facts(self, name: str) -> list[F.Fact]:
        """What one object's descriptor says and its geometry."""
        entry = self.descriptors.by_name(name)
        try:
            return [*F.object_facts(entry), *F.geometry_facts(self.metrics[name])]
        except KBError as error:
            raise KBError(f"{entry.path}: {error}") from None

    def user_rule_files(self) -> list[Path]:
        """The rule files loaded from outside the knowledge-base folder (``--rules``, packs)."""
        root = self.root.resolve()
        return [p for p in self.rule_files if root not in p.resolve().parents]

    def label(self, term: str) -> Label | None:
        """The annotation of a rule label such as ``constraint(4)``, if one exists."""
        return self.labels.get(term.replace(" ", ""))


def load_kb(
    root: Path | None = None,
    extra_descriptors: list[Path] = (),
    extra_rules: list[Path] = (),
    cache_dir: Path | None = None,
    progress=None,
    map_jobs=None,
) -> KnowledgeBase:
    """Load a knowledge base: validate its YAML, list its rule files, compute its geometry.

    ``progress`` (a callable taking a message) is told when geometry is being computed
    rather than read from the cache. ``map_jobs(function, jobs)`` (results in job order), when
    given, computes the objects' geometry, e.g. on a cluster's workers
    (``sim_check.workers.Pool.map``); the cache then holds it for everyone.
    """
    root = kb_root(root)
    if not root.is_dir():
        raise KBError(f"{root}: no such knowledge-base folder")
    parameters = load_parameters(root / "parameters.yaml")
    yaml_files = sorted((root / "descriptors").rglob("*.yaml")) + sorted((root / "observations").rglob("*.yaml"))
    descriptors = load_descriptors(yaml_files + [Path(p) for p in extra_descriptors])
    rule_files = _rule_files(root) + [Path(p) for p in extra_rules]
    kb = KnowledgeBase(root, parameters, descriptors, rule_files, cache_dir=cache_dir)
    kb.labels = read_labels(rule_files)
    kb.presentation = load_presentation(root)
    _compute_geometry(kb, cache_dir, progress, map_jobs)
    return kb


def kb_root(root: Path | None = None) -> Path:
    """The knowledge-base folder: ``root``, else ``$MANIP_KB``, else the shipped kb/."""
    return Path(root or os.environ.get("MANIP_KB") or DEFAULT_KB)


def load_parameters(path: Path) -> dict:
    """Read and validate ``parameters.yaml``."""
    data = read_yaml(path)
    Validator(path, "parameters").check_mapping(data, SCHEMAS["parameters"])
    return data


#: Rule packs live here and are loaded only when asked for (``--pack NAME``).
PACKS = "packs"


def _rule_files(root: Path) -> list[Path]:
    main = root / "rules.lp"
    others = sorted(p for p in root.rglob("*.lp") if p != main and PACKS not in p.relative_to(root).parts)
    return ([main] if main.is_file() else []) + others


def pack_file(root: Path | None, name: str) -> Path:
    """The rule file of a pack under ``kb/packs/``."""
    root = kb_root(root)
    path = root / PACKS / f"{name}.lp"
    if not path.is_file():
        known = sorted(p.stem for p in (root / PACKS).glob("*.lp"))
        raise KBError(f"unknown rule pack {name!r} (known: {', '.join(known) or 'none'})")
    return path


def read_labels(files: list[Path]) -> dict[str, Label]:
    """Index the ``%@ label: text`` annotations of some rule files by label."""
    labels: dict[str, Label] = {}
    for path in files:
        try:
            lines = path.read_text(encoding="utf-8").splitlines()
        except (OSError, UnicodeDecodeError):
            continue  # the solver reports unreadable files with their location
        for number, line in enumerate(lines, start=1):
            match = LABEL_LINE.match(line)
            if match:
                label = match["label"].replace(" ", "")
                covered = _covered_rules(lines, number)
                first = covered[0] if covered else number
                labels.setdefault(label, Label(label, path, first, match["text"].strip(), covered))
    return labels


def _covered_rules(lines: list[str], number: int) -> tuple[int, ...]:
    """The first lines of the rules an annotation on line ``number`` covers: every rule after it
    up to a blank line or the next annotation (comment lines in between are skipped)."""
    starts, in_rule = [], False
    for index in range(number, len(lines)):
        stripped = lines[index].strip()
        if not stripped or LABEL_LINE.match(lines[index]):
            if starts or not stripped and index > number:
                break
            continue
        if stripped.startswith("%"):
            continue
        if not in_rule:
            starts.append(index + 1)
        code = stripped.split("%", 1)[0].rstrip()
        in_rule = not code.endswith(".")
    return tuple(starts)


def _compute_geometry(kb: KnowledgeBase, cache_dir: Path | None, progress, map_jobs=None) -> None:
    from .geometry_cache import cached_support_top, default_cache_dir

    geometry = kb.parameters["geometry"]
    reasoning = kb.parameters["reasoning"]
    entries = [entry for entry in kb.descriptors.supports if entry.get("type") == "surface"]
    surfaces = [entry.resolved() for entry in entries]
    for entry, support in zip(entries, surfaces):
        try:
            kb.support_tops[support["name"]] = cached_support_top(support, geometry, cache_dir=cache_dir)
        except KBError:
            raise
        except Exception as error:  # a mesh trimesh cannot read, an open one, a top with no area, ...
            raise KBError(f"{entry.path}: support '{entry.name}', field 'parts': cannot compute its top: "
                          f"{type(error).__name__}: {error}") from None
    objects = kb.descriptors.objects
    if map_jobs is None:
        on_compute = (lambda name: progress(f"computing the geometry of {name}")) if progress else None
        jobs = [(entry, surfaces, geometry, reasoning, cache_dir) for entry in objects]
        # what another process sharing the cache is computing is left to it, and read after
        metrics = [object_geometry(job, on_compute, skip_busy=True) for job in jobs]
        metrics = [m if m is not None else object_geometry(job, on_compute) for m, job in zip(metrics, jobs)]
    else:  # the workers share this cache folder, named in full (they may not share the environment)
        root = (Path(cache_dir) if cache_dir is not None else default_cache_dir()).resolve()
        metrics = map_jobs(object_geometry, [(entry, surfaces, geometry, reasoning, root) for entry in objects])
    kb.metrics.update((entry.name, m) for entry, m in zip(objects, metrics))


def object_geometry(job: tuple, on_compute=None, skip_busy: bool = False) -> dict | None:
    """One object's geometric metrics, from the cache or computed (and cached); an object whose
    geometry cannot be computed is bad input naming its file and entry. With ``skip_busy``, None
    while another process computes it."""
    from .geometry_cache import cached_object_metrics

    entry, surfaces, geometry, reasoning, cache_dir = job
    try:
        return cached_object_metrics(entry.resolved(), surfaces, geometry, reasoning, cache_dir=cache_dir,
                                     on_compute=on_compute, skip_busy=skip_busy)
    except KBError:
        raise
    except Exception as error:  # a mesh trimesh cannot read, a shape with no volume, ...
        raise KBError(f"{entry.path}: object '{entry.name}', field 'parts': cannot compute its geometry: "
                      f"{type(error).__name__}: {error}") from None


#: Paths in what a command prints: absolute (its ``--json``), else relative to the working
#: directory where they lie below it (text for people). :func:`absolute_paths` switches.
_ABSOLUTE_PATHS = False


def absolute_paths(on: bool) -> None:
    """Write every path :func:`display_path` gives absolute (``--json``), or back to relative."""
    global _ABSOLUTE_PATHS
    _ABSOLUTE_PATHS = on


def display_path(path) -> str:
    """A path as a command shows it: absolute under ``--json`` (the same from every folder),
    else relative to the working directory when it lies below it."""
    resolved = _resolved(str(path)) if os.path.isabs(path) else Path(path).resolve()
    if _ABSOLUTE_PATHS:
        return str(resolved)
    try:
        return str(resolved.relative_to(Path.cwd()))
    except ValueError:
        return str(path)


@functools.lru_cache(maxsize=4096)
def _resolved(path: str) -> Path:
    """An absolute path resolved (links followed) once: explanations show the same files often."""
    return Path(path).resolve()


def stderr_progress(message: str) -> None:
    """Progress messages go to standard error, so standard output stays parseable (none with ``--quiet``)."""
    from .progress import notice

    notice(f"{message} ...")
