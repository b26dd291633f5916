"""asmc: the designed first-order sliding mode with an adaptive switching gain per joint [C] (docs/design.md)."""

from __future__ import annotations

from typing import Any

import numpy as np

from pinsmc.controllers.actuator_limits import hold_growth
from pinsmc.controllers.base import DEFAULT_PERIOD, NO_SIGNALS, ControlInput, ControlOutput, clamp, sat
from pinsmc.controllers.design import (
    ADAPTATION,
    CEILING,
    DEFAULT_UNCERTAINTY,
    DESIGNED,
    LEAKAGE,
    rounded,
)
from pinsmc.controllers.first_order import LAYER_GAIN_PERIOD, FirstOrderLaw, first_order_gains
from pinsmc.controllers.registry import register
from pinsmc.controllers.state import StateLayout
from pinsmc.errors import InvalidParameterError, check_number, check_vector
from pinsmc.model import RobotModel
from pinsmc.model.workspace import Workspace


@register
class AdaptiveSlidingModeControl(FirstOrderLaw):
    """Sliding-mode control in acceleration space whose switching gain adapts per joint; gains designed.

    The law of :class:`~pinsmc.controllers.smc.SlidingModeControl` with the switching gain adapted outside
    the boundary layer and pulled back by leakage::

        switching_gain_i' = adaptation switching_gain0_i sat(|s_i| / boundary_layer_i - 1)^+
                            - leakage (switching_gain_i - switching_gain0_i)

    projected onto ``[0, switching_gain_max]``. State: ``switching_gain`` [rad/s^2] and (with ``integral``)
    ``integral`` [rad s]. Gains left at ``designed`` come from :meth:`design`.

    Args:
        robot: the nominal model.
        period: the control period [s] the gains are designed for.
        uncertainty: the matched uncertainty the design covers, a fraction of the model torque [-].
        lam: the surface's bandwidth [1/s].
        linear_gain: the linear feedback on ``s`` [1/s].
        boundary_layer: the width of the switching term's layer on ``s`` [rad/s].
        integral: whether the surface carries ``lam^2 int(e)`` [-].
        known_direction: the actuator directions ``B`` the law is told, +1 or -1 per joint [-].
        switching_gain0: the adapted switching gain's initial and resting value [rad/s^2].
        switching_gain_max: its ceiling [rad/s^2].
        adaptation: its growth outside the layer, in initial values per second [1/s].
        leakage: its pull back towards ``switching_gain0`` [1/s].
    """

    name = "asmc"
    ADAPTIVE_STATES = ("switching_gain",)
    GAINS = ("lam", "linear_gain", "boundary_layer", "switching_gain0", "switching_gain_max")

    def __init__(self, robot: RobotModel, *, period: float = DEFAULT_PERIOD, uncertainty: float = DEFAULT_UNCERTAINTY,
                 lam: object = DESIGNED, linear_gain: object = DESIGNED, boundary_layer: object = DESIGNED,
                 integral: object = True, known_direction: object = 1.0, switching_gain0: object = DESIGNED,
                 switching_gain_max: object = DESIGNED, adaptation: object = ADAPTATION,
                 leakage: object = LEAKAGE) -> None:
        super().__init__(robot, period=period)
        self.setup(uncertainty, {"lam": lam, "linear_gain": linear_gain, "boundary_layer": boundary_layer,
                                 "integral": integral, "known_direction": known_direction,
                                 "switching_gain0": switching_gain0, "switching_gain_max": switching_gain_max,
                                 "adaptation": adaptation, "leakage": leakage})

    def configure(self, gains: dict[str, Any]) -> None:
        self.configure_surface(gains)
        n = self.nv
        self.switching_gain0 = check_vector("switching_gain0", gains["switching_gain0"], n, nonnegative=True)
        self.switching_gain_max = check_vector("switching_gain_max", gains["switching_gain_max"], n, positive=True)
        if np.any(self.switching_gain_max < self.switching_gain0):
            raise InvalidParameterError(f"switching_gain_max: expected values >= switching_gain0="
                                        f"{self.switching_gain0.tolist()}, received {self.switching_gain_max.tolist()}")
        self.adaptation = check_number("adaptation", gains["adaptation"])
        self.leakage = check_number("leakage", gains["leakage"])
        self._growth = self.adaptation * self.switching_gain0
        self._integral_bound = self.integral_limit(self.switching_gain_max)
        self.layout = (StateLayout(switching_gain=n, integral=n) if self.integral
                       else StateLayout(switching_gain=n))
        self._parts = self.layout.parts

    def largest_switching_gain(self) -> np.ndarray:
        return self.switching_gain_max

    def resting_switching_gain(self) -> np.ndarray:
        return self.switching_gain0

    def initial_state(self) -> np.ndarray:
        return self.layout.pack({"switching_gain": self.switching_gain0})

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        x = self.reaching_input(x, z)
        parts = self._parts
        gain = z[parts.switching_gain]
        e, s, a = self.designed_surface(x, z[parts.integral] if self.integral else z)
        ratio = s * self._inv_layer  # |ratio| = |s| / boundary_layer exactly: the layer is positive
        tau = self.torque(x, a - gain * sat(ratio))
        derivative = np.zeros(z.size)
        clipped = self.clipped(tau)  # anti-windup: while clipped, the states may shrink, not grow
        derivative[parts.switching_gain] = hold_growth(self._growth * clamp(np.abs(ratio) - 1.0, 0.0, 1.0)
                                                       - self.leakage * (gain - self.switching_gain0),
                                                       gain - self.switching_gain0, clipped)
        if self.integral:
            derivative[parts.integral] = hold_growth(e, z[parts.integral], clipped)
        return ControlOutput(tau, derivative, {"s": s} if log else NO_SIGNALS)

    def project_state(self, z_next: np.ndarray, z: np.ndarray) -> np.ndarray:
        parts = self._parts
        gain = z_next[parts.switching_gain]
        clamp(gain, 0.0, self.switching_gain_max, out=gain)
        if self.integral:
            integral = z_next[parts.integral]
            clamp(integral, -self._integral_bound, self._integral_bound, out=integral)
        return z_next

    @classmethod
    def design_gains(cls, space: Workspace, period: float, bound: np.ndarray,
                     bound_reason: str) -> tuple[dict[str, Any], dict[str, str]]:
        params, reasons = first_order_gains(period, bound, bound_reason)
        params["switching_gain0"] = params.pop("switching_gain")
        ceiling = np.maximum(np.minimum(CEILING * bound, space.acceleration_authority), bound)
        params.update(switching_gain_max=rounded(ceiling), adaptation=ADAPTATION, leakage=LEAKAGE)
        reasons["switching_gain0"] = reasons.pop("switching_gain") + "; the estimate starts at the designed bound"
        reasons.update(switching_gain_max=f"[rad/s^2] = min({CEILING:g} switching_gain0, effort / max M_ii): the "
                                          f"layer's slope stays below {(0.5 + CEILING / 2) * LAYER_GAIN_PERIOD:g} "
                                          "/ period",
                       adaptation=f"[1/s]: growth of at most {ADAPTATION:g} designed gains per second outside the "
                                  "layer",
                       leakage=f"[1/s]: return towards switching_gain0 at rate {LEAKAGE:g} (sigma-modification)")
        return params, reasons
