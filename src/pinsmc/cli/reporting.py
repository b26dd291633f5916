"""``pinsmc report``: the main job, both papers' comparisons with figures and claims vs measurements."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from pinsmc.cli.output import note, progress_bars, say, table

if TYPE_CHECKING:
    from pinsmc.studies.claims import Verdict


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Register ``report``."""
    report = sub.add_parser("report", help="reproduce both papers and write out/report.md",
                            description="Run paper 000's comparison (NTSMC1, NTSMC2, ANTSMC; fault-free and with "
                            "actuator faults from 10 s) and paper 001's (SMC, ASMC, Nussbaum-ASMC with friction; "
                            "the three miswired cases), write their results and figures, and a report.md with "
                            "the metrics tables and each paper's claims next to what this run measured. Prints "
                            "the claims summary and the report's path on stdout; progress on stderr.")
    report.add_argument("--out", type=Path, default=Path("out"), help="output folder (default: out)")
    report.add_argument("--html", action="store_true", help="also write meshcat playbacks and link them")
    report.set_defaults(handler=report_command)


def report_command(args: argparse.Namespace) -> int:
    """Write the report, print the claims tables and where the report is; 1 if a verdict is not the expected one."""
    from pinsmc.studies.claims import headline
    from pinsmc.studies.report import write_report

    outcome = write_report(args.out, html=args.html, progress=None if args.quiet else _announced(progress_bars))
    for source, title in SOURCES.items():
        rows = [[v.claim.paper, verdict_text(v), v.claim.statement] for v in outcome.verdicts
                if v.claim.source == source]
        if rows:
            table(["paper", "verdict", "claim"], rows, title=title, wrap=[False, False, True])
    say(headline(outcome.verdicts).strip("*"))  # markdown bold in the report, plain here
    say(f"wrote {outcome.path}")
    return 0 if outcome.all_claims_hold else 1


SOURCES = {"paper": "The papers' claims:", "ours": "Our extensions (claims of ours, not the papers'):"}
"""Claim source -> the title of its table."""


def verdict_text(verdict: Verdict) -> str:
    """The outcome, and the expected one after it when they differ (``not reproduced, expected reproduced``)."""
    if verdict.as_expected:
        return verdict.outcome
    return f"{verdict.outcome}, expected {verdict.claim.expected}"


def _announced(bars: Callable[[str], Callable[[str], Callable[[float], None]]]
               ) -> Callable[[str], Callable[[str], Callable[[float], None]]]:
    """Progress that also notes each scenario and the background jobs on stderr (bars only on a terminal)."""
    def start(what: str) -> Callable[[str], Callable[[float], None]]:
        note(f"running {what}")
        return bars(what)

    return start
