"""The main job: both papers' comparisons, their files and figures, and ``report.md`` with claims vs measurements."""

from __future__ import annotations

import datetime
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pinsmc import metrics
from pinsmc.artifacts import write_json, write_scenario_results
from pinsmc.io import atomic_write
from pinsmc.papers.claims import CLAIMS, Verdict, needed_runs, variable_step_runs
from pinsmc.scenarios import load_scenario
from pinsmc.simulation import SimulationResult

PAPERS = {
    "000": ("Adaptive nonsingular terminal sliding mode control for robot manipulator with parameter uncertainty "
            "and actuator faults (ANTSMC vs the NTSMC of Feng, Yu & Man 2002), two-link arm",
            ("feng2002", "paper000", "paper000_faults")),
    "001": ("Adaptive sliding mode control for a robotic manipulator with unknown friction and unknown control "
            "direction (Nussbaum-ASMC vs SMC and ASMC), 3-DOF arm",
            ("paper001", "paper001_joint1", "paper001_joints12", "paper001_all", "paper001_ur5")),
}


@dataclass(frozen=True)
class ReportOutcome:
    """What the report found: the verdict of every claim and where the report is."""

    path: Path
    verdicts: tuple[Verdict, ...]
    results: Mapping[tuple[str, str], SimulationResult]

    @property
    def all_claims_hold(self) -> bool:
        """True when every verdict is the one the controller tests assert."""
        return all(v.as_tested for v in self.verdicts)


Progress = Callable[[str], Callable[[str], Callable[[float], None]]]
"""``progress(scenario)(label)`` gives the progress callback of one run (see :func:`pinsmc.simulate`)."""


def run_scenarios(names: tuple[str, ...], out: Path, progress: Progress | None = None, html: bool = False
                  ) -> tuple[dict[tuple[str, str], SimulationResult], dict[str, dict[str, Any]]]:
    """Run every controller of each scenario, writing its files under ``out`` as ``pinsmc run`` does."""
    runs, tables = {}, {}
    for name in names:
        scenario = load_scenario(name)
        results = scenario.run(progress=progress(name) if progress else None)
        tables[name] = write_scenario_results(scenario, results, out, html_fps=30.0 if html else None)
        runs.update({(name, label): result for label, result in results.items()})
    return runs, tables


def write_report(out: Path, html: bool = False, progress: Progress | None = None) -> ReportOutcome:
    """Run both papers' scenarios, judge every claim and write ``out/report.md`` (and ``claims.json``)."""
    names = tuple(n for _, scenarios in PAPERS.values() for n in scenarios)
    missing = set(needed_runs()) - set(names)
    if missing:
        raise RuntimeError(f"claims need scenarios the report does not run: {sorted(missing)}")
    runs, tables = run_scenarios(names, out, progress, html)
    runs.update(variable_step_runs())  # the paper's Nussbaum-ASMC once more, by an error-controlled solver
    out.mkdir(parents=True, exist_ok=True)
    verdicts = tuple(claim.evaluate(runs) for claim in CLAIMS)
    write_json(out / "claims.json", [{"paper": v.claim.paper, "claim": v.claim.statement, "check": v.claim.check,
                                      "measured": _json_number(v.value), "unit": v.claim.unit, "held": v.held,
                                      "as_tested": v.as_tested} for v in verdicts])
    text = _markdown(tables, verdicts, html, out)
    path = atomic_write(out / "report.md", lambda stream: stream.write(text.encode()))
    return ReportOutcome(path, verdicts, runs)


def _escape(text: str) -> str:
    return text.replace("|", "\\|")


def _json_number(value: float) -> float | str:
    return value if np.isfinite(value) else str(value)


def _format(value: float, unit: str) -> str:
    if not np.isfinite(value):
        return "never (completed)" if unit == "s" else "inf"
    return f"{value:.4g} {unit}".strip()


def _cell(values: Any, fmt: str) -> str:
    if isinstance(values, list):
        return " / ".join("n/a" if v is None else format(v, fmt) for v in values)
    return str(values)


def _markdown(tables: Mapping[str, Mapping[str, Any]], verdicts: tuple[Verdict, ...], html: bool,
              out: Path) -> str:
    lines = ["# pinsmc: the two papers reproduced", "",
             f"Written by `pinsmc report` (`make run`) on {datetime.date.today().isoformat()}. Every number below "
             "was measured by this run; the thresholds are those the test suite asserts "
             "(`tests/test_paper000.py`, `tests/test_paper001.py`). Mathematics and every choice of ours: "
             "`../shared/seeds/EQUATIONS.md`, the scenario files in `src/pinsmc/scenarios/data/`.", ""]
    agree = sum(v.as_tested for v in verdicts)
    lines += [f"**{agree} of {len(verdicts)} claim checks agree with the tests.**", ""]
    for paper, (title, scenarios) in PAPERS.items():
        lines += [f"## Paper {paper}: {title}", "", "### Claims and what this run measured", "",
                  "| paper's claim | our check | measured | verdict | as the tests assert |",
                  "|---|---|---|---|---|"]
        for v in (v for v in verdicts if v.claim.paper == paper):
            verdict = "reproduced" if v.held else "**not reproduced**"
            lines.append(f"| {_escape(v.claim.statement)} | {_escape(v.claim.check)} | "
                         f"{_format(v.value, v.claim.unit)} | {verdict} | {'yes' if v.as_tested else '**no**'} |")
        lines.append("")
        for name in scenarios:
            lines += _scenario_section(name, tables[name], html, out)
    lines += ["## Notes", "",
              "- Torque total variation is summed over every control sample (0.5 ms or 1 ms) whatever the log "
              "keeps; a sampled sliding-mode law alternates at the sampling rate, so these totals are larger than "
              "those of a decimated log (the ~1966 and ~261 once quoted for NTSMC2 and ANTSMC match every 10th and "
              "2nd sample). The spectral measure, the share of the torque's power above "
              f"{metrics.CHATTERING_CUTOFF:g} Hz (docs/metrics.md), characterises the signal rather than its "
              "scale; the chattering claims are judged on both.",
              "- Paper 001's Nussbaum-ASMC is also run continuously by an error-controlled solver (DOP853, rtol 1e-6, "
              "first 0.5 s): it passes the zero of N that the fixed-step runs die at (0.4221 s) and tracks; the "
              "fixed-step divergence belongs to the fixed step (docs/simulation.md).",
              "- `nussbaum_robust` and `direction_asmc` are our designs, deviations from paper 001 documented "
              "in their docstrings; `nussbaum_asmc` is the paper's law literally.", ""]
    return "\n".join(lines)


def _scenario_section(name: str, table: Mapping[str, Any], html: bool, out: Path) -> list[str]:
    scenario = load_scenario(name)
    first = next(iter(table.values()))
    start, end = first["window_s"]
    lines = [f"### Scenario `{name}`", "", scenario.data.get("description", "").strip(), "",
             f"Metrics over {start:g}-{end:g} s, per joint (joint 1 / joint 2 / ...):", "",
             "| controller | status | RMS e [rad] | max abs e [rad] | torque TV [N m] | torque power above "
             f"{metrics.CHATTERING_CUTOFF:g} Hz | saturated [s] |",
             "|---|---|---|---|---|---|---|"]
    for label, summary in table.items():
        m = summary["metrics"]
        status = summary["status"] + (f" at {summary['diverged_at']:.3g} s" if summary["diverged_at"] else "")
        playback = f" ([3-D](./{name}/{label}/playback.html))" if html else ""
        lines.append(f"| {label}{playback} | {status} | {_cell(m.get('rms_error', ''), '.2e')} | "
                     f"{_cell(m.get('max_error', ''), '.2e')} | {_cell(m.get('torque_total_variation', ''), '.3g')} | "
                     f"{_cell(m.get('torque_high_frequency_share', ''), '.1%')} | "
                     f"{_cell(m.get('time_in_saturation', ''), '.3g')} |")
    lines += ["", f"![tracking error](./{name}/comparison_error.png)", "",
              f"![torque](./{name}/comparison_torque.png)", ""]
    for signal in ("b_hat", "eta_hat", "N"):
        if (out / name / f"signal_{signal}.png").is_file():
            lines.append(f"![{signal}](./{name}/signal_{signal}.png)")
    return [*lines, ""]
