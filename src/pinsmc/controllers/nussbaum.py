"""Paper 001's proposed controller: the ASMC multiplied by a Nussbaum gain per joint (eqs. 22-28).

The law and what was measured of it: docs/paper001.md and docs/unknown_direction.md.
"""

from __future__ import annotations

import math

import numpy as np

from pinsmc.controllers.base import NO_SIGNALS, ControlInput, ControlOutput
from pinsmc.controllers.registry import register
from pinsmc.controllers.sliding_mode import AdaptiveSlidingModeBase
from pinsmc.errors import check_vector
from pinsmc.model import RobotModel


def nussbaum(zeta: np.ndarray) -> np.ndarray:
    """The paper's Nussbaum function ``N(zeta) = exp(zeta^2) cos(pi zeta / 2)``, element-wise (eq. 23)."""
    return np.exp(zeta * zeta) * np.cos(0.5 * math.pi * zeta)


@register
class NussbaumASMC(AdaptiveSlidingModeBase):
    """Nussbaum-ASMC of paper 001 (eqs. 22-28): the ASMC law with ``B = I``, times ``N(zeta)`` per joint.

    The paper's law, with the adaptation gain of ``zeta`` and the initial estimates exposed::

        u0 = M (q_d'' - lambda e') + C(q, q') (q_d' - lambda e) + G - k s - eta_hat sign(s)   (22) [R]
        u = N(zeta) u0,   N(zeta) = diag(exp(zeta_i^2) cos(pi zeta_i / 2))                    (22, 23) [V]
        zeta_i' = zeta_gain_i s_i u0_i                      (23) [V] with zeta_gain = 1 (the paper)
        zeta(0) = zeta0 (the paper: 0, so N = +1),  eta_hat(0) = eta_hat0 (the paper's literal default: 0)
        eta_hat' as in eq. 13 (see :class:`~pinsmc.controllers.sliding_mode.AdaptiveSlidingModeBase`)

    ``zeta_gain`` scales the ``g_i`` of Lemma 1 (eq. 5); the proof of Theorem 2 (eqs. 24-26) holds for any
    positive value. Parameters of the paper: ``lam``, ``k``, ``eps1``, ``kappa1``, ``kappa2`` (Table 2) and
    ``N``; ours [C]: ``zeta_gain`` (1: the paper), ``zeta0`` (0), the in-band rule and the other ASMC options,
    off or literal by default. The logged ``N`` is the gain applied (``N(zeta)``); ``direction`` is its
    sign (eq. 28's ``sign(N(zeta))``, which only normalises the paper's plots). Only the paper's form.

    Measured (tests/test_paper001.py, the paper's 3-link arm, its friction, Table 2's gains):

    * ``zeta_gain = 1`` (the paper) diverges in every case, sampled at 1 kHz (B = I at 0.43 s, one to three
      actuators reversed within 0.05 s) and evaluated continuously (B = I: 0.4221 s at 1e-4 s and at
      5e-5 s; actuator 1 reversed: 0.0899 s), a time that does not depend on the step. With ``eta_hat(0) =
      0`` the Coulomb friction holds ``s_3`` near -0.15 rad/s; ``zeta' = s u0`` with the gravity
      feed-forward inside ``u0`` drives ``|zeta|`` to 1 (the first zero of N) within 0.4 s, past which the
      torque reverses and ``exp(zeta^2)`` explodes. N is even, so the sign of ``zeta'`` cannot be observed.
    * ``zeta_gain = 0.01``, evaluated continuously at 1e-4 s: tracks with B = I (RMS over 5-10 s <= 1.3e-4
      rad) and with actuator 1 reversed (<= 9.2e-4 rad; N ends at (-3.67, 0.90, 1.00): negative on exactly
      joint 1); diverges with actuators 1 and 2 reversed (0.287 s) and with all three (2.036 s).

    For a law that handles every wiring see ``monitoring_smc`` and ``direction_asmc``.

    Args:
        robot: the nominal model.
        lam, k, eps1, kappa1, kappa2, eta_hat0, band_rule, mu, band_period, band_factor, boundary_layer: as
            for ``asmc``'s paper form (Table 2; the rest our choices, see :class:`AdaptiveSlidingModeBase`).
        zeta_gain: the adaptation gain of ``zeta`` [1/(N m rad/s)], positive, scalar or ``(nv,)`` (paper: 1).
        zeta0: ``zeta(0)``, scalar or ``(nv,)`` (paper: 0).
    """

    name = "nussbaum_asmc"

    def __init__(self, robot: RobotModel, *, lam: object = 10.0, k: object = 3.0, eps1: float = 1e-3,
                 kappa1: object = 1e-2, kappa2: object = 5e-4, eta_hat0: object = 0.0,
                 band_rule: str = "decrease", mu: float = 0.0, band_period: float = 0.0,
                 band_factor: float = 1.0, boundary_layer: float = 0.0, zeta_gain: object = 1.0,
                 zeta0: object = 0.0) -> None:
        super().__init__(robot, lam=lam, k=k, eps1=eps1, kappa1=kappa1, kappa2=kappa2, eta_hat0=eta_hat0,
                         band_rule=band_rule, mu=mu, band_period=band_period, band_factor=band_factor,
                         smoothing=boundary_layer)
        self.boundary_layer = self.smoothing
        self.zeta_gain = check_vector("zeta_gain", zeta_gain, self.nv, positive=True)
        self.zeta0 = check_vector("zeta0", zeta0, self.nv)
        self._n = self.nv

    def state_layout(self) -> dict[str, int]:
        return {"eta_hat": self.nv, "zeta": self.nv}

    def initial_state(self) -> np.ndarray:
        return np.concatenate([self.eta_hat0, self.zeta0])

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        n = self._n
        eta_hat, zeta = z[:n], z[n:]
        _, de, s = self.surface(x)
        u0 = self.model_torque(x, de, s) - eta_hat * self.switch(s)
        gain = nussbaum(zeta)
        derivative = np.concatenate([self.gain_rate(x.q, s, eta_hat), self.zeta_gain * s * u0])
        signals = {"s": s, "N": gain, "direction": np.where(gain < 0.0, -1.0, 1.0)} if log else NO_SIGNALS
        return ControlOutput(gain * u0, derivative, signals)

    def project_state(self, z_next: np.ndarray, z: np.ndarray) -> np.ndarray:
        n = self._n
        z_next[:n] = self.floor_gain(z[:n], z_next[:n])
        return z_next
