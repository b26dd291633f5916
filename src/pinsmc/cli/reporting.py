"""``pinsmc report``: the main job, both papers' comparisons with figures and claims vs measurements."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Register ``report``."""
    report = sub.add_parser("report", help="reproduce both papers and write out/report.md",
                            description="Run paper 000's comparison (NTSMC1, NTSMC2, ANTSMC; fault-free and with "
                            "actuator faults from 10 s) and paper 001's (SMC, ASMC, Nussbaum-ASMC with friction; "
                            "the three miswired cases), write their results and figures, and a report.md with "
                            "the metrics tables and each paper's claims next to what this run measured.")
    report.add_argument("--out", type=Path, default=Path("out"), help="output folder (default: out)")
    report.add_argument("--html", action="store_true", help="also write meshcat playbacks and link them")
    report.set_defaults(handler=report_command)


def report_command(args: argparse.Namespace) -> int:
    """Write the report; 1 if a claim that the tests hold failed."""
    from pinsmc.cli.output import progress_bars
    from pinsmc.studies.report import write_report

    outcome = write_report(args.out, html=args.html, progress=None if args.quiet else progress_bars)
    return 0 if outcome.all_claims_hold else 1
