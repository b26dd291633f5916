"""The report's margins section: the papers' laws on the papers' arms, the designed laws on the UR5 and the Panda.

A reduced set, so that the report stays quick: one axis (the loss of effectiveness of every actuator), a coarser
resolution, and shorter runs (:data:`STUDIES` states each one's settings). Each study is the ``pinsmc margins``
command :meth:`ReportStudy.command` prints, and gives the numbers that command gives (a test checks it).
"""

from __future__ import annotations

import copy
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from pinsmc.margins import MarginSetup, make_setup, robot_scenario, run_margins, text_rows
from pinsmc.scenarios import Scenario, load_scenario, validate_scenario_data
from pinsmc.scenarios.scenario import fit_inherited_window
from pinsmc.sweep.targets import assign

AXIS = "effectiveness"
RESOLUTION = 0.02
"""The bracket's width of the report's searches [1] (the axis's own is 0.01)."""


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

    def study(self) -> MarginSetup:
        return make_setup(self.scenario(), self.laws, [AXIS], resolutions={AXIS: RESOLUTION})

    def command(self) -> list[str]:
        """The ``pinsmc margins`` arguments of the same study."""
        words = ["pinsmc", "margins", self.source, *[f"--controller={law}" for law in self.laws], f"--axis={AXIS}",
                 f"--resolution={AXIS}={RESOLUTION:g}"]
        words += [f"--set={key}={value!r}" for key, value in self.changes]
        if self.period is not None:
            words += [f"--period={self.period:g}", f"--duration={self.duration:g}"]
        if self.lock:
            words += ["--lock", *self.lock]
        return words


STUDIES = (
    ReportStudy("paper000", ("ntsmc2", "antsmc"), (("simulation.duration", 6.0),)),
    ReportStudy("paper001", ("smc", "asmc"), (("simulation.duration", 7.0),)),
    ReportStudy("ur5", ("smc", "antsmc"), period=2e-3, duration=3.0),
    ReportStudy("panda", ("smc", "antsmc"), period=2e-3, duration=3.0,
                lock=("panda_finger_joint1",)),
)
"""The section's studies: paper 000's NTSMC (high bound) and ANTSMC on the two-link arm (6 s runs, window 2-6 s),
paper 001's SMC and ASMC on the 3-DOF arm (7 s, window 5-7 s), the designed SMC and ANTSMC on the UR5 and the
Panda (fingers locked) at 2 ms (3 s, window 1-3 s)."""


def report_margins(studies: tuple[ReportStudy, ...] = STUDIES) -> list[dict[str, Any]]:
    """Every study of ``studies``, in this process: its command and its margins (``Margin.as_dict()``)."""
    found = []
    for entry in studies:
        with tempfile.TemporaryDirectory() as folder:
            outcome = run_margins(entry.study(), folder, executor="serial", progress=False, figures=False)
        found.append({"command": entry.command(), "runs": outcome.runs,
                      "margins": [m.as_dict() for m in outcome.margins]})
    return found


def margins_section(measured: Mapping[str, Any]) -> list[str]:
    """The markdown of the section, from :func:`report_margins`'s value (``measured["margins"]``)."""
    from pinsmc.margins import Margin

    lines = ["## Robustness margins", "",
             "The remaining actuator effectiveness (every joint at once) down to which each law still meets the "
             "specification: completed, max |e| over the metrics window <= 0.05 rad, saturated at most 10 % of "
             "the window, torque RMS above 10 Hz at most 5 % of each effort limit "
             "([docs/margins.md](../docs/margins.md)). A reduced set, so that the report stays quick: a "
             f"resolution of {RESOLUTION:g} and shorter runs; each table is the command above it, which prints "
             "the same numbers. `pinsmc margins ROBOT` searches every designed law on more axes.", ""]
    for study in measured["margins"]:
        margins = [Margin(**{**m, "failed_checks": tuple(m["failed_checks"])}) for m in study["margins"]]
        headers, rows = text_rows(margins)
        lines += [f"`{' '.join(study['command'])}` ({study['runs']} runs):", "",
                  "| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
        lines += ["| " + " | ".join(cell.replace("|", "\\|") for cell in row) + " |" for row in rows]
        lines.append("")
    return lines
