"""Gains of the unknown-direction laws (monitoring_smc, direction_asmc's designed form) [C].

The mathematics: docs/unknown_direction.md ("Gains"). Every constant is one of our choices.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pinsmc.tuning.constants import CEILING
from pinsmc.tuning.workspace import Workspace

RATE_PERIOD = 0.1
"""``omega dt``: the closed loop's rate ``omega`` [1/s] is at most 0.1 / dt (10 samples per time constant), so
``k dt = 2 omega dt <= 0.2``, the first-order laws' sampled-data margin ``Gamma dt`` (docs/design.md) [C]."""
MAX_RATE = 50.0
"""[1/s]: ``omega`` never exceeds this, whatever the period [C]."""
TOLERANCE = 0.01
"""[rad]: the tracking error the direction logic treats as normal (monitoring offset ``lam TOLERANCE``) [C]."""
GROWTH = 2.0
"""``c_k+1 / c_k`` of the monitoring function [C]."""
FORGETTING_TIME = 0.5
"""[s]: memory of direction_asmc's least-squares sums [C]."""
THRESHOLD = 0.3
"""direction_asmc's dead zone on ``gain_hat`` (the estimate of ``b_i``, about 1 when right): a flip needs it
past -0.3, far from the wobble of a healthy estimate at a fault (measured down to -0.11) [C]."""
HOLD_RATE = 0.5
"""direction_asmc's ``hold`` is ``0.5 / omega`` [s]: half the loop's time constant, so that a wrong
direction, unstable at about ``omega``, cannot grow much before the flip [C]."""


def _rounded(values: Any) -> list[float]:
    return [float(f"{v:.4g}") for v in np.asarray(values, float)]


def designed_law(space: Workspace, period: float, bound: np.ndarray) -> tuple[dict[str, Any], dict[str, str]]:
    """The shared acceleration-space law's gains and their reasons; ``bound``: the stated uncertainty [rad/s^2].

    A joint whose actuator has no effort limit may ask its integral for ``CEILING x bound`` (the ceiling of the
    first-order laws' adaptive estimates, :data:`pinsmc.tuning.constants.CEILING`), as no actuator bound applies [C].
    """
    omega = min(RATE_PERIOD / period, MAX_RATE)
    eta = omega / 5.0
    limited = np.isfinite(space.effort_limit)
    reachable = space.inverse_abs_max @ np.where(limited, space.effort_limit, 0.0)
    reachable = np.where(limited, reachable, CEILING * np.asarray(bound, float))
    params = {"lam": float(f"{omega / 2:.4g}"), "k": float(f"{2 * omega:.4g}"),
              "integral_gain": float(f"{omega * omega:.4g}"), "eta": float(f"{eta:.4g}"),
              "boundary_layer": float(f"{max(4.0 * eta * period, 0.02):.4g}"),
              "integral_limit": _rounded(np.where(reachable > 0.0, reachable, 1.0))}
    reasons = {"lam": f"[1/s] = omega / 2, omega = min({RATE_PERIOD:g} / dt, {MAX_RATE:g}) the loop's rate",
               "k": "[1/s] = 2 omega: with integral_gain, a double pole of the (s, xi) loop at -omega",
               "integral_gain": "[1/s^2] = omega^2",
               "eta": "[rad/s^2] = omega / 5: a small switching term; the integral takes the slow uncertainty",
               "boundary_layer": "[rad/s] = max(4 eta dt, 0.02): the switching term cannot limit-cycle at the "
                                 "sample rate",
               "integral_limit": "[rad/s^2] = (max |M^-1| . effort)_i: never ask more than the actuators give "
                                 f"({CEILING:g} x the uncertainty bound on a joint without an effort "
                                 "limit)"}
    return params, reasons


def design_monitoring(space: Workspace, period: float, eta: np.ndarray) -> tuple[dict[str, Any], dict[str, str]]:
    """monitoring_smc: the shared law plus ``decay``, ``offset`` and ``growth`` (``eta``: the uncertainty bound)."""
    params, reasons = designed_law(space, period, eta)
    omega = min(RATE_PERIOD / period, MAX_RATE)
    params.update(decay=float(f"{omega / 4:.4g}"), offset=float(f"{0.5 * omega * TOLERANCE:.4g}"), growth=GROWTH)
    reasons.update(decay="[1/s] = omega / 4: below the loop's rate, so a right direction stays under phi_k",
                   offset=f"[rad/s] = lam x {TOLERANCE:g} rad: |s| a tracking error of {TOLERANCE:g} rad gives",
                   growth=f"c_k+1 = {GROWTH:g} c_k: the offsets grow without bound, so switches are finite")
    return params, reasons


def design_direction(space: Workspace, period: float, eta: np.ndarray) -> tuple[dict[str, Any], dict[str, str]]:
    """direction_asmc (designed form): the shared law plus the estimator's ``forgetting`` and ``hold``."""
    params, reasons = designed_law(space, period, eta)
    omega = min(RATE_PERIOD / period, MAX_RATE)
    params.update(forgetting=float(f"{float(np.exp(-period / FORGETTING_TIME)):.6g}"),
                  hold=float(f"{HOLD_RATE / omega:.4g}"), threshold=THRESHOLD)
    reasons.update(forgetting=f"per sample: exp(-dt / {FORGETTING_TIME:g} s), a {FORGETTING_TIME:g} s memory",
                   hold=f"[s] = {HOLD_RATE:g} / omega: evidence against a direction must hold this long",
                   threshold=f"dead zone on gain_hat: a flip needs gain_hat past -{THRESHOLD:g} (about +1 when right)")
    return params, reasons
