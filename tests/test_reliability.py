"""The ranking's probability of success against physics (sim_check/reliability.py): the Brier
score, its base rate and the reliability table, on forecasts with known answers."""

from __future__ import annotations

import pytest

from sim_check.reliability import Reliability, band_rows, summary_words


def test_a_perfect_forecast_scores_0_and_an_even_one_a_quarter():
    perfect = Reliability.of([(1.0, True), (0.0, False), (1.0, True)])
    assert perfect.brier == 0.0 and perfect.delivered_share == pytest.approx(2 / 3)
    even = Reliability.of([(0.5, True), (0.5, False)])
    assert even.brier == pytest.approx(0.25) and even.base_rate_brier == pytest.approx(0.25) and even.auc == 0.5
    assert perfect.auc == 1.0 and Reliability.of([(0.2, True), (0.8, False)]).auc == 0.0
    assert Reliability.of([(0.2, True), (0.8, True)]).auc is None


def test_the_score_and_the_table_of_a_mixed_forecast():
    # forecasts 0.9 (delivered, delivered, not), 0.3 (not), 0.1 (delivered); one without a forecast
    reliability = Reliability.of([(0.9, True), (0.9, True), (0.9, False), (0.3, False), (0.1, True), (None, False)])
    assert reliability.unforecast == 1 and len(reliability.pairs) == 5
    # (0.01 + 0.01 + 0.81 + 0.09 + 0.81) / 5
    assert reliability.brier == pytest.approx(1.73 / 5)
    assert reliability.delivered_share == pytest.approx(0.6) and reliability.base_rate_brier == pytest.approx(0.24)
    assert reliability.mean_forecast == pytest.approx(3.1 / 5)
    # delivered forecasts 0.9, 0.9, 0.1 against failed 0.9, 0.3: pairs won 0.5+1, 0.5+1, 0+0 of 6
    assert reliability.auc == pytest.approx(3 / 6)
    bands = {(row["from"], row["to"]): row for row in reliability.bands()}
    assert bands[(0.8, 1.0)] == {"from": 0.8, "to": 1.0, "executions": 3, "mean_forecast": 0.9, "delivered_share": 0.6667}
    assert bands[(0.2, 0.4)]["executions"] == 1 and bands[(0.2, 0.4)]["delivered_share"] == 0.0
    assert bands[(0.0, 0.2)]["delivered_share"] == 1.0
    assert bands[(0.4, 0.6)] == {"from": 0.4, "to": 0.6, "executions": 0, "mean_forecast": None, "delivered_share": None}
    assert sum(row["executions"] for row in bands.values()) == 5


def test_a_forecast_of_1_falls_in_the_last_band_and_none_leaves_the_score_undefined():
    assert Reliability.of([(1.0, True)]).bands()[-1]["executions"] == 1
    empty = Reliability.of([(None, True)])
    assert empty.brier is None and empty.record()["executions"] == 0 and empty.unforecast == 1
    assert summary_words(empty.record()).startswith("No execution")
    rows = band_rows(Reliability.of([(0.65, True)]).record())
    assert rows[3] == ("0.6-0.8", "1", "65 %", "100 %") and rows[0] == ("0.0-0.2", "0", "-", "-")
