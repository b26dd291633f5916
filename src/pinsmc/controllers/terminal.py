"""The designed nonsingular terminal sliding mode that ntsmc and antsmc share: manifold, law and design [C].

The terminal manifold of Feng, Yu & Man (2002) in acceleration space (docs/design.md), with
``r = p_num / q_den``::

    s = e + beta^-1 sig^r(e')                                                        [rad]
    a = q_d'' - (1/r) beta sig^(2-r)(e') - rho sat(S / manifold_layer) - stiffness S [rad/s^2]
    S = s + integral_rate sigma,  sigma' = manifold_layer sat(S / manifold_layer) - integral_rate sigma
    tau = M0(q) a + h0(q, q')                                                        [N m]

so that ``s' = r beta^-1 diag(|e'|^(r-1)) (d - rho sat(S / manifold_layer) - ...)`` for a matched uncertainty
``d`` [rad/s^2]. ``rho`` is the switching gain [rad/s^2] (fixed in ntsmc, adapted in antsmc). Below
``|e'| = velocity_layer`` the velocity term continues linearly (``sig^(2-r)`` has an infinite slope at 0,
which a sampled loop turns into a period-2 oscillation), along the secant through the origin and its value at
``velocity_layer``: slope ``(beta / r) velocity_layer^(1-r)``, continuous there.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pinsmc.controllers.actuator_limits import hold_growth
from pinsmc.controllers.base import ControlInput, sat
from pinsmc.controllers.design import TERMINAL_BOUND, DesignedLaw, bound_messages, rounded, rounded1
from pinsmc.controllers.sampled_loop import loop_matrix
from pinsmc.controllers.surfaces import check_exponents, nominal_torque
from pinsmc.errors import check_number, check_vector
from pinsmc.model.workspace import Workspace

TERMINAL_LAYER_PERIOD = 0.15
"""``omega T``: the natural frequency of the second-order terminal layer times the period [C]."""
DAMPING_PERIOD = 0.5
"""``K_v T``: the largest slope of the velocity term times the period [C]."""
INTEGRAL_RATIO = 10.0
"""``omega / integral_rate``: the conditional integrator is ten times slower than the layer [C]."""
TERMINAL_EXPONENTS = (5, 3)
"""``(p_num, q_den)`` of the terminal manifold (every public reproduction uses 5/3)."""


def terminal_gains(period: float, bound: np.ndarray, bound_reason: str) -> tuple[dict[str, Any], dict[str, str]]:
    """The manifold, the layer and the linear stiffness for period ``T`` [s] and the switching gain ``bound``."""
    p_num, q_den = TERMINAL_EXPONENTS
    r = p_num / q_den
    omega = TERMINAL_LAYER_PERIOD / period
    stiffness = omega ** 2 / 2.0  # half the layer's stiffness is linear: it keeps pulling outside the layer
    layer = bound / (omega ** 2 - stiffness)
    beta = 2.0 * r * omega * (omega * layer) ** (r - 1.0)
    velocity_layer = (beta / r * period / DAMPING_PERIOD) ** (1.0 / (r - 1.0))  # (beta / r) v^(1-r) = K_v
    params = {"p_num": p_num, "q_den": q_den, "beta": rounded(beta), "switching_gain": rounded(bound),
              "manifold_layer": rounded(layer), "stiffness": rounded1(stiffness),
              "integral_rate": rounded1(omega / INTEGRAL_RATIO), "velocity_layer": rounded(velocity_layer)}
    reasons = {"p_num": "terminal exponent numerator (r = p_num / q_den = 5/3)",
               "q_den": "terminal exponent denominator",
               "beta": "critical damping of the layer at its own scale: beta = 2 r omega (omega manifold_layer)^(r-1)",
               "switching_gain": bound_reason,
               "manifold_layer": f"[rad] = 2 switching_gain / omega^2, omega = {TERMINAL_LAYER_PERIOD:g} / period: "
                                 f"with the stiffness, the layer's natural frequency times the period is "
                                 f"{TERMINAL_LAYER_PERIOD:g}",
               "stiffness": "[1/s^2] = omega^2 / 2: the linear half of the layer's stiffness, unbounded outside "
                            "the layer",
               "integral_rate": f"[1/s] = omega / {INTEGRAL_RATIO:g}: conditional integrator, no steady error "
                                "under constant matched uncertainty",
               "velocity_layer": f"[rad/s]: below it the velocity term is linear with slope {DAMPING_PERIOD:g} / "
                                 "period (its sampled-data bound)"}
    return params, reasons


class TerminalLaw(DesignedLaw):
    """The designed terminal sliding mode of the module docstring; not registered."""

    def configure_manifold(self, gains: dict[str, Any]) -> None:
        """Validate and store the manifold, the layer, the stiffness and the conditional integrator."""
        n = self.nv
        self.p_num, self.q_den = check_exponents(gains["p_num"], gains["q_den"])
        self.beta = check_vector("beta", gains["beta"], n, positive=True)
        self.manifold_layer = check_vector("manifold_layer", gains["manifold_layer"], n, positive=True)
        self.integral_rate = check_number("integral_rate", gains["integral_rate"])
        self.stiffness = check_vector("stiffness", gains["stiffness"], n, nonnegative=True)
        self.velocity_layer = check_vector("velocity_layer", gains["velocity_layer"], n, nonnegative=True)
        self._inv_layer = 1.0 / self.manifold_layer
        self._integral = self.integral_rate > 0.0
        r = self.p_num / self.q_den
        self._r_minus_1, self._two_minus_r = r - 1.0, 2.0 - r
        self._inv_beta = 1.0 / self.beta
        self._ff_gain = self.beta / r  # (1/r) beta
        # below the velocity layer the term continues along the secant through the origin and (v_c, its value):
        # continuous at v_c, with the slope (beta / r) v_c^(1-r), three times the tangent's (2 - r) (beta / r) v_c^(1-r)
        self._slope = self._ff_gain * np.where(self.velocity_layer > 0, self.velocity_layer, 1.0) ** (1.0 - r)
        self._empty = np.zeros(0)

    def manifold(self, x: ControlInput) -> tuple[np.ndarray, np.ndarray]:
        """``s`` [rad] and the acceleration before the switching term, ``q_d'' - (1/r) beta sig^(2-r)(e')``."""
        e, de = self.tracking_error(x)
        ade = np.abs(de)
        s = e + self._inv_beta * (de * ade ** self._r_minus_1)
        term = np.where(ade < self.velocity_layer, self._slope * de,
                        self._ff_gain * np.copysign(ade ** self._two_minus_r, de))
        return s, x.a_ref - term

    def layer_torque(self, x: ControlInput, a: np.ndarray, s: np.ndarray, rho: np.ndarray,
                     sigma: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, bool]:
        """The torque [N m] within the limits, the integrator's rate [rad/s], ``S / manifold_layer``, and clipped.

        ``clipped``: whether the torque sits at an effort limit (:meth:`clipped`).

        ``tau = M0(q) (a - rho sat(S / manifold_layer) - stiffness S) + h0(q, q')`` with
        ``S = s + integral_rate sigma`` and ``sigma' = manifold_layer sat(S / manifold_layer) - integral_rate
        sigma`` [rad/s]. ``sigma`` stays within ``manifold_layer / integral_rate`` by construction; it
        integrates ``S`` only inside the layer (outside, ``sigma' = +-manifold_layer - integral_rate sigma``
        relaxes it towards that bound: Seshagiri & Khalil 2005). Without the integrator ``S = s``.
        """
        big_s = s + self.integral_rate * sigma if self._integral else s
        ratio = big_s * self._inv_layer
        unit = sat(ratio)
        tau = self.within_limits(x, nominal_torque(self._model, self._data, x, a - rho * unit - self.stiffness * big_s))
        clipped = self.clipped(tau)
        sigma_rate = (hold_growth(self.manifold_layer * unit - self.integral_rate * sigma, sigma, clipped)
                      if self._integral else self._empty)  # anti-windup: while clipped, sigma may shrink only
        return tau, sigma_rate, ratio, clipped

    def largest_switching_gain(self) -> np.ndarray:
        """The largest switching gain the law can apply [rad/s^2]."""
        raise NotImplementedError

    def gain_warnings(self, period: float) -> list[str]:
        """``sqrt(stiffness + largest switching gain / manifold_layer) T <= 0.5`` per joint."""
        value = np.sqrt(self.stiffness + self.largest_switching_gain() * self._inv_layer) * period
        return bound_messages(self.name, self.robot, value, TERMINAL_BOUND,
                              "sqrt(stiffness + switching_gain / manifold_layer) period", period)

    def resting_switching_gain(self) -> np.ndarray:
        """The smallest switching gain the law applies [rad/s^2]: its designed value (an estimate's start)."""
        return self.largest_switching_gain()

    def sampled_loop(self, scale: float, period: float | None = None, joint: int = 0,
                     resting: bool = False) -> np.ndarray:
        """Joint ``joint``'s loop inside both layers at its largest switching gain, over one held period.

        ``resting``: at its smallest (:meth:`resting_switching_gain`) instead, the stiffness the accuracy
        of :meth:`predicted_error` assumes.

        Near ``e' = 0`` the manifold is ``s = e`` to first order (``sig^r`` has a zero slope there, ``r > 1``),
        the velocity term is ``K_v e'`` (its secant slope below ``velocity_layer``) and, with
        ``omega^2 = stiffness + rho / manifold_layer``, ``a = -omega^2 (e + integral_rate sigma) - K_v e'``,
        ``sigma' = e`` (see :mod:`pinsmc.controllers.sampled_loop`).
        """
        j = joint
        rho = self.resting_switching_gain() if resting else self.largest_switching_gain()
        omega2 = float(self.stiffness[j] + rho[j] * self._inv_layer[j])
        slope = float(self._slope[j])
        if self._integral:
            feedback = np.array([-omega2, -slope, -omega2 * self.integral_rate])
            return loop_matrix(feedback, np.array([1.0, 0.0]), period or self.period, scale)
        return loop_matrix(np.array([-omega2, -slope]), None, period or self.period, scale)

    @classmethod
    def design_gains(cls, space: Workspace, period: float, bound: np.ndarray,
                     bound_reason: str) -> tuple[dict[str, Any], dict[str, str]]:
        return terminal_gains(period, bound, bound_reason)

