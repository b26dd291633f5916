"""Wiring matrices: unknown-direction controllers against every (or a seeded sample of) actuator wiring.

Used by the wiring-matrix tests (the robot matrix of docs/design.md plus a wiring ``B = diag(signs)``) and
by the wiring-matrix table of the paper-001 report (the paper's 3-link arm with its friction, its 8 wirings).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from pinsmc import metrics
from pinsmc.simulation import SimulationResult


def all_wirings(nv: int) -> list[tuple[float, ...]]:
    """Every ``B = diag(+-1)`` of an ``nv``-joint arm, ``B = I`` first."""
    return [tuple(1.0 - 2.0 * b for b in bits) for bits in itertools.product((0, 1), repeat=nv)]


def random_wirings(nv: int, count: int, seed: int) -> list[tuple[float, ...]]:
    """``count`` seeded random wirings of an ``nv``-joint arm (each sign +-1 with probability 1/2)."""
    rng = np.random.default_rng(seed)
    return [tuple(float(b) for b in rng.choice((-1.0, 1.0), size=nv)) for _ in range(count)]


@dataclass(frozen=True)
class CaseOutcome:
    """What a wiring case measured: completion, errors and whether ``direction`` matched ``B``."""

    signs: tuple[float, ...]
    completed: bool
    diverged_at: float | None
    max_error: float
    rms_error: float
    direction_right_after: float | None
    """The time [s] from which ``direction`` equals ``B`` on every joint (None: not at the end)."""

    @property
    def direction_right(self) -> bool:
        return self.direction_right_after is not None


def outcome(result: SimulationResult, signs: Sequence[float], window: tuple[float, float] = (6.0, 10.0)
            ) -> CaseOutcome:
    """Summarise one run: max and RMS |e| over ``window`` (worst joint), and when ``direction`` settled."""
    truth = np.asarray(signs, dtype=float)
    diverged = not result.success
    max_e = math.inf if diverged else float(metrics.max_error(result, *window).max())
    rms_e = math.inf if diverged else float(metrics.rms_error(result, *window).max())
    settled: float | None = None
    direction = result.signals.get("direction")
    if direction is not None and len(direction) and not diverged:
        wrong = np.any(direction != truth, axis=1)
        if not wrong[-1]:
            last = np.flatnonzero(wrong)
            settled = float(result.t[last[-1] + 1]) if last.size else float(result.t[0])
    return CaseOutcome(tuple(float(b) for b in truth), not diverged,
                       result.diverged_at if diverged else None, max_e, rms_e, settled)


TABLE_CONTROLLERS = ("nussbaum_asmc", "monitoring_smc", "direction_asmc")
"""The unknown-direction laws of the paper-001 scenario, as labelled there."""


Outcomes = dict[tuple[str, tuple[float, ...]], CaseOutcome]
"""(controller label, wiring) -> what the case measured."""


TABLE_WINDOW = (5.0, 10.0)
"""The window of the table's errors [s]: the second half of the paper's 10 s."""


def paper001_outcome(label: str, signs: tuple[float, ...]) -> CaseOutcome:
    """Controller ``label`` of the paper-001 scenario on the paper's 3-link arm and friction, wiring ``signs``."""
    from pinsmc.studies.paper001 import paper001_case

    return outcome(paper001_case(label, signs).run(), signs, window=TABLE_WINDOW)


def scenario_wirings() -> dict[tuple[float, ...], str]:
    """The table's wirings that a shipped paper-001 scenario runs as it is: wiring -> scenario name."""
    from pinsmc.studies import paper001

    return {paper001.WIRING_CASES[case]: name for case, name in paper001.SCENARIOS.items()}


def paper001_outcomes(controllers: Sequence[str] = TABLE_CONTROLLERS,
                      known: Mapping[tuple[str, tuple[float, ...]], CaseOutcome] | None = None) -> Outcomes:
    """Each controller of the paper-001 scenario on the paper's 3-link arm, its friction, every wiring (1 kHz, 10 s).

    ``known``: outcomes already measured (e.g. from a scenario's own run of the same case), taken as they are.
    """
    known = known or {}
    return {(label, signs): known[label, signs] if (label, signs) in known else paper001_outcome(label, signs)
            for label in controllers for signs in all_wirings(3)}


def markdown_table(outcomes: Outcomes) -> list[str]:
    """Controllers x wirings: status, worst-joint RMS |e| over 5-10 s [rad], and whether ``direction`` ends right."""
    wirings = sorted({signs for _, signs in outcomes}, key=lambda w: [-b for b in w])
    labels = list(dict.fromkeys(label for label, _ in outcomes))
    header = ["controller", *("B = diag(" + ", ".join(f"{b:+.0f}" for b in w) + ")" for w in wirings)]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for label in labels:
        cells = [f"`{label}`"]
        for signs in wirings:
            case = outcomes[label, signs]
            if not case.completed:
                cells.append(f"diverged at {case.diverged_at:.3g} s")
                continue
            verdict = "right" if case.direction_right else "**wrong**"
            settled = f" from {case.direction_right_after:.3g} s" if case.direction_right else ""
            cells.append(f"completed, RMS {case.rms_error:.2e} rad, direction {verdict}{settled}")
        lines.append("| " + " | ".join(cells) + " |")
    return lines


SMALL_ZETA_GAIN = 0.01
"""The scaled Nussbaum adaptation gain of the report's second table [C]."""


def nussbaum_small_gain_runs(zeta_gain: float = SMALL_ZETA_GAIN, dt: float = 1e-4) -> dict[str, SimulationResult]:
    """``nussbaum_asmc`` with ``zeta_gain`` on the paper's 4 wiring cases, evaluated continuously at ``dt`` [s].

    Logged every millisecond; each result without its in-memory robot, so that it pickles (it rebuilds on
    demand: :meth:`SimulationResult.load_robot`).
    """
    from pinsmc.studies import paper001

    results = {}
    for wiring in ("healthy", *paper001.MISWIRED_CASES):
        result = paper001.paper001_case("nussbaum_asmc", wiring, mode="continuous", dt=dt, zeta_gain=zeta_gain).run(
            log_every=max(1, round(1e-3 / dt)))
        result.robot = None
        results[wiring] = result
    return results


def nussbaum_small_gain_table(results: dict[str, SimulationResult]) -> list[str]:
    """The runs of :func:`nussbaum_small_gain_runs` as a table: outcome, RMS e over 5-10 s, final N, direction."""
    from pinsmc.studies import paper001

    lines = ["| wiring | outcome | RMS e over 5-10 s [rad] | final N | direction right |", "|---|---|---|---|---|"]
    for wiring, result in results.items():
        signs = paper001.WIRING_CASES[wiring]  # read from the scenario files on first use
        case = outcome(result, signs, window=(5.0, 10.0))
        if not case.completed:
            lines.append(f"| {wiring} | diverged at {case.diverged_at:.4g} s | | | |")
            continue
        rms = " / ".join(f"{x:.2e}" for x in metrics.rms_error(result, 5.0, 10.0))
        final_n = " / ".join(f"{x:.3g}" for x in result.signals["N"][-1])
        lines.append(f"| {wiring} | completed | {rms} | {final_n} | {'yes' if case.direction_right else 'no'} |")
    return lines
