"""han_direction_asmc: Han, Tran & Tran's ASMC applied through the model-based direction estimate (ours)."""

from __future__ import annotations

import numpy as np

from pinsmc.controllers.base import DEFAULT_PERIOD, NO_SIGNALS, ControlInput, ControlOutput
from pinsmc.controllers.direction_estimator import DirectionEstimator
from pinsmc.controllers.han_sliding import HanAdaptiveGain
from pinsmc.controllers.registry import register
from pinsmc.model import RobotModel


@register
class HanDirectionASMC(DirectionEstimator, HanAdaptiveGain):
    """The paper's ASMC with ``B = I`` (eqs. 6, 10, 12, 13; Table 2's gains) times an estimated direction.

    ``u = diag(direction) u0`` with ``u0`` the ASMC and ``direction`` the estimate of
    :mod:`pinsmc.controllers.direction_estimator`; once the directions are right the closed loop is the
    paper's ASMC. The estimator and its constants are ours [C] (docs/unknown_direction.md). Logged: ``s``
    [rad/s], ``direction`` (+1/-1) and ``gain_hat``.

    Args:
        robot: the nominal model.
        period: the control period [s] the law runs at (checked against the sampled-data bound).
        lam: the surface's slope lambda [1/s].
        k: the gain on ``s`` in (10) [N m s/rad].
        eps1, kappa1, kappa2, eta_hat0, band_rule, mu, band_period, band_factor: the adaptive gain of eq. 13
            (:class:`~pinsmc.controllers.han_sliding.HanAdaptiveGain`).
        boundary_layer: 0 for ``sign(s)``; positive: ``tanh(s / boundary_layer)`` [rad/s].
        forgetting: the least-squares sums' forgetting factor per sample, in (0, 1) [-].
        threshold: the dead zone on ``gain_hat direction`` that a flip must pass [-].
        hold: how long the evidence against a direction must hold [s].
        direction0: the initial estimate of ``sign(B_ii)``, +1 or -1 per joint [-].
    """

    name = "han_direction_asmc"

    def __init__(self, robot: RobotModel, *, period: float = DEFAULT_PERIOD, lam: object = 10.0, k: object = 3.0,
                 eps1: object = 1e-3, kappa1: object = 1e-2, kappa2: object = 5e-4, eta_hat0: object = 0.0,
                 band_rule: object = "decrease", mu: object = 0.0, band_period: object = 0.0,
                 band_factor: object = 1.0, boundary_layer: object = 0.0, forgetting: object = 0.998,
                 threshold: object = 0.1, hold: object = 0.01, direction0: object = 1.0) -> None:
        super().__init__(robot, period=period)
        self.configure_surface(lam, k, boundary_layer)
        self.configure_gain(eps1, kappa1, kappa2, eta_hat0, band_rule, mu, band_period, band_factor)
        self.configure_estimator("eta_hat", forgetting, threshold, hold, direction0)

    def initial_state(self) -> np.ndarray:
        return self.estimator_initial("eta_hat", self.eta_hat0)  # the first two samples add nothing to the sums

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        parts = self._parts
        eta_hat, direction = z[parts.eta_hat], z[parts.held_direction]
        _, de, s = self.surface(x)
        tau = direction * (self.model_torque(x, de, s) - eta_hat * self.switch(s))
        derivative = np.zeros(z.size)
        derivative[parts.eta_hat] = self.gain_rate(x.q, s, eta_hat)
        derivative[parts.command_integral] = self.command_rate(tau)
        signals = {"s": s, "direction": direction, "gain_hat": self.gain_estimate(z)} if log else NO_SIGNALS
        return ControlOutput(tau, derivative, signals)

    def jump(self, x: ControlInput, z: np.ndarray, dt: float) -> np.ndarray:
        return self.estimate(x, z, dt)[0]

    def project_state(self, z_next: np.ndarray, z: np.ndarray) -> np.ndarray:
        part = self._parts.eta_hat
        z_next[part] = self.floor_gain(z[part], z_next[part])
        return z_next
