"""NTSMC: the nonsingular terminal sliding-mode controller of Feng, Yu & Man (2002), as paper 000 uses it."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from pinsmc.controllers.base import NO_SIGNALS, ControlInput, ControlOutput
from pinsmc.controllers.registry import register
from pinsmc.controllers.terminal_sliding import TerminalSlidingMode
from pinsmc.errors import check_vector
from pinsmc.model import RobotModel


@register
class NTSMC(TerminalSlidingMode):
    """Nonsingular terminal sliding mode with a fixed uncertainty bound (paper 000, eqs. 5-8; Feng 2002).

    ``form="paper"``, with ``e = q (-) q_d``, ``e' = q' - q_d'``, ``r = p_num / q_den`` and the nominal
    model M0, C0, G0::

        s    = e + beta^-1 sig^r(e')                                              (eq. 5)
        tau  = tau0 + tau1
        tau0 = M0 q_d'' + C0 q' + G0 - (1/r) M0 beta sig^(2-r)(e')                (eq. 6)
        A    = r beta^-1 diag(|e'_i|^(r-1)) M0^-1                                 (eq. 7)
        tau1 = -(s^T A)^T / (||s^T A|| + delta)^2 * ||s|| ||A|| rho               (eq. 8, Remark 4)
        rho  = b0 + b1 ||q|| + b2 ||q'||^2                                        (Assumption 1, eq. 9)

    so that ``s' = A (tau1 + rho_true)`` and ``s^T s' < 0`` whenever ``||rho_true|| < rho`` (outside the
    small layer the chattering form leaves). On ``s = 0`` each joint reaches ``e_i = 0`` in finite time
    ``p / (beta_i^(q/p) (p - q)) |e_i(t_r)|^(1 - q/p)`` (eqs. 28-30). ``||A||`` is the induced 2-norm.

    Parameters: the law and p, q (``p_num``, ``q_den``), beta, (b0, b1, b2) are the paper's [R]; the values
    5, 3, beta = 1 and the bounds (1, 2, 3) ("NTSMC1") or (10, 20, 30) ("NTSMC2") are the reconstruction's
    [C] (eqs. 38-41), as are ``delta = 1e-5`` and the ``chattering_form`` (Remark 4 only says "delta is a
    small constant"). ``||q||`` is the norm of the configuration vector (for continuous joints, of its
    (cos, sin) coordinates) [C]. ``bound`` in [N m], [N m/rad], [N m s^2/rad^2].

    ``form="designed"`` [C] (docs/design.md): the same manifold in acceleration space,
    ``a = q_d'' - (1/r) beta sig^(2-r)(e') - eta sat(s / boundary_layer) - k s``, ``tau = M0 a + h0``, with
    ``eta`` [rad/s^2], ``boundary_layer`` [rad] and ``k`` [1/s^2] per joint and a conditional integrator of rate
    ``integral_rate`` [1/s] (state ``integral``, see ``TerminalSlidingMode._designed_torque``); the gains
    left out come from :func:`pinsmc.tuning.design`.

    Logged signals: ``s`` (``(nv,)``) and, in the paper form, ``rho`` (the bound [N m]).
    """

    name = "ntsmc"
    PAPER_DEFAULTS = {"p_num": 5, "q_den": 3, "beta": 1.0, "bound": (1.0, 2.0, 3.0), "delta": 1e-5,
                      "chattering_form": "squared"}
    DESIGNED = ("p_num", "q_den", "beta", "eta", "boundary_layer", "k", "integral_rate", "velocity_layer")

    def __init__(self, robot: RobotModel, *, form: str = "designed", p_num: object = None, q_den: object = None,
                 beta: object = None, bound: object = None, delta: object = None, chattering_form: object = None,
                 eta: object = None, boundary_layer: object = None, integral_rate: object = None,
                 velocity_layer: object = None, k: object = None) -> None:
        super().__init__(robot)
        given = {"p_num": p_num, "q_den": q_den, "beta": beta, "bound": bound, "delta": delta,
                 "chattering_form": chattering_form, "eta": eta, "boundary_layer": boundary_layer,
                 "integral_rate": integral_rate, "velocity_layer": velocity_layer, "k": k}
        self.setup_form(form, {key: value for key, value in given.items() if value is not None})

    def configure(self, params: dict[str, Any]) -> None:
        self.configure_manifold(params)
        if self.form == "paper":
            self.bound = check_vector("bound", params["bound"], 3, nonnegative=True)
            self._b0, self._b1, self._b2 = self.bound.tolist()
        else:
            self.eta = check_vector("eta", params["eta"], self.nv, positive=True)

    def state_layout(self) -> dict[str, int]:
        """Designed form with ``integral_rate > 0``: the conditional integrator's ``integral`` [rad]."""
        self.require_configured()
        return {"integral": self._integral_size} if self.form == "designed" and self._integral_size else {}

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        self.require_configured()
        if self.form == "designed":
            s, a = self._designed(x)
            tau, sigma_rate = self._designed_torque(x, a, s, self.eta, z)
            return ControlOutput(tau, sigma_rate, {"s": s} if log else NO_SIGNALS)
        s, tau0, sta, norm_s, norm_a = self._sliding(x)
        rho = self._b0 + self._b1 * math.sqrt(x.q @ x.q) + self._b2 * float(x.v @ x.v)
        tau = tau0 + self._robust(sta, norm_s, norm_a, rho)
        return ControlOutput(tau, self._empty, {"s": s, "rho": np.array([rho])} if log else NO_SIGNALS)
