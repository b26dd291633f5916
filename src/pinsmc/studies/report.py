"""The main job: both papers' comparisons, their files and figures, and ``report.md`` with claims vs measurements."""

from __future__ import annotations

import datetime
import functools
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pinsmc import metrics
from pinsmc.artifacts import write_json, write_scenario_results
from pinsmc.io import atomic_write
from pinsmc.scenarios import load_scenario
from pinsmc.simulation import SimulationResult
from pinsmc.studies import wiring_matrix as matrix
from pinsmc.studies.background import Background, default_workers
from pinsmc.studies.claims import CLAIMS, REPRODUCED, SAMPLED, Run, Runs, Verdict, headline, needed_runs
from pinsmc.studies.margins_report import MarginsJob, gather, margin_jobs, margins_section

PAPERS = {
    "000": ("Adaptive nonsingular terminal sliding mode control for robot manipulator with parameter uncertainty "
            "and actuator faults (Mathematical Problems in Engineering, 2021): ANTSMC vs the NTSMC of Feng, Yu & Man "
            "(Automatica, 2002), two-link arm", ("feng2002", "paper000", "paper000_faults")),
    "001": ("Han, Tran & Tran, Adaptive sliding mode control for a robotic manipulator with unknown friction and "
            "unknown control direction (Applied Sciences, 2021): Nussbaum-ASMC vs SMC and ASMC, 3-DOF arm",
            ("paper001", "paper001_joint1", "paper001_joints12", "paper001_all", "paper001_ur5")),
}
"""Paper -> (title line, scenarios the report runs and tabulates)."""
PLAYBACK_FPS = 20.0
"""Frame rate of the report's playbacks [1/s]: smooth enough to follow the arm, and ``make run`` stays under 40 MB."""


def _wiring_matrix(measured: Mapping[str, Any]) -> list[str]:
    """Paper 001: every wiring B = diag(+-1) of the paper's arm, and the Nussbaum-ASMC with a scaled zeta update."""
    return ["### Wiring matrix: every B = diag(+-1) on the paper's arm", "",
            "The paper's 3-link arm and friction, 1 kHz, 10 s; worst-joint RMS |e| over 5-10 s; whether the "
            "logged `direction` ends equal to B (and from when). "
            "[docs/unknown_direction.md](../docs/unknown_direction.md) explains the laws.", "",
            *matrix.markdown_table(measured["wiring_outcomes"]), "",
            f"### The paper's Nussbaum-ASMC with its adaptation scaled (zeta_gain = {matrix.SMALL_ZETA_GAIN:g}) "
            "[[C]](../docs/paper001.md#our-choices)", "",
            "Evaluated continuously (controller inside every RK4 stage) at 1e-4 s, Table 2's gains; the paper's "
            "zeta_gain = 1 diverges in every case (claims above: not reproduced).", "",
            *matrix.nussbaum_small_gain_table(measured["nussbaum_small_gain"]), ""]


SECTION_JOBS: dict[str, Callable[[], Any]] = {"nussbaum_small_gain": matrix.nussbaum_small_gain_runs}
"""What the extra sections measure, by name: each a job of its own (it may run in another process). The
sections also have ``"wiring_outcomes"``: the wiring table, whose cases are jobs of their own
(:class:`WiringCase`) but for the wirings a scenario of the report runs as it is (taken from that run); and
``"margins"``: the margins section's studies, each law of each a job of its own
(:class:`pinsmc.studies.margins_report.MarginsJob`)."""
SECTIONS: dict[str, tuple[Callable[[Mapping[str, Any]], list[str]], ...]] = {"000": (), "001": (_wiring_matrix,)}
"""Paper -> extra report sections, each ``section(measured)`` giving markdown lines (after the claims) from the
values of :data:`SECTION_JOBS`, ``"wiring_outcomes"`` and ``"margins"``."""


@dataclass(frozen=True)
class WiringCase:
    """A job's key: one case of the wiring table (:func:`pinsmc.studies.wiring_matrix.paper001_outcome`)."""

    label: str
    signs: tuple[float, ...]


@dataclass(frozen=True)
class ReportOutcome:
    """What the report found: the verdict of every claim, where the report is, and what it measured."""

    path: Path
    verdicts: tuple[Verdict, ...]
    results: Runs
    measured: Mapping[str, Any]
    """The extra sections' values, by the names of :data:`SECTION_JOBS`, ``"wiring_outcomes"`` and ``"margins"``."""

    @property
    def all_claims_hold(self) -> bool:
        """True when every verdict is the expected one (the one the test suite checks)."""
        return all(v.as_expected for v in self.verdicts)


Progress = Callable[[str], Callable[[str], Callable[[float], None]]]
"""``progress(what)(label)`` gives the progress callback of one run (see :func:`pinsmc.simulate`); ``what`` is
``"scenario NAME"``, or the background jobs (each bar completes when its value is known)."""


def run_scenarios(names: tuple[str, ...], out: Path, progress: Progress | None = None, html: bool = False
                  ) -> tuple[dict[Run, SimulationResult], dict[str, dict[str, Any]]]:
    """Run every controller of each scenario, writing its files under ``out`` as ``pinsmc run`` does."""
    runs, tables = {}, {}
    for name in names:
        scenario = load_scenario(name)
        results = scenario.run(progress=progress(f"scenario {name}") if progress else None)
        tables[name] = write_scenario_results(scenario, results, out, html_fps=PLAYBACK_FPS if html else None)
        runs.update({Run(name, label): result for label, result in results.items()})
    return runs, tables


def write_report(out: Path, html: bool = False, progress: Progress | None = None,
                 workers: int | None = None) -> ReportOutcome:
    """Run both papers' scenarios and the claims' extra runs, judge every claim, write ``out/report.md``.

    Also writes ``out/claims.json`` (every check's number) and each scenario's files. The claims' extra runs
    and the extra sections' measurements are jobs for ``workers`` other processes (default: one per other
    core; 0: all here) while this process runs the scenarios and draws their figures
    (:mod:`pinsmc.studies.background`); the numbers are the same either way. A case of the wiring table that
    a scenario of the report runs as it is (B = I and the three miswired scenarios) is read from that run.
    """
    names = tuple(n for _, scenarios in PAPERS.values() for n in scenarios)
    scenario_runs = {Run(name, label) for name in names for label in load_scenario(name).labels}
    wired = {signs: name for signs, name in matrix.scenario_wirings().items() if name in names}
    wiring_jobs = {WiringCase(label, signs): functools.partial(matrix.paper001_outcome, label, signs)
                   for label in matrix.TABLE_CONTROLLERS for signs in matrix.all_wirings(3) if signs not in wired}
    extra = sorted((run for run in needed_runs() if run not in scenario_runs), key=lambda run: run.mode == SAMPLED)
    # The long jobs first (the workers take the front), the short ones last (this process takes the back when
    # its scenarios are done), so that the last job to finish is a short one.
    jobs: dict[Any, Callable[[], Any]] = {**SECTION_JOBS, **margin_jobs(),
                                          **{run: functools.partial(_simulate_detached, run) for run in extra},
                                          **wiring_jobs}
    with Background(jobs, default_workers() if workers is None else workers) as background:
        where = f"in {background.workers} background worker(s)" if background.workers else "after the scenarios"
        bars = progress(f"{len(jobs)} jobs {where}: the claims' extra runs, the wiring matrix, the margins") \
            if progress else None
        runs, tables = run_scenarios(names, out, progress, html)
        measured = background.values(on_done=None if bars is None else lambda key: bars(_job_label(key))(1.0))
    runs.update({key: value for key, value in measured.items() if isinstance(key, Run)})
    out.mkdir(parents=True, exist_ok=True)
    verdicts = tuple(claim.evaluate(runs) for claim in CLAIMS)
    write_json(out / "claims.json", [_claim_json(v) for v in verdicts])
    known = {(key.label, key.signs): value for key, value in measured.items() if isinstance(key, WiringCase)}
    known.update({(label, signs): matrix.outcome(runs[Run(name, label)], signs, window=matrix.TABLE_WINDOW)
                  for signs, name in wired.items() for label in matrix.TABLE_CONTROLLERS})
    sections = {**{key: measured[key] for key in SECTION_JOBS},
                "wiring_outcomes": matrix.paper001_outcomes(known=known),  # every case known: nothing runs here
                "margins": gather({key: value for key, value in measured.items() if isinstance(key, MarginsJob)})}
    text = _markdown(tables, verdicts, sections, html, out)
    path = atomic_write(out / "report.md", lambda stream: stream.write(text.encode()))
    return ReportOutcome(path, verdicts, runs, sections)


def _simulate_detached(run: Run) -> SimulationResult:
    """``run.simulate()`` without the in-memory robot, so that the result pickles (it rebuilds on demand)."""
    result = run.simulate()
    result.robot = None
    return result


def _job_label(key: Any) -> str:
    """A background job's name in progress bars: ``scenario (mode) label``, or the section's measurement."""
    if isinstance(key, WiringCase):
        return f"wiring table: {key.label}, B = diag({', '.join(f'{b:+.0f}' for b in key.signs)})"
    if isinstance(key, MarginsJob):
        return f"margins: {key.law} on {key.study.source}"
    return f"{key.scenario} ({key.mode}) {key.label}" if isinstance(key, Run) else str(key)


def _claim_json(v: Verdict) -> dict[str, Any]:
    checks = [{"check": c.text, "measured": _json_number(value), "condition": c.condition, "held": held,
               "other_mode": None if other is None else _json_number(other)}
              for c, value, held, other in zip(v.claim.checks, v.values, v.held, v.other_values, strict=True)]
    return {"key": v.claim.key, "paper": v.claim.paper, "source": v.claim.source, "claim": v.claim.statement,
            "outcome": v.outcome, "expected": v.claim.expected, "as_expected": v.as_expected, "checks": checks,
            "note": v.claim.note, "observed": v.observed}


def _escape(text: str) -> str:
    return text.replace("|", "\\|")


def _json_number(value: float) -> float | str:
    return value if np.isfinite(value) else str(value)


def _format(value: float | None, unit: str) -> str:
    if value is None:
        return ""
    if np.isnan(value):
        return "n/a (diverged)"
    if not np.isfinite(value):
        return "never (completed)" if unit == "s" else "inf (diverged)"
    return f"{value:.4g} {unit}".strip()


def _cell(values: Any, fmt: str) -> str:
    if isinstance(values, list):
        return " / ".join("n/a" if v is None else format(v, fmt) for v in values)
    return str(values)


def _claims_table(verdicts: list[Verdict]) -> list[str]:
    lines = ["| claim | verdict | check | measured | needed | check holds | continuous mode |",
             "|---|---|---|---|---|---|---|"]
    for v in verdicts:
        verdict = v.outcome if v.outcome == REPRODUCED else f"**{v.outcome}**"
        if not v.as_expected:
            verdict += f" (the tests expect {v.claim.expected})"
        for i, (check, value, held, other) in enumerate(zip(v.claim.checks, v.values, v.held, v.other_values,
                                                            strict=True)):
            first = i == 0
            other_text = ""
            if check.other_mode is not None and other is not None:
                other_text = f"{_format(other, check.unit)} ({'holds' if check.holds(other) else 'fails'})"
            lines.append(f"| {_escape(v.claim.statement) if first else ''} | {verdict if first else ''} | "
                         f"{_escape(check.text)} | {_format(value, check.unit)} | {_escape(check.condition)} | "
                         f"{'yes' if held else '**no**'} | {other_text} |")
    lines.append("")
    for v in verdicts:
        for text in (v.observed, v.claim.note):
            if text:
                lines.append(f"- *{v.claim.statement}*: {text}.")
    return [*lines, ""]


def _markdown(tables: Mapping[str, Mapping[str, Any]], verdicts: tuple[Verdict, ...], measured: Mapping[str, Any],
              html: bool, out: Path) -> str:
    lines = ["# pinsmc: the two papers reproduced", "", headline(verdicts), "",
             f"Written by `pinsmc report` (`make run`) on {datetime.date.today().isoformat()}. Every number below "
             "was measured by this run. A claim is *reproduced* when every check holds, *partly reproduced* when "
             "some do, *not reproduced* when none does. Checks are judged in the papers' setting (the controller "
             "sampled at the paper's step, zero-order hold) unless the check says \"variable step\" "
             "(scipy's error-controlled DOP853, the kin of MATLAB's ode45); the continuous-mode column shows the "
             "same number with the controller evaluated in every integrator stage, where it was measured. The "
             "thresholds are defined once, in `pinsmc.studies.claims`, for this report and the tests. Mathematics "
             "and every choice of ours: [docs/paper000.md](../docs/paper000.md), "
             "[docs/paper001.md](../docs/paper001.md); the scenario files are in `src/pinsmc/studies/data/`.", ""]
    for paper, (title, scenarios) in PAPERS.items():
        chosen = [v for v in verdicts if v.claim.paper == paper]
        lines += [f"## Paper {paper}: {title}", "", "### The paper's claims and what this run measured", "",
                  *_claims_table([v for v in chosen if v.claim.source == "paper"])]
        ours = [v for v in chosen if v.claim.source == "ours"]
        if ours:
            lines += ["### Our extensions (claims of ours, not the paper's)", "", *_claims_table(ours)]
        for section in SECTIONS.get(paper, ()):
            lines += section(measured)
        for name in scenarios:
            lines += _scenario_section(name, tables[name], html, out)
    lines += margins_section(measured)
    lines += ["## Notes", "",
              "- Torque total variation is summed sample to sample over the log (0.5 ms or 1 ms). A sampled "
              "sliding-mode law alternates at the sampling rate, so most of a sampled run's total is that "
              "alternation; the continuous-mode column shows how much (docs/simulation.md). Total variation and "
              f"the spectral measure (the share of the torque's power above {metrics.CHATTERING_CUTOFF:g} Hz, "
              "[docs/metrics.md](../docs/metrics.md)) are computed from the torque at every control sample, "
              "whatever the log keeps; each chattering claim judges total variation and the torque's RMS above "
              f"{metrics.CHATTERING_CUTOFF:g} Hz, on the same threshold.",
              "- `monitoring_smc` and `direction_asmc` are our designs, deviations from paper 001 "
              "([docs/unknown_direction.md](../docs/unknown_direction.md)); `nussbaum_asmc` is the paper's law "
              "literally; `asmc_banded` is the ASMC with our sampling-aware band, which `han_direction_asmc` "
              "reduces to with B = I.", ""]
    return "\n".join(lines)


def _scenario_section(name: str, table: Mapping[str, Any], html: bool, out: Path) -> list[str]:
    scenario = load_scenario(name)
    first = next(iter(table.values()))
    start, end = first["window_s"]
    lines = [f"### Scenario `{name}`", "", scenario.data.get("description", "").strip(), "",
             f"Metrics over {start:g}-{end:g} s, per joint (joint 1 / joint 2 / ...):", "",
             "| controller | status | RMS e [rad] | max abs e [rad] | torque TV [N m] | torque power above "
             f"{metrics.CHATTERING_CUTOFF:g} Hz | torque RMS above {metrics.CHATTERING_CUTOFF:g} Hz [N m] | "
             "saturated [s] |",
             "|---|---|---|---|---|---|---|---|"]
    for label, summary in table.items():
        m = summary["metrics"]
        status = summary["status"] + (f" at {summary['diverged_at']:.3g} s" if summary["diverged_at"] else "")
        playback = f" ([3-D](./{name}/{label}/playback.html))" if html else ""
        lines.append(f"| {label}{playback} | {status} | {_cell(m.get('rms_error', ''), '.2e')} | "
                     f"{_cell(m.get('max_error', ''), '.2e')} | {_cell(m.get('torque_total_variation', ''), '.3g')} | "
                     f"{_cell(m.get('torque_high_frequency_share', ''), '.1%')} | "
                     f"{_cell(m.get('torque_high_frequency_rms', ''), '.3g')} | "
                     f"{_cell(m.get('time_in_saturation', ''), '.3g')} |")
    if html:
        lines += ["", f"[All controllers side by side in 3-D](./{name}/comparison.html)"]
    lines += ["", f"![tracking error](./{name}/comparison_error.png)", "",
              f"![torque](./{name}/comparison_torque.png)", ""]
    for signal in ("direction", "b_hat", "eta_hat", "N"):
        if (out / name / f"signal_{signal}.png").is_file():
            lines.append(f"![{signal}](./{name}/signal_{signal}.png)")
    return [*lines, ""]
