"""feng_ntsmc: the NTSMC of Feng, Yu & Man (Automatica, 2002) with a fixed bound, as docs/paper000.md states it."""

from __future__ import annotations

import math

import numpy as np

from pinsmc.controllers.base import DEFAULT_PERIOD, NO_SIGNALS, ControlInput, ControlOutput
from pinsmc.controllers.paper_terminal import PaperTerminalSlidingMode
from pinsmc.controllers.registry import register
from pinsmc.errors import check_vector
from pinsmc.model import RobotModel


@register
class FengNTSMC(PaperTerminalSlidingMode):
    """Nonsingular terminal sliding mode with a fixed uncertainty bound (Feng, Yu & Man 2002; eqs. 5-8).

    With ``e = q (-) q_d``, ``e' = q' - q_d'``, ``r = p_num / q_den`` and the nominal model M0, C0, G0::

        s    = e + beta^-1 sig^r(e')                                              (eq. 5)
        tau  = tau0 + tau1
        tau0 = M0 q_d'' + C0 q' + G0 - (1/r) M0 beta sig^(2-r)(e')                (eq. 6)
        A    = r beta^-1 diag(|e'_i|^(r-1)) M0^-1                                 (eq. 7)
        tau1 = -(s^T A)^T / (||s^T A|| + delta)^2 * ||s|| ||A|| rho               (eq. 8, Remark 4)
        rho  = b0 + b1 ||q|| + b2 ||q'||^2                                        (Assumption 1, eq. 9)

    so that ``s' = A (tau1 + rho_true)`` and ``s^T s' < 0`` whenever ``||rho_true|| < rho`` (outside the
    small layer the chattering form leaves). On ``s = 0`` each joint reaches ``e_i = 0`` in finite time
    ``p / (beta_i^(q/p) (p - q)) |e_i(t_r)|^(1 - q/p)`` (eqs. 28-30). ``||A||`` is the induced 2-norm.

    The law and p, q, beta, (b0, b1, b2) are the paper's [R]; the values 5, 3, beta = 1 and the bounds
    (1, 2, 3) ("NTSMC1") or (10, 20, 30) ("NTSMC2") are the reconstruction's [C], as are ``delta = 1e-5`` and
    the ``chattering_form`` (Remark 4 only says "delta is a small constant"). ``||q||`` is the norm of the
    configuration vector (for continuous joints, of its (cos, sin) coordinates) [C].

    Logged signals: ``s`` (``(nv,)``) and ``rho`` (the bound [N m]).

    Args:
        robot: the nominal model.
        period: the control period [s] the law runs at.
        p_num, q_den: the terminal exponents, positive odd integers, ``1 < p_num / q_den < 2`` [-].
        beta: the manifold's gain [rad^(r-1)/s^r].
        bound: the bound's coefficients ``(b0, b1, b2)`` [N m, N m/rad, N m s^2/rad^2].
        delta: Remark 4's small constant, positive [rad^2/(s N m)].
        chattering_form: ``"squared"``, ``"piecewise"`` or ``"unit_vector"`` (Remark 4) [-].
    """

    name = "feng_ntsmc"

    def __init__(self, robot: RobotModel, *, period: float = DEFAULT_PERIOD, p_num: object = 5, q_den: object = 3,
                 beta: object = 1.0, bound: object = (1.0, 2.0, 3.0), delta: object = 1e-5,
                 chattering_form: object = "squared") -> None:
        super().__init__(robot, period=period)
        self.configure_manifold(p_num, q_den, beta, delta, chattering_form)
        self.bound = check_vector("bound", bound, 3, nonnegative=True)
        self._b0, self._b1, self._b2 = self.bound.tolist()

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        s, tau0, sta, norm_s, norm_a = self.sliding(x)
        rho = self._b0 + self._b1 * math.sqrt(x.q @ x.q) + self._b2 * float(x.v @ x.v)
        tau = tau0 + self.robust(sta, norm_s, norm_a, rho)
        return ControlOutput(tau, self._empty, {"s": s, "rho": np.array([rho])} if log else NO_SIGNALS)
