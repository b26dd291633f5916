"""direction_asmc: the designed direction law through a model-based estimate of each direction (ours).

The estimator, its evidence window and every choice marked [C]: docs/unknown_direction.md.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pinsmc.controllers.base import DEFAULT_PERIOD, NO_SIGNALS, ControlInput, ControlOutput
from pinsmc.controllers.design import DEFAULT_UNCERTAINTY, DESIGNED, rounded1
from pinsmc.controllers.direction_estimator import DirectionEstimator
from pinsmc.controllers.registry import register
from pinsmc.controllers.unknown_direction import DirectionLaw, direction_law_gains, loop_rate
from pinsmc.model import RobotModel
from pinsmc.model.workspace import Workspace

FORGETTING_TIME = 0.5
"""[s]: memory of the least-squares sums [C]."""
THRESHOLD = 0.3
"""The dead zone on ``gain_hat`` (the estimate of ``b_i``, about 1 when right): a flip needs it past -0.3, far
from the wobble of a healthy estimate at a fault [C]."""
HOLD_RATE = 0.5
"""``hold`` is ``0.5 / omega`` [s]: half the loop's time constant, so that a wrong direction, unstable at about
``omega``, cannot grow much before the flip [C]."""


@register
class DirectionASMC(DirectionEstimator, DirectionLaw):
    """The designed law of :mod:`pinsmc.controllers.unknown_direction` times an estimated direction per joint.

    Not a Nussbaum design and not a paper's: it solves the problem of an unknown sign of ``b_i`` in
    ``M q'' + C q' + G + F(q') + d = B u`` from the model identity, with the estimator of
    :mod:`pinsmc.controllers.direction_estimator`: ``u = diag(direction) u0`` with ``u0`` the designed law,
    whose integral ``xi`` restarts when its joint's direction flips. A hybrid law: ``xi`` and the command's
    integral flow, the estimator's update and a flip are the jump map (:meth:`jump`), applied at every sample
    (sampled mode) or at the end of every integration step (continuous mode); a flip acts at the instant that
    decides it. Logged: ``s`` [rad/s], ``direction`` (+1/-1) and ``gain_hat``. Gains left at ``designed``
    come from :meth:`design`.

    Args:
        robot: the nominal model.
        period: the control period [s] the gains are designed for.
        uncertainty: the matched uncertainty the design covers, a fraction of the model torque [-].
        lam: the surface's bandwidth [1/s].
        linear_gain: the linear feedback on ``s`` [1/s].
        integral_gain: the feedback on ``xi``, the integral of ``s`` [1/s^2].
        switching_gain: the switching term's gain [rad/s^2].
        boundary_layer: the width of the switching term's layer on ``s`` [rad/s].
        integral_limit: the most the integral term may ask for [rad/s^2].
        forgetting: the least-squares sums' forgetting factor per sample, in (0, 1) [-].
        threshold: the dead zone on ``gain_hat direction`` that a flip must pass [-].
        hold: how long the evidence against a direction must hold [s].
        direction0: the initial estimate of ``sign(B_ii)``, +1 or -1 per joint [-].
    """

    name = "direction_asmc"
    GAINS = ("lam", "linear_gain", "integral_gain", "switching_gain", "boundary_layer", "integral_limit",
             "forgetting", "hold")

    def __init__(self, robot: RobotModel, *, period: float = DEFAULT_PERIOD, uncertainty: float = DEFAULT_UNCERTAINTY,
                 lam: object = DESIGNED, linear_gain: object = DESIGNED, integral_gain: object = DESIGNED,
                 switching_gain: object = DESIGNED, boundary_layer: object = DESIGNED,
                 integral_limit: object = DESIGNED, forgetting: object = DESIGNED, threshold: object = THRESHOLD,
                 hold: object = DESIGNED, direction0: object = 1.0) -> None:
        super().__init__(robot, period=period)
        self.setup(uncertainty, {"lam": lam, "linear_gain": linear_gain, "integral_gain": integral_gain,
                                 "switching_gain": switching_gain, "boundary_layer": boundary_layer,
                                 "integral_limit": integral_limit, "forgetting": forgetting, "threshold": threshold,
                                 "hold": hold, "direction0": direction0})

    def configure(self, gains: dict[str, Any]) -> None:
        self.configure_law(gains)
        self.configure_estimator("xi", gains["forgetting"], gains["threshold"], gains["hold"], gains["direction0"])

    def initial_state(self) -> np.ndarray:
        return self.estimator_initial("xi", 0.0)  # the first two samples add nothing to the sums

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        x = self.reaching_input(x, z)
        parts = self._parts
        xi, direction = z[parts.xi], z[parts.held_direction]
        _, de, s = self.surface(x)
        tau = direction * self.command(x, de, s, xi)
        derivative = np.zeros(z.size)
        clipped = self.clipped(tau)
        derivative[parts.xi] = self.integral_rate(s, xi, clipped)
        derivative[parts.command_integral] = self.command_rate(tau)
        derivative[parts.clipped_time] = clipped  # a clipped command is no evidence (the estimator's discount)
        signals = {"s": s, "direction": direction, "gain_hat": self.gain_estimate(z)} if log else NO_SIGNALS
        return ControlOutput(tau, derivative, signals)

    def jump(self, x: ControlInput, z: np.ndarray, dt: float) -> np.ndarray:
        jumped, flipped = self.estimate(x, self.start_reaching(x, z), dt)
        if flipped.any():
            xi = jumped[self._parts.xi]
            xi[flipped] = 0.0  # the integral restarts with the direction
        return jumped

    def project_state(self, z_next: np.ndarray, z: np.ndarray) -> np.ndarray:
        part = self._parts.xi
        z_next[part] = self.clamp_integral(z_next[part])
        return z_next

    @classmethod
    def design_gains(cls, space: Workspace, period: float, bound: np.ndarray,
                     bound_reason: str) -> tuple[dict[str, Any], dict[str, str]]:
        """The shared law plus the estimator's ``forgetting``, ``threshold`` and ``hold``."""
        params, reasons = direction_law_gains(space, period, bound, bound_reason)
        omega = loop_rate(period)
        params.update(forgetting=float(f"{float(np.exp(-period / FORGETTING_TIME)):.6g}"),
                      hold=rounded1(HOLD_RATE / omega), threshold=THRESHOLD)
        reasons.update(forgetting=f"per sample: exp(-period / {FORGETTING_TIME:g} s), a {FORGETTING_TIME:g} s memory",
                       hold=f"[s] = {HOLD_RATE:g} / omega: evidence against a direction must hold this long",
                       threshold=f"dead zone on gain_hat: a flip needs gain_hat past -{THRESHOLD:g} (about +1 when "
                                 "right)")
        return params, reasons
