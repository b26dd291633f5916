"""ASMC with an online estimate of each actuator's direction: our robust variant of paper 001's controller."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from pinsmc.controllers.base import NO_SIGNALS, ControlInput, ControlOutput
from pinsmc.controllers.registry import register
from pinsmc.controllers.sliding_mode import AdaptiveSlidingModeBase
from pinsmc.errors import InvalidParameterError, check_number, check_vector
from pinsmc.model import RobotModel


@register
class DirectionEstimatingASMC(AdaptiveSlidingModeBase):
    """Paper 001's ASMC with the Nussbaum gain replaced by an estimated direction (a discrete-time law).

    A deviation from the paper (EQUATIONS.md, "Numerical findings": the variant recorded as working),
    not a Nussbaum design. It solves the paper's problem, an unknown sign of ``b_i`` in
    ``M q'' + C q' + G + F(q') + d = B u``, from the model identity ``M q'' + C q' + G ~ B u`` (friction
    and ``d`` act as noise). At each sample ``k`` (period ``T``), with the command ``u_{k-1}`` held over
    the previous period::

        a_k = (q'_k - q'_{k-1}) / T                                  (finite-difference acceleration)
        y_k = M(q_k) a_k + C(q_k, q'_k) q'_k + G(q_k)                (one RNEA on the nominal model)
        S_yu,i <- rho S_yu,i + y_i u_{k-1,i},   S_uu,i <- rho S_uu,i + u_{k-1,i}^2
        b_hat_i <- sign(S_yu,i)   once |S_yu,i| > threshold S_uu,i   (else unchanged; b_hat(0) = b_hat0)
        u_k = diag(b_hat) u0_k

    ``S_yu / S_uu`` is the forgetting-factor least-squares estimate of ``b_i`` (it does not depend on
    ``b_hat``: the sums see the command actually sent). ``u0`` and the gain ``eta_hat`` are the ASMC's
    (eqs. 6, 10, 12, 13 with ``B = I``; Table 2 gains), so once ``b_hat = sign(b)`` the closed loop is the
    ASMC and the Lyapunov argument of eqs. 14-21 applies as it stands. The sums, ``b_hat``, the previous
    velocity and the previous command live in the state vector; the law is discrete only
    (``continuous = False``: use ``mode="sampled"``).

    The paper's parameters: ``lam``, ``k``, ``eps1``, ``kappa1``, ``kappa2``. Ours: ``forgetting`` (rho, per
    sample: 0.99 is a 0.1 s memory at 1 kHz), ``threshold`` (0.1), ``b_hat0`` (+1, like ``N(0) = 1``), and the
    ASMC options ``eta_hat0``, ``band_rule``, ``mu``, ``band_period``, ``band_factor``, ``smoothing`` (see
    :class:`~pinsmc.controllers.sliding_mode.AdaptiveSlidingModeBase`). Give ``band_period = T`` for runs
    beyond about 10 s: with the paper's fixed band the ASMC gain inherited here runs away at 1 kHz (on the
    3-link arm, all actuators reversed, the run diverges at 34.5 s; with the band it tracks for 40 s).

    Measured (tests/test_paper001.py, 1 kHz, 10 s, ``band_period = T``): on the 3-link arm every wiring
    case is identified at the second sample (2 ms) and never changes after, no healthy joint ever flips,
    second-half RMS error <= 2.2e-3 rad, also with the disturbance; on the UR5 with joints 1 and 3 reversed,
    RMS <= 0.6e-3 rad, the weakly excited pan joint hesitating (17 flips) until 0.92 s.

    Args:
        forgetting: rho, in (0, 1).
        threshold: positive; the dead zone of the sign decision on ``|S_yu / S_uu|``.
        b_hat0: the initial direction guess per joint, +1 or -1.
    """

    name = "direction_asmc"
    continuous = False

    def __init__(self, robot: RobotModel, *, lam: object = 10.0, k: object = 3.0, eps1: float = 1e-3,
                 kappa1: object = 1e-2, kappa2: object = 5e-4, eta_hat0: object = 0.0,
                 band_rule: str = "decrease", mu: float = 0.0, band_period: float = 0.0,
                 band_factor: float = 1.0, smoothing: float = 0.0, forgetting: float = 0.99, threshold: float = 0.1,
                 b_hat0: object = 1.0) -> None:
        super().__init__(robot, lam=lam, k=k, eps1=eps1, kappa1=kappa1, kappa2=kappa2, eta_hat0=eta_hat0,
                         band_rule=band_rule, mu=mu, band_period=band_period, band_factor=band_factor,
                         smoothing=smoothing)
        self.forgetting = check_number("forgetting", forgetting)
        if not 0.0 < self.forgetting < 1.0:
            raise InvalidParameterError(f"forgetting: expected a factor in (0, 1), received {forgetting!r}")
        self.threshold = check_number("threshold", threshold, positive=True)
        self.b_hat0 = check_vector("b_hat0", b_hat0, self.nv)
        if not np.all(np.abs(self.b_hat0) == 1.0):
            raise InvalidParameterError(f"b_hat0: expected +1 or -1 per joint, received {self.b_hat0.tolist()}")
        n = self.nv
        self._slices = [slice(i * n, (i + 1) * n) for i in range(6)]

    def state_layout(self) -> dict[str, int]:
        n = self.nv
        return {"eta_hat": n, "b_hat": n, "s_yu": n, "s_uu": n, "v_prev": n, "u_prev": n}

    def initial_state(self) -> np.ndarray:
        z = np.zeros(6 * self.nv)
        z[self._slices[0]] = self.eta_hat0
        z[self._slices[1]] = self.b_hat0
        return z  # u_prev = 0: the first sample, with no previous velocity, adds nothing to the sums

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        eta_hat, b_hat = z[self._slices[0]], z[self._slices[1]]
        _, de, s = self.surface(x)
        u0 = self.model_torque(x, de, s) - eta_hat * self.switch(s)
        signals = NO_SIGNALS
        if log:
            s_yu, s_uu = z[self._slices[2]], z[self._slices[3]]
            with np.errstate(divide="ignore", invalid="ignore"):
                ratio = np.where(s_uu > 0.0, s_yu / s_uu, 0.0)
            signals = {"s": s, "N": b_hat, "b_ratio": ratio}
        return ControlOutput(b_hat * u0, self.gain_rate(x.q, s, eta_hat), signals)

    def update(self, x: ControlInput, z: np.ndarray, output: ControlOutput, dt: float) -> np.ndarray:
        eta, b, syu, suu, v_prev, u_prev = (z[part] for part in self._slices)
        y = pin.rnea(self._model, self._data, x.q, x.v, (x.v - v_prev) / dt)
        rho = self.forgetting
        syu = rho * syu + y * u_prev
        suu = rho * suu + u_prev * u_prev
        b = np.where(np.abs(syu) > self.threshold * suu, np.sign(syu), b)
        eta_new = self.floor_gain(eta, eta + dt * output.state_derivative)
        return np.concatenate([eta_new, b, syu, suu, x.v, output.tau])
