"""The main job: the report runs both papers, and its claims' verdicts are the expected ones."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from conftest import MakeRun, make_run_arguments
from pinsmc.cli import main
from pinsmc.scenarios import load_scenario
from pinsmc.studies.claims import CLAIMS, OUTCOMES, PAPER000, PAPER001, needed_runs
from pinsmc.studies.report import PAPERS

PRINTED: dict[str, str] = {}
"""What the job of ``make run`` printed on stdout (filled by the ``report`` fixture)."""
MAKE_RUN_BUDGET = 40e6
"""``make run`` writes at most 40 MB."""


@pytest.fixture(scope="module")
def report(make_run: MakeRun):
    """Exactly the job of ``make run`` (into a temporary folder, once per pytest run: conftest's ``make_run``); its
    folder, exit code and the claims."""
    PRINTED["stdout"] = make_run.stdout
    return make_run.out, make_run.code, json.loads((make_run.out / "claims.json").read_text())


def test_make_run_is_the_report_with_playbacks(tmp_path):
    assert make_run_arguments(tmp_path) == ["report", "--out", str(tmp_path), "--html"]


def headline_of(rows: list[dict]) -> str:
    """The headline the report must open with, counted from ``claims.json`` (format pinned in test_claims)."""
    parts = []
    for source, title in (("paper", "The papers' claims"), ("ours", "Our extensions")):
        chosen = [r for r in rows if r["source"] == source]
        counts = ", ".join(f"{sum(r['outcome'] == o for r in chosen)} {o}" for o in OUTCOMES)
        parts.append(f"{title}: {counts} (of {len(chosen)}).")
    parts.append(f"{sum(r['as_expected'] for r in rows)} of {len(rows)} verdicts are the expected ones (the test suite "
                 "checks each claim's verdict; a different one means a result changed).")
    return "**" + " ".join(parts) + "**"


@pytest.mark.slow
def test_report_has_both_papers_tables_figures_and_claims(report):
    out, code, rows = report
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
    assert text.splitlines()[2] == headline_of(rows)
    links = re.findall(r"\(\./([^)]+/playback\.html)\)", text)
    runs = sum(len(load_scenario(name).labels) for _, names in PAPERS.values() for name in names)
    assert len(links) == len(list(out.glob("*/*/result.npz"))) == runs == 36  # every run links its playback ...
    # ... and the file is there, loading the one viewer script of the folder (out/meshcat.js)
    assert all((out / link).stat().st_size > 20_000 for link in links)
    assert all('<script src="../../meshcat.js">' in (out / link).read_text() for link in links)
    assert (out / "meshcat.js").stat().st_size > 500_000 and len(list(out.rglob("*.js"))) == 1
    comparisons = re.findall(r"\(\./([^)]+/comparison\.html)\)", text)  # one side-by-side page per scenario
    assert sorted(comparisons) == sorted(f"{s}/comparison.html" for _, names in PAPERS.values() for s in names)
    assert all((out / page).is_file() for page in comparisons)
    paper001 = text[text.index("## Paper 001"):]
    assert "### Wiring matrix: every B = diag(+-1) on the paper's arm" in paper001  # controllers x 8 wirings
    matrix = {row[0]: row[1:] for row in _table_after(paper001, "### Wiring matrix")}
    assert list(matrix) == ["`nussbaum_asmc`", "`monitoring_smc`", "`direction_asmc`"]
    assert all(len(cells) == 8 for cells in matrix.values())
    assert all(re.fullmatch(r"diverged at [0-9.]+ s", cell) for cell in matrix["`nussbaum_asmc`"])  # paper mode
    for label in ("`monitoring_smc`", "`direction_asmc`"):  # every wiring found, tracking kept
        assert all(re.fullmatch(r"completed, RMS [0-9.e-]+ rad, direction right from [0-9.]+ s", cell)
                   for cell in matrix[label])
    small_gain = _table_after(paper001, "### The paper's Nussbaum-ASMC with its adaptation scaled")
    assert [row[0] for row in small_gain] == ["healthy", "joint1", "joints12", "all"]
    # the outcomes test_paper001 measures: tracks with none or one reversed, diverges at 0.2867 s and 2.036 s
    assert [row[1] for row in small_gain] == ["completed", "completed", "diverged at 0.2867 s", "diverged at 2.036 s"]
    assert "| asmc_banded" in paper001 and "zeta_gain = 0.01" in paper001  # B = I: the banded ASMC is listed


def _table_after(text: str, heading: str) -> list[list[str]]:
    """The cells of the first markdown table after ``heading``, header and rule left out."""
    lines = text[text.index(heading):].splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("|"))
    rows = []
    for line in lines[start + 2:]:
        if not line.startswith("|"):
            break
        rows.append([cell.strip() for cell in line.strip("|").split("|")])
    return rows


@pytest.mark.slow
def test_every_claim_outcome_is_what_the_tests_pin(report):
    _, _, rows = report
    assert [r["key"] for r in rows] == [c.key for c in CLAIMS]
    assert [r["outcome"] for r in rows] == [c.expected for c in CLAIMS]
    assert all(r["as_expected"] for r in rows)
    by_key = {r["key"]: r for r in rows}
    # the paper-mode Nussbaum-ASMC is recorded as not reproduced, with its time of divergence
    nussbaum = [by_key[k] for k in ("001.proposed", "001.joint1.proposed", "001.joints12.proposed", "001.all.proposed")]
    assert all(r["outcome"] == "not reproduced" and 0 < r["checks"][0]["measured"] < 1.0 for r in nussbaum)
    # NTSMC1's shape: the window's error holds, converging by about 2 s and regaining tracking do not
    assert [c["held"] for c in by_key["000.ntsmc1_window"]["checks"]] == [False, True, False]
    assert "peak" in by_key["000.ntsmc1_window"]["observed"]
    # the chattering claims carry the continuous-mode number next to the sampled one
    for key in ("000.ntsmc2_chatters", "001.asmc_chatters_less"):  # another run's number, not the sampled one again
        assert all(isinstance(c["other_mode"], float) and c["other_mode"] != c["measured"]
                   for c in by_key[key]["checks"])


REFERENCE = Path(__file__).resolve().parent / "data" / "claims_reference.json"
"""A stored ``claims.json``: the verdicts and numbers the report gives. A change to the code that alters any
of them fails here; a deliberate one replaces this file in the same change, saying why."""


def _printed(value: object) -> object:
    """A measured value as the report prints it (four significant digits)."""
    return f"{value:.4g}" if isinstance(value, float) else value


@pytest.mark.slow
def test_every_verdict_and_number_is_the_stored_references(report):
    _, _, rows = report
    reference = json.loads(REFERENCE.read_text())
    assert [r["key"] for r in rows] == [r["key"] for r in reference]
    for row, stored in zip(rows, reference, strict=True):
        assert row["outcome"] == stored["outcome"], row["key"]
        assert len(row["checks"]) == len(stored["checks"]), row["key"]
        for check, kept in zip(row["checks"], stored["checks"], strict=True):
            label = f"{row['key']}: {check['check']}"
            assert check["held"] == kept["held"], label
            assert _printed(check["measured"]) == _printed(kept["measured"]), label
            assert _printed(check["other_mode"]) == _printed(kept["other_mode"]), label


@pytest.mark.slow
def test_make_run_writes_at_most_40_mb_and_prints_the_report_path(report):
    out = report[0]
    files = [p for p in out.rglob("*") if p.is_file()]
    sizes = {kind: sum(p.stat().st_size for p in files if p.suffix == kind) for kind in {p.suffix for p in files}}
    lines = PRINTED["stdout"].splitlines()
    assert lines[-1] == f"wrote {out / 'report.md'}"
    # the report's headline, plain: reproduced / partly / not reproduced counted apart
    assert re.fullmatch(r"The papers' claims: \d+ reproduced, \d+ partly reproduced, \d+ not reproduced \(of \d+\)\. "
                        r"Our extensions: .* \d+ of \d+ verdicts are the expected ones \(the test suite checks each "
                        r"claim's verdict; a different one means a result changed\)\.", lines[-2]), lines[-2]
    assert sizes[".npz"] <= 0.5 * MAKE_RUN_BUDGET, sizes  # the logs: float32, each array once
    assert sum(sizes.values()) <= MAKE_RUN_BUDGET, sizes


def test_claims_cover_both_papers_and_name_their_runs():
    assert len(PAPER000) == 11 and len(PAPER001) >= 16
    scenarios = {s for _, names in PAPERS.values() for s in names}
    assert {run.scenario for run in needed_runs()} <= scenarios
    assert [r.label for r in needed_runs() if r.scenario == "paper000" and r.mode == "sampled"
            and not r.overrides][:3] == ["ntsmc1", "ntsmc2", "antsmc"]


def test_the_printed_claims_set_ours_apart_and_mark_an_unexpected_verdict(tmp_path, monkeypatch, capsys):
    """The summary on stdout: the papers' claims, then ours under their own title, a verdict that is not the
    expected one says so in its cell, and no column or headline the reader cannot decode."""
    from pinsmc.studies import report as report_module
    from pinsmc.studies.claims import REPRODUCED, Check, Claim, Verdict
    from pinsmc.studies.report import ReportOutcome

    def verdict(key: str, source: str, held: bool) -> Verdict:
        check = Check("a number", (), lambda runs: 0.0, "<=", 1.0)
        claim = Claim(key, "001", f"claim {key}", (check,), REPRODUCED, source=source)
        return Verdict(claim, (0.0,), (held,), (None,))

    verdicts = (verdict("p1", "paper", True), verdict("p2", "paper", False), verdict("o1", "ours", True))
    monkeypatch.setattr(report_module, "write_report",
                        lambda out, html, progress: ReportOutcome(out / "report.md", verdicts, {}, {}))
    assert main(["-q", "report", "--out", str(tmp_path)]) == 1  # a verdict is not the expected one
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "The papers' claims:" and lines[1].split() == ["paper", "verdict", "claim"]
    ours = lines.index("Our extensions (claims of ours, not the papers'):")
    assert [line.split("  ")[-1].strip() for line in lines[2:4]] == ["claim p1", "claim p2"]
    assert "not reproduced, expected reproduced" in lines[3] and lines[ours + 2].endswith("claim o1")
    assert not any("as tested" in line or "tests pin" in line for line in lines)
    assert "2 of 3 verdicts are the expected ones" in lines[-2] and lines[-1] == f"wrote {tmp_path / 'report.md'}"
