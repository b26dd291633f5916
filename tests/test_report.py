"""The main job: the report runs both papers, and its claims table agrees with the controller tests."""

from __future__ import annotations

import json
import re

import pytest

from pinsmc.papers.claims import CLAIMS, PAPER000, PAPER001, needed_runs
from pinsmc.report import PAPERS, write_report


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    return out, write_report(out, html=True)


@pytest.mark.slow
def test_report_has_both_papers_tables_figures_and_claims(report):
    out, outcome = report
    text = (out / "report.md").read_text()
    for paper in PAPERS:
        assert f"## Paper {paper}" in text
    for scenario in (s for _, names in PAPERS.values() for s in names):
        assert f"### Scenario `{scenario}`" in text
        assert (out / scenario / "comparison_error.png").stat().st_size > 10_000
        assert (out / scenario / "metrics.json").is_file()
    for claim in CLAIMS:
        assert claim.statement.replace("|", "\\|") in text
    assert f"**{len(CLAIMS)} of {len(CLAIMS)} claim checks agree with the tests.**" in text
    links = re.findall(r"\(\./([^)]+/playback\.html)\)", text)
    assert len(links) == len(outcome.results)  # every run links its 3-D playback ...
    assert all((out / link).stat().st_size > 100_000 for link in links)  # ... and the file is there


@pytest.mark.slow
def test_every_claim_verdict_is_what_the_controller_tests_assert(report):
    _, outcome = report
    disagreeing = [(v.claim.statement, v.value) for v in outcome.verdicts if not v.as_tested]
    assert not disagreeing
    assert outcome.all_claims_hold
    # the paper-mode Nussbaum-ASMC is recorded as not reproduced, with its time of divergence
    nussbaum = [v for v in outcome.verdicts if "paper mode" in v.claim.statement]
    assert len(nussbaum) == 4 and all(not v.held and 0 < v.value < 1.0 for v in nussbaum)


@pytest.mark.slow
def test_claims_json_matches_the_verdicts(report):
    out, outcome = report
    rows = json.loads((out / "claims.json").read_text())
    assert [r["held"] for r in rows] == [v.held for v in outcome.verdicts]
    assert all(r["as_tested"] for r in rows)


def test_claims_cover_both_papers_and_name_their_runs():
    assert len(PAPER000) == 9 and len(PAPER001) >= 17
    needed = needed_runs()
    assert set(needed) <= {s for _, names in PAPERS.values() for s in names}
    assert needed["paper000"] == ["antsmc", "ntsmc1", "ntsmc2"]
