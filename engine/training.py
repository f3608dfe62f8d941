"""The shipped training dataset (section 4.10.1, issue 4): every maneuver of the repertoire
tried on each Appendix A scene, three trials, labelled S = 0, 1 or 2.

The labels are knowledge: labelled rules in ``kb/training/labels.lp`` derive them from the
scene's criteria and geometry, each with the narrative it rests on (Figure 4-20 for the box).
:func:`author_trials` applies them; ``manip trials author`` writes the result to
``kb/training/appendix_a_trials.csv``, the file a new catalogue is seeded with.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import yaml

from .answers import read_training_labels
from .catalogue import derive_catalogue
from .descriptors import read_yaml
from .errors import KBError
from .reasoner import Reasoner
from .trials import UNTRIED, Trial, TrialStore, read_csv, replace_text, write_csv_file

#: Trials per scene and value (section 4.10: "each object combination three times").
TRIALS_PER_SET = 3
#: When the labels were authored: the dataset's trials carry it as their time.
AUTHORED = "2026-12-12T00:00:00+00:00"
DATASET = Path("training") / "appendix_a_trials.csv"
#: The shipped self-exploration (``manip train --sim --ship``): its trials and where they came from.
SIMULATED = Path("training") / "simulated_trials.csv"
SIMULATED_MANIFEST = Path("training") / "simulated_trials.yaml"
PHYSICS = Path("sim") / "physics.yaml"


def dataset_path(kb_root: Path) -> Path:
    """The shipped training dataset of a knowledge base."""
    return Path(kb_root) / DATASET


def author_trials(reasoner: Reasoner) -> list[Trial]:
    """The training trials the label rules give for every Appendix A scene, in catalogue order."""
    catalogue = derive_catalogue(reasoner, "training")
    trials = []
    for entry in catalogue.scenes:
        scene = entry.scene
        for training in read_training_labels(reasoner.solve(scene.scope())):
            if not training.authored:
                continue  # unauthored: a restated rejection or a fitted threshold; physics tries the value
            step, score, label = training.step, training.score, training.label
            steps = [UNTRIED] * 8
            steps[step - 1] = str(training.value)
            for number in range(1, TRIALS_PER_SET + 1):
                trials.append(Trial(scene, tuple(steps),
                                    "score", "training", score=score, time=AUTHORED,
                                    note=f"{label}; Appendix A scene {entry.id}; trial {number} of {TRIALS_PER_SET}"))
    return trials


def authored_trials_shipped(kb_root: Path) -> list[Trial]:
    """The shipped authored training dataset (the label rules' trials)."""
    dataset = dataset_path(kb_root)
    if not dataset.exists():
        raise KBError(f"{dataset}: the training dataset is missing (manip trials author writes it)")
    return read_csv(dataset)


def physics_digest(kb_root: Path) -> str:
    """The SHA-256 of the physics parameters (kb/sim/physics.yaml) simulated trials come from."""
    return hashlib.sha256((Path(kb_root) / PHYSICS).read_bytes()).hexdigest()


def simulated_manifest(kb_root: Path) -> dict | None:
    """Where the shipped simulated trials came from (seed, physics digest, counts), or None
    when the knowledge base ships none."""
    path = Path(kb_root) / SIMULATED_MANIFEST
    return read_yaml(path) if path.exists() else None


def simulated_trials_shipped(kb_root: Path) -> list[Trial]:
    """The shipped simulated trials (none when the knowledge base ships none)."""
    path = Path(kb_root) / SIMULATED
    return read_csv(path) if path.exists() else []


def ship_simulated_trials(kb_root: Path, trials: list[Trial], seed: int, workers: int, counts: dict) -> Path:
    """Write simulated trials as the knowledge base's shipped self-exploration, with the seed
    and the digest of the physics parameters they came from (each file replaced whole)."""
    root = Path(kb_root)
    write_csv_file(root / SIMULATED, trials)
    manifest = {"kind": "simulated_trials", "command": f"manip train --sim --ship --seed {seed}", "seed": seed,
                "physics": f"kb/{PHYSICS}", "physics_sha256": physics_digest(root), "trials": len(trials),
                "workers": workers, **counts}
    replace_text(root / SIMULATED_MANIFEST,
                 "# Written by `manip train --sim --ship`: where kb/training/simulated_trials.csv came from.\n"
                 "# tests/test_ranking.py fails when kb/sim/physics.yaml no longer has this digest.\n"
                 + yaml.safe_dump(manifest, sort_keys=False))
    return root / SIMULATED


def shipped_trials(kb_root: Path) -> list[Trial]:
    """What a new catalogue starts with: the authored training dataset and the shipped
    simulated trials."""
    return authored_trials_shipped(kb_root) + simulated_trials_shipped(kb_root)


def authored_tables(reasoner: Reasoner) -> dict:
    """The networks' success tables learned from the authored training dataset alone (what the
    self-exploration orders a scene's strategies by: the same whatever the catalogue holds)."""
    import tempfile

    from .ranking import network_tables

    with tempfile.TemporaryDirectory() as folder:
        store = TrialStore(Path(folder) / "authored.sqlite3", seed=lambda: authored_trials_shipped(reasoner.kb.root))
        try:
            return network_tables(reasoner, store)
        finally:
            store.close()


def open_catalogue(kb_root: Path, path: Path | None = None) -> TrialStore:
    """The trial catalogue; a new one is seeded with the shipped training dataset, in the
    same transaction that creates it (first use)."""
    return TrialStore(path, seed=lambda: shipped_trials(kb_root))
