"""What the ``manip`` commands share: reasons as text and JSON, tables, the scene options,
the trial catalogue of ``--db``."""

from __future__ import annotations

from ..answers import Reason
from ..errors import KBError
from ..kb import kb_root
from ..progress import notice
from ..reasoner import Reasoner
from ..scenes import Scene
from ..strategies import resolve_scene
from ..training import open_catalogue
from ..trials import TrialStore


def reason_record(reasoner: Reasoner, reason: Reason) -> dict:
    """A reason as JSON: its label, the rule's text and location, and the triggering facts."""
    label = reasoner.kb.label(reason.label)
    return {
        "label": reason.label,
        "text": label.text if label else None,
        "location": label.location() if label else None,
        "detail": [str(d) for d in reason.detail],
    }


def reason_text(reasoner: Reasoner, reason: Reason) -> str:
    """A reason in one line: ``label (file:line): facts``."""
    label = reasoner.kb.label(reason.label)
    where = f" ({label.location()})" if label else ""
    return f"{reason.label}{where}: {reasoner.kb.presentation.detail_words(reason.detail)}"


def table(records: list[dict], columns: list[str]) -> str:
    widths = {c: max([len(c)] + [len(str(r.get(c, ""))) for r in records]) for c in columns}
    rows = ["  ".join(c.ljust(widths[c]) for c in columns)]
    rows += ["  ".join(str(r.get(c, "")).ljust(widths[c]) for c in columns) for r in records]
    return "\n".join(row.rstrip() for row in rows)


def workers_from_args(args, loader, count: int):
    """Where a command's simulations run: ``--workers N`` (``count``) local processes, or the
    Dask cluster of ``--cluster``; ``loader`` says how each worker loads the knowledge base."""
    from sim_check.workers import Workers

    if count < 1:
        raise KBError(f"--workers must be at least 1, got {count}")
    workers = Workers(count, loader, args.cluster)
    if workers.processes < count:  # a local cluster runs one process per core at most
        notice(f"--workers {count}: this machine has {workers.processes} cores, so {workers.processes} worker processes run")
    return workers


def scene_from_args(reasoner: Reasoner, args) -> Scene:
    missing = [f"--{key}" for key in ("object", "orientation", "support", "receiver") if not getattr(args, key)]
    if missing:
        raise KBError(f"a scene needs {', '.join(missing)} (or use --all)")
    return resolve_scene(reasoner, args.object, args.orientation, args.support, args.receiver,
                         args.manipulator, args.human_attentive == "yes")


def impossible_summary(plan) -> tuple[int | None, list[str]]:
    """The first impossible step and its decisive labels: those that reject every value of the
    step (reach rejects every grasp), or else every label that rejects one."""
    step = plan.impossible_steps[0] if plan.impossible_steps else None
    if step is None:
        return None, []
    here = [r for r in plan.rejections if r.step == step]
    values = {str(r.value) for r in here}
    decisive = sorted(label for label in {r.reason.label for r in here}
                      if {str(r.value) for r in here if r.reason.label == label} == values)
    return step, decisive or sorted({r.reason.label for r in here})


def open_store(args, reasoner: Reasoner | None = None) -> TrialStore:
    """The trial catalogue of ``--db`` (seeded with the shipped training data on first use)."""
    return open_catalogue(reasoner.kb.root if reasoner else kb_root(args.kb), args.db)


def chosen_scenes(reasoner: Reasoner, set_name: str, random: int | None, seed: int, scenes: str | None,
                  default_random: int | None = None) -> list:
    """The catalogue entries a command runs on: ``--random N`` drawn with ``--seed``, else the
    ``--scenes`` ids, else ``default_random`` drawn, else every scene of the set — the one
    meaning of ``--scenes`` (catalogue ids) in every command."""
    from ..catalogue import derive_catalogue, draw

    if random is not None and scenes:
        raise KBError("give --random N or --scenes IDS, not both")
    catalogue = derive_catalogue(reasoner, set_name)
    if random is not None or (not scenes and default_random is not None):
        return draw(catalogue, random if random is not None else default_random, seed)
    ids = scene_ids(scenes)
    entries = [e for e in catalogue.scenes if ids is None or e.id in ids]
    if not entries:
        raise KBError(f"--scenes {scenes}: no {set_name} scene has these ids")
    return entries


def scene_ids(text: str | None) -> set[int] | None:
    """``--scenes 4,10,31`` as a set of ids (None: every scene)."""
    if not text:
        return None
    try:
        return {int(part) for part in text.split(",")}
    except ValueError:
        raise KBError(f"--scenes must be catalogue ids separated by commas, e.g. 4,10,31, got {text!r}") from None
