"""The report's margins section: the papers' laws on the papers' arms, the designed laws on the UR5 and the Panda.

A reduced set, so that the report stays quick: one axis (the loss of effectiveness of every actuator), a coarser
resolution, fewer checks and shorter runs (:data:`RESOLUTION`, :data:`CHECKS`, and :data:`STUDIES` for each one's
runs). Each study is the ``pinsmc margins`` command :meth:`ReportStudy.command` prints, and gives the numbers that
command gives (a test checks it). Every law of a study is a job of its own (:func:`margin_jobs`, for the report's
background workers): a search sees only its own law's runs, so a law searched alone gives the numbers it gives
beside the others.
"""

from __future__ import annotations

import copy
import functools
import tempfile
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from pinsmc.margins import MarginSetup, make_setup, robot_scenario, run_margins, text_rows
from pinsmc.scenarios import Scenario, load_scenario, validate_scenario_data
from pinsmc.scenarios.scenario import fit_inherited_window
from pinsmc.sweep.targets import assign

AXIS = "effectiveness"
RESOLUTION = 0.05
"""The bracket's width of the report's searches [1] (the axis's own is 0.01)."""
CHECKS = 2
"""Runs below each margin that must pass too (the command's default is 3)."""


@dataclass(frozen=True)
class ReportStudy:
    """One study of the section: a shipped scenario (``changes`` to its keys) or a robot (``period``, ``duration``)."""

    source: str
    laws: tuple[str, ...]
    changes: tuple[tuple[str, float], ...] = ()
    period: float | None = None
    duration: float | None = None
    lock: tuple[str, ...] = ()

    def scenario(self) -> Scenario:
        """The base scenario."""
        if self.period is None:
            base = load_scenario(self.source)
            data = copy.deepcopy(dict(base.data))
            for key, value in self.changes:
                assign(data, key, value)
            if any(key == "simulation.duration" for key, _ in self.changes):
                data, _ = fit_inherited_window(data, "simulation.duration", base.path)
            return validate_scenario_data(data, base.name, base.path)
        return robot_scenario(self.source, self.laws, period=self.period, duration=self.duration or 4.0,
                              lock=self.lock)

    def study(self, laws: tuple[str, ...] | None = None) -> MarginSetup:
        """The setup of ``laws`` (default: every law of the study) on the study's base scenario."""
        return make_setup(self.scenario(), laws or self.laws, [AXIS], resolutions={AXIS: RESOLUTION},
                          checks=CHECKS)

    def command(self) -> list[str]:
        """The ``pinsmc margins`` arguments of the same study."""
        words = ["pinsmc", "margins", self.source, *[f"--controller={law}" for law in self.laws], f"--axis={AXIS}",
                 f"--resolution={AXIS}={RESOLUTION:g}", f"--checks={CHECKS}"]
        words += [f"--set={key}={value!r}" for key, value in self.changes]
        if self.period is not None:
            words += [f"--period={self.period:g}", f"--duration={self.duration:g}"]
        if self.lock:
            words += ["--lock", *self.lock]
        return words


STUDIES = (
    ReportStudy("paper000", ("ntsmc2", "antsmc"), (("simulation.duration", 4.0),)),
    ReportStudy("paper001", ("smc", "asmc"), (("simulation.duration", 6.0),)),
    ReportStudy("ur5", ("smc", "antsmc"), period=2e-3, duration=3.0),
    ReportStudy("panda", ("smc", "antsmc"), period=2e-3, duration=3.0,
                lock=("panda_finger_joint1",)),
)
"""The section's studies: paper 000's NTSMC (high bound) and ANTSMC on the two-link arm (4 s runs, window 2-4 s),
paper 001's SMC and ASMC on the 3-DOF arm (6 s, window 5-6 s), the designed SMC and ANTSMC on the UR5 and the
Panda (fingers locked) at 2 ms (3 s, window 1-3 s)."""


@dataclass(frozen=True)
class MarginsJob:
    """A job's key: the search of one law of one study (:func:`margin_jobs`)."""

    study: ReportStudy
    law: str


def law_margins(study: ReportStudy, law: str) -> dict[str, Any]:
    """The search of ``law`` alone on ``study``, in this process: its runs and its margins (``Margin.as_dict()``)."""
    with tempfile.TemporaryDirectory() as folder:
        outcome = run_margins(study.study((law,)), folder, executor="serial", progress=False, figures=False)
    return {"runs": outcome.runs, "margins": [m.as_dict() for m in outcome.margins]}


def margin_jobs(studies: tuple[ReportStudy, ...] = STUDIES) -> dict[MarginsJob, Callable[[], dict[str, Any]]]:
    """One job per study and law, in the studies' order (the costliest, paper 000's, first)."""
    return {MarginsJob(study, law): functools.partial(law_margins, study, law)
            for study in studies for law in study.laws}


def gather(values: Mapping[MarginsJob, Mapping[str, Any]],
           studies: tuple[ReportStudy, ...] = STUDIES) -> list[dict[str, Any]]:
    """Each study's command, runs and margins (its laws in order) from the values of :func:`margin_jobs`.

    A run's key names its controller, so the laws share no run: a study's runs are the sum of its laws'.
    """
    found = []
    for study in studies:
        parts = [values[MarginsJob(study, law)] for law in study.laws]
        found.append({"command": study.command(), "runs": sum(part["runs"] for part in parts),
                      "margins": [m for part in parts for m in part["margins"]]})
    return found


def report_margins(studies: tuple[ReportStudy, ...] = STUDIES) -> list[dict[str, Any]]:
    """Every study of ``studies``, in this process: its command, runs and margins (:func:`gather`)."""
    return gather({key: job() for key, job in margin_jobs(studies).items()}, studies)


def margins_section(measured: Mapping[str, Any]) -> list[str]:
    """The markdown of the section, from :func:`report_margins`'s value (``measured["margins"]``)."""
    from pinsmc.margins import Margin

    lines = ["## Robustness margins", "",
             "The remaining actuator effectiveness (every joint at once) down to which each law still meets the "
             "specification: completed, max |e| over the metrics window <= 0.05 rad, saturated at most 10 % of "
             "the window, torque RMS above 10 Hz at most 5 % of each effort limit "
             "([docs/margins.md](../docs/margins.md)). A reduced set, so that the report stays quick: a "
             f"resolution of {RESOLUTION:g} (the axis's own is 0.01), {CHECKS} checks below each margin (the "
             "command's default is 3) and shorter runs; each table is the command above it, which prints the same "
             "numbers. `pinsmc margins ROBOT` searches every designed law on more axes.", ""]
    for study in measured["margins"]:
        margins = [Margin(**{**m, "failed_checks": tuple(m["failed_checks"])}) for m in study["margins"]]
        headers, rows = text_rows(margins)
        lines += [f"`{' '.join(study['command'])}` ({study['runs']} runs):", "",
                  "| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
        lines += ["| " + " | ".join(cell.replace("|", "\\|") for cell in row) + " |" for row in rows]
        lines.append("")
    return lines
