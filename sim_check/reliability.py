"""How well the ranking's probability of success forecasts physics: each executed strategy as
the probability the networks gave it (:attr:`engine.ranking.RankedStrategy.probability`, E[S]/2
over the steps a trial informs) and whether physics delivered it. The Brier score (the mean
squared difference between forecast and outcome) beside the score of always forecasting the
observed share; the area under the ROC curve (how often a delivered execution had the higher
forecast of a delivered and an undelivered one: 0.5 for a forecast that tells them apart no
better than chance, whatever its scale); and a reliability table: within each band of forecast
probability, how many were forecast, the mean forecast and the share delivered. A yes/no agreement scores a strategy
that delivers half the time (Figure 4-20's S = 1) as wrong whichever way one run falls; this
scores the forecast itself."""

from __future__ import annotations

from dataclasses import dataclass

from .intervals import percent

#: The forecast bands of the reliability table: fifths of the probability (the last band includes 1).
BANDS = (0.0, 0.2, 0.4, 0.6, 0.8, 1.0)


@dataclass(frozen=True)
class Reliability:
    """Forecasts and outcomes: ``pairs`` of (probability of success, delivered), and how many
    executions had no forecast (no trial informs any of their strategy's steps)."""

    pairs: tuple[tuple[float, bool], ...]
    unforecast: int = 0

    @classmethod
    def of(cls, forecasts) -> "Reliability":
        """From (probability or None, delivered) pairs: those without a probability are counted
        as unforecast."""
        forecasts = list(forecasts)
        return cls(tuple((float(p), bool(d)) for p, d in forecasts if p is not None),
                   sum(1 for p, _ in forecasts if p is None))

    @property
    def delivered_share(self) -> float | None:
        return sum(d for _, d in self.pairs) / len(self.pairs) if self.pairs else None

    @property
    def mean_forecast(self) -> float | None:
        return sum(p for p, _ in self.pairs) / len(self.pairs) if self.pairs else None

    @property
    def brier(self) -> float | None:
        """The mean of (forecast - outcome)²: 0 for a perfect forecast, 0.25 for an even 0.5 always."""
        return sum((p - d) ** 2 for p, d in self.pairs) / len(self.pairs) if self.pairs else None

    @property
    def base_rate_brier(self) -> float | None:
        """The Brier score of forecasting the observed delivered share every time (s(1 - s)):
        a forecast that knows something about each strategy scores below it."""
        share = self.delivered_share
        return None if share is None else share * (1 - share)

    @property
    def auc(self) -> float | None:
        """The area under the ROC curve, from the Mann-Whitney U of the forecasts of the delivered
        executions against the undelivered (ties count half); None without both."""
        delivered = [p for p, d in self.pairs if d]
        failed = [p for p, d in self.pairs if not d]
        if not delivered or not failed:
            return None
        from scipy.stats import mannwhitneyu

        return float(mannwhitneyu(delivered, failed).statistic) / (len(delivered) * len(failed))

    def bands(self) -> list[dict]:
        """The reliability table: each band of forecast probability (``from`` inclusive, ``to``
        exclusive but for the last) with its count, mean forecast and share delivered."""
        rows = []
        for low, high in zip(BANDS, BANDS[1:]):
            inside = [(p, d) for p, d in self.pairs if low <= p < high or (high == BANDS[-1] and p == high)]
            rows.append({"from": low, "to": high, "executions": len(inside),
                         "mean_forecast": _rounded(sum(p for p, _ in inside) / len(inside)) if inside else None,
                         "delivered_share": _rounded(sum(d for _, d in inside) / len(inside)) if inside else None})
        return rows

    def record(self) -> dict:
        return {"executions": len(self.pairs), "unforecast": self.unforecast,
                "mean_forecast": _rounded(self.mean_forecast), "delivered_share": _rounded(self.delivered_share),
                "brier": _rounded(self.brier), "base_rate_brier": _rounded(self.base_rate_brier), "auc": _rounded(self.auc),
                "bands": self.bands()}


def _rounded(value: float | None) -> float | None:
    return None if value is None else round(value, 4)


def band_rows(record: dict) -> list[tuple[str, ...]]:
    """A :meth:`Reliability.record`'s table as text rows (:data:`BAND_HEAD`)."""
    return [(f"{row['from']:.1f}-{row['to']:.1f}", str(row["executions"]), percent(row["mean_forecast"]),
             percent(row["delivered_share"])) for row in record["bands"]]


BAND_HEAD = ("forecast probability", "executions", "mean forecast", "delivered")


def summary_words(record: dict) -> str:
    """One sentence on a :meth:`Reliability.record`."""
    if not record["executions"]:
        return "No execution had a forecast probability of success."
    return (f"Brier score {record['brier']:.3f} over {record['executions']} executions (forecasting the delivered share "
            f"{100 * record['delivered_share']:.0f} % every time would score {record['base_rate_brier']:.3f}; lower is "
            f"better); mean forecast {100 * record['mean_forecast']:.0f} %; "
            + ("area under the ROC curve " + f"{record['auc']:.2f} (0.5: no better than chance)" if record["auc"] is not None
               else "every execution delivered, or none: no ROC curve")
            + (f"; {record['unforecast']} without a forecast (no trial informs their steps)" if record["unforecast"] else ""))
