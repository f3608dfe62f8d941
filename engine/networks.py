"""The eight Bayesian networks (section 4.5): one per strategy step, learned from the trial
catalogue with pgmpy.

The structure is knowledge (``kb/bn/structure.yaml``: edges as data); the scene factors are
derived by the ASP layer (``kb/bn/factors.lp``); the parameters are learned from catalogued
trials with a Bayesian (BDeu) estimator, so combinations no trial has seen keep a non-zero
probability. Networks are written and read as XMLBIF. pgmpy is imported only here, and only
when a network is built: commands that do not rank never import it.
"""

from __future__ import annotations

import warnings

from dataclasses import dataclass
from pathlib import Path

from .descriptors import read_yaml
from .answers import (SCENE_EVIDENCE, Answer, Grasp, parse_step, read_grasp_targets, read_network_domains,
                      read_network_factors)
from .reasoner import Reasoner
from .scenes import Scene
from .interrupts import interrupts_held
from .schema import Field, Validator
from .trials import UNTRIED, Trial

#: Success of a step: S of section 4.10.1 (executions: success counts as 2, failure as 0).
SUCCESS_STATES = ["0", "1", "2"]

_STRUCTURE = {
    "kind": Field("enum", required=True, choices=("networks",)),
    "networks": Field("list", required=True, non_empty=True, item=Field("mapping", schema={
        "step": Field("int", required=True),
        "name": Field("name", required=True),
        "edges": Field("list", required=True, non_empty=True, item=Field("list", item=Field("name"))),
    })),
}


@dataclass(frozen=True)
class NetworkSpec:
    """The structure of one step's network."""

    step: int
    name: str
    edges: tuple[tuple[str, str], ...]

    @property
    def nodes(self) -> list[str]:
        """Every node, in the order the edges name them."""
        return list(dict.fromkeys(node for edge in self.edges for node in edge))


def load_structure(root: Path) -> list[NetworkSpec]:
    """Read and check ``kb/bn/structure.yaml``: one network per step 1-8, `value` and `success`
    in each, edges between named nodes."""
    path = Path(root) / "bn" / "structure.yaml"
    data = read_yaml(path)
    validator = Validator(path, "networks")
    validator.check_mapping(data, _STRUCTURE)
    specs = []
    for index, network in enumerate(data["networks"]):
        where = f"networks[{index}].edges"
        for edge in network["edges"]:
            if len(edge) != 2:
                raise validator.fail(where, f"an edge is [parent, child], got {edge}")
        spec = NetworkSpec(network["step"], network["name"], tuple(tuple(edge) for edge in network["edges"]))
        if not {"value", "success"} <= set(spec.nodes):
            raise validator.fail(where, "a network needs the nodes `value` and `success`")
        specs.append(spec)
    if sorted(s.step for s in specs) != list(range(1, 9)):
        raise validator.fail("networks", f"needs one network per step 1-8, got steps {sorted(s.step for s in specs)}")
    return sorted(specs, key=lambda s: s.step)


def scene_answer(reasoner: Reasoner, scene: Scene) -> Answer:
    """The answer set of a scene's configuration and receiver (a training scene has none),
    holding only what its network evidence and rank texts read (``SCENE_EVIDENCE``). Solved on
    the scene's own scope, so a scene just planned reuses its grounding."""
    return reasoner.solve(scene.scope(), reading=SCENE_EVIDENCE)


def scene_factors(reasoner: Reasoner, scene: Scene, answer: Answer | None = None) -> dict[str, str]:
    """The factors kb/bn/factors.lp derives for a scene (a training scene has no receiver)."""
    answer = answer or scene_answer(reasoner, scene)
    return read_network_factors(answer)


def factor_domains(reasoner: Reasoner) -> dict[str, list[str]]:
    """Every value each factor can take."""
    return read_network_domains(reasoner.solve({}))


def success_of(trial: Trial) -> str | None:
    """A trial's outcome as a success state; None when it says nothing about the strategy
    (a sensor error, section 4.10.4, is the perception's failure)."""
    if trial.outcome == "score":
        return str(trial.score)
    if trial.failure_mode == "sensor_error":
        return None
    return "2" if trial.outcome == "success" else "0"


def grasp_targets(answer: Answer) -> dict[str, str]:
    """The kind of each grasp target of the scene's object (kb/bn/factors.lp): ``part(rope)``
    → ``flexible_member``."""
    return read_grasp_targets(answer)


def step_nodes(step: int, term: str, targets: dict[str, str]) -> dict[str, str]:
    """The network nodes a step value sets: a grasp gives its maneuver as `value` and the kind
    of what it holds as `target`; any other value is its own `value`."""
    value = parse_step(term)
    if step == 3 and isinstance(value, Grasp):
        return {"value": value.maneuver, "target": targets.get(str(value.target), "compact_part")}
    return {"value": term}


def training_rows(reasoner: Reasoner, trials: list[Trial], spec: NetworkSpec,
                  evidence: dict | None = None) -> list[dict[str, str]]:
    """One row per trial that tried the step: its scene's factors, the step's value, success.
    ``evidence`` caches each scene's factors and grasp targets; pass the same dict for the
    eight networks so each scene is solved once."""
    evidence = {} if evidence is None else evidence
    rows = []
    for trial in trials:
        term, success = trial.steps[spec.step - 1], success_of(trial)
        if term == UNTRIED or success is None:
            continue
        key = trial.scene
        if key not in evidence:
            answer = scene_answer(reasoner, key)
            evidence[key] = (scene_factors(reasoner, key, answer=answer), grasp_targets(answer))
        factors, targets = evidence[key]
        row = {node: factors.get(node, "none") for node in spec.nodes}
        row.update(step_nodes(spec.step, term, targets))
        row["success"] = success
        rows.append({node: row[node] for node in spec.nodes})
    return rows


def learn(spec: NetworkSpec, rows: list[dict[str, str]], domains: dict[str, list[str]], values: list[str],
          equivalent_sample_size: float = 5.0):
    """A step's network with parameters learned from ``rows`` (BDeu prior), checked."""
    with warnings.catch_warnings(), interrupts_held():   # Ctrl-C while they are imported: raised after
        warnings.simplefilter("ignore")  # pgmpy announces deprecations on import
        import pandas as pd
        from pgmpy.estimators import BayesianEstimator
        from pgmpy.models import DiscreteBayesianNetwork

    model = DiscreteBayesianNetwork(list(spec.edges))
    states = {node: list(domains[node]) for node in spec.nodes if node in domains}
    states["value"] = sorted(set(values) | {row["value"] for row in rows}) or [UNTRIED]
    states["success"] = SUCCESS_STATES
    frame = pd.DataFrame(rows, columns=spec.nodes)
    with warnings.catch_warnings():
        # BayesianEstimator is deprecated in pgmpy 1.1 in favour of an estimator whose API is
        # still moving; pyproject pins pgmpy below 1.3, where it goes.
        warnings.simplefilter("ignore", FutureWarning)
        estimator = BayesianEstimator(model, frame, state_names=states)
        model.add_cpds(*estimator.get_parameters(prior_type="BDeu", equivalent_sample_size=equivalent_sample_size))
    model.check_model()
    return model


def write_network(model, path: Path) -> None:
    """Write a learned network as XMLBIF."""
    from pgmpy.readwrite import XMLBIFWriter

    path.parent.mkdir(parents=True, exist_ok=True)
    XMLBIFWriter(model).write(str(path))


def read_network(path: Path):
    """Read a network written by :func:`write_network`."""
    from pgmpy.readwrite import XMLBIFReader

    model = XMLBIFReader(str(path)).get_model()
    model.check_model()
    return model
