"""Proportions with their 95 % intervals, their spread over repeated runs, and the comparison of
a simulated proportion with the thesis's (issue 19).

A proportion is a count out of a total (successes of attempts, sensor errors of failures). Its
interval is Wilson's score interval (scipy's ``binomtest``), which stays inside 0-1 and keeps its
coverage for the small counts of one simulated run or of the thesis's 82 trials; two proportions
are compared by Fisher's exact test of equal proportions (two-sided) and by whether their
intervals overlap.
"""

from __future__ import annotations

import math
import statistics
from dataclasses import dataclass


LEVEL = 0.95


@dataclass(frozen=True)
class Proportion:
    """``count`` out of ``total``."""

    count: int
    total: int

    @property
    def share(self) -> float | None:
        return self.count / self.total if self.total else None

    def interval(self, level: float = LEVEL) -> tuple[float, float] | None:
        """Wilson's score interval at ``level`` (None when there is nothing to divide)."""
        if not self.total:
            return None
        from scipy.stats import binomtest   # scipy.stats takes a second to import: only when asked

        ci = binomtest(self.count, self.total).proportion_ci(confidence_level=level, method="wilson")
        return float(ci.low), float(ci.high)

    def record(self) -> dict:
        interval = self.interval()
        return {"count": self.count, "total": self.total, "share": _round(self.share),
                "interval": None if interval is None else [_round(v) for v in interval]}


@dataclass(frozen=True)
class Spread:
    """A proportion's values over repeated runs (runs with nothing to divide left out)."""

    values: tuple[float, ...]

    @property
    def mean(self) -> float | None:
        return statistics.fmean(self.values) if self.values else None

    @property
    def sd(self) -> float | None:
        return statistics.stdev(self.values) if len(self.values) > 1 else None

    def record(self) -> dict:
        return {"runs": len(self.values), "values": [_round(v) for v in self.values], "mean": _round(self.mean),
                "sd": _round(self.sd), "min": _round(min(self.values, default=None)),
                "max": _round(max(self.values, default=None))}


def spread(proportions: list[Proportion]) -> Spread:
    """The shares of the runs' proportions that have a total."""
    return Spread(tuple(p.share for p in proportions if p.total))


@dataclass(frozen=True)
class Comparison:
    """A simulated proportion beside the thesis's: whether the intervals overlap, and Fisher's
    exact test's two-sided p-value for equal proportions (None where either has no total)."""

    simulation: Proportion
    thesis: Proportion

    @property
    def overlap(self) -> bool | None:
        ours, theirs = self.simulation.interval(), self.thesis.interval()
        if ours is None or theirs is None:
            return None
        return ours[0] <= theirs[1] and theirs[0] <= ours[1]

    @property
    def fisher_p(self) -> float | None:
        if not self.simulation.total or not self.thesis.total:
            return None
        table = [[self.simulation.count, self.simulation.total - self.simulation.count],
                 [self.thesis.count, self.thesis.total - self.thesis.count]]
        from scipy.stats import fisher_exact

        return float(fisher_exact(table, alternative="two-sided").pvalue)

    def record(self) -> dict:
        return {"simulation": self.simulation.record(), "thesis": self.thesis.record(), "overlap": self.overlap,
                "fisher_p": _round(self.fisher_p)}


def percent(value: float | None) -> str:
    """A share in whole percents (``44 %``); ``-`` for none."""
    return "-" if value is None else f"{100 * value:.0f} %"


def percent_interval(proportion: Proportion) -> str:
    """``44 % (34-55 %)``: the share and its interval, in whole percents; ``-`` without a total."""
    interval = proportion.interval()
    if interval is None:
        return "-"
    low, high = interval
    return f"{100 * proportion.share:.0f} % ({100 * low:.0f}-{100 * high:.0f} %)"


def p_words(p: float | None) -> str:
    """A p-value in words: ``0.062``, ``< 0.001``, or ``-`` when there is none."""
    return "-" if p is None else "< 0.001" if p < 0.001 else f"{p:.3f}"


def _round(value: float | None) -> float | None:
    return None if value is None or (isinstance(value, float) and math.isnan(value)) else round(value, 4)
