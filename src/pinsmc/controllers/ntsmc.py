"""NTSMC: the nonsingular terminal sliding-mode controller of Feng, Yu & Man (2002), as paper 000 uses it."""

from __future__ import annotations

import math

import numpy as np

from pinsmc.controllers.base import NO_SIGNALS, ControlInput, ControlOutput
from pinsmc.controllers.registry import register
from pinsmc.controllers.terminal_sliding import TerminalSlidingMode
from pinsmc.errors import check_vector
from pinsmc.model import RobotModel


@register
class NTSMC(TerminalSlidingMode):
    """Nonsingular terminal sliding mode with a fixed uncertainty bound (paper 000, eqs. 5-8; Feng 2002).

    With ``e = q (-) q_d``, ``e' = q' - q_d'`` and the nominal model M0, C0, G0::

        s    = e + beta^-1 sig^(p/q)(e')                                          (eq. 5)
        tau  = tau0 + tau1
        tau0 = M0 q_d'' + C0 q' + G0 - (q/p) M0 beta sig^(2-p/q)(e')              (eq. 6)
        A    = (p/q) beta^-1 diag(|e'_i|^(p/q-1)) M0^-1                           (eq. 7)
        tau1 = -(s^T A)^T / (||s^T A|| + delta)^2 * ||s|| ||A|| rho               (eq. 8, Remark 4)
        rho  = b0 + b1 ||q|| + b2 ||q'||^2                                        (Assumption 1, eq. 9)

    so that ``s' = A (tau1 + rho_true)`` and ``s^T s' < 0`` whenever ``||rho_true|| < rho`` (outside the
    small layer the smoothing leaves). On ``s = 0`` each joint reaches ``e_i = 0`` in finite time
    ``p / (beta_i^(q/p) (p - q)) |e_i(t_r)|^(1 - q/p)`` (eqs. 28-30). ``||A||`` is the induced 2-norm.

    Parameters: the law and p, q, beta, (b0, b1, b2) are the paper's [R]; the values p = 5, q = 3,
    beta = 1 and the bounds (1, 2, 3) ("NTSMC1") or (10, 20, 30) ("NTSMC2") are the reconstruction's [C]
    (eqs. 38-41), as are ``delta = 1e-5`` and the smoothing form (Remark 4 only says "delta is a small
    constant"). ``||q||`` is the norm of the configuration vector (for continuous joints, of its
    (cos, sin) coordinates) [C].

    Args:
        robot: the nominal model.
        p, q: terminal exponents, positive odd integers with ``1 < p/q < 2``.
        beta: manifold gain per joint [rad^(p/q-1) s^(-p/q)], scalar or ``(nv,)``, positive.
        bound: ``(b0, b1, b2)`` of the uncertainty bound, non-negative ([N m], [N m/rad], [N m s^2/rad^2]).
        delta: chattering-removal constant (Remark 4), positive.
        smoothing: ``"squared"`` (above), ``"piecewise"`` or ``"boundary_layer"``
            (see :data:`pinsmc.controllers.terminal_sliding.SMOOTHING`).

    Logged signals: ``s`` (the sliding variable, ``(nv,)``) and ``rho`` (the bound [N m]).
    """

    name = "ntsmc"

    def __init__(self, robot: RobotModel, *, p: int = 5, q: int = 3, beta: object = 1.0,
                 bound: object = (1.0, 2.0, 3.0), delta: float = 1e-5, smoothing: str = "squared") -> None:
        super().__init__(robot, p=p, q=q, beta=beta, delta=delta, smoothing=smoothing)
        self.bound = check_vector("bound", bound, 3, nonnegative=True)
        self._b0, self._b1, self._b2 = self.bound.tolist()

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        s, tau0, sta, norm_s, norm_a = self._sliding(x)
        rho = self._b0 + self._b1 * math.sqrt(x.q @ x.q) + self._b2 * float(x.v @ x.v)
        tau = tau0 + self._robust(sta, norm_s, norm_a, rho)
        return ControlOutput(tau, self._empty, {"s": s, "rho": np.array([rho])} if log else NO_SIGNALS)
