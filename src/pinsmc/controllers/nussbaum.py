"""Paper 001's proposed controller: the ASMC multiplied by a Nussbaum gain per joint (eqs. 22-28)."""

from __future__ import annotations

import math

import numpy as np

from pinsmc.controllers.base import NO_SIGNALS, ControlInput, ControlOutput
from pinsmc.controllers.registry import register
from pinsmc.controllers.sliding_mode import AdaptiveSlidingModeBase
from pinsmc.errors import InvalidParameterError, check_number, check_vector
from pinsmc.model import RobotModel

MODES = ("paper", "robust")
ROBUST_DEFAULTS = {"zeta_gain": 1e-2, "zeta_band": 0.05, "zeta_leak": 1.0}
"""Our choices for ``mode="robust"`` (not the paper's)."""


def nussbaum(zeta: np.ndarray) -> np.ndarray:
    """The paper's Nussbaum function ``N(zeta) = exp(zeta^2) cos(pi zeta / 2)``, element-wise (eq. 23)."""
    return np.exp(zeta * zeta) * np.cos(0.5 * math.pi * zeta)


@register
class NussbaumASMC(AdaptiveSlidingModeBase):
    """Nussbaum-ASMC of paper 001 (eqs. 22-28): the ASMC law with ``B = I``, times ``N(zeta)`` per joint.

    ``mode="paper"`` is exactly the paper::

        u0 = M (q_d'' - lambda e') + C(q, q') (q_d' - lambda e) + G - k s - eta_hat sign(s)   (22) [R]
        u = N(zeta) u0,   N(zeta) = diag(exp(zeta_i^2) cos(pi zeta_i / 2))                    (22, 23) [V]
        zeta_i' = s_i u0_i,   zeta(0) = 0 (so N = +1)                                           (23) [V], [R]
        eta_hat' as in eq. 13 (see :class:`~pinsmc.controllers.sliding_mode.AdaptiveSlidingModeBase`)

    Parameters of the paper: ``lam``, ``k``, ``eps1``, ``kappa1``, ``kappa2`` (Table 2) and ``N``; ours: the
    in-band rule and the other ASMC options, off or literal by default. The logged ``N`` is the gain
    applied (``N(zeta)`` here); eq. 28's ``sign(N(zeta))`` only normalises the paper's plots.

    Measured (tests/test_paper001.py, 3-link arm, Table 2): taken literally the law diverges at 1 kHz in
    every wiring case (at 0.43 s with ``B = I``, within 0.05 s when miswired), and also evaluated
    continuously at 1e-5..2e-5 s steps with ``B = I`` (0.42 s) and one or two actuators reversed; it
    survives only with all three reversed. With ``B = I`` the cause is ``eta_hat(0) = 0``: the
    uncompensated Coulomb friction keeps ``s_3 ~ -0.15 rad/s``, so ``zeta_3' = s_3 u0_3 < 0`` lowers
    ``N_3``, which lowers the torque (a positive feedback); with ``eta_hat0 = (6, 8, 5)`` N m the
    continuous law tracks to 3e-5 rad, while the 1 kHz one still diverges (0.63 s).

    ``mode="robust"`` (our design, a deviation from the paper) keeps the structure ``u = N u0``,
    ``zeta' ~ s u0`` of the proof of Theorem 2 (eqs. 24-26) but changes three things::

        zeta_i' = gamma s_i u0_i  if |s_i| >= zeta_band, else 0       (adaptation gain, dead zone)
                  - zeta_leak sin(pi zeta_i) / pi                      (plateau attractor)
        u = sign(N(zeta)) u0 = sign(cos(pi zeta / 2)) u0               (eq. 28 inside the loop)

    ``gamma`` scales the ``g_i`` of Lemma 1 (eq. 5) only; the dead zone stops the drift ``zeta' =
    -eta_hat |s| - k s^2 + ...`` that the discrete chattering of ``s`` feeds in sliding; the bounded sign
    normalisation cannot explode; the attractor term pulls zeta to the middle of its current plateau
    (the even integers, where ``sin(pi zeta) = 0`` is stable) and away from the odd integers where N
    flips, a continuous-time hysteresis that needs no reset (so continuous mode works). Inside the dead
    zone the Lyapunov argument reduces to ultimate boundedness, as for the band of eq. 13. The logged
    ``N`` is ``sign(N(zeta))``. Measured at 1 kHz with ``band_period = T``: tracks with ``B = I`` and one
    reversed actuator on the 3-link arm and with joints 1 and 3 reversed on the UR5, but diverges with two
    or three reversed on the 3-link arm (the flip overshoots the next plateau while the arm is still
    moving away). Use :class:`~pinsmc.controllers.direction_estimating.DirectionEstimatingASMC` for a
    design that handles every case.

    Args:
        robot: the nominal model.
        lam, k, eps1, kappa1, kappa2, eta_hat0, band_rule, mu, band_period, band_factor, smoothing: as for
            ``"asmc"`` (paper: Table 2; the rest our choices, see :class:`AdaptiveSlidingModeBase`).
        mode: ``"paper"`` (default) or ``"robust"``.
        zeta_gain: ``gamma`` [1/(N m rad)], positive, scalar or ``(nv,)`` (robust only; defaults in
            :data:`ROBUST_DEFAULTS`).
        zeta_band: dead zone on ``|s_i|`` [rad/s], non-negative (robust only).
        zeta_leak: plateau attractor rate [1/s], non-negative (robust only).
    """

    name = "nussbaum_asmc"

    def __init__(self, robot: RobotModel, *, lam: object = 10.0, k: object = 3.0, eps1: float = 1e-3,
                 kappa1: object = 1e-2, kappa2: object = 5e-4, eta_hat0: object = 0.0,
                 band_rule: str = "decrease", mu: float = 0.0, band_period: float = 0.0,
                 band_factor: float = 1.0, smoothing: float = 0.0, mode: str = "paper", zeta_gain: object = None,
                 zeta_band: float | None = None, zeta_leak: float | None = None) -> None:
        super().__init__(robot, lam=lam, k=k, eps1=eps1, kappa1=kappa1, kappa2=kappa2, eta_hat0=eta_hat0,
                         band_rule=band_rule, mu=mu, band_period=band_period, band_factor=band_factor,
                         smoothing=smoothing)
        if mode not in MODES:
            raise InvalidParameterError(f"mode: expected one of {list(MODES)}, received {mode!r}")
        self.mode = mode
        given = {"zeta_gain": zeta_gain, "zeta_band": zeta_band, "zeta_leak": zeta_leak}
        if mode == "paper":
            extra = sorted(key for key, value in given.items() if value is not None)
            if extra:
                raise InvalidParameterError(f"{', '.join(extra)}: only for mode='robust' (mode='paper' is "
                                            "the literal law)")
            self.zeta_gain = np.ones(self.nv)
            self.zeta_band, self.zeta_leak = 0.0, 0.0
        else:
            value = {key: ROBUST_DEFAULTS[key] if v is None else v for key, v in given.items()}
            self.zeta_gain = check_vector("zeta_gain", value["zeta_gain"], self.nv, positive=True)
            self.zeta_band = check_number("zeta_band", value["zeta_band"])
            self.zeta_leak = check_number("zeta_leak", value["zeta_leak"])
        self._paper = mode == "paper"
        self._n = self.nv

    def state_layout(self) -> dict[str, int]:
        return {"eta_hat": self.nv, "zeta": self.nv}

    def initial_state(self) -> np.ndarray:
        return np.concatenate([self.eta_hat0, np.zeros(self.nv)])

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        n = self._n
        eta_hat, zeta = z[:n], z[n:]
        _, de, s = self.surface(x)
        u0 = self.model_torque(x, de, s) - eta_hat * self.switch(s)
        if self._paper:
            gain = nussbaum(zeta)
            zeta_rate = s * u0
        else:
            gain = np.sign(np.cos(0.5 * math.pi * zeta))
            zeta_rate = np.where(np.abs(s) >= self.zeta_band, self.zeta_gain * s * u0, 0.0)
            if self.zeta_leak > 0.0:
                zeta_rate -= (self.zeta_leak / math.pi) * np.sin(math.pi * zeta)
        derivative = np.concatenate([self.gain_rate(x.q, s, eta_hat), zeta_rate])
        signals = {"s": s, "N": gain} if log else NO_SIGNALS
        return ControlOutput(gain * u0, derivative, signals)

    def update(self, x: ControlInput, z: np.ndarray, output: ControlOutput, dt: float) -> np.ndarray:
        new = z + dt * output.state_derivative
        n = self._n
        new[:n] = self.floor_gain(z[:n], new[:n])
        return new
