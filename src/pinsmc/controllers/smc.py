"""smc: the designed first-order sliding mode with a fixed switching gain [C] (docs/design.md)."""

from __future__ import annotations

from typing import Any

import numpy as np

from pinsmc.controllers.actuator_limits import hold_growth
from pinsmc.controllers.base import DEFAULT_PERIOD, NO_SIGNALS, ControlInput, ControlOutput, clamp, sat
from pinsmc.controllers.design import DEFAULT_UNCERTAINTY, DESIGNED
from pinsmc.controllers.first_order import FirstOrderLaw
from pinsmc.controllers.registry import register
from pinsmc.controllers.state import EMPTY, StateLayout
from pinsmc.errors import check_vector
from pinsmc.model import RobotModel

INTEGRAL_SHARE = 1.0
"""The integral may ask for up to this many switching gains through the linear gains [C]."""


@register
class SlidingModeControl(FirstOrderLaw):
    """Sliding-mode control in acceleration space with a fixed switching gain; gains designed for the robot.

    ::

        s = e' + 2 lam e + lam^2 int(e)
        a = q_d'' - 2 lam e' - lam^2 e - linear_gain s - switching_gain sat(s / boundary_layer)
        tau = B^-1 (M0(q) a + h0(q, q'))

    State: ``integral`` (``int(e)`` [rad s], bounded so that it never asks for more than one switching gain)
    when ``integral`` is on, else none. Gains left at ``designed`` come from :meth:`design`.

    Args:
        robot: the nominal model.
        period: the control period [s] the gains are designed for.
        uncertainty: the matched uncertainty the design covers, a fraction of the model torque [-].
        lam: the surface's bandwidth [1/s].
        linear_gain: the linear feedback on ``s`` [1/s].
        switching_gain: the switching term's gain [rad/s^2].
        boundary_layer: the width of the switching term's layer on ``s`` [rad/s].
        integral: whether the surface carries ``lam^2 int(e)`` [-].
        known_direction: the actuator directions ``B`` the law is told, +1 or -1 per joint [-].
    """

    name = "smc"
    GAINS = ("lam", "linear_gain", "switching_gain", "boundary_layer")

    def __init__(self, robot: RobotModel, *, period: float = DEFAULT_PERIOD, uncertainty: float = DEFAULT_UNCERTAINTY,
                 lam: object = DESIGNED, linear_gain: object = DESIGNED, switching_gain: object = DESIGNED,
                 boundary_layer: object = DESIGNED, integral: object = True, known_direction: object = 1.0) -> None:
        super().__init__(robot, period=period)
        self.setup(uncertainty, {"lam": lam, "linear_gain": linear_gain, "switching_gain": switching_gain,
                                 "boundary_layer": boundary_layer, "integral": integral,
                                 "known_direction": known_direction})

    def configure(self, gains: dict[str, Any]) -> None:
        self.configure_surface(gains)
        self.switching_gain = check_vector("switching_gain", gains["switching_gain"], self.nv, positive=True)
        self._integral_bound = self.integral_limit(INTEGRAL_SHARE * self.switching_gain)
        self.layout = StateLayout(integral=self.nv) if self.integral else EMPTY
        self._empty = np.zeros(0)

    def largest_switching_gain(self) -> np.ndarray:
        return self.switching_gain

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        x = self.reaching_input(x, z)
        integral = z[:self.nv] if self.integral else self._empty
        e, s, a = self.designed_surface(x, integral)
        tau = self.torque(x, a - self.switching_gain * sat(s * self._inv_layer))
        derivative = np.zeros(z.size)
        if self.integral:
            derivative[:self.nv] = hold_growth(e, integral, self.clipped(tau))  # anti-windup
        return ControlOutput(tau, derivative, {"s": s} if log else NO_SIGNALS)

    def project_state(self, z_next: np.ndarray, z: np.ndarray) -> np.ndarray:
        if self.integral:
            integral = z_next[:self.nv]
            clamp(integral, -self._integral_bound, self._integral_bound, out=integral)
        return z_next
