"""The papers' claims as checks on simulation results: what the paper says, what we measure, the verdict.

Each :class:`Claim` names the shipped scenario runs it needs, computes one number from them and compares it
with the threshold that the tests of the controllers (``tests/test_paper000.py``, ``tests/test_paper001.py``;
``tests/test_variable_step.py`` for the error-controlled run of :data:`VARIABLE_STEP`) assert. ``expected``
records what those tests hold: ``True`` where the claim is reproduced, ``False`` where the tests pin that it is
not (the paper-mode Nussbaum-ASMC at fixed steps). The report prints them side by side.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from pinsmc import metrics
from pinsmc.simulation import SimulationResult

Runs = Mapping[tuple[str, str], SimulationResult]


@dataclass(frozen=True)
class Claim:
    """One claim of a paper and the check that tests it."""

    paper: str
    statement: str
    check: str
    runs: tuple[tuple[str, str], ...]
    measure: Callable[[Runs], float]
    holds: Callable[[float], bool]
    unit: str = ""
    expected: bool = True

    def evaluate(self, runs: Runs) -> Verdict:
        """Measure and judge the claim on ``runs`` (keyed by (scenario, controller label))."""
        value = float(self.measure(runs))
        return Verdict(self, value, bool(self.holds(value)))


@dataclass(frozen=True)
class Verdict:
    """A measured claim: the number and whether the claim held."""

    claim: Claim
    value: float
    held: bool

    @property
    def as_tested(self) -> bool:
        """True when the verdict is the one the controller tests assert."""
        return self.held == self.claim.expected


def _max_error(scenario: str, label: str, start: float, end: float) -> Callable[[Runs], float]:
    return lambda runs: float(metrics.max_error(runs[scenario, label], start, end, allow_diverged=True).max())


def _ratio(numerator: Callable[[Runs], float], denominator: Callable[[Runs], float]) -> Callable[[Runs], float]:
    return lambda runs: numerator(runs) / denominator(runs)


def _rms_second_half(scenario: str, label: str) -> Callable[[Runs], float]:
    def measure(runs: Runs) -> float:
        result = runs[scenario, label]
        if not result.success:
            return float("inf")
        half = result.metadata["duration"] / 2
        return float(metrics.rms_error(result, half, result.metadata["duration"]).max())

    return measure


def _diverged_at(scenario: str, label: str) -> Callable[[Runs], float]:
    def measure(runs: Runs) -> float:
        result = runs[scenario, label]
        return float("inf") if result.success or result.diverged_at is None else float(result.diverged_at)

    return measure


def _tv_ratio(scenario: str, label: str, reference: str, start: float, end: float) -> Callable[[Runs], float]:
    """Smallest per-joint ratio of torque total variations, label / reference."""
    def measure(runs: Runs) -> float:
        tv = metrics.torque_total_variation(runs[scenario, label], start, end)
        return float(np.min(tv / metrics.torque_total_variation(runs[scenario, reference], start, end)))

    return measure


def _share_ratio(scenario: str, label: str, reference: str, start: float, end: float,
                 worst: Callable[[np.ndarray], float]) -> Callable[[Runs], float]:
    """``worst`` over joints of the ratio of the torque's power shares above the cut-off, label / reference."""
    def measure(runs: Runs) -> float:
        share = metrics.torque_high_frequency_share(runs[scenario, label], start, end)
        return float(worst(share / metrics.torque_high_frequency_share(runs[scenario, reference], start, end)))

    return measure


def _estimate_rise(runs: Runs) -> float:
    b_hat = runs["paper000", "antsmc"].signals["b_hat"]
    return float(np.min(b_hat[-1] - b_hat[0]))


def _saturation(runs: Runs) -> float:
    return float(np.min(metrics.time_in_saturation(runs["paper000", "ntsmc2"], 0.0, 1.5)))


def _settling(runs: Runs) -> float:
    return float(np.max(metrics.settling_time(runs["feng2002", "ntsmc1"], 0.01)))


def _asmc_over_smc_tv(runs: Runs) -> float:
    smc, asmc = runs["paper001", "smc"], runs["paper001", "asmc"]
    half, end = smc.metadata["duration"] / 2, smc.metadata["duration"]
    return float(np.max(metrics.torque_total_variation(asmc, half, end)
                        / metrics.torque_total_variation(smc, half, end)))


def _eta_ratio(runs: Runs) -> float:
    eta_hat = runs["paper001", "asmc"].signals["eta_hat"][-1]
    eta = np.asarray(runs["paper001", "smc"].metadata["controller_parameters"]["eta"], dtype=float)
    return float(np.max(eta_hat / eta))


def _direction_mismatch(scenario: str) -> Callable[[Runs], float]:
    """Number of joints whose final direction estimate differs from the true wiring."""
    def measure(runs: Runs) -> float:
        result = runs[scenario, "direction_asmc"]
        truth = next(e["direction"] for e in result.metadata["plant_effects"] if e["type"] == "Wiring")
        return float(np.sum(result.signals["b_hat"][-1] != np.asarray(truth)))

    return measure


def _sign_flip(scenario: str) -> Callable[[Runs], float]:
    """Largest correlation, over the miswired joints, of tau_cmd with the healthy run's (second half)."""
    def measure(runs: Runs) -> float:
        healthy, miswired = runs["paper001", "direction_asmc"], runs[scenario, "direction_asmc"]
        truth = next(e["direction"] for e in miswired.metadata["plant_effects"] if e["type"] == "Wiring")
        window = healthy.window(healthy.metadata["duration"] / 2, np.inf)
        correlations = [np.corrcoef(healthy.tau_cmd[window, j], miswired.tau_cmd[window, j])[0, 1]
                        for j, b in enumerate(truth) if b < 0]
        return float(np.max(correlations))

    return measure


PAPER000 = (
    Claim("000", "Feng's NTSMC converges in finite time on his benchmark",
          "NTSMC (1, 2, 3): |e| settles below 0.01 rad within 3 s", (("feng2002", "ntsmc1"),), _settling,
          lambda x: x <= 3.0, "s"),
    Claim("000", "ANTSMC tracks, converging within about 2 s", "ANTSMC max |e| over 2-20 s <= 0.02 rad",
          (("paper000", "antsmc"),), _max_error("paper000", "antsmc", 2.0, 20.0), lambda x: x <= 0.02, "rad"),
    Claim("000", "NTSMC1 (bound too low) loses tracking in about 2.5-5.8 s",
          "NTSMC1 max |e| over 2.5-5.8 s >= 10x ANTSMC's", (("paper000", "ntsmc1"), ("paper000", "antsmc")),
          _ratio(_max_error("paper000", "ntsmc1", 2.5, 5.8), _max_error("paper000", "antsmc", 2.5, 5.8)),
          lambda x: x >= 10.0, "x"),
    Claim("000", "NTSMC2 (bound high) chatters in the first 1.5 s",
          "NTSMC2 torque total variation over 0-1.5 s >= 3x ANTSMC's (every joint)",
          (("paper000", "ntsmc2"), ("paper000", "antsmc")), _tv_ratio("paper000", "ntsmc2", "antsmc", 0.0, 1.5),
          lambda x: x >= 3.0, "x"),
    Claim("000", "NTSMC2 (bound high) chatters in the first 1.5 s",
          f"NTSMC2's share of torque power above {metrics.CHATTERING_CUTOFF:g} Hz over 0-1.5 s > ANTSMC's "
          "(every joint; value: smallest ratio)", (("paper000", "ntsmc2"), ("paper000", "antsmc")),
          _share_ratio("paper000", "ntsmc2", "antsmc", 0.0, 1.5, np.min), lambda x: x > 1.0, "x"),
    Claim("000", "NTSMC2 saturates in the first 1.5 s", "NTSMC2 time at the 50 N m limit over 0-1.5 s > 0",
          (("paper000", "ntsmc2"),), _saturation, lambda x: x > 0.0, "s"),
    Claim("000", "ANTSMC's estimates start low and rise", "every b_hat ends above its initial value",
          (("paper000", "antsmc"),), _estimate_rise, lambda x: x > 0.0, ""),
    Claim("000", "After the faults at 10 s, ANTSMC recovers tracking", "ANTSMC max |e| over 12-20 s <= 0.05 rad",
          (("paper000_faults", "antsmc"),), _max_error("paper000_faults", "antsmc", 12.0, 20.0),
          lambda x: x <= 0.05, "rad"),
    Claim("000", "After the faults at 10 s, NTSMC2 recovers tracking", "NTSMC2 max |e| over 12-20 s <= 0.05 rad",
          (("paper000_faults", "ntsmc2"),), _max_error("paper000_faults", "ntsmc2", 12.0, 20.0),
          lambda x: x <= 0.05, "rad"),
    Claim("000", "After the faults, NTSMC1 keeps an error", "NTSMC1 max |e| over 12-20 s >= 10x ANTSMC's",
          (("paper000_faults", "ntsmc1"), ("paper000_faults", "antsmc")),
          _ratio(_max_error("paper000_faults", "ntsmc1", 12.0, 20.0),
                 _max_error("paper000_faults", "antsmc", 12.0, 20.0)), lambda x: x >= 10.0, "x"),
)

_MISWIRED = (("paper001_joint1", "actuator 1"), ("paper001_joints12", "actuators 1, 2"),
             ("paper001_all", "all three actuators"))

VARIABLE_STEP: dict[str, Any] = {"mode": "continuous", "integrator": "DOP853", "rtol": 1e-6, "atol": 1e-8,
                                 "dt": 1e-3, "duration": 0.5}
"""How the report also evaluates the paper's Nussbaum-ASMC: continuously, by an error-controlled solver, over the
first 0.5 s (the fixed-step runs diverge at 0.4221 s with B = I; a sliding phase makes the solver crawl, see
docs/simulation.md, so the run is kept short)."""
VARIABLE_STEP_LABEL = "nussbaum_asmc (DOP853)"
VARIABLE_STEP_SCENARIOS = (("paper001", "B = I"),)


def variable_step_runs() -> dict[tuple[str, str], SimulationResult]:
    """The paper-mode Nussbaum-ASMC of :data:`VARIABLE_STEP_SCENARIOS` simulated with :data:`VARIABLE_STEP`."""
    from pinsmc.papers.case import make_case

    settings = dict(VARIABLE_STEP)
    mode, duration, dt = settings.pop("mode"), settings.pop("duration"), settings.pop("dt")
    return {(scenario, VARIABLE_STEP_LABEL): make_case(scenario, "nussbaum_asmc", mode=mode, dt=dt,
                                                       duration=duration).run(**settings)
            for scenario, _ in VARIABLE_STEP_SCENARIOS}


PAPER001 = (
    Claim("001", "With B = I, SMC tracks", "SMC RMS |e| over the second half <= 0.01 rad (every joint)",
          (("paper001", "smc"),), _rms_second_half("paper001", "smc"), lambda x: x <= 0.01, "rad"),
    Claim("001", "With B = I, ASMC tracks", "ASMC RMS |e| over the second half <= 0.01 rad (every joint)",
          (("paper001", "asmc"),), _rms_second_half("paper001", "asmc"), lambda x: x <= 0.01, "rad"),
    Claim("001", "ASMC chatters much less than SMC", "ASMC torque total variation <= 1/3 of SMC's (every joint)",
          (("paper001", "smc"), ("paper001", "asmc")), _asmc_over_smc_tv, lambda x: x <= 1 / 3, "x"),
    Claim("001", "ASMC chatters much less than SMC",
          f"ASMC's share of torque power above {metrics.CHATTERING_CUTOFF:g} Hz (second half) <= 1/2 of SMC's "
          "(every joint)", (("paper001", "smc"), ("paper001", "asmc")),
          _share_ratio("paper001", "asmc", "smc", 5.0, 10.0, np.max), lambda x: x <= 0.5, "x"),
    Claim("001", "The adaptive gain stays below the SMC's fixed gain", "ASMC final eta_hat / SMC eta < 1",
          (("paper001", "smc"), ("paper001", "asmc")), _eta_ratio, lambda x: x < 1.0, "x"),
    Claim("001", "With B = I the proposed Nussbaum-ASMC tracks (paper mode, 1 kHz)",
          "runs 10 s without diverging (value: time of divergence)", (("paper001", "nussbaum_asmc"),),
          _diverged_at("paper001", "nussbaum_asmc"), lambda x: x == np.inf, "s",
          expected=False),
    *(Claim("001", f"With {text} the proposed Nussbaum-ASMC tracks (paper mode, continuous, DOP853 at rtol 1e-6)",
            "max |e| over its first 0.5 s <= 0.1 rad", ((scenario, VARIABLE_STEP_LABEL),),
            _max_error(scenario, VARIABLE_STEP_LABEL, 0.0, 0.5), lambda x: x <= 0.1, "rad")
      for scenario, text in VARIABLE_STEP_SCENARIOS),
    *(claim for scenario, text in _MISWIRED for claim in (
        Claim("001", f"With {text} miswired the proposed controller tracks (paper mode)",
              "runs 10 s without diverging (value: time of divergence)", ((scenario, "nussbaum_asmc"),),
              _diverged_at(scenario, "nussbaum_asmc"), lambda x: x == np.inf, "s", expected=False),
        Claim("001", f"With {text} miswired, the direction-estimating ASMC (ours) tracks",
              "RMS |e| over the second half <= 0.01 rad", ((scenario, "direction_asmc"),),
              _rms_second_half(scenario, "direction_asmc"), lambda x: x <= 0.01, "rad"),
        Claim("001", f"The direction estimate turns to -1 on exactly the miswired joints ({text})",
              "joints whose final estimate differs from B", ((scenario, "direction_asmc"),),
              _direction_mismatch(scenario), lambda x: x == 0, "joints"),
        Claim("001", f"The control signal of a miswired joint has the opposite sign ({text})",
              "correlation of tau_cmd with the healthy run's < 0 (second half, miswired joints)",
              (("paper001", "direction_asmc"), (scenario, "direction_asmc")), _sign_flip(scenario),
              lambda x: x < 0.0, ""),
        Claim("001", f"Plain ASMC loses tracking with {text} miswired", "ASMC diverges within 10 s "
              "(value: time of divergence)", ((scenario, "asmc"),), _diverged_at(scenario, "asmc"),
              lambda x: x < 10.0, "s"),
    )),
    Claim("001", "Our extension: UR5 with joints 1 and 3 miswired, the direction-estimating ASMC tracks",
          "RMS |e| over the second half <= 0.01 rad", (("paper001_ur5", "direction_asmc"),),
          _rms_second_half("paper001_ur5", "direction_asmc"), lambda x: x <= 0.01, "rad"),
    Claim("001", "Our extension: UR5 direction estimates end at -1 on exactly joints 1 and 3",
          "joints whose final estimate differs from B", (("paper001_ur5", "direction_asmc"),),
          _direction_mismatch("paper001_ur5"), lambda x: x == 0, "joints"),
)

CLAIMS = PAPER000 + PAPER001
"""Every claim, paper 000's first."""


def needed_runs(claims: tuple[Claim, ...] = CLAIMS) -> dict[str, list[str]]:
    """Scenario -> controller labels the claims need, in first-use order."""
    needed: dict[str, list[str]] = {}
    for claim in claims:
        for scenario, label in claim.runs:
            labels = needed.setdefault(scenario, [])
            if label not in labels:
                labels.append(label)
    return needed
