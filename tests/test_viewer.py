"""Issue 18, items 5 and 6: the browser viewer `manip serve` answers at `GET /`, driven in
headless Chromium through Playwright with the machine's own Chromium (Debian's `chromium`;
Playwright's own browser download cannot reach the network here). Without a Chromium these
tests are skipped and say so — except with CI=true, where they fail. A screenshot of each is
saved under tests/artifacts/ (not committed)."""

from __future__ import annotations

import json
import os
import re
import shutil
from pathlib import Path

import pytest

from conftest import ROOT

pytestmark = pytest.mark.xdist_group("served")   # the `manip serve` process they share is started by one worker (make test: --dist loadgroup)

ARTIFACTS = ROOT / "tests" / "artifacts"
CHROMIUM = next((found for name in ("chromium", "chromium-browser", "google-chrome") if (found := shutil.which(name))), None)


def _browser():
    """The system Chromium and Playwright's API. Without a Chromium (a system package, not one
    `make test` installs) the tests are skipped and say why — or, with CI=true, fail; Playwright
    is one of the test extras, so its absence is an error like any missing dependency's."""
    if CHROMIUM is None:
        missing = "no Chromium found (apt-get install chromium)"
        if os.environ.get("CI", "").lower() in ("true", "1", "yes"):
            pytest.fail(f"{missing}: the viewer's browser tests cannot run, and CI=true requires them")
        pytest.skip(f"{missing}: the viewer's browser tests are skipped")
    from playwright import sync_api

    return CHROMIUM, sync_api


@pytest.fixture(scope="module")
def page(request):
    chromium, sync_api = _browser()   # before the service is started for nothing
    where, _ = request.getfixturevalue("served")
    ARTIFACTS.mkdir(exist_ok=True)
    with sync_api.sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=chromium, args=["--no-sandbox"])
        tab = browser.new_page(viewport={"width": 1280, "height": 800})
        tab.goto(where["url"].rsplit("/v1/", 1)[0] + "/")
        tab.wait_for_selector("#object option", state="attached")
        yield tab
        browser.close()


def _choose(page, obj: str, orientation: str, support: str, receiver: str) -> None:
    for name, value in (("object", obj), ("orientation", orientation), ("support", support), ("receiver", receiver)):
        page.select_option(f"#{name}", value)
    page.click("#plan")


def test_scenario_d_is_impossible_at_step_7_with_both_reasons_and_where_they_are(page):
    _choose(page, "box_with_handles", "flat", "hang", "xylo")
    card = page.wait_for_selector("#impossible")
    text = card.inner_text()
    assert "Impossible at step 7" in text
    assert "constraint(2)" in text and "criterion(xylo_lay_across)" in text
    assert re.search(r"kb/constraints/table_3_3\.lp:\d+", text) and re.search(r"kb/rules\.lp:\d+", text), text
    assert page.query_selector(".strategy") is None
    page.screenshot(path=str(ARTIFACTS / "viewer_scenario_d.png"), full_page=False)


def test_a_derivation_tree_opens_from_a_rejected_value(page):
    _choose(page, "box_with_handles", "flat", "hang", "xylo")
    page.wait_for_selector("#impossible")
    first = page.query_selector("details.rejection")
    first.query_selector("summary").click()
    atom = page.wait_for_selector("details.rejection[open] .tree .atom")
    assert atom.inner_text().startswith("rejected(")
    # the rule's label and file:line, and below it what it needed: derived atoms, or what does not hold
    opened = page.query_selector("details.rejection[open] .tree").inner_text()
    assert re.search(r"criterion\(\w+\)|constraint\(\d\)|rule\(\d+\)", opened) and re.search(r"\.lp:\d+", opened), opened
    assert page.query_selector("details.rejection[open] .tree .tree .atom, details.rejection[open] .tree .why-not") is not None
    page.screenshot(path=str(ARTIFACTS / "viewer_derivation_tree.png"), full_page=False)


def test_scenario_c_shows_rank_1s_eight_steps_as_the_cli_plans_them(page, run, catalogue_template):
    _choose(page, "box_with_handles", "upright", "table", "human")
    page.wait_for_selector('.strategy[data-rank="1"]')
    shown = [cell.inner_text() for cell in page.query_selector_all('.strategy[data-rank="1"] td.value')]
    code, out, err = run("plan", "--object", "box_with_handles", "--orientation", "upright", "--support", "table",
                         "--receiver", "human", "--top", "1", "--db", catalogue_template, "--json")
    assert code == 0, err
    assert shown == [step["value"] for step in json.loads(out)[0]["steps"]] and len(shown) == 8
    # Nexi's route: the leg to the object and the leg to the receiver, as manip navigate plans them
    page.wait_for_selector("#route svg polyline")
    assert len(page.query_selector_all("#route svg polyline")) == 2
    code, out, err = run("navigate", "--object", "box_with_handles", "--orientation", "upright", "--support", "table",
                         "--receiver", "human", "--json")
    legs = json.loads(out)["legs"]
    drawn = [line.get_attribute("points").split() for line in page.query_selector_all("#route svg polyline")]
    assert [len(points) for points in drawn] == [len(leg["waypoints"]) for leg in legs]
    page.screenshot(path=str(ARTIFACTS / "viewer_scenario_c.png"), full_page=False)


def test_a_simulation_check_runs_from_the_page_and_its_snapshots_appear(page):
    _choose(page, "box_with_handles", "upright", "table", "human")
    card = page.wait_for_selector('.strategy[data-rank="1"]')
    card.query_selector("button.check").click()
    page.wait_for_selector('.strategy[data-rank="1"] .snapshots img', timeout=240_000)
    verdict = page.query_selector('.strategy[data-rank="1"] .outcome p').inner_text()
    assert verdict.startswith("Physics: delivered") and "agrees with the reasoner" in verdict, verdict
    names = [img.get_attribute("alt") for img in page.query_selector_all('.strategy[data-rank="1"] .snapshots img')]
    assert names[0] == "start scene" and names[-1] == "final" and len(names) >= 10, names
    page.query_selector('.strategy[data-rank="1"] .snapshots').scroll_into_view_if_needed()
    page.screenshot(path=str(ARTIFACTS / "viewer_simulation_check.png"), full_page=False)
