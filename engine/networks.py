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
from .errors import KBError
from .reasoner import Reasoner
from .schema import Field, Validator
from .trials import Trial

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


def scene_factors(reasoner: Reasoner, obj: str, orientation: str, support: str, receiver: str | None = None) -> dict[str, str]:
    """The factors kb/bn/factors.lp derives for a scene (a training scene has no receiver)."""
    scope = {"object": obj, "orientation": orientation, "support": support}
    receivers = {e.name for e in reasoner.kb.descriptors.agents if "receiver" in e.data["roles"]}
    if receiver in receivers:  # a training scene's factor is an approach direction instead
        scope["receiver"] = receiver
    return {name: str(value) for name, value in reasoner.solve(scope).rows("bn_factor", 2)}


def factor_domains(reasoner: Reasoner) -> dict[str, list[str]]:
    """Every value each factor can take."""
    domains: dict[str, list[str]] = {}
    for name, value in sorted(reasoner.solve({}).rows("bn_domain", 2)):
        domains.setdefault(name, []).append(str(value))
    return domains


def success_of(trial: Trial) -> str:
    """A trial's outcome as a success state."""
    if trial.outcome == "score":
        return str(trial.score)
    return "2" if trial.outcome == "success" else "0"


def training_rows(reasoner: Reasoner, trials: list[Trial], spec: NetworkSpec) -> list[dict[str, str]]:
    """One row per trial for a step's network: its scene's factors, the step's value, success."""
    factors: dict[tuple, dict[str, str]] = {}
    rows = []
    for trial in trials:
        key = (trial.object, trial.orientation, trial.support, trial.factor)
        if key not in factors:
            factors[key] = scene_factors(reasoner, *key)
        row = {node: factors[key].get(node, "none") for node in spec.nodes if node not in ("value", "success")}
        row["value"] = trial.steps[spec.step - 1]
        row["success"] = success_of(trial)
        rows.append(row)
    return rows


def learn(spec: NetworkSpec, rows: list[dict[str, str]], domains: dict[str, list[str]], values: list[str],
          equivalent_sample_size: float = 5.0):
    """A step's network with parameters learned from ``rows`` (BDeu prior), checked."""
    if not rows:
        raise KBError(f"no catalogued trial to learn the {spec.name} network (step {spec.step}) from")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # pgmpy announces deprecations on import
        import pandas as pd
        from pgmpy.estimators import BayesianEstimator
        from pgmpy.models import DiscreteBayesianNetwork

    model = DiscreteBayesianNetwork(list(spec.edges))
    states = {node: list(domains[node]) for node in spec.nodes if node in domains}
    states["value"] = sorted(set(values) | {row["value"] for row in rows})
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
