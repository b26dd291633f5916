"""ANTSMC: adaptive nonsingular terminal sliding mode (paper 000, Theorem 1), generic for any n-DOF arm."""

from __future__ import annotations

import math

import numpy as np

from pinsmc.controllers.base import NO_SIGNALS, ControlInput, ControlOutput
from pinsmc.controllers.registry import register
from pinsmc.controllers.terminal_sliding import TerminalSlidingMode
from pinsmc.errors import InvalidParameterError, check_number, check_vector
from pinsmc.model import RobotModel

ADAPT_ON = ("s", "e")


@register
class ANTSMC(TerminalSlidingMode):
    """NTSMC whose uncertainty bound is estimated online (paper 000, Theorem 1, eqs. 10-20).

    Same manifold, ``tau0`` and ``A`` as :class:`~pinsmc.controllers.ntsmc.NTSMC` (eqs. 5-7); the fixed
    bound becomes ``rho_hat`` and three adaptive laws drive its coefficients::

        s       = e + beta^-1 sig^(p/q)(e')
        tau     = tau0 + tau1,  tau0 = M0 q_d'' + C0 q' + G0 - (q/p) M0 beta sig^(2-p/q)(e')
        A       = (p/q) beta^-1 diag(|e'_i|^(p/q-1)) M0^-1
        tau1    = -(s^T A)^T / (||s^T A|| + delta)^2 * ||s|| ||A|| rho_hat          (Remark 4 smoothing)
        rho_hat = b0_hat + b1_hat ||q|| + b2_hat ||q'||^2
        b0_hat' = gamma0 ||s|| ||A||,  b1_hat' = gamma1 ||s|| ||A|| ||q||,  b2_hat' = gamma2 ||s|| ||A|| ||q'||^2

    from ``V = 1/2 s^T s + sum_i (b_i - b_i_hat)^2 / (2 gamma_i)``: ``V' <= 0`` needs exactly these laws.
    ``||A||`` is the induced 2-norm. The estimates never decrease (no dead zone or leakage in the paper).

    Parameters: the laws and p, q, beta, b_hat(0), gamma are the paper's [R]; the values p = 5, q = 3,
    beta = 1, b_hat(0) = (0.1, 0.2, 0.3) ("start low", Remark 2) and gamma = (50, 50, 50) are the
    reconstruction's [C] (eqs. 38-41), as are delta = 1e-5 and the smoothing form. Not in the paper,
    all off by default [C]: ``adapt_on="e"`` (adapt on ``||e||`` instead of ``||s||``: the abstract's
    "actual tracking error" reading, which does not close the proof), a ``dead_zone`` on ``||s||``, a
    ``sigma``-modification ``b_hat' = gamma (... - sigma b_hat)``, and an upper clamp ``b_max``
    (projection: the estimate stops at the clamp; with ``sigma > 0`` it is also kept >= 0).

    Args:
        robot: the nominal model.
        p, q: terminal exponents, positive odd integers with ``1 < p/q < 2``.
        beta: manifold gain per joint [rad^(p/q-1) s^(-p/q)], scalar or ``(nv,)``, positive.
        b_hat0: initial estimates ``(b0, b1, b2)``, non-negative.
        gamma: adaptation gains ``(gamma0, gamma1, gamma2)``, positive.
        delta: chattering-removal constant (Remark 4), positive.
        smoothing: ``"squared"``, ``"piecewise"`` or ``"boundary_layer"``
            (see :data:`pinsmc.controllers.terminal_sliding.SMOOTHING`).
        adapt_on: ``"s"`` (the paper) or ``"e"``.
        dead_zone: no adaptation while ``||s||`` (or ``||e||``) is below it; 0 disables.
        sigma: leakage rate of the sigma-modification; 0 disables.
        b_max: upper clamp on the estimates (3 values, each >= its initial value) or ``None``.

    Internal state: ``b_hat`` (3,). Logged signals: ``s`` (``(nv,)``) and ``rho_hat`` [N m].
    """

    name = "antsmc"

    def __init__(self, robot: RobotModel, *, p: int = 5, q: int = 3, beta: object = 1.0,
                 b_hat0: object = (0.1, 0.2, 0.3), gamma: object = (50.0, 50.0, 50.0), delta: float = 1e-5,
                 smoothing: str = "squared", adapt_on: str = "s", dead_zone: float = 0.0, sigma: float = 0.0,
                 b_max: object = None) -> None:
        super().__init__(robot, p=p, q=q, beta=beta, delta=delta, smoothing=smoothing)
        self.b_hat0 = check_vector("b_hat0", b_hat0, 3, nonnegative=True)
        self.gamma = check_vector("gamma", gamma, 3, positive=True)
        if adapt_on not in ADAPT_ON:
            raise InvalidParameterError(f"adapt_on: expected 's' or 'e', received {adapt_on!r}")
        self.adapt_on = adapt_on
        self.dead_zone = check_number("dead_zone", dead_zone)
        self.sigma = check_number("sigma", sigma)
        self.b_max = None if b_max is None else self._check_b_max(b_max)
        self._upper = np.full(3, np.inf) if self.b_max is None else self.b_max
        self._lower = 0.0 if self.sigma > 0 else -np.inf
        self._project = self.b_max is not None or self.sigma > 0

    def _check_b_max(self, b_max: object) -> np.ndarray:
        bound = check_vector("b_max", b_max, 3, positive=True)
        if np.any(bound < self.b_hat0):
            raise InvalidParameterError(f"b_max: expected values >= b_hat0={self.b_hat0.tolist()}, "
                                        f"received {bound.tolist()}")
        return bound

    def state_layout(self) -> dict[str, int]:
        """The estimates ``(b0_hat, b1_hat, b2_hat)``."""
        return {"b_hat": 3}

    def initial_state(self) -> np.ndarray:
        """``b_hat(0)``."""
        return self.b_hat0.copy()

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        s, tau0, sta, norm_s, norm_a = self._sliding(x)
        phi = np.array([1.0, math.sqrt(x.q @ x.q), float(x.v @ x.v)])  # regressor of the bound
        b_hat = np.minimum(z, self.b_max) if self.b_max is not None else z
        rho_hat = float(b_hat @ phi)
        tau = tau0 + self._robust(sta, norm_s, norm_a, rho_hat)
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

    def update(self, x: ControlInput, z: np.ndarray, output: ControlOutput, dt: float) -> np.ndarray:
        """Forward Euler, projected onto ``[0 (with sigma), b_max]`` when an add-on needs it."""
        z_next = z + dt * output.state_derivative
        if self._project:
            np.clip(z_next, self._lower, self._upper, out=z_next)
        return z_next
