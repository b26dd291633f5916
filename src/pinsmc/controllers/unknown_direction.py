"""The designed sliding law that the unknown-direction controllers apply through their direction estimate [C].

In acceleration space, mapped through the nominal model (docs/unknown_direction.md, "The designed law")::

    e = q (-) q_d,   s = e' + lam e                                                      [rad/s]
    a = q_d'' - lam e' - linear_gain s - integral_gain xi - switching_gain sat(s / boundary_layer)  [rad/s^2]
    xi' = s,   |integral_gain xi| <= integral_limit                  (integral action, bounded)
    u = M0(q) a + h0(q, q') = rnea(q, q', a)                                              [N m]
    tau = diag(direction) u

``direction`` is the controller's estimate of ``sign(B_ii)`` (+1 or -1); how it is found is the
subclass's job. With ``direction = sign(B)`` the closed loop is, per joint,
``s' = -linear_gain s - integral_gain xi - switching_gain sat(s / boundary_layer) + delta`` with ``delta``
the matched uncertainty in acceleration units.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pinsmc.controllers.actuator_limits import hold_growth
from pinsmc.controllers.base import ControlInput, clamp, sat
from pinsmc.controllers.design import CEILING, LINEAR_BOUND, DesignedLaw, bound_messages, rounded, rounded1
from pinsmc.controllers.sampled_loop import loop_matrix
from pinsmc.controllers.surfaces import nominal_torque
from pinsmc.errors import check_vector
from pinsmc.model.workspace import Workspace

RATE_PERIOD = 0.1
"""``omega T``: the closed loop's rate ``omega`` [1/s] is at most 0.1 / period (10 samples per time constant)
[C]."""
MAX_RATE = 50.0
"""[1/s]: ``omega`` never exceeds this, whatever the period [C]."""
LAYER_PERIODS = 4.0
"""``switching_gain / boundary_layer`` is ``1 / (4 period)``: the layer's slope is fixed by the period, whatever the
gain [C]."""
LAYER_FLOOR = 0.02
"""[rad/s]: the layer of a joint without a switching gain (``uncertainty = 0``) [C]."""


def loop_rate(period: float) -> float:
    """The closed loop's rate ``omega`` [1/s] for the control period ``period`` [s]."""
    return min(RATE_PERIOD / period, MAX_RATE)


def direction_law_gains(space: Workspace, period: float, bound: np.ndarray,
                        bound_reason: str) -> tuple[dict[str, Any], dict[str, str]]:
    """The shared law's gains and their reasons; ``bound``: the stated uncertainty [rad/s^2] per joint.

    The switching gain is the uncertainty bound, as the other designed laws' (``bound_reason`` says how it
    was found); its layer keeps the slope ``switching_gain / boundary_layer`` at ``1 / (4 period)``.

    A joint whose actuator has no effort limit may ask its integral for ``CEILING x bound`` (the ceiling of the
    first-order laws' adaptive estimates), as no actuator bound applies [C].
    """
    omega = loop_rate(period)
    switching = np.asarray(bound, float)
    limited = np.isfinite(space.effort_limit)
    reachable = space.inverse_abs_max @ np.where(limited, space.effort_limit, 0.0)
    reachable = np.where(limited, reachable, CEILING * np.asarray(bound, float))
    params = {"lam": rounded1(omega / 2), "linear_gain": rounded1(2 * omega),
              "integral_gain": rounded1(omega * omega), "switching_gain": rounded(switching),
              "boundary_layer": rounded(np.where(switching > 0.0, LAYER_PERIODS * switching * period, LAYER_FLOOR)),
              "integral_limit": rounded(np.where(reachable > 0.0, reachable, 1.0))}
    reasons = {"lam": f"[1/s] = omega / 2, omega = min({RATE_PERIOD:g} / period, {MAX_RATE:g}) the loop's rate",
               "linear_gain": "[1/s] = 2 omega: with integral_gain, a double pole of the (s, xi) loop at -omega",
               "integral_gain": "[1/s^2] = omega^2",
               "switching_gain": bound_reason + " (the integral takes the slow part of it)",
               "boundary_layer": f"[rad/s] = {LAYER_PERIODS:g} switching_gain period: the layer's slope is "
                                 f"1 / ({LAYER_PERIODS:g} period) whatever the gain, so the switching term cannot "
                                 f"limit-cycle at the sample rate ({LAYER_FLOOR:g} without a switching gain)",
               "integral_limit": "[rad/s^2] = (max |M^-1| . effort)_i: never ask more than the actuators give "
                                 f"({CEILING:g} x the uncertainty bound on a joint without an effort limit)"}
    return params, reasons


class DirectionLaw(DesignedLaw):
    """The designed acceleration-space sliding law of the module docstring; not registered."""

    def configure_law(self, gains: dict[str, Any]) -> None:
        """Validate and store the law's gains."""
        n = self.nv
        self.lam = check_vector("lam", gains["lam"], n, positive=True)
        self.linear_gain = check_vector("linear_gain", gains["linear_gain"], n, positive=True)
        self.integral_gain = check_vector("integral_gain", gains["integral_gain"], n, nonnegative=True)
        self.switching_gain = check_vector("switching_gain", gains["switching_gain"], n, nonnegative=True)
        self.boundary_layer = check_vector("boundary_layer", gains["boundary_layer"], n, positive=True)
        self.integral_limit = check_vector("integral_limit", gains["integral_limit"], n, positive=True)
        self._inv_layer = 1.0 / self.boundary_layer
        safe = np.where(self.integral_gain > 0.0, self.integral_gain, 1.0)
        self._xi_max = np.where(self.integral_gain > 0.0, self.integral_limit / safe, np.inf)

    def surface(self, x: ControlInput) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``e``, ``e'`` and ``s = e' + lam e``, shape ``(nv,)`` each."""
        e, de = self.tracking_error(x)
        return e, de, de + self.lam * e

    def command(self, x: ControlInput, de: np.ndarray, s: np.ndarray, xi: np.ndarray) -> np.ndarray:
        """``u = rnea(q, q', a)`` [N m], the designed acceleration ``a`` before the direction, within the limits."""
        a = (x.a_ref - self.lam * de - self.linear_gain * s - self.integral_gain * xi
             - self.switching_gain * sat(s * self._inv_layer))
        return self.within_limits(x, nominal_torque(self._model, self._data, x, a))  # |diag(d) u| = |u|

    def integral_rate(self, s: np.ndarray, xi: np.ndarray, clipped: bool = False) -> np.ndarray:
        """``xi' = s``, stopped where ``xi`` sits at its bound and ``s`` would push it further.

        While the command is ``clipped`` (anti-windup) ``xi`` may shrink but not grow.
        """
        return hold_growth(np.where((np.abs(xi) >= self._xi_max) & (s * xi > 0.0), 0.0, s), xi, clipped)

    def clamp_integral(self, xi: np.ndarray) -> np.ndarray:
        """``xi`` inside ``|integral_gain xi| <= integral_limit``."""
        return clamp(xi, -self._xi_max, self._xi_max)

    def sampled_loop(self, scale: float, period: float | None = None, joint: int = 0,
                     resting: bool = False) -> np.ndarray:
        """Joint ``joint``'s loop inside the layer with the right direction, over one held period.

        The switching gain is fixed, so ``resting`` (the smallest gain) changes nothing.

        With ``g = linear_gain + switching_gain / boundary_layer``: ``a = -lam g e - (lam + g) e' -
        integral_gain xi``, ``xi' = s = e' + lam e`` (see :mod:`pinsmc.controllers.sampled_loop`).
        """
        j = joint
        lam = float(self.lam[j])
        g = float(self.linear_gain[j] + self.switching_gain[j] * self._inv_layer[j])
        feedback = np.array([-lam * g, -(lam + g), -float(self.integral_gain[j])])
        return loop_matrix(feedback, np.array([lam, 1.0]), period or self.period, scale)

    def layer_poles(self, joint: int = 0) -> np.ndarray:
        """The continuous poles [1/s] of ``(s, xi)`` inside the layer: ``p^2 + g p + integral_gain = 0``."""
        g = float(self.linear_gain[joint] + self.switching_gain[joint] * self._inv_layer[joint])
        return np.sort(np.roots([1.0, g, float(self.integral_gain[joint])]).real)

    def gain_warnings(self, period: float) -> list[str]:
        """``(linear_gain + switching_gain / boundary_layer) T <= 1`` per joint."""
        value = (self.linear_gain + self.switching_gain * self._inv_layer) * period
        return bound_messages(self.name, self.robot, value, LINEAR_BOUND,
                              "(linear_gain + switching_gain / boundary_layer) period", period)
