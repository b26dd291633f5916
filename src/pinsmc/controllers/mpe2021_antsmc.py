"""mpe2021_antsmc: the ANTSMC of Mathematical Problems in Engineering 2021, article 8883752, Theorem 1.

The paper: *Adaptive nonsingular terminal sliding mode control for robot manipulator with parameter uncertainty
and actuator faults*. Its mathematics and our choices [C]: docs/paper000.md.
"""

from __future__ import annotations

import math

import numpy as np

from pinsmc.controllers.base import DEFAULT_PERIOD, NO_SIGNALS, ControlInput, ControlOutput, clamp
from pinsmc.controllers.paper_terminal import PaperTerminalSlidingMode
from pinsmc.controllers.registry import register
from pinsmc.controllers.state import StateLayout
from pinsmc.errors import InvalidParameterError, check_number, check_vector
from pinsmc.model import RobotModel

ADAPT_ON = ("s", "e")


@register
class MPE2021ANTSMC(PaperTerminalSlidingMode):
    """Feng's NTSMC whose uncertainty bound is estimated online (Theorem 1, eqs. 10-20).

    ::

        s       = e + beta^-1 sig^r(e'),  r = p_num / q_den
        tau     = tau0 + tau1,  tau0 = M0 q_d'' + C0 q' + G0 - (1/r) M0 beta sig^(2-r)(e')
        A       = r beta^-1 diag(|e'_i|^(r-1)) M0^-1
        tau1    = -(s^T A)^T / (||s^T A|| + delta)^2 * ||s|| ||A|| rho_hat          (Remark 4)
        rho_hat = b0_hat + b1_hat ||q|| + b2_hat ||q'||^2
        b0_hat' = gamma0 ||s|| ||A||,  b1_hat' = gamma1 ||s|| ||A|| ||q||,  b2_hat' = gamma2 ||s|| ||A|| ||q'||^2

    from ``V = 1/2 s^T s + sum_i (b_i - b_i_hat)^2 / (2 gamma_i)``: ``V' <= 0`` needs exactly these laws.
    The estimates never decrease (no dead zone or leakage in the paper).

    The laws and p, q, beta, b_hat(0), gamma are the paper's [R]; the values 5, 3, beta = 1, b_hat(0) =
    (0.1, 0.2, 0.3) ("start low", Remark 2) and gamma = (50, 50, 50) are the reconstruction's [C] (eqs.
    38-41), as are delta = 1e-5 and the ``chattering_form``. Not in the paper, all off by default [C]:
    ``adapt_on="e"`` (adapt on ``||e||``: the abstract's "actual tracking error" reading, which does not close
    the proof), a ``dead_zone`` on ``||s||``, a ``sigma``-modification ``b_hat' = gamma (... - sigma b_hat)``,
    and an upper clamp ``b_max`` (with ``sigma > 0`` the estimates are also kept >= 0); the projection acts in
    :meth:`project_state`.

    Internal state: ``b_hat`` (3,). Logged signals: ``s`` (``(nv,)``) and ``rho_hat`` [N m].

    Args:
        robot: the nominal model.
        period: the control period [s] the law runs at.
        p_num, q_den: the terminal exponents, positive odd integers, ``1 < p_num / q_den < 2`` [-].
        beta: the manifold's gain [rad^(r-1)/s^r].
        b_hat0: the estimates ``(b0_hat, b1_hat, b2_hat)`` at t = 0 [N m, N m/rad, N m s^2/rad^2].
        gamma: the adaptation gains ``(gamma0, gamma1, gamma2)`` [N^2 m^2/rad^2, N^2 m^2/rad^4, N^2 m^2 s^2/rad^6].
        delta: Remark 4's small constant, positive [rad^2/(s N m)].
        chattering_form: ``"squared"``, ``"piecewise"`` or ``"unit_vector"`` (Remark 4) [-].
        adapt_on: ``"s"`` (the paper) or ``"e"``: the norm that drives the adaptation [-].
        dead_zone: no adaptation while that norm is below it (0: off) [rad].
        sigma: the sigma-modification's factor on ``b_hat`` (0: off) [rad^2/(s N^2 m^2)] (the unit that
            matches ``b0_hat``: the add-on, ours, applies one factor to estimates of three units).
        b_max: the estimates' ceilings, or None for none [N m, N m/rad, N m s^2/rad^2].
    """

    name = "mpe2021_antsmc"
    ADAPTIVE_STATES = ("b_hat",)

    def __init__(self, robot: RobotModel, *, period: float = DEFAULT_PERIOD, p_num: object = 5, q_den: object = 3,
                 beta: object = 1.0, b_hat0: object = (0.1, 0.2, 0.3), gamma: object = (50.0, 50.0, 50.0),
                 delta: object = 1e-5, chattering_form: object = "squared", adapt_on: object = "s",
                 dead_zone: object = 0.0, sigma: object = 0.0, b_max: object = None) -> None:
        super().__init__(robot, period=period)
        self.configure_manifold(p_num, q_den, beta, delta, chattering_form)
        self.b_hat0 = check_vector("b_hat0", b_hat0, 3, nonnegative=True)
        self.gamma = check_vector("gamma", gamma, 3, positive=True)
        self.b_max = None if b_max is None else check_vector("b_max", b_max, 3, positive=True)
        if self.b_max is not None and np.any(self.b_max < self.b_hat0):
            raise InvalidParameterError(f"b_max: expected values >= b_hat0={self.b_hat0.tolist()}, "
                                        f"received {self.b_max.tolist()}")
        if adapt_on not in ADAPT_ON:
            raise InvalidParameterError(f"adapt_on: expected 's' or 'e', received {adapt_on!r}")
        self.adapt_on = str(adapt_on)
        self.dead_zone = check_number("dead_zone", dead_zone)
        self.sigma = check_number("sigma", sigma)
        self._upper = np.full(3, np.inf) if self.b_max is None else self.b_max
        self._lower = np.zeros(3) if self.sigma > 0 else np.full(3, -np.inf)
        self._project = self.b_max is not None or self.sigma > 0
        self.layout = StateLayout(b_hat=3)

    def initial_state(self) -> np.ndarray:
        """``b_hat(0)``."""
        return self.b_hat0.copy()

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        s, tau0, sta, norm_s, norm_a = self.sliding(x)
        phi = np.array([1.0, math.sqrt(x.q @ x.q), float(x.v @ x.v)])  # regressor of the bound
        b_hat = np.minimum(z, self.b_max) if self.b_max is not None else z
        rho_hat = float(b_hat @ phi)
        tau = tau0 + self.robust(sta, norm_s, norm_a, rho_hat)
        norm = norm_s if self.adapt_on == "s" else float(np.linalg.norm(self.tracking_error(x)[0]))
        signals = {"s": s, "rho_hat": np.array([rho_hat])} if log else NO_SIGNALS
        return ControlOutput(tau, self._adaptation(z, phi, norm, norm_a), signals)

    def _adaptation(self, z: np.ndarray, phi: np.ndarray, norm: float, norm_a: float) -> np.ndarray:
        """``b_hat' = gamma (||s|| ||A|| phi - sigma b_hat)``, with the dead zone and the clamp."""
        rate = 0.0 if norm < self.dead_zone else norm * norm_a
        derivative = self.gamma * (rate * phi - self.sigma * z) if self.sigma else (self.gamma * rate) * phi
        if self.b_max is not None:
            derivative[(z >= self.b_max) & (derivative > 0.0)] = 0.0
        return derivative

    def project_state(self, z_next: np.ndarray, z: np.ndarray) -> np.ndarray:
        """Projected onto ``[0 (with sigma), b_max]`` when an add-on needs it."""
        if self._project:
            clamp(z_next, self._lower, self._upper, out=z_next)
        return z_next
