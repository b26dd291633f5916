"""antsmc: the designed nonsingular terminal sliding mode with an adapted switching gain [C] (docs/design.md)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from pinsmc.controllers.actuator_limits import hold_growth
from pinsmc.controllers.base import DEFAULT_PERIOD, NO_SIGNALS, ControlInput, ControlOutput, clamp
from pinsmc.controllers.design import ADAPTATION, CEILING, DEFAULT_UNCERTAINTY, DESIGNED, LEAKAGE
from pinsmc.controllers.registry import register
from pinsmc.controllers.state import StateLayout
from pinsmc.controllers.terminal import TERMINAL_EXPONENTS, TERMINAL_LAYER_PERIOD, TerminalLaw, terminal_gains
from pinsmc.errors import InvalidParameterError, check_number, check_vector
from pinsmc.model import RobotModel
from pinsmc.model.workspace import Workspace

BOUND_FACTORS0 = (1.0, 0.1, 0.1)
"""``(c0, c1, c2)`` at the start: the bound is the designed switching gain at rest, growing with speed [C]."""


@register
class ANTSMC(TerminalLaw):
    """Nonsingular terminal sliding mode in acceleration space whose switching gain adapts; gains designed.

    The law of :mod:`pinsmc.controllers.terminal` with a per-joint switching gain that follows the speed::

        rho_i = min(switching_gain_i (c0 + c1 ||q'|| + c2 ||q'||^2), ceiling_ratio switching_gain_i)

    with ``c = bound_factors`` estimated online: while the switching term saturates (``x = max_i |S_i| /
    manifold_layer_i - 1 > 0``, ``S`` the layer's variable with the integrator) they grow in proportion to
    their share of the bound, and leak back towards ``bound_factors0``::

        c' = adaptation bound_factors0 w clip(x, 0, 1) - leakage (c - bound_factors0),
        w_k = bound_factors0_k phi_k / (bound_factors0 . phi)

    so that each factor grows by at most ``adaptation`` initial values per second (``w_k <= 1``).

    with ``phi = (1, ||q'||, ||q'||^2)``, projected onto ``[0, bound_factors_max]``. State: ``bound_factors``
    (3,) and (with ``integral_rate > 0``) ``integral`` [rad]. Logged: ``s`` and ``switching_gain`` (``rho``
    [rad/s^2] per joint). Gains left at ``designed`` come from :meth:`design`.

    Args:
        robot: the nominal model.
        period: the control period [s] the gains are designed for.
        uncertainty: the matched uncertainty the design covers, a fraction of the model torque [-].
        p_num, q_den: the terminal exponents, positive odd integers, ``1 < p_num / q_den < 2`` [-].
        beta: the manifold's gain [rad^(r-1)/s^r].
        switching_gain: the switching gain the bound factors multiply [rad/s^2].
        manifold_layer: the width of the switching term's layer on ``s`` [rad].
        stiffness: the linear feedback on ``S`` [1/s^2].
        integral_rate: the conditional integrator's rate, 0 for none [1/s].
        velocity_layer: below it the velocity term is linear [rad/s].
        bound_factors0: ``(c0, c1, c2)`` at the start and at rest [1, s/rad, s^2/rad^2].
        bound_factors_max: their ceilings [1, s/rad, s^2/rad^2].
        adaptation: their growth outside the layer, per factor [1/s].
        leakage: their pull back towards ``bound_factors0`` [1/s].
        ceiling_ratio: ``rho_i`` never exceeds this many ``switching_gain_i`` [-].
    """

    name = "antsmc"
    ADAPTIVE_STATES = ("bound_factors",)
    GAINS = ("beta", "switching_gain", "manifold_layer", "stiffness", "integral_rate", "velocity_layer",
             "bound_factors_max")

    def __init__(self, robot: RobotModel, *, period: float = DEFAULT_PERIOD, uncertainty: float = DEFAULT_UNCERTAINTY,
                 p_num: object = TERMINAL_EXPONENTS[0], q_den: object = TERMINAL_EXPONENTS[1], beta: object = DESIGNED,
                 switching_gain: object = DESIGNED, manifold_layer: object = DESIGNED, stiffness: object = DESIGNED,
                 integral_rate: object = DESIGNED, velocity_layer: object = DESIGNED,
                 bound_factors0: object = BOUND_FACTORS0, bound_factors_max: object = DESIGNED,
                 adaptation: object = ADAPTATION, leakage: object = LEAKAGE, ceiling_ratio: object = CEILING) -> None:
        super().__init__(robot, period=period)
        self.setup(uncertainty, {"p_num": p_num, "q_den": q_den, "beta": beta, "switching_gain": switching_gain,
                                 "manifold_layer": manifold_layer, "stiffness": stiffness,
                                 "integral_rate": integral_rate, "velocity_layer": velocity_layer,
                                 "bound_factors0": bound_factors0, "bound_factors_max": bound_factors_max,
                                 "adaptation": adaptation, "leakage": leakage, "ceiling_ratio": ceiling_ratio})

    def configure(self, gains: dict[str, Any]) -> None:
        self.configure_manifold(gains)
        self.switching_gain = check_vector("switching_gain", gains["switching_gain"], self.nv, positive=True)
        self.bound_factors0 = check_vector("bound_factors0", gains["bound_factors0"], 3, nonnegative=True)
        self.bound_factors_max = check_vector("bound_factors_max", gains["bound_factors_max"], 3, positive=True)
        if np.any(self.bound_factors_max < self.bound_factors0):
            raise InvalidParameterError(f"bound_factors_max: expected values >= bound_factors0="
                                        f"{self.bound_factors0.tolist()}, received {self.bound_factors_max.tolist()}")
        self.adaptation = check_vector("adaptation", gains["adaptation"], 3, positive=True)
        self.leakage = check_number("leakage", gains["leakage"])
        self.ceiling_ratio = check_number("ceiling_ratio", gains["ceiling_ratio"], positive=True)
        self._rho_cap = self.ceiling_ratio * self.switching_gain
        self._factors0 = tuple(self.bound_factors0.tolist())
        self._growth = tuple((self.adaptation * self.bound_factors0).tolist())  # adaptation bound_factors0
        self.layout = (StateLayout(bound_factors=3, integral=self.nv) if self._integral
                       else StateLayout(bound_factors=3))
        self._parts = self.layout.parts

    def largest_switching_gain(self) -> np.ndarray:
        return self._rho_cap

    def resting_switching_gain(self) -> np.ndarray:
        """``switching_gain c0`` at rest: the estimates leak back to ``bound_factors0`` and grow only above."""
        return np.minimum(self.switching_gain * self.bound_factors0[0], self._rho_cap)

    def initial_state(self) -> np.ndarray:
        return self.layout.pack({"bound_factors": self.bound_factors0})

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        x = self.reaching_input(x, z)
        parts = self._parts
        s, a = self.manifold(x)
        factors = z[parts.bound_factors]
        speed = math.sqrt(x.v @ x.v)
        speed2 = speed * speed
        rho = np.minimum(self.switching_gain * float(factors @ np.array([1.0, speed, speed2])), self._rho_cap)
        derivative = np.zeros(z.size)
        sigma = z[parts.integral] if self._integral else self._empty
        tau, sigma_rate, ratio, clipped = self.layer_torque(x, a, s, rho, sigma)
        excess = min(max(float(np.abs(ratio).max()) - 1.0, 0.0), 1.0)  # the switching saturates
        # on three entries, in floats: w_k = bound_factors0_k phi_k and each factor's growth
        b0, b1, b2 = self._factors0
        weights = (b0 * 1.0, b1 * speed, b2 * speed2)
        total = weights[0] + weights[1] + weights[2]
        # each factor grows by at most `adaptation` initial values per second, in proportion to its share
        growth = ([rate * weight * (excess / total) for rate, weight in zip(self._growth, weights, strict=True)]
                  if total > 0.0 else [0.0, 0.0, 0.0])
        rate = np.array([grow - self.leakage * (factor - start) for grow, factor, start
                         in zip(growth, factors.tolist(), self._factors0, strict=True)])
        # anti-windup: while clipped, the factors may shrink towards bound_factors0, not grow
        derivative[parts.bound_factors] = hold_growth(rate, factors - self.bound_factors0, clipped)
        if self._integral:
            derivative[parts.integral] = sigma_rate
        return ControlOutput(tau, derivative, {"s": s, "switching_gain": rho} if log else NO_SIGNALS)

    def project_state(self, z_next: np.ndarray, z: np.ndarray) -> np.ndarray:
        """The bound factors projected onto ``[0, bound_factors_max]``."""
        factors = z_next[self._parts.bound_factors]
        clamp(factors, 0.0, self.bound_factors_max, out=factors)
        return z_next

    @classmethod
    def design_gains(cls, space: Workspace, period: float, bound: np.ndarray,
                     bound_reason: str) -> tuple[dict[str, Any], dict[str, str]]:
        params, reasons = terminal_gains(period, bound, bound_reason)
        params.update(bound_factors0=list(BOUND_FACTORS0), bound_factors_max=[CEILING * b for b in BOUND_FACTORS0],
                      adaptation=[ADAPTATION] * 3, leakage=LEAKAGE, ceiling_ratio=CEILING)
        reasons.update(bound_factors0="rho_i = switching_gain_i (c0 + c1 ||q'|| + c2 ||q'||^2): start at the "
                                      "designed bound",
                       bound_factors_max=f"{CEILING:g} x bound_factors0: the estimates stay bounded",
                       adaptation=f"[1/s]: growth of at most {ADAPTATION:g} initial values per second outside the "
                                  "layer",
                       leakage=f"[1/s]: return towards bound_factors0 at rate {LEAKAGE:g} (sigma-modification)",
                       ceiling_ratio=f"rho_i <= {CEILING:g} switching_gain_i: the layer's natural frequency stays "
                                     f"below {math.sqrt(0.5 + 0.5 * CEILING):.3g} omega = "
                                     f"{math.sqrt(0.5 + 0.5 * CEILING) * TERMINAL_LAYER_PERIOD:.3g} / period")
        return params, reasons
