"""``pinsmc report``: the main job, both papers' comparisons with figures and claims vs measurements."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path

from pinsmc.cli.output import note, progress_bars, say, table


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
    """Write the report, print the claims summary and where it is; 1 if a claim that the tests hold failed."""
    from pinsmc.studies.claims import headline
    from pinsmc.studies.report import write_report

    outcome = write_report(args.out, html=args.html, progress=None if args.quiet else _announced(progress_bars))
    rows = [[v.claim.paper, v.outcome, "yes" if v.as_expected else "NO", v.claim.statement]
            for v in outcome.verdicts]
    table(["paper", "verdict", "as tested", "claim"], rows)
    say(headline(outcome.verdicts).strip("*"))  # markdown bold in the report, plain here
    say(f"wrote {outcome.path}")
    return 0 if outcome.all_claims_hold else 1


def _announced(bars: Callable[[str], Callable[[str], Callable[[float], None]]]
               ) -> Callable[[str], Callable[[str], Callable[[float], None]]]:
    """Progress that also notes each scenario and the background jobs on stderr (bars only on a terminal)."""
    def start(what: str) -> Callable[[str], Callable[[float], None]]:
        note(f"running {what}")
        return bars(what)

    return start
