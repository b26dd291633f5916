"""ntsmc: the designed nonsingular terminal sliding mode with a fixed switching gain [C] (docs/design.md)."""

from __future__ import annotations

from typing import Any

import numpy as np

from pinsmc.controllers.base import DEFAULT_PERIOD, NO_SIGNALS, ControlInput, ControlOutput
from pinsmc.controllers.design import DEFAULT_UNCERTAINTY, DESIGNED
from pinsmc.controllers.registry import register
from pinsmc.controllers.state import EMPTY, StateLayout
from pinsmc.controllers.terminal import TERMINAL_EXPONENTS, TerminalLaw
from pinsmc.errors import check_vector
from pinsmc.model import RobotModel


@register
class NTSMC(TerminalLaw):
    """Nonsingular terminal sliding mode in acceleration space, fixed switching gain; gains designed.

    The law of :mod:`pinsmc.controllers.terminal` with ``rho = switching_gain``. State: ``integral`` (the
    conditional integrator's ``sigma`` [rad]) when ``integral_rate > 0``. Gains left at ``designed`` come
    from :meth:`design`.

    Args:
        robot: the nominal model.
        period: the control period [s] the gains are designed for.
        uncertainty: the matched uncertainty the design covers, a fraction of the model torque [-].
        p_num, q_den: the terminal exponents, positive odd integers, ``1 < p_num / q_den < 2`` [-].
        beta: the manifold's gain [rad^(r-1)/s^r].
        switching_gain: the switching term's gain [rad/s^2].
        manifold_layer: the width of the switching term's layer on ``s`` [rad].
        stiffness: the linear feedback on ``S`` [1/s^2].
        integral_rate: the conditional integrator's rate, 0 for none [1/s].
        velocity_layer: below it the velocity term is linear [rad/s].
    """

    name = "ntsmc"
    GAINS = ("beta", "switching_gain", "manifold_layer", "stiffness", "integral_rate", "velocity_layer")

    def __init__(self, robot: RobotModel, *, period: float = DEFAULT_PERIOD, uncertainty: float = DEFAULT_UNCERTAINTY,
                 p_num: object = TERMINAL_EXPONENTS[0], q_den: object = TERMINAL_EXPONENTS[1], beta: object = DESIGNED,
                 switching_gain: object = DESIGNED, manifold_layer: object = DESIGNED, stiffness: object = DESIGNED,
                 integral_rate: object = DESIGNED, velocity_layer: object = DESIGNED) -> None:
        super().__init__(robot, period=period)
        self.setup(uncertainty, {"p_num": p_num, "q_den": q_den, "beta": beta, "switching_gain": switching_gain,
                                 "manifold_layer": manifold_layer, "stiffness": stiffness,
                                 "integral_rate": integral_rate, "velocity_layer": velocity_layer})

    def configure(self, gains: dict[str, Any]) -> None:
        self.configure_manifold(gains)
        self.switching_gain = check_vector("switching_gain", gains["switching_gain"], self.nv, positive=True)
        self.layout = StateLayout(integral=self.nv) if self._integral else EMPTY

    def largest_switching_gain(self) -> np.ndarray:
        return self.switching_gain

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        x = self.reaching_input(x, z)
        s, a = self.manifold(x)
        tau, sigma_rate, _, _ = self.layer_torque(x, a, s, self.switching_gain, z[:self.nv] if self._integral
                                                  else self._empty)
        derivative = np.zeros(z.size)
        derivative[:sigma_rate.size] = sigma_rate
        return ControlOutput(tau, derivative, {"s": s} if log else NO_SIGNALS)
