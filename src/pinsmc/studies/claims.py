"""The papers' claims as checks on simulation results: what the paper says, what we measure, the verdict.

A :class:`Claim` is one statement of a paper (or of ours, ``source="ours"``), judged by one or more
:class:`Check` s, each a number measured on named runs and compared with a threshold defined here once: the
report and the tests (``tests/test_claims.py``) use these definitions. A claim is *reproduced* when every
check holds, *partly reproduced* when some do, *not reproduced* when none does. Checks are judged in the
simulation mode of the paper's setting (both papers give a fixed step or a sampling time: ``"sampled"``);
where the other mode (``"continuous"``) gives a different outcome the check also measures it, for the
report to show (docs/simulation.md). The chattering checks take a measure from :data:`CHATTER_MEASURES`
(one check per measure). ``expected`` is the verdict the test suite checks the claim against.
"""

from __future__ import annotations

import operator
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from pinsmc import metrics
from pinsmc.scenarios import load_scenario
from pinsmc.simulation import SimulationResult
from pinsmc.studies.case import Case, make_case

REPRODUCED, PARTLY, NOT_REPRODUCED = "reproduced", "partly reproduced", "not reproduced"
OUTCOMES = (REPRODUCED, PARTLY, NOT_REPRODUCED)
SAMPLED, CONTINUOUS, VARIABLE_STEP = "sampled", "continuous", "variable step"
CONTINUOUS_DT = {"paper000": 5e-4, "paper001": 5e-5}
"""Plant step [s] of a continuous-mode run, by paper family: paper 000's own step; 50 us for paper 001's
1 kHz sign terms (docs/simulation.md) [C]."""
VARIABLE_STEP_SOLVER = {"integrator": "DOP853", "rtol": 1e-6, "atol": 1e-8}
"""A ``"variable step"`` run: continuous mode with scipy's error-controlled DOP853 (the kin of MATLAB's ode45,
the papers' usual setting), output every millisecond (docs/simulation.md) [C]."""


@dataclass(frozen=True)
class Run:
    """One simulation a claim needs: a controller of a shipped scenario, optionally varied.

    ``mode`` ``"sampled"`` is the scenario's own setting; ``"continuous"`` uses :data:`CONTINUOUS_DT`;
    ``"variable step"`` is continuous with :data:`VARIABLE_STEP_SOLVER`, its output every millisecond.
    ``duration`` [s] shortens (or lengthens) the run; ``overrides`` replace controller parameters;
    ``without`` removes plant effects by type (e.g. ``("saturation",)``).
    """

    scenario: str
    label: str
    mode: str = SAMPLED
    duration: float | None = None
    overrides: tuple[tuple[str, Any], ...] = ()
    without: tuple[str, ...] = ()

    def case(self) -> Case:
        """The :class:`~pinsmc.studies.case.Case` that simulates this run (continuous runs logged every ms at most)."""
        scenario = load_scenario(self.scenario)
        if self.without:
            scenario = scenario.replace(effects=[dict(e) for e in scenario.data.get("effects", [])
                                                 if e["type"] not in self.without])
        if self.mode == CONTINUOUS:
            dt = CONTINUOUS_DT[self.scenario.split("_")[0]]
            solver: dict[str, Any] = {"mode": CONTINUOUS, "dt": dt, "log_every": max(1, round(1e-3 / dt))}
        elif self.mode == VARIABLE_STEP:
            solver = {"mode": CONTINUOUS, "dt": 1e-3, **VARIABLE_STEP_SOLVER}  # dt: the output grid
        else:
            solver = {}
        if solver:
            scenario = scenario.replace(simulation={**scenario.data["simulation"], **solver})
        return make_case(scenario, self.label, duration=self.duration, **dict(self.overrides))

    def simulate(self, progress: Callable[[float], None] | None = None) -> SimulationResult:
        """Simulate; ``progress`` as in :func:`simulate`."""
        result = self.case().run(progress=progress)
        result.metadata["scenario"], result.metadata["controller_label"] = self.scenario, self.label
        return result


Runs = Mapping[Run, SimulationResult]
Measure = Callable[[Runs], float]
_COMPARE = {"<=": operator.le, ">=": operator.ge, "<": operator.lt, ">": operator.gt, "==": operator.eq}


@dataclass(frozen=True)
class Check:
    """One measured number of a claim and the threshold it must meet."""

    text: str
    runs: tuple[Run, ...]
    measure: Measure
    compare: str
    threshold: float
    unit: str = ""
    other_mode: Check | None = None
    """The same measure in the other simulation mode: shown next to the verdict, never judged."""

    @property
    def condition(self) -> str:
        """The threshold as text, e.g. ``">= 10 x"`` (``"never (completes)"`` for a time that must be infinite)."""
        if self.compare == "==" and self.threshold == float("inf"):
            return "never (completes)"
        return f"{self.compare} {self.threshold:.3g} {self.unit}".strip()

    def holds(self, value: float) -> bool:
        """True when ``value`` meets the threshold (NaN never does)."""
        return not np.isnan(value) and bool(_COMPARE[self.compare](value, self.threshold))


@dataclass(frozen=True)
class Claim:
    """One claim and the checks that judge it."""

    key: str
    paper: str
    statement: str
    checks: tuple[Check, ...]
    expected: str
    source: str = "paper"
    note: str = ""
    observe: Callable[[Runs], str] | None = None
    """A sentence describing what the runs show (e.g. when tracking was lost), for the report."""

    @property
    def judged_runs(self) -> tuple[Run, ...]:
        """The runs the verdict depends on (the other mode's left out)."""
        return tuple(dict.fromkeys(run for check in self.checks for run in check.runs))

    @property
    def runs(self) -> tuple[Run, ...]:
        """Every run the checks need (the other mode's included), in first-use order."""
        needed: list[Run] = []
        for check in self.checks:
            for other in (check, check.other_mode):
                for run in other.runs if other is not None else ():
                    if run not in needed:
                        needed.append(run)
        return tuple(needed)

    def evaluate(self, runs: Runs) -> Verdict:
        """Measure and judge every check on ``runs`` (the other mode's numbers only where its runs are given)."""
        values = tuple(float(check.measure(runs)) for check in self.checks)
        others = tuple(float(c.other_mode.measure(runs))
                       if c.other_mode is not None and all(r in runs for r in c.other_mode.runs) else None
                       for c in self.checks)
        return Verdict(self, values, tuple(c.holds(v) for c, v in zip(self.checks, values, strict=True)), others,
                       self.observe(runs) if self.observe is not None else "")


@dataclass(frozen=True)
class Verdict:
    """A judged claim: each check's number and outcome."""

    claim: Claim
    values: tuple[float, ...]
    held: tuple[bool, ...]
    other_values: tuple[float | None, ...] = ()
    observed: str = ""

    @property
    def outcome(self) -> str:
        """``"reproduced"``, ``"partly reproduced"`` or ``"not reproduced"``."""
        return REPRODUCED if all(self.held) else PARTLY if any(self.held) else NOT_REPRODUCED

    @property
    def as_expected(self) -> bool:
        """True when the outcome is the expected verdict (:attr:`Claim.expected`, which the test suite checks)."""
        return self.outcome == self.claim.expected


# ------------------------------------------------------------------------------------------ measures
def _result(runs: Runs, run: Run) -> SimulationResult:
    return runs[run]


def worst_error(run: Run, start: float, end: float) -> Measure:
    """Largest |e_i| [rad] over joints and ``[start, end]`` (inf when the run diverged before ``end``)."""
    def measure(runs: Runs) -> float:
        result = _result(runs, run)
        if not result.success and (result.diverged_at or 0.0) < min(end, result.metadata["duration"]):
            return float("inf")
        return float(metrics.max_error(result, start, end).max())

    return measure


def ratio(numerator: Measure, denominator: Measure) -> Measure:
    """``numerator / denominator``."""
    return lambda runs: numerator(runs) / denominator(runs)


def convergence_time(run: Run, tolerance: float) -> Measure:
    """First time [s] at which every |e_i| is below ``tolerance`` [rad] (inf: never)."""
    def measure(runs: Runs) -> float:
        result = _result(runs, run)
        below = np.abs(result.error).max(axis=1) < tolerance
        return float(result.t[np.argmax(below)]) if below.any() else float("inf")

    return measure


def rms_second_half(run: Run) -> Measure:
    """Largest per-joint RMS |e| [rad] over the second half of the run (inf when it diverged)."""
    def measure(runs: Runs) -> float:
        result = _result(runs, run)
        if not result.success:
            return float("inf")
        duration = result.metadata["duration"]
        return float(metrics.rms_error(result, duration / 2, duration).max())

    return measure


def diverged_at(run: Run) -> Measure:
    """Time of divergence [s] (inf when the run completed)."""
    def measure(runs: Runs) -> float:
        result = _result(runs, run)
        return float("inf") if result.success or result.diverged_at is None else float(result.diverged_at)

    return measure


ChatterMeasure = Callable[[SimulationResult, float, float], np.ndarray]
CHATTER_MEASURES: dict[str, ChatterMeasure] = {
    "torque total variation": metrics.torque_total_variation,
    f"torque RMS above {metrics.CHATTERING_CUTOFF:g} Hz": metrics.torque_high_frequency_rms,
}
"""Per-joint chattering measures of the commanded torque over ``[start, end]`` [s]: each chattering claim has
one check per entry, judged on the same threshold: the ratio of two runs' values (docs/metrics.md)."""


def chatter_ratio(name: str, run: Run, reference: Run, start: float, end: float, combine: str) -> Measure:
    """Per-joint ratio of chattering measure ``name``, run / reference, reduced by ``combine`` ("min", "max")."""
    chatter = CHATTER_MEASURES[name]

    def measure(runs: Runs) -> float:
        a, b = _result(runs, run), _result(runs, reference)
        if not (a.success and b.success):
            return float("nan")
        return float(getattr(np, combine)(chatter(a, start, end) / chatter(b, start, end)))

    return measure


def saturated_time(run: Run, start: float, end: float) -> Measure:
    """Shortest per-joint time [s] at the saturation limit over ``[start, end]``."""
    return lambda runs: float(np.min(metrics.time_in_saturation(_result(runs, run), start, end)))


def estimate_growth(run: Run, signal: str) -> Measure:
    """Smallest final / initial ratio of an adaptive estimate's components."""
    def measure(runs: Runs) -> float:
        values = _result(runs, run).signals[signal]
        return float(np.min(values[-1] / values[0]))

    return measure


def late_growth(run: Run, signal: str, start: float) -> Measure:
    """Largest share of an estimate's total change made after ``start`` [s] (0: settled, 1: all of it late)."""
    def measure(runs: Runs) -> float:
        result = _result(runs, run)
        values = result.signals[signal]
        late = values[-1] - values[np.searchsorted(result.t, start)]
        return float(np.max(late / np.maximum(values[-1] - values[0], 1e-12)))

    return measure


def gain_over_fixed(run: Run, fixed: Run, start: float = 0.0) -> Measure:
    """Largest ratio of the ASMC gain eta_hat after ``start`` [s] to the SMC's fixed eta."""
    def measure(runs: Runs) -> float:
        result = _result(runs, run)
        eta = np.asarray(_result(runs, fixed).metadata["controller_parameters"]["eta"], dtype=float)
        return float(np.max(result.signals["eta_hat"][result.t >= start].max(axis=0) / eta))

    return measure


def wiring_signs(result: SimulationResult) -> np.ndarray:
    """The plant's true wiring ``B`` (all +1 without a wiring effect)."""
    for effect in result.metadata["plant_effects"]:
        if effect["type"] == "Wiring":
            return np.asarray(effect["signs"], dtype=float)
    return np.ones(result.tau_cmd.shape[1])


def direction_estimate(result: SimulationResult) -> np.ndarray:
    """The controller's final estimate of sign(B_ii), from its logged ``direction`` or sign(N) (Nussbaum)."""
    for name in ("direction", "N"):
        if name in result.signals:
            return np.sign(result.signals[name][-1])
    raise KeyError(f"{result.metadata.get('controller_label')}: no direction estimate logged")


def smallest_final_zeta(run: Run) -> Measure:
    """Smallest final ``|zeta_i|`` of a Nussbaum law (NaN when the run diverged)."""
    def measure(runs: Runs) -> float:
        result = _result(runs, run)
        return float(np.abs(result.signals["zeta"][-1]).min()) if result.success else float("nan")

    return measure


def direction_mismatch(run: Run) -> Measure:
    """Joints whose final direction estimate differs from the true wiring (all of them when it diverged)."""
    def measure(runs: Runs) -> float:
        result = _result(runs, run)
        truth = wiring_signs(result)
        if not result.success:
            return float(truth.size)
        return float(np.sum(direction_estimate(result) != truth))

    return measure


def sign_correlation(healthy: Run, miswired: Run) -> Measure:
    """Largest correlation, over the miswired joints, of tau_cmd with the healthy run's (second half)."""
    def measure(runs: Runs) -> float:
        a, b = _result(runs, healthy), _result(runs, miswired)
        if not (a.success and b.success):
            return float("nan")
        window = a.window(a.metadata["duration"] / 2, np.inf)
        truth = wiring_signs(b)
        return float(max(np.corrcoef(a.tau_cmd[window, j], b.tau_cmd[window, j])[0, 1]
                         for j in np.flatnonzero(truth < 0)))

    return measure


def torque_difference(run: Run, other: Run) -> Measure:
    """Largest |tau_cmd| difference [N m] between two runs of the same case (inf when either diverged)."""
    def measure(runs: Runs) -> float:
        a, b = _result(runs, run), _result(runs, other)
        if not (a.success and b.success) or a.tau_cmd.shape != b.tau_cmd.shape:
            return float("inf")
        return float(np.abs(a.tau_cmd - b.tau_cmd).max())

    return measure


def lost_tracking(run: Run, level: float) -> Callable[[Runs], str]:
    """A sentence: the intervals in which max |e_i| exceeded ``level`` [rad], and the peak."""
    def observe(runs: Runs) -> str:
        result = _result(runs, run)
        above = np.abs(result.error).max(axis=1) > level
        after_start = np.flatnonzero(~above)
        if not after_start.size:
            return f"{run.label}: max |e| above {level:g} rad throughout"
        first = after_start[0]
        edges = np.flatnonzero(np.diff(above[first:].astype(int))) + first + 1
        spans = [(result.t[i], result.t[j - 1] if j < result.t.size else result.t[-1])
                 for i, j in zip(edges[::2], [*edges[1::2], result.t.size], strict=False)]
        peak = first + int(np.argmax(np.abs(result.error[first:]).max(axis=1)))
        text = ", ".join(f"{a:.2f}-{b:.2f} s" for a, b in spans) or "never"
        return (f"{run.label}: max |e| first below {level:g} rad at {result.t[first]:.2f} s; above it again "
                f"{text}; peak {np.abs(result.error[peak]).max():.3g} rad at {result.t[peak]:.2f} s")

    return observe


# ------------------------------------------------------------------------------------------ paper 000
def _check(text: str, runs: Iterable[Run], measure: Measure, compare: str, threshold: float, unit: str = "",
           other_mode: Check | None = None) -> Check:
    return Check(text, tuple(runs), measure, compare, threshold, unit, other_mode)


def _continuous(run: Run) -> Run:
    return replace(run, mode=CONTINUOUS)


P0 = {label: Run("paper000", label) for label in ("ntsmc1", "ntsmc2", "antsmc")}
P0F = {label: Run("paper000_faults", label) for label in ("ntsmc1", "ntsmc2", "antsmc")}
FENG = Run("feng2002", "ntsmc1")
CONVERGED = 0.02
"""Tracking [rad]: every |e_i| below it (our threshold for the papers' "converge" and "track") [C]."""
ABOUT_2_S = 2.5
"""The latest convergence time [s] we accept as the paper's "within about 2 s" [C]."""
LOST = 0.1
"""Lost tracking [rad]: max |e_i| above it (five times :data:`CONVERGED`) [C]."""


def _chatter_checks(run: Run, reference: Run, start: float, end: float, compare: str, threshold: float,
                    combine: str) -> tuple[Check, ...]:
    checks = []
    for name in CHATTER_MEASURES:
        text = f"{run.label} / {reference.label} {name} over {start:g}-{end:g} s ({combine} over joints)"
        other_runs = (_continuous(run), _continuous(reference))
        other = _check(text, other_runs, chatter_ratio(name, *other_runs, start, end, combine), compare, threshold,
                       "x")
        checks.append(_check(text, (run, reference), chatter_ratio(name, run, reference, start, end, combine),
                             compare, threshold, "x", other))
    return tuple(checks)


SMOOTH = 3.0
"""Smooth torque: a chattering measure at most this many times the continuous-mode run's [C]."""


def _smooth_checks(run: Run, start: float, end: float) -> tuple[Check, ...]:
    where = "with faults" if "faults" in run.scenario else "fault-free"
    return tuple(_check(f"{run.label} ({where}) {name} over {start:g}-{end:g} s, sampled / continuous (worst joint)",
                        (run, _continuous(run)), chatter_ratio(name, run, _continuous(run), start, end, "max"), "<=",
                        SMOOTH, "x") for name in CHATTER_MEASURES)


def _converges(run: Run) -> Check:
    return _check(f"{run.label}: first time every |e_i| < {CONVERGED:g} rad", (run,),
                  convergence_time(run, CONVERGED), "<=", ABOUT_2_S, "s")


PAPER000 = (
    Claim("000.feng", "000", "Feng's NTSMC converges in finite time on his benchmark (Feng, Yu & Man 2002)",
          (_check("NTSMC (1, 2, 3): settling time below 0.01 rad", (FENG,),
                  lambda runs: float(np.max(metrics.settling_time(runs[FENG], 0.01))), "<=", 3.0, "s"),),
          REPRODUCED),
    Claim("000.all_converge", "000", "All three controllers converge within about 2 s",
          tuple(_converges(P0[label]) for label in ("ntsmc1", "ntsmc2", "antsmc")), PARTLY),
    Claim("000.antsmc_tracks", "000", "ANTSMC tracks after converging",
          (_check("ANTSMC max |e| over 2-20 s", (P0["antsmc"],), worst_error(P0["antsmc"], 2.0, 20.0), "<=",
                  CONVERGED, "rad"),), REPRODUCED),
    Claim("000.ntsmc1_window", "000", "NTSMC1 (bound too low) converges, then loses tracking in about 2.5-5.8 s",
          (_converges(P0["ntsmc1"]),
           _check("NTSMC1 / ANTSMC max |e| over 2.5-5.8 s", (P0["ntsmc1"], P0["antsmc"]),
                  ratio(worst_error(P0["ntsmc1"], 2.5, 5.8), worst_error(P0["antsmc"], 2.5, 5.8)), ">=", 10.0, "x"),
           _check("NTSMC1 max |e| over 6.5-10 s (tracking regained after the window)", (P0["ntsmc1"],),
                  worst_error(P0["ntsmc1"], 6.5, 10.0), "<=", LOST, "rad")),
          PARTLY, observe=lost_tracking(P0["ntsmc1"], LOST)),
    Claim("000.ntsmc2_chatters", "000", "NTSMC2 (bound high) chatters in the first 1.5 s",
          _chatter_checks(P0["ntsmc2"], P0["antsmc"], 0.0, 1.5, ">=", 3.0, "min"), PARTLY,
          note="in continuous mode (the controller evaluated in every RK4 stage, docs/simulation.md) NTSMC2's torque "
               "varies less than ANTSMC's: the chattering is the sampled loop's"),
    Claim("000.ntsmc2_saturates", "000", "NTSMC2 saturates in the first 1.5 s",
          (_check("NTSMC2 time at the 50 N m limit over 0-1.5 s (shortest joint)", (P0["ntsmc2"],),
                  saturated_time(P0["ntsmc2"], 0.0, 1.5), ">=", 0.15, "s"),), REPRODUCED,
          note="threshold: 10 % of the window on every joint, our choice (docs/paper000.md#our-thresholds)"),
    Claim("000.antsmc_smooth", "000", "ANTSMC's torque is smooth over 1-20 s (with and without the faults)",
          _smooth_checks(P0["antsmc"], 1.0, 10.0) + _smooth_checks(P0F["antsmc"], 10.0, 20.0), PARTLY,
          note=f"smooth: at most {SMOOTH:g} x the chattering of the same law evaluated continuously, i.e. without "
               "the sampling artefact, our choice (docs/paper000.md#our-thresholds)"),
    Claim("000.estimates", "000", "ANTSMC's estimates start low and rise, levelling off",
          (_check("smallest final / initial b_hat", (P0["antsmc"],), estimate_growth(P0["antsmc"], "b_hat"),
                  ">=", 5.0, "x"),
           _check("largest share of the rise made in 10-20 s", (P0["antsmc"],),
                  late_growth(P0["antsmc"], "b_hat", 10.0), "<=", 0.05)), REPRODUCED),
    Claim("000.faults_antsmc", "000", "After the faults at 10 s, ANTSMC recovers tracking",
          (_check("ANTSMC max |e| over 12-20 s with faults", (P0F["antsmc"],), worst_error(P0F["antsmc"], 12.0, 20.0),
                  "<=", 0.05, "rad"),), REPRODUCED),
    Claim("000.faults_ntsmc2", "000", "After the faults at 10 s, NTSMC2 recovers tracking",
          (_check("NTSMC2 max |e| over 12-20 s with faults", (P0F["ntsmc2"],), worst_error(P0F["ntsmc2"], 12.0, 20.0),
                  "<=", 0.05, "rad"),), REPRODUCED),
    Claim("000.faults_ntsmc1", "000", "After the faults, NTSMC1 keeps an error",
          (_check("NTSMC1 / ANTSMC max |e| over 12-20 s with faults", (P0F["ntsmc1"], P0F["antsmc"]),
                  ratio(worst_error(P0F["ntsmc1"], 12.0, 20.0), worst_error(P0F["antsmc"], 12.0, 20.0)), ">=", 10.0,
                  "x"),
           _check("NTSMC1 max |e| over 12-20 s, with / without the faults", (P0F["ntsmc1"], P0["ntsmc1"]),
                  ratio(worst_error(P0F["ntsmc1"], 12.0, 20.0), worst_error(P0["ntsmc1"], 12.0, 20.0)), ">=", 2.0,
                  "x")), REPRODUCED),
)

# ------------------------------------------------------------------------------------------ paper 001
P1 = {label: Run("paper001", label) for label in ("smc", "asmc", "nussbaum_asmc", "monitoring_smc",
                                                  "direction_asmc")}
BANDED_ASMC = Run("paper001", "asmc", overrides=(("band_period", 1e-3),))
"""The ASMC with our sampling-aware band (docs/paper001.md): han_direction_asmc reduces to it with B = I."""
ASMC_30S = Run("paper001", "asmc", duration=30.0)
MISWIRED = (("paper001_joint1", "actuator 1"), ("paper001_joints12", "actuators 1, 2"),
            ("paper001_all", "all three actuators"))
TRACKS = 0.01
"""Tracking [rad]: RMS |e_i| over the second half below it, every joint [C]."""
NUSSBAUM_VARIABLE = Run("paper001", "nussbaum_asmc", mode=VARIABLE_STEP, duration=0.5)
"""The paper's law with B = I and an error-controlled solver, over 0-0.5 s: past the fixed steps' divergence at
0.42 s; a 10 s run at these tolerances did not get past 0.6 s in nine minutes (docs/simulation.md)."""


def _tracks(run: Run, who: str) -> Check:
    return _check(f"{who}: RMS |e| over the second half (worst joint)", (run,), rms_second_half(run), "<=", TRACKS,
                  "rad")


def _completes(run: Run) -> Check:
    return _check(f"{run.label}: time of divergence", (run,), diverged_at(run), "==", float("inf"), "s")


def _miswired_claims(scenario: str, text: str) -> tuple[Claim, ...]:
    nussbaum, ours, asmc = Run(scenario, "nussbaum_asmc"), Run(scenario, "direction_asmc"), Run(scenario, "asmc")
    name = scenario.removeprefix("paper001_")
    return (
        Claim(f"001.{name}.proposed", "001", f"With {text} miswired, the proposed Nussbaum-ASMC tracks, N turns to -1 "
              "on exactly the miswired joints and their control signal has the opposite sign (paper mode)",
              (_completes(nussbaum),
               _check("joints whose final sign N differs from B", (nussbaum,), direction_mismatch(nussbaum), "==", 0,
                      "joints"),
               _check("correlation of tau_cmd with the healthy run's (second half, miswired joints)",
                      (P1["nussbaum_asmc"], nussbaum), sign_correlation(P1["nussbaum_asmc"], nussbaum), "<", 0.0)),
              NOT_REPRODUCED),
        Claim(f"001.{name}.asmc_fails", "001", f"Plain ASMC loses tracking with {text} miswired",
              (_check("ASMC: time of divergence", (asmc,), diverged_at(asmc), "<", 10.0, "s"),), REPRODUCED),
        Claim(f"001.{name}.ours", "001", f"With {text} miswired, the direction-estimating ASMC tracks and its "
              "estimate turns to -1 on exactly the miswired joints",
              (_tracks(ours, "direction_asmc"),
               _check("joints whose final estimate differs from B", (ours,), direction_mismatch(ours), "==", 0,
                      "joints"),
               _check("correlation of tau_cmd with the healthy run's (second half, miswired joints)",
                      (P1["direction_asmc"], ours), sign_correlation(P1["direction_asmc"], ours), "<", 0.0)),
              REPRODUCED, source="ours",
              note="the opposite torque follows from the estimate by construction (u = diag(b) u0)"),
    )


UR5 = Run("paper001_ur5", "direction_asmc")
PAPER001 = (
    Claim("001.smc", "001", "With B = I, SMC tracks", (_tracks(P1["smc"], "SMC"),), REPRODUCED),
    Claim("001.asmc", "001", "With B = I, ASMC tracks", (_tracks(P1["asmc"], "ASMC"),), REPRODUCED),
    Claim("001.asmc_chatters_less", "001", "ASMC chatters much less than SMC",
          _chatter_checks(P1["asmc"], P1["smc"], 5.0, 10.0, "<=", 1 / 3, "max"), PARTLY,
          note="in continuous mode (50 us steps, docs/simulation.md) the two vary about equally: the difference is "
               "the sampled loop's"),
    Claim("001.asmc_gain", "001", "The adaptive gain stays below the SMC's fixed gain",
          (_check("ASMC max eta_hat / SMC eta over the paper's 10 s", (P1["asmc"], P1["smc"]),
                  gain_over_fixed(P1["asmc"], P1["smc"]), "<", 1.0, "x"),
           _check("the same over 20-30 s of a 30 s run (where a settled gain would stay)", (ASMC_30S, P1["smc"]),
                  gain_over_fixed(ASMC_30S, P1["smc"], 20.0), "<", 1.0, "x")), PARTLY,
          note="the gain is still rising at 10 s; our sampling-aware band keeps it below 4 N m (docs/paper001.md)"),
    Claim("001.proposed", "001", "With B = I the proposed Nussbaum-ASMC tracks (paper mode, 1 kHz)",
          (_completes(P1["nussbaum_asmc"]), _tracks(P1["nussbaum_asmc"], "nussbaum_asmc")), NOT_REPRODUCED),
    Claim("001.proposed_variable_step", "001", "With B = I and an error-controlled solver (DOP853, as MATLAB's "
          "ode45), the proposed Nussbaum-ASMC passes the first zero of N, where every fixed step diverges (0-0.5 s)",
          (_check("nussbaum_asmc (variable step): time of divergence", (NUSSBAUM_VARIABLE,),
                  diverged_at(NUSSBAUM_VARIABLE), "==", float("inf"), "s"),
           _check("nussbaum_asmc (variable step): max |e| over 0-0.5 s", (NUSSBAUM_VARIABLE,),
                  worst_error(NUSSBAUM_VARIABLE, 0.0, 0.5), "<=", LOST, "rad"),
           _check("smallest final |zeta_i| (the first zero of N is at 1)", (NUSSBAUM_VARIABLE,),
                  smallest_final_zeta(NUSSBAUM_VARIABLE), ">", 1.0)), REPRODUCED, source="ours",
          note="the same law at fixed steps of 1e-4 and 5e-5 s diverges at 0.4221 s (claim 001.proposed: 1 kHz "
               "sampled); whether it keeps tracking over 10 s in continuous time is not known (docs/simulation.md)"),
    Claim("001.reduce_to_banded", "001", "With B = I, han_direction_asmc is the ASMC with the "
          "sampling-aware band: its edge over `asmc` comes from the band, not from its direction logic",
          (_check("direction_asmc: max |tau_cmd - banded ASMC's tau_cmd|", (P1["direction_asmc"], BANDED_ASMC),
                  torque_difference(P1["direction_asmc"], BANDED_ASMC), "<=", 1e-9, "N m"),), REPRODUCED,
          source="ours"),
    *(claim for scenario, text in MISWIRED for claim in _miswired_claims(scenario, text)),
    Claim("001.ur5", "001", "Our extension: UR5 with joints 1 and 3 miswired, the direction-estimating ASMC tracks "
          "and its estimates end at -1 on exactly joints 1 and 3",
          (_tracks(UR5, "direction_asmc"),
           _check("joints whose final estimate differs from B", (UR5,), direction_mismatch(UR5), "==", 0, "joints")),
          REPRODUCED, source="ours"),
)

CLAIMS = PAPER000 + PAPER001
"""Every claim, paper 000's first."""
BY_KEY = {claim.key: claim for claim in CLAIMS}


def needed_runs(claims: Iterable[Claim] = CLAIMS) -> list[Run]:
    """Every run the claims need, in first-use order."""
    needed: list[Run] = []
    for claim in claims:
        needed.extend(run for run in claim.runs if run not in needed)
    return needed


def simulate_runs(runs: Iterable[Run], known: Mapping[Run, SimulationResult] | None = None
                  ) -> dict[Run, SimulationResult]:
    """Results of ``runs``, simulating those not in ``known``."""
    results = dict(known or {})
    for run in runs:
        if run not in results:
            results[run] = run.simulate()
    return results


def headline(verdicts: Iterable[Verdict]) -> str:
    """The report's first line: the outcome counts of the papers' claims, then of ours, then how many are expected."""
    verdicts = list(verdicts)
    parts = []
    for source, title in (("paper", "The papers' claims"), ("ours", "Our extensions")):
        chosen = [v for v in verdicts if v.claim.source == source]
        counts = ", ".join(f"{sum(v.outcome == o for v in chosen)} {o}" for o in OUTCOMES)
        parts.append(f"{title}: {counts} (of {len(chosen)}).")
    agree = sum(v.as_expected for v in verdicts)
    parts.append(f"{agree} of {len(verdicts)} verdicts are the expected ones (the test suite checks each claim's "
                 "verdict; a different one means a result changed).")
    return "**" + " ".join(parts) + "**"


__all__ = ["BY_KEY", "CHATTER_MEASURES", "CLAIMS", "OUTCOMES", "PAPER000", "PAPER001", "Check", "Claim", "Run",
           "Verdict", "headline", "needed_runs", "simulate_runs"]
