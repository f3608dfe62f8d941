"""Two sets of learned networks compared by the rankings they give (issue 5: the networks
learned from simulated trials against those learned from the authored ones).

Each feasible scene of a catalogue is planned once and ranked with each set of success
tables, with no execution history, so only what the networks learned can differ: whether
the rank-1 strategy is the same, how many strategies moved, and Kendall's tau between the
two orders.
"""

from __future__ import annotations

from dataclasses import dataclass

from .catalogue import derive_catalogue
from .ranking import SuccessTable, rank, strategy_terms
from .reasoner import Reasoner
from .scenes import Scene
from .strategies import plan as plan_scene


@dataclass(frozen=True)
class SceneComparison:
    """One scene ranked by both sets of networks."""

    id: int
    scene: Scene
    strategies: int
    rank_1: tuple[tuple[str, ...], tuple[str, ...]]   # the rank-1 strategy's terms: first, second
    moved: int                                        # strategies ranked differently
    kendall_tau: float | None                         # None with fewer than two strategies

    @property
    def same_rank_1(self) -> bool:
        return self.rank_1[0] == self.rank_1[1]

    def record(self) -> dict:
        return {"id": self.id, **self.scene.scope(), "strategies": self.strategies, "same_rank_1": self.same_rank_1,
                "rank_1": {"first": list(self.rank_1[0]), "second": list(self.rank_1[1])}, "moved": self.moved,
                "kendall_tau": None if self.kendall_tau is None else round(self.kendall_tau, 4)}


def kendall_tau(first: list, second: list) -> float | None:
    """Kendall's tau between two orders of the same items (1: the same order, -1: reversed;
    ``scipy.stats.kendalltau``: orders have no ties, so its tau-b is tau)."""
    if len(first) < 2:
        return None
    from scipy.stats import kendalltau   # scipy.stats takes a third of a second to import: only here

    position = {item: index for index, item in enumerate(second)}
    tau = kendalltau(range(len(first)), [position[item] for item in first]).statistic
    return round(float(tau), 12)   # scipy's tau-b divides by a square root: 1 can come out 1 - 2e-16


def compare_rankings(reasoner: Reasoner, first: dict[int, SuccessTable], second: dict[int, SuccessTable],
                     set_name: str = "experiment") -> list[SceneComparison]:
    """Every feasible scene of ``set_name`` ranked by the ``first`` and the ``second`` tables."""
    compared = []
    for entry in derive_catalogue(reasoner, set_name).scenes:
        s = entry.scene
        plan = plan_scene(reasoner, s)
        if plan.impossible:
            continue
        orders = [[strategy_terms(r.strategy) for r in rank(reasoner, plan, tables, {})] for tables in (first, second)]
        moved = sum(1 for a, b in zip(*orders) if a != b)
        compared.append(SceneComparison(entry.id, plan.scene, len(orders[0]), (orders[0][0], orders[1][0]), moved,
                                        kendall_tau(*orders)))
    return compared
