"""nussbaum_asmc: Han, Tran & Tran's proposed controller, the ASMC multiplied by a Nussbaum gain per joint (eqs. 22-28).

The law and what was measured of it: docs/paper001.md and docs/unknown_direction.md.
"""

from __future__ import annotations

import math

import numpy as np

from pinsmc.controllers.base import DEFAULT_PERIOD, NO_SIGNALS, ControlInput, ControlOutput
from pinsmc.controllers.han_sliding import HanAdaptiveGain
from pinsmc.controllers.registry import register
from pinsmc.controllers.state import StateLayout
from pinsmc.errors import check_vector
from pinsmc.model import RobotModel


def nussbaum(zeta: np.ndarray) -> np.ndarray:
    """The paper's Nussbaum function ``N(zeta) = exp(zeta^2) cos(pi zeta / 2)``, element-wise (eq. 23)."""
    return np.exp(zeta * zeta) * np.cos(0.5 * math.pi * zeta)


@register
class NussbaumASMC(HanAdaptiveGain):
    """Nussbaum-ASMC of Han, Tran & Tran (2021), eqs. 22-28: the ASMC law with ``B = I``, times ``N(zeta)`` per joint.

    The paper's law, with the adaptation gain of ``zeta`` and the initial estimates exposed::

        u0 = M (q_d'' - lambda e') + C(q, q') (q_d' - lambda e) + G - k s - eta_hat sign(s)   (22) [R]
        u = N(zeta) u0,   N(zeta) = diag(exp(zeta_i^2) cos(pi zeta_i / 2))                    (22, 23) [V]
        zeta_i' = zeta_gain_i s_i u0_i                      (23) [V] with zeta_gain = 1 (the paper)
        zeta(0) = zeta0 (the paper: 0, so N = +1),  eta_hat(0) = eta_hat0 (the paper's literal default: 0)
        eta_hat' as in eq. 13 (see :class:`~pinsmc.controllers.han_sliding.HanAdaptiveGain`)

    ``zeta_gain`` scales the ``g_i`` of Lemma 1 (eq. 5); the proof of Theorem 2 (eqs. 24-26) holds for any
    positive value. Parameters of the paper: ``lam``, ``k``, ``eps1``, ``kappa1``, ``kappa2`` (Table 2) and
    ``N``; ours [C]: ``zeta_gain`` (1: the paper), ``zeta0`` (0), the in-band rule and the other ASMC options,
    off or literal by default. The logged ``N`` is the gain applied (``N(zeta)``); ``direction`` is its
    sign (eq. 28's ``sign(N(zeta))``, which only normalises the paper's plots). Only the paper's form.

    What the paper's gains do on its arm: docs/paper001.md and the report (``pinsmc report``).

    For a law that handles every wiring see ``monitoring_smc`` and ``direction_asmc``.

    Args:
        robot: the nominal model.
        period: the control period [s] the law runs at (checked against the sampled-data bound).
        lam: the surface's slope lambda [1/s].
        k: the gain on ``s`` in (10) [N m s/rad].
        eps1, kappa1, kappa2, eta_hat0, band_rule, mu, band_period, band_factor: the adaptive gain of eq. 13
            (:class:`~pinsmc.controllers.han_sliding.HanAdaptiveGain`).
        boundary_layer: 0 for ``sign(s)``; positive: ``tanh(s / boundary_layer)`` [rad/s].
        zeta_gain: the adaptation gain of ``zeta``, positive, scalar or ``(nv,)`` (paper: 1) [1/(N m rad/s)].
        zeta0: ``zeta(0)``, scalar or ``(nv,)`` (paper: 0) [-].
    """

    name = "nussbaum_asmc"

    def __init__(self, robot: RobotModel, *, period: float = DEFAULT_PERIOD, lam: object = 10.0, k: object = 3.0,
                 eps1: float = 1e-3, kappa1: object = 1e-2, kappa2: object = 5e-4, eta_hat0: object = 0.0,
                 band_rule: str = "decrease", mu: float = 0.0, band_period: float = 0.0,
                 band_factor: float = 1.0, boundary_layer: float = 0.0, zeta_gain: object = 1.0,
                 zeta0: object = 0.0) -> None:
        super().__init__(robot, period=period)
        self.configure_surface(lam, k, boundary_layer)
        self.configure_gain(eps1, kappa1, kappa2, eta_hat0, band_rule, mu, band_period, band_factor)
        self.zeta_gain = check_vector("zeta_gain", zeta_gain, self.nv, positive=True)
        self.zeta0 = check_vector("zeta0", zeta0, self.nv)
        self.layout = StateLayout(eta_hat=self.nv, zeta=self.nv)
        self._parts = self.layout.parts

    def initial_state(self) -> np.ndarray:
        return self.layout.pack({"eta_hat": self.eta_hat0, "zeta": self.zeta0})

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        parts = self._parts
        eta_hat, zeta = z[parts.eta_hat], z[parts.zeta]
        _, de, s = self.surface(x)
        u0 = self.model_torque(x, de, s) - eta_hat * self.switch(s)
        gain = nussbaum(zeta)
        derivative = np.empty(z.size)
        derivative[parts.eta_hat] = self.gain_rate(x.q, s, eta_hat)
        derivative[parts.zeta] = self.zeta_gain * s * u0
        signals = {"s": s, "N": gain, "direction": np.where(gain < 0.0, -1.0, 1.0)} if log else NO_SIGNALS
        return ControlOutput(gain * u0, derivative, signals)

    def project_state(self, z_next: np.ndarray, z: np.ndarray) -> np.ndarray:
        part = self._parts.eta_hat
        z_next[part] = self.floor_gain(z[part], z_next[part])
        return z_next
