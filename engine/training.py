"""The shipped training dataset (section 4.10.1, issue 4): every maneuver of the repertoire
tried on each Appendix A scene, three trials, labelled S = 0, 1 or 2.

The labels are knowledge: labelled rules in ``kb/training/labels.lp`` derive them from the
scene's criteria and geometry, each with the narrative it rests on (Figure 4-20 for the box).
:func:`author_trials` applies them; ``manip trials author`` writes the result to
``kb/training/appendix_a_trials.csv``, the file a new catalogue is seeded with.
"""

from __future__ import annotations

from pathlib import Path

from .answers import read_training_labels
from .catalogue import derive_catalogue
from .errors import KBError
from .reasoner import Reasoner
from .trials import UNTRIED, Trial, TrialStore, read_csv

#: Trials per scene and value (section 4.10: "each object combination three times").
TRIALS_PER_SET = 3
#: When the labels were authored: the dataset's trials carry it as their time.
AUTHORED = "2026-12-12T00:00:00+00:00"
DATASET = Path("training") / "appendix_a_trials.csv"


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
            step, score, label = training.step, training.score, training.label
            steps = [UNTRIED] * 8
            steps[step - 1] = str(training.value)
            for number in range(1, TRIALS_PER_SET + 1):
                trials.append(Trial(scene, tuple(steps),
                                    "score", "training", score=score, time=AUTHORED,
                                    note=f"{label}; Appendix A scene {entry.id}; trial {number} of {TRIALS_PER_SET}"))
    return trials


def shipped_trials(kb_root: Path) -> list[Trial]:
    """The shipped training dataset's trials: what a new catalogue starts with."""
    dataset = dataset_path(kb_root)
    if not dataset.exists():
        raise KBError(f"{dataset}: the training dataset is missing (manip trials author writes it)")
    return read_csv(dataset)


def open_catalogue(kb_root: Path, path: Path | None = None) -> TrialStore:
    """The trial catalogue; a new one is seeded with the shipped training dataset, in the
    same transaction that creates it (first use)."""
    return TrialStore(path, seed=lambda: shipped_trials(kb_root))
