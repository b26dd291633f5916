"""han_asmc: the ASMC of Han, Tran & Tran (2021), eqs. 9-21, the paper's literal torque-level law (docs/paper001.md)."""

from __future__ import annotations

import numpy as np

from pinsmc.controllers.base import DEFAULT_PERIOD, NO_SIGNALS, ControlInput, ControlOutput
from pinsmc.controllers.han_sliding import HanAdaptiveGain
from pinsmc.controllers.registry import register
from pinsmc.controllers.state import StateLayout
from pinsmc.controllers.surfaces import check_direction
from pinsmc.model import RobotModel


@register
class HanASMC(HanAdaptiveGain):
    """The paper's ASMC (eqs. 9-21): the SMC with the adaptive switching gain of eq. 13.

    ::

        u = B^-1 [M (q_d'' - lambda e') + C(q, q') (q_d' - lambda e) + G - k s]
            - B^-1 eta_hat sign(s)                                                   (9, 10, 12)
        eta_hat' as in eq. 13 (see HanAdaptiveGain)

    The paper's parameters: ``lam``, ``k``, ``eps1``, ``kappa1``, ``kappa2`` (Table 2) and the known ``B``
    (``known_direction``). Our choices, each a parameter [C]: ``eta_hat0`` (0, the literal default),
    ``band_rule`` (``"decrease"``), ``mu`` (0), ``band_period`` (0: off), ``boundary_layer`` (0: off).
    State: ``eta_hat`` [N m]; the decrease rule stops at ``mu`` (in :meth:`project_state`, both modes).

    Args:
        robot: the nominal model.
        period: the control period [s] the law runs at (checked against the sampled-data bound).
        lam: the surface's slope lambda [1/s].
        k: the gain on ``s`` in (10) [N m s/rad].
        known_direction: the actuator directions ``B`` the law is told, +1 or -1 per joint [-].
        boundary_layer: 0 for ``sign(s)``; positive: ``tanh(s / boundary_layer)`` [rad/s].
    """

    name = "han_asmc"

    def __init__(self, robot: RobotModel, *, period: float = DEFAULT_PERIOD, lam: object = 10.0, k: object = 3.0,
                 eps1: object = 1e-3, kappa1: object = 1e-2, kappa2: object = 5e-4, eta_hat0: object = 0.0,
                 band_rule: object = "decrease", mu: object = 0.0, band_period: object = 0.0,
                 band_factor: object = 1.0, known_direction: object = 1.0, boundary_layer: object = 0.0) -> None:
        super().__init__(robot, period=period)
        self.configure_surface(lam, k, boundary_layer)
        self.configure_gain(eps1, kappa1, kappa2, eta_hat0, band_rule, mu, band_period, band_factor)
        self.known_direction = check_direction("known_direction", known_direction, self.nv)
        self._inverse_b = 1.0 / self.known_direction
        self.layout = StateLayout(eta_hat=self.nv)

    def initial_state(self) -> np.ndarray:
        return self.eta_hat0.copy()

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        _, de, s = self.surface(x)
        tau = (self.model_torque(x, de, s) - z * self.switch(s)) * self._inverse_b
        return ControlOutput(tau, self.gain_rate(x.q, s, z), {"s": s} if log else NO_SIGNALS)

    def project_state(self, z_next: np.ndarray, z: np.ndarray) -> np.ndarray:
        return self.floor_gain(z, z_next)
