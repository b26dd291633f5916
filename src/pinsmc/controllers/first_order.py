"""The designed first-order sliding mode that smc and asmc share: surface, law and design [C].

In acceleration space, mapped through the nominal model (docs/design.md)::

    s = e' + 2 lam e + lam^2 int(e)            (integral = True; else s = e' + lam e)       [rad/s]
    a = q_d'' - 2 lam e' - lam^2 e - linear_gain s - switching_gain sat(s / boundary_layer)  [rad/s^2]
    tau = B^-1 (M0(q) a + h0(q, q'))           (one RNEA on the nominal model)           [N m]

Every gain is in closed-loop units: ``lam`` [1/s], ``linear_gain`` [1/s], ``switching_gain`` [rad/s^2],
``boundary_layer`` [rad/s].
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pinsmc.controllers.base import ControlInput
from pinsmc.controllers.design import LINEAR_BOUND, DesignedLaw, bound_messages, rounded, rounded1
from pinsmc.controllers.sampled_loop import loop_matrix
from pinsmc.controllers.surfaces import check_direction, nominal_torque
from pinsmc.errors import check_vector
from pinsmc.model.workspace import Workspace

LAYER_GAIN_PERIOD = 0.2
"""``Gamma T``: the total linear gain of the boundary layer times the period [C] (see docs/design.md)."""
SURFACE_RATIO = 5.0
"""``Gamma / lambda``: the surface is five times slower than the boundary layer [C]."""


def first_order_gains(period: float, bound: np.ndarray, bound_reason: str
                      ) -> tuple[dict[str, Any], dict[str, str]]:
    """The surface, the linear gain and the layer for period ``T`` [s] and the switching gain ``bound``."""
    gamma = LAYER_GAIN_PERIOD / period
    layer = 2.0 * bound / gamma  # switching_gain / layer = gamma / 2: the layer's slope adds to the gain
    params = {"lam": rounded1(gamma / SURFACE_RATIO), "linear_gain": rounded1(gamma / 2.0),
              "switching_gain": rounded(bound), "boundary_layer": rounded(layer), "integral": True}
    reasons = {"lam": f"surface bandwidth [1/s] = Gamma / {SURFACE_RATIO:g}, Gamma = {LAYER_GAIN_PERIOD:g} / period",
               "linear_gain": "[1/s] = Gamma / 2 (linear_gain x period well below 1)",
               "switching_gain": bound_reason,
               "boundary_layer": "[rad/s] = 2 switching_gain / Gamma: linear_gain + switching_gain / boundary_layer "
                                 f"= Gamma, so their sum times the period is {LAYER_GAIN_PERIOD:g}",
               "integral": "surface e' + 2 lam e + lam^2 int(e): no steady error under constant matched "
                           "uncertainty"}
    return params, reasons


class FirstOrderLaw(DesignedLaw):
    """The designed first-order sliding mode of the module docstring; not registered."""

    def configure_surface(self, gains: dict[str, Any]) -> None:
        """Validate the surface, the linear gain, the layer and the known direction."""
        n = self.nv
        self.lam = check_vector("lam", gains["lam"], n, positive=True)
        self.linear_gain = check_vector("linear_gain", gains["linear_gain"], n, positive=True)
        self.boundary_layer = check_vector("boundary_layer", gains["boundary_layer"], n, positive=True)
        self.integral = bool(gains["integral"])
        self.known_direction = check_direction("known_direction", gains["known_direction"], n)
        self._inverse_b = None if np.all(self.known_direction == 1.0) else 1.0 / self.known_direction
        self._inv_layer = 1.0 / self.boundary_layer
        self._two_lam, self._lam2 = 2.0 * self.lam, self.lam * self.lam

    def designed_surface(self, x: ControlInput, integral: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``e``, ``s`` and the acceleration ``a`` before the switching term [rad/s^2]."""
        e, de = self.tracking_error(x)
        if self.integral:
            s = de + self._two_lam * e + self._lam2 * integral
            a = x.a_ref - self._two_lam * de - self._lam2 * e - self.linear_gain * s
        else:
            s = de + self.lam * e
            a = x.a_ref - self.lam * de - self.linear_gain * s
        return e, s, a

    def torque(self, x: ControlInput, a: np.ndarray) -> np.ndarray:
        """``B^-1 (M0(q) a + h0(q, q'))`` [N m], within the effort limits (:meth:`within_limits`)."""
        tau = nominal_torque(self._model, self._data, x, a)
        tau = tau if self._inverse_b is None else tau * self._inverse_b  # B = I: nothing to divide
        return self.within_limits(x, tau, self._inverse_b)

    def integral_limit(self, largest: np.ndarray) -> np.ndarray:
        """``|int(e)|`` bound [rad s]: the integral never asks for more than ``largest`` through the gains."""
        return largest / (self.linear_gain * self._lam2)

    def largest_switching_gain(self) -> np.ndarray:
        """The largest switching gain the law can apply [rad/s^2] (an adaptive one's ceiling)."""
        raise NotImplementedError

    def gain_warnings(self, period: float) -> list[str]:
        """``(linear_gain + largest switching gain / boundary_layer) T <= 1`` per joint."""
        value = (self.linear_gain + self.largest_switching_gain() * self._inv_layer) * period
        return bound_messages(self.name, self.robot, value, LINEAR_BOUND,
                              "(linear_gain + switching_gain / boundary_layer) period", period)

    def resting_switching_gain(self) -> np.ndarray:
        """The smallest switching gain the law applies [rad/s^2]: its designed value (an estimate's start)."""
        return self.largest_switching_gain()

    def sampled_loop(self, scale: float, period: float | None = None, joint: int = 0,
                     resting: bool = False) -> np.ndarray:
        """Joint ``joint``'s loop inside the layer at its largest switching gain, over one held period.

        ``resting``: at its smallest (:meth:`resting_switching_gain`) instead, the stiffness the accuracy
        of :meth:`predicted_error` assumes.

        ``Gamma = linear_gain + switching_gain / boundary_layer``; with the integral (states ``e, e', int(e)``)
        ``a = -(lam^2 + 2 lam Gamma) e - (2 lam + Gamma) e' - Gamma lam^2 int(e)``, else ``a = -lam Gamma e -
        (lam + Gamma) e'`` (see :mod:`pinsmc.controllers.sampled_loop`).
        """
        lam, j = float(self.lam[joint]), joint
        rho = self.resting_switching_gain() if resting else self.largest_switching_gain()
        gamma = float(self.linear_gain[j] + rho[j] * self._inv_layer[j])
        if self.integral:
            feedback = np.array([-(lam * lam + 2 * lam * gamma), -(2 * lam + gamma), -gamma * lam * lam])
            return loop_matrix(feedback, np.array([1.0, 0.0]), period or self.period, scale)
        return loop_matrix(np.array([-lam * gamma, -(lam + gamma)]), None, period or self.period, scale)

    @classmethod
    def design_gains(cls, space: Workspace, period: float, bound: np.ndarray,
                     bound_reason: str) -> tuple[dict[str, Any], dict[str, str]]:
        return first_order_gains(period, bound, bound_reason)
