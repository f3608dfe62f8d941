"""Ranking a scene's feasible strategies (section 4.10.3) and learning from what happened.

The order is lexicographic, most important first:

1. failures recorded for the strategy in this scene (section 4.10.4: a strategy that failed
   by being a poor strategy is unfit for the scene; ``ranking.unfit_after_failures``);
2. the preferences of ``kb/ranking/keys.lp`` (the receiver's capabilities, one hand before
   two), each a labelled rule, by their priority;
3. the probability of success from the eight networks (the success rate S), to the trials'
   resolution: a difference one more trial could undo is no difference (:func:`resolution`);
4. the stated physical criteria of ``kb/ranking/ties.lp`` for strategies S cannot tell apart
   (more contact, the front approach, forward reach, the delivery extension's direction), then
   the probability's difference below the resolution;
5. a seeded random draw between strategies still tied (the thesis picks at random).

The networks are learned from the trial catalogue with pgmpy only when the catalogue or the
knowledge base changed; their success tables are kept as JSON beside the catalogue (with
the networks as XMLBIF), so ranking reads tables and does not import pgmpy. Every parent of a
network's `success` node is observed when a strategy is ranked, so inference is the lookup
of P(success | parents) in the learned table.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import json
import math
import os
import random
import shutil
from dataclasses import dataclass, field
from pathlib import Path

from .answers import RankKey, Strategy, read_rank_value_texts
from .networks import SUCCESS_STATES, NetworkSpec, grasp_targets, load_structure, scene_answer, scene_factors, step_nodes
from .reasoner import Reasoner
from .strategies import Plan, terms as strategy_terms  # the terms the catalogue stores
from .trials import TrialStore

#: Version of the cached tables' format; a change makes old caches stale.
TABLES_VERSION = "2"  # 2: each column keeps how many trials informed it


#: The prior of a column no trial has informed (BDeu's is uniform).
UNIFORM = (1 / 3, 1 / 3, 1 / 3)


@dataclass(frozen=True)
class SuccessTable:
    """P(S = 0, 1, 2 | parents) of one step's network; parent combinations no trial has seen
    keep the prior, which for BDeu is uniform."""

    step: int
    name: str
    parents: tuple[str, ...]
    columns: dict[tuple[str, ...], tuple[float, float, float]]
    trials: int
    counts: dict[tuple[str, ...], int] = field(default_factory=dict)  # trials behind each column

    def column(self, nodes: dict[str, str]) -> tuple[str, ...]:
        """The column of the table these nodes' values pick (``none`` for a parent they lack)."""
        return tuple(nodes.get(p, "none") for p in self.parents)

    def distribution(self, nodes: dict[str, str]) -> tuple[float, float, float]:
        """P(S = 0, 1, 2) given the step's nodes."""
        return self.columns.get(self.column(nodes), UNIFORM)

    def success_of(self, column: tuple[str, ...]) -> float:
        """The step's probability of success in a column (:meth:`column`): E[S] / 2 (S = 1 is
        an even chance)."""
        p0, p1, p2 = self.columns.get(column, UNIFORM)
        return p1 / 2 + p2


def kb_digest(reasoner: Reasoner) -> str:
    """A digest of everything the networks depend on in the knowledge base."""
    return hashlib.sha256(f"{TABLES_VERSION}|{reasoner.kb.content_digest()}".encode()).hexdigest()


#: How many knowledge bases' networks are kept beside a catalogue.
NETWORKS_KEPT = 8


def network_tables(reasoner: Reasoner, store: TrialStore, progress=None) -> dict[int, SuccessTable]:
    """The success tables of the eight networks learned from ``store``: read from the cache
    beside the catalogue, or learned (with pgmpy) and cached when the catalogue or the
    knowledge base changed."""
    key = hashlib.sha256(f"{kb_digest(reasoner)}|{store.fingerprint()}".encode()).hexdigest()[:20]
    cache = store.path.parent / f"{store.path.name}.networks"
    tables_file = cache / key / "tables.json"
    if tables_file.exists():
        with contextlib.suppress(OSError):   # used now: the last to be dropped (a read-only catalogue: never)
            os.utime(tables_file.parent)
        return _read_tables(tables_file)
    tables = _learn_tables(reasoner, store, cache / key, progress)
    # the networks of the few knowledge bases used last (a service's requests may bring rule
    # files of their own); those of older catalogue states and knowledge bases go
    kept = sorted(cache.iterdir(), key=lambda folder: folder.stat().st_mtime_ns, reverse=True)
    for stale in kept[NETWORKS_KEPT:]:
        if stale.name != key:
            shutil.rmtree(stale, ignore_errors=True)
    return tables


def _learn_tables(reasoner: Reasoner, store: TrialStore, folder: Path, progress) -> dict[int, SuccessTable]:
    from .networks import factor_domains, training_rows
    from .trial_check import check_catalogue

    check_catalogue(reasoner.kb, store)   # a trial it does not know: the catalogue named, and what to do
    specs = load_structure(reasoner.kb.root)
    trials = store.trials()
    domains = factor_domains(reasoner)
    ess = reasoner.kb.parameters["ranking"]["equivalent_sample_size"]
    evidence: dict = {}  # each scene's factors, solved once for the eight networks
    rows = {spec.step: training_rows(reasoner, trials, spec, evidence) for spec in specs}
    digest = _evidence_digest(specs, rows, domains, ess)
    partial = folder.with_name(folder.name + f".partial-{os.getpid()}")
    taught = _networks_of_evidence(folder.parent, digest)
    if taught is not None:   # learned before from the same rows: a rule file that leaves every trial's factors as they were
        shutil.copytree(taught, partial, dirs_exist_ok=True)
        tables = _read_tables(taught / "tables.json")
    else:
        if progress:
            progress(f"learning the eight networks from the {len(trials)} catalogued trials (once per change of the catalogue)")
        tables = _learned(specs, rows, domains, ess, partial)
    (partial / EVIDENCE_FILE).write_text(digest)
    try:
        partial.rename(folder)  # atomic: a reader sees all of the tables or none
    except OSError:  # another process got there first with the same tables
        shutil.rmtree(partial, ignore_errors=True)
    return tables


#: In each folder of learned networks: the digest of the evidence they were learned from.
EVIDENCE_FILE = "evidence.sha256"


def _evidence_digest(specs: list[NetworkSpec], rows: dict[int, list[dict[str, str]]],
                     domains: dict[str, list[str]], ess: float) -> str:
    """A digest of all the networks are learned from: their structure, every training row,
    the nodes' domains and the prior's sample size (and the tables' format)."""
    payload = {"version": TABLES_VERSION, "ess": ess, "domains": domains,
               "networks": [[spec.step, spec.name, list(spec.nodes), [list(edge) for edge in spec.edges], rows[spec.step]]
                            for spec in specs]}
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()


def _networks_of_evidence(cache: Path, digest: str) -> Path | None:
    """A folder of networks beside the catalogue learned from the evidence ``digest`` names."""
    if not cache.is_dir():
        return None
    for folder in cache.iterdir():
        if ".partial-" in folder.name:   # another process is still writing it
            continue
        with contextlib.suppress(OSError):
            if (folder / EVIDENCE_FILE).read_text() == digest and (folder / "tables.json").is_file():
                return folder
    return None


def _learned(specs: list[NetworkSpec], rows: dict[int, list[dict[str, str]]], domains: dict[str, list[str]],
             ess: float, folder: Path) -> dict[int, SuccessTable]:
    """The eight networks learned with pgmpy, written to ``folder`` with their tables."""
    from .networks import learn, write_network

    folder.mkdir(parents=True, exist_ok=True)
    tables = {}
    for spec in specs:
        model = learn(spec, rows[spec.step], domains, [], equivalent_sample_size=ess)
        write_network(model, folder / f"step{spec.step}_{spec.name}.xml")
        tables[spec.step] = _table_of(spec, model, rows[spec.step])
    (folder / "tables.json").write_text(json.dumps(tables_to_json(tables)))
    return tables


def _table_of(spec: NetworkSpec, model, rows: list[dict[str, str]]) -> SuccessTable:
    """The learned columns of `success` that some trial has seen (the others are uniform)."""
    cpd = model.get_cpds("success")
    parents = tuple(cpd.variables[1:])
    index = {p: {s: i for i, s in enumerate(cpd.state_names[p])} for p in parents}
    order = [cpd.state_names["success"].index(s) for s in SUCCESS_STATES]
    columns, counts = {}, {}
    for row in rows:
        combination = tuple(row[p] for p in parents)
        counts[combination] = counts.get(combination, 0) + 1
        if combination not in columns:
            cell = tuple(index[p][row[p]] for p in parents)
            columns[combination] = tuple(float(cpd.values[(i, *cell)]) for i in order)
    return SuccessTable(spec.step, spec.name, parents, columns, len(rows), counts)


def _read_tables(path: Path) -> dict[int, SuccessTable]:
    """The cached tables, read once per version of the file (a service plans many scenes)."""
    stat = path.stat()
    return _tables_of_version(str(path), stat.st_size, stat.st_mtime_ns)


@functools.lru_cache(maxsize=NETWORKS_KEPT)
def _tables_of_version(path: str, _size: int, _changed: int) -> dict[int, SuccessTable]:
    return tables_from_json(json.loads(Path(path).read_text()))


def tables_to_json(tables: dict[int, SuccessTable]) -> dict:
    """Success tables as JSON (the networks' cache, an evaluation run's snapshot)."""
    return {str(step): {"name": t.name, "parents": list(t.parents), "trials": t.trials,
                        "columns": [[list(k), list(v), t.counts.get(k, 0)] for k, v in t.columns.items()]}
            for step, t in tables.items()}


def tables_from_json(data: dict) -> dict[int, SuccessTable]:
    """Success tables back from :func:`tables_to_json`."""
    return {int(step): SuccessTable(int(step), t["name"], tuple(t["parents"]),
                                    {tuple(column[0]): tuple(column[1]) for column in t["columns"]}, t["trials"],
                                    {tuple(column[0]): column[2] for column in t["columns"] if len(column) > 2})
            for step, t in data.items()}


@dataclass
class RankedStrategy:
    """A strategy with its rank, probability of success and the keys that placed it."""

    rank: int
    strategy: Strategy
    ranking_probability: float         # over the 8 steps, the prior's even chance where no trial informs one
    step_probabilities: list[float]    # each step's, the prior's 0.5 where no trial informs it
    untrained_steps: list[int]         # steps whose network no trial has informed for this value
    step_trials: list[int]             # how many trials informed each step's column
    keys: tuple[RankKey, ...]
    failures: int                      # poor-strategy failures recorded in this scene
    successes: int
    unfit: bool
    reason: str = ""
    tied: bool = False                 # the random draw placed it against an equal strategy
    history: dict = field(default_factory=dict)
    key_texts: dict = field(default_factory=dict)  # (label, value) -> what it means
    level: int = 0                     # its level of probability among those equal on the keys before it

    @property
    def probability(self) -> float | None:
        """The probability of success over the steps some trial has informed (None: no step
        has evidence). No assumed even chance is multiplied in."""
        informed = [p for step, p in enumerate(self.step_probabilities, start=1) if step not in self.untrained_steps]
        return math.prod(informed) if informed else None


def rank(reasoner: Reasoner, plan: Plan, tables: dict[int, SuccessTable],
         executions: dict[tuple[str, ...], dict[str, int]]) -> list[RankedStrategy]:
    """The plan's strategies in rank order (R = 1 first), each with the reason for its place."""
    scene = plan.scene
    settings = reasoner.kb.parameters["ranking"]
    answer = scene_answer(reasoner, scene)
    factors, targets = scene_factors(reasoner, scene, answer=answer), grasp_targets(answer)
    texts = read_rank_value_texts(answer)
    priorities = sorted({k.priority for s in plan.strategies for k in s.rank_keys})
    tie_priorities = sorted({k.priority for s in plan.strategies for k in s.tie_keys})
    ranked = []
    for strategy in plan.strategies:
        terms = strategy_terms(strategy)
        columns = {n: tables[n].column({**factors, **step_nodes(n, terms[n - 1], targets)}) for n in range(1, 9) if n in tables}
        steps = [tables[n].success_of(columns[n]) if n in tables else 0.5 for n in range(1, 9)]
        untrained = [n for n in range(1, 9) if n not in tables or columns[n] not in tables[n].columns]
        behind = [tables[n].counts.get(columns[n], 0) if n in tables else 0 for n in range(1, 9)]
        probability = math.prod(steps)
        history = executions.get(terms, {"success": 0, "poor_strategy": 0, "sensor_error": 0})
        unfit = history["poor_strategy"] >= settings["unfit_after_failures"] > 0 and history["poor_strategy"] > history["success"]
        ranked.append(RankedStrategy(0, strategy, probability, steps, untrained, behind, strategy.rank_keys,
                                     history["poor_strategy"], history["success"], unfit, history=history,
                                     key_texts={(k.label, k.value): texts.get((k.label, k.value))
                                                for k in (*strategy.rank_keys, *strategy.tie_keys)}))
    draw = random.Random(f"{settings['tie_seed']}:{scene.object}:{scene.orientation}:{scene.support}:{scene.receiver}")
    tiebreak = {id(r): draw.random() for r in ranked}

    def preference(r: RankedStrategy) -> tuple:
        values = {k.priority: k.value for k in r.keys}
        return (r.unfit, r.failures - r.successes if r.unfit else 0, *(values.get(p, 0) for p in priorities))

    level = _probability_levels(ranked, preference)
    for r in ranked:
        r.level = level[id(r)]

    def key(r: RankedStrategy) -> tuple:
        ties = {k.priority: k.value for k in r.strategy.tie_keys}
        # within a level: the tie criteria, then what is left of the probability's difference
        return (*preference(r), level[id(r)], *(ties.get(p, 0) for p in tie_priorities), -round(r.ranking_probability, 12))

    ranked.sort(key=lambda r: (key(r), tiebreak[id(r)]))
    groups: list[list[RankedStrategy]] = []
    for index, r in enumerate(ranked):
        r.rank = index + 1
        if not groups or key(groups[-1][0]) != key(r):
            groups.append([])
        groups[-1].append(r)
    for number, group in enumerate(groups):
        for r in group:
            r.tied = len(group) > 1
            if len(groups) == 1:
                r.reason = "the only feasible strategy" if len(ranked) == 1 else "every feasible strategy is equal on every key"
            elif number == 0:
                r.reason = _reason(r, groups[1][0], True, texts, level)
            else:
                r.reason = _reason(r, groups[number - 1][-1], False, texts, level)
            if r.tied:
                r.reason += f"; tied on every key with {len(group) - 1} other(s) (ranks {group[0].rank}-{group[-1].rank}), " \
                            "ordered by a seeded random draw (section 4.10.3)"
    return ranked


def against(r: RankedStrategy, better: RankedStrategy) -> str:
    """Why ``r`` ranks behind ``better`` (e.g. rank 1): the first key, or the networks'
    probability, that tells them apart (``manip explain --strategy``)."""
    return _reason(r, better, False, {**better.key_texts, **r.key_texts}, {id(r): r.level, id(better): better.level})


def resolution(a: RankedStrategy, b: RankedStrategy) -> float:
    """The relative difference of probability the trials cannot resolve between two strategies:
    what one trial more could change at the least-tried of the steps where their values differ,
    1 / (n + 1) for a column of n trials (1 where one of them has no trial: nothing resolves it)."""
    differing = [n for n in range(8) if a.strategy.steps[n].value != b.strategy.steps[n].value]
    if not differing:
        return 0.0
    return 1 / (min(min(a.step_trials[n], b.step_trials[n]) for n in differing) + 1)


def _probability_levels(ranked: list[RankedStrategy], preference) -> dict[int, int]:
    """Each strategy's level of probability among those equal on the preferences before it:
    from the most probable down, a strategy starts a new level when its probability is below
    the level's first by more than the trials resolve between the two (:func:`resolution`)."""
    levels: dict[int, int] = {}
    ordered = sorted(ranked, key=lambda r: (preference(r), -r.ranking_probability))
    first, current, previous = None, 0, None
    for r in ordered:
        if preference(r) != previous:
            previous, first, current = preference(r), r, 0
        elif r.ranking_probability < first.ranking_probability * (1 - resolution(first, r)):
            first, current = r, current + 1
        levels[id(r)] = current
    return levels


def _reason(r: RankedStrategy, other: RankedStrategy, ahead: bool, texts: dict[tuple[str, int], str],
            level: dict[int, int]) -> str:
    """Why ``r`` is ahead of (or behind) ``other``: the first key that tells them apart."""
    where = f"ahead of rank {other.rank}" if ahead else f"behind rank {other.rank}"
    if r.unfit != other.unfit:
        return (f"{where}: recorded unfit for this scene ({r.failures} poor-strategy failures; section 4.10.4)" if r.unfit
                else f"{where}, which is recorded unfit for this scene ({other.failures} poor-strategy failures; section 4.10.4)")
    if r.unfit and r.failures - r.successes != other.failures - other.successes:
        return f"{where}: {r.failures} poor-strategy failures recorded here against {other.failures}"
    differs = _first_difference(r.keys, other.keys)
    if differs is not None:
        return f"{where} by {differs.label}: {texts.get((differs.label, differs.value), differs.value)}"
    if level[id(r)] != level[id(other)]:
        return f"{where} by the networks: {_compared(r, other)}"
    differs = _first_difference(r.strategy.tie_keys, other.strategy.tie_keys)
    if differs is not None:
        equal = "equal on the networks' probability" if round(r.ranking_probability, 12) == round(other.ranking_probability, 12) \
            else f"equal on the networks' probability within the trials' resolution ({_compared(r, other)})"
        return (f"{where}, {equal}, by {differs.label}: "
                f"{texts.get((differs.label, differs.value), differs.value)}")
    if round(r.ranking_probability, 12) != round(other.ranking_probability, 12):
        return f"{where}, equal on every tie criterion, by the networks below the trials' resolution: {_compared(r, other)}"
    return f"{where}: equal on every key"


def probability_text(probability: float | None) -> str:
    """A probability for people: three decimals, or a dash when no step has evidence."""
    return "-" if probability is None else f"{probability:.3f}"


def _compared(r: RankedStrategy, other: RankedStrategy) -> str:
    """The networks' probabilities of two strategies, as the ranking compared them: over the
    steps with evidence when both have evidence at the same steps, else with the prior's even
    chance at the steps without (said so)."""
    if r.untrained_steps == other.untrained_steps and r.probability is not None:
        return f"probability of success {probability_text(r.probability)} against {probability_text(other.probability)}"
    return (f"probability of success {r.ranking_probability:.3f} against {other.ranking_probability:.3f} with an even "
            f"chance at the steps without evidence ({_steps_text(r.untrained_steps)} against "
            f"{_steps_text(other.untrained_steps)})")


def _steps_text(steps: list[int]) -> str:
    return "steps " + ", ".join(map(str, steps)) if steps else "none"


def _first_difference(mine: tuple[RankKey, ...], theirs: tuple[RankKey, ...]) -> RankKey | None:
    """The first of ``mine`` (by priority) whose value ``theirs`` has otherwise."""
    by_priority = {k.priority: k for k in theirs}
    return next((k for k in mine if k.priority in by_priority and by_priority[k.priority].value != k.value), None)


def rank_plan(reasoner: Reasoner, plan: Plan, store: TrialStore, tables: dict[int, SuccessTable] | None = None,
              progress=None) -> list[RankedStrategy]:
    """Rank a plan against the catalogue: its learned networks and the scene's executions."""
    if tables is None:
        tables = network_tables(reasoner, store, progress)
    return rank(reasoner, plan, tables, store.executions(plan.scene))
