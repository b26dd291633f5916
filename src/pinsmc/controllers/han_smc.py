"""han_smc: the SMC of Han, Tran & Tran (2021), eqs. 6-11, the paper's literal torque-level law (docs/paper001.md)."""

from __future__ import annotations

import numpy as np

from pinsmc.controllers.base import DEFAULT_PERIOD, NO_SIGNALS, ControlInput, ControlOutput
from pinsmc.controllers.han_sliding import HanSlidingMode
from pinsmc.controllers.registry import register
from pinsmc.controllers.surfaces import check_direction
from pinsmc.errors import check_vector
from pinsmc.model import RobotModel


@register
class HanSMC(HanSlidingMode):
    """The paper's SMC (eqs. 6-11), with Table 2's numbers as defaults.

    ::

        s = e' + lambda e                                                            (6)
        u_eq = B^-1 [M (q_d'' - lambda e') + C(q, q') (q_d' - lambda e) + G - k s]    (10)
        u_r = -B^-1 eta sign(s)                                                      (11)
        u = u_eq + u_r                                                               (9)

    Table 2: ``lambda = 10``, ``k = 3``, ``eta = 15 diag(2, 1, 1)``; the known ``B`` is the identity in its
    simulation 1. Our choice [C]: ``boundary_layer`` (0, off: ``sign(s)``).

    Args:
        robot: the nominal model (the paper: the controller knows M, C, G exactly).
        period: the control period [s] the law runs at (checked against the sampled-data bound).
        lam: the surface's slope lambda [1/s].
        k: the gain on ``s`` in (10) [N m s/rad].
        eta: the switching gain of (11) [N m].
        known_direction: the actuator directions ``B`` the law is told, +1 or -1 per joint [-].
        boundary_layer: 0 for ``sign(s)``; positive: ``tanh(s / boundary_layer)`` [rad/s].
    """

    name = "han_smc"

    def __init__(self, robot: RobotModel, *, period: float = DEFAULT_PERIOD, lam: object = 10.0, k: object = 3.0,
                 eta: object = 15.0, known_direction: object = 1.0, boundary_layer: object = 0.0) -> None:
        super().__init__(robot, period=period)
        self.configure_surface(lam, k, boundary_layer)
        self.eta = check_vector("eta", eta, self.nv, positive=True)
        self.known_direction = check_direction("known_direction", known_direction, self.nv)
        self._inverse_b = 1.0 / self.known_direction

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        _, de, s = self.surface(x)
        tau = (self.model_torque(x, de, s) - self.eta * self.switch(s)) * self._inverse_b
        return ControlOutput(tau, self._empty, {"s": s} if log else NO_SIGNALS)
