"""The scene catalogue (section 5.2): derived scenes in the thesis's order, drops with reasons,
and seeded random draws as the thesis's experimenter made them (section 5.1.2)."""

from __future__ import annotations

import random
from dataclasses import dataclass

from .answers import Reason, read_catalogue
from .errors import KBError
from .reasoner import Reasoner
from .scenes import Scene


@dataclass(frozen=True)
class CatalogueEntry:
    """A kept scene with its number in the catalogue (1-based)."""

    id: int
    scene: Scene


@dataclass
class Catalogue:
    """A scene set's raw combinations, kept scenes and dropped ones with their reasons."""

    set: str
    factor: str
    raw: list[Scene]
    scenes: list[CatalogueEntry]
    dropped: list[tuple[Scene, list[Reason]]]


def scene_sets(reasoner: Reasoner) -> list[str]:
    """The names of the scene sets the knowledge base's objects belong to."""
    return sorted({entry.get("set") for entry in reasoner.kb.descriptors.objects})


def derive_catalogue(reasoner: Reasoner, set_name: str) -> Catalogue:
    """Derive one scene set's catalogue from the knowledge base."""
    known = scene_sets(reasoner)
    if set_name not in known:
        raise KBError(f"unknown scene set {set_name!r} (known: {', '.join(known)})")
    answer = reasoner.solve(shown_only=True)
    raw, kept, reasons, factors = read_catalogue(answer)
    factor = factors.get(set_name, "receiver")
    order = _ordering(reasoner)
    raw_scenes = sorted(raw[set_name], key=order)
    kept_scenes = sorted(kept[set_name], key=order)
    dropped = [(scene, reasons[(set_name, scene)]) for scene in raw_scenes if (set_name, scene) in reasons]
    return Catalogue(
        set_name, factor, raw_scenes, [CatalogueEntry(i, s) for i, s in enumerate(kept_scenes, start=1)], dropped
    )


def draw(catalogue: Catalogue, count: int, seed: int) -> list[CatalogueEntry]:
    """Draw ``count`` distinct scenes at random with a seed, in the order drawn."""
    if count < 1 or count > len(catalogue.scenes):
        raise KBError(f"--random must be between 1 and {len(catalogue.scenes)} for the {catalogue.set} set, got {count}")
    return random.Random(seed).sample(catalogue.scenes, count)


def _ordering(reasoner: Reasoner):
    """Sort key of the thesis's tables: object, support, orientation, then receiver/approach
    (alphabetical, or in the object's ``catalogue_approach_order`` for its orientation)."""
    kb = reasoner.kb
    objects = {e.name: (e.get("catalogue_order", 10**6), e.name) for e in kb.descriptors.objects}
    factor_orders = {(e.name, orientation): order for e in kb.descriptors.objects
                     for orientation, order in (e.get("catalogue_approach_order") or {}).items()}
    supports = {e.name: (e.get("catalogue_order", 10**6), e.name) for e in kb.descriptors.supports}
    orientations = {name: index for index, name in enumerate(kb.parameters["geometry"]["default_orientations"])}

    def key(scene: Scene):
        return (
            objects.get(scene.object, (10**6, scene.object)),
            supports.get(scene.support, (10**6, scene.support)),
            orientations.get(scene.orientation, len(orientations)),
            scene.orientation,
            _listed(factor_orders.get((scene.object, scene.orientation), ()), scene.factor),
        )

    return key


def _listed(order, factor: str) -> tuple[int, str]:
    """A factor's place in a listed order (after the listed ones, alphabetically, if not in it)."""
    return (order.index(factor), factor) if factor in order else (len(order), factor)


def display_support(reasoner: Reasoner, support: str) -> str:
    """The support as the thesis's tables spell it: either hanging support is ``hang``."""
    entry = reasoner.kb.descriptors.by_name(support)
    return "hang" if entry is not None and entry.get("type") == "hanging" else support


def scene_record(reasoner: Reasoner, catalogue: Catalogue, entry: CatalogueEntry) -> dict:
    """The JSON record of a scene, keys spelt as in the thesis's reference tables."""
    scene = entry.scene
    return {
        "id": entry.id,
        "object": scene.object,
        "support": display_support(reasoner, scene.support),
        "orientation": scene.orientation,
        catalogue.factor: scene.factor,
        "support_name": scene.support,
    }
