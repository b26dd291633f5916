"""The main job: the report runs both papers, and its claims table agrees with the controller tests."""

from __future__ import annotations

import json
import re
import shlex
from pathlib import Path

import pytest

from pinsmc.cli import main
from pinsmc.papers.claims import CLAIMS, PAPER000, PAPER001, needed_runs
from pinsmc.report import PAPERS
from pinsmc.scenarios import load_scenario

MAKEFILE = Path(__file__).resolve().parent.parent / "Makefile"


def make_run_arguments(out: Path) -> list[str]:
    """The arguments ``make run`` gives the ``pinsmc`` command, with ``$(OUT)`` set to ``out``."""
    recipe = MAKEFILE.read_text().split("\nrun:", 1)[1].split("\n\n", 1)[0]
    line = next(part for part in recipe.splitlines() if "/bin/pinsmc " in part)
    return [str(out) if word == "$(OUT)" else word for word in shlex.split(line.split("/bin/pinsmc ", 1)[1])]


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    """Run exactly the job of ``make run`` (into a temporary folder); its exit code and the claims."""
    out = tmp_path_factory.mktemp("report")
    code = main(["-q", *make_run_arguments(out)])
    return out, code, json.loads((out / "claims.json").read_text())


def test_make_run_is_the_report_with_playbacks(tmp_path):
    assert make_run_arguments(tmp_path) == ["report", "--out", str(tmp_path), "--html"]


@pytest.mark.slow
def test_report_has_both_papers_tables_figures_and_claims(report):
    out, code, _ = report
    assert code == 0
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
    runs = sum(len(load_scenario(name).labels) for _, names in PAPERS.values() for name in names)
    assert len(links) == len(list(out.glob("*/*/result.npz"))) == runs == 32  # every run links its playback ...
    assert all((out / link).stat().st_size > 100_000 for link in links)  # ... and the file is there


@pytest.mark.slow
def test_every_claim_verdict_is_what_the_controller_tests_assert(report):
    _, _, rows = report
    assert [r["claim"] for r in rows] == [c.statement for c in CLAIMS]
    assert [r["held"] for r in rows] == [c.expected for c in CLAIMS]  # what the tests assert, claim by claim
    assert all(r["as_tested"] for r in rows)
    # the paper-mode Nussbaum-ASMC is recorded as not reproduced, with its time of divergence
    nussbaum = [r for r in rows if "paper mode" in r["claim"] and "DOP853" not in r["claim"]]
    assert len(nussbaum) == 4 and all(not r["held"] and 0 < r["measured"] < 1.0 for r in nussbaum)


def test_claims_cover_both_papers_and_name_their_runs():
    assert len(PAPER000) == 10 and len(PAPER001) >= 20
    needed = needed_runs()
    assert set(needed) <= {s for _, names in PAPERS.values() for s in names}
    assert needed["paper000"] == ["antsmc", "ntsmc1", "ntsmc2"]
