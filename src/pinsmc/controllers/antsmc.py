"""ANTSMC: adaptive nonsingular terminal sliding mode (paper 000, Theorem 1), generic for any n-DOF arm."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from pinsmc.controllers.base import NO_SIGNALS, ControlInput, ControlOutput, clamp
from pinsmc.controllers.registry import register
from pinsmc.controllers.terminal_sliding import TerminalSlidingMode
from pinsmc.errors import InvalidParameterError, check_number, check_vector
from pinsmc.model import RobotModel

ADAPT_ON = ("s", "e")


@register
class ANTSMC(TerminalSlidingMode):
    """NTSMC whose uncertainty bound is estimated online (paper 000, Theorem 1, eqs. 10-20).

    ``form="paper"``: the manifold, ``tau0`` and ``A`` of :class:`~pinsmc.controllers.ntsmc.NTSMC`
    (eqs. 5-7); the fixed bound becomes ``rho_hat`` and three adaptive laws drive its coefficients::

        s       = e + beta^-1 sig^r(e'),  r = p_num / q_den
        tau     = tau0 + tau1,  tau0 = M0 q_d'' + C0 q' + G0 - (1/r) M0 beta sig^(2-r)(e')
        A       = r beta^-1 diag(|e'_i|^(r-1)) M0^-1
        tau1    = -(s^T A)^T / (||s^T A|| + delta)^2 * ||s|| ||A|| rho_hat          (Remark 4)
        rho_hat = b0_hat + b1_hat ||q|| + b2_hat ||q'||^2
        b0_hat' = gamma0 ||s|| ||A||,  b1_hat' = gamma1 ||s|| ||A|| ||q||,  b2_hat' = gamma2 ||s|| ||A|| ||q'||^2

    from ``V = 1/2 s^T s + sum_i (b_i - b_i_hat)^2 / (2 gamma_i)``: ``V' <= 0`` needs exactly these laws.
    The estimates never decrease (no dead zone or leakage in the paper).

    Parameters: the laws and p, q (``p_num``, ``q_den``), beta, b_hat(0), gamma are the paper's [R]; the
    values 5, 3, beta = 1, b_hat(0) = (0.1, 0.2, 0.3) ("start low", Remark 2) and gamma = (50, 50, 50)
    are the reconstruction's [C] (eqs. 38-41), as are delta = 1e-5 and the ``chattering_form``. Not in
    the paper, all off by default [C]: ``adapt_on="e"`` (adapt on ``||e||``: the abstract's "actual
    tracking error" reading, which does not close the proof), a ``dead_zone`` on ``||s||``, a
    ``sigma``-modification ``b_hat' = gamma (... - sigma b_hat)``, and an upper clamp ``b_max`` (with
    ``sigma > 0`` the estimates are also kept >= 0); the projection acts in :meth:`project_state`.

    ``form="designed"`` [C] (docs/design.md): the acceleration-space terminal law with a per-joint bound
    ``rho_hat_i = min(eta_i (b0 + b1 ||q'|| + b2 ||q'||^2), rho_ceiling eta_i)`` [rad/s^2]; outside the
    boundary layer (``x = max_i |s_i| / boundary_layer_i - 1 > 0``) the estimates grow in proportion to
    their share of the bound, and leak back towards ``b_hat0``::

        b_hat' = gamma b_hat0 w sat(x)^+ - leakage (b_hat - b_hat0),   w_k = b_hat0_k phi_k / (b_hat0 . phi)

    with ``phi = (1, ||q'||, ||q'||^2)``, projected onto ``[0, b_max]``. Parameters: ``p_num``, ``q_den``,
    ``beta``, ``eta``, ``boundary_layer``, ``k``, ``integral_rate``, ``velocity_layer`` as for the designed NTSMC,
    ``b_hat0``, ``b_max``, ``gamma`` and
    ``leakage`` [1/s], ``rho_ceiling``.

    Internal state: ``b_hat`` (3,). Logged signals: ``s`` (``(nv,)``) and ``rho_hat`` ([N m] in the paper
    form, ``(nv,)`` [rad/s^2] in the designed form).
    """

    name = "antsmc"
    ADAPTIVE_STATES = ("b_hat",)
    PAPER_DEFAULTS = {"p_num": 5, "q_den": 3, "beta": 1.0, "b_hat0": (0.1, 0.2, 0.3), "gamma": (50.0, 50.0, 50.0),
                      "delta": 1e-5, "chattering_form": "squared", "adapt_on": "s", "dead_zone": 0.0,
                      "sigma": 0.0, "b_max": None}
    DESIGNED = ("p_num", "q_den", "beta", "eta", "boundary_layer", "k", "integral_rate", "velocity_layer", "b_hat0",
                "b_max", "gamma", "leakage", "rho_ceiling")

    def __init__(self, robot: RobotModel, *, form: str = "designed", p_num: object = None, q_den: object = None,
                 beta: object = None, b_hat0: object = None, gamma: object = None, delta: object = None,
                 chattering_form: object = None, adapt_on: object = None, dead_zone: object = None,
                 sigma: object = None, b_max: object = None, eta: object = None, boundary_layer: object = None,
                 leakage: object = None, rho_ceiling: object = None, integral_rate: object = None,
                 velocity_layer: object = None, k: object = None) -> None:
        super().__init__(robot)
        given = {"p_num": p_num, "q_den": q_den, "beta": beta, "b_hat0": b_hat0, "gamma": gamma, "delta": delta,
                 "chattering_form": chattering_form, "adapt_on": adapt_on, "dead_zone": dead_zone, "sigma": sigma,
                 "b_max": b_max, "eta": eta, "boundary_layer": boundary_layer, "leakage": leakage,
                 "rho_ceiling": rho_ceiling, "integral_rate": integral_rate, "velocity_layer": velocity_layer, "k": k}
        self.setup_form(form, {key: value for key, value in given.items() if value is not None})

    def configure(self, params: dict[str, Any]) -> None:
        self.configure_manifold(params)
        self.b_hat0 = check_vector("b_hat0", params["b_hat0"], 3, nonnegative=True)
        self.gamma = check_vector("gamma", params["gamma"], 3, positive=True)
        self.b_max = None if params["b_max"] is None else self._check_b_max(params["b_max"])
        if self.form == "designed":
            if self.b_max is None:
                raise InvalidParameterError("b_max: the designed form needs the upper bound of the estimates")
            self.eta = check_vector("eta", params["eta"], self.nv, positive=True)
            self.leakage = check_number("leakage", params["leakage"])
            self.rho_ceiling = check_number("rho_ceiling", params["rho_ceiling"], positive=True)
            self._lower, self._upper, self._project = np.zeros(3), self.b_max, True
            self._rho_cap = self.rho_ceiling * self.eta
            return
        if params["adapt_on"] not in ADAPT_ON:
            raise InvalidParameterError(f"adapt_on: expected 's' or 'e', received {params['adapt_on']!r}")
        self.adapt_on = params["adapt_on"]
        self.dead_zone = check_number("dead_zone", params["dead_zone"])
        self.sigma = check_number("sigma", params["sigma"])
        self._upper = np.full(3, np.inf) if self.b_max is None else self.b_max
        self._lower = np.zeros(3) if self.sigma > 0 else np.full(3, -np.inf)
        self._project = self.b_max is not None or self.sigma > 0

    def _check_b_max(self, b_max: object) -> np.ndarray:
        bound = check_vector("b_max", b_max, 3, positive=True)
        if np.any(bound < self.b_hat0):
            raise InvalidParameterError(f"b_max: expected values >= b_hat0={self.b_hat0.tolist()}, "
                                        f"received {bound.tolist()}")
        return bound

    def state_layout(self) -> dict[str, int]:
        """The estimates ``(b0_hat, b1_hat, b2_hat)`` (and the designed form's conditional ``integral``)."""
        self.require_configured()
        if self.form == "designed" and self._integral_size:
            return {"b_hat": 3, "integral": self._integral_size}
        return {"b_hat": 3}

    def initial_state(self) -> np.ndarray:
        """``b_hat(0)`` (and a zero integral)."""
        self.require_configured()
        return np.concatenate([self.b_hat0, np.zeros(self._integral_size if self.form == "designed" else 0)])

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        self.require_configured()
        if self.form == "designed":
            return self._compute_designed(x, z, log)
        s, tau0, sta, norm_s, norm_a = self._sliding(x)
        phi = np.array([1.0, math.sqrt(x.q @ x.q), float(x.v @ x.v)])  # regressor of the bound
        b_hat = np.minimum(z, self.b_max) if self.b_max is not None else z
        rho_hat = float(b_hat @ phi)
        tau = tau0 + self._robust(sta, norm_s, norm_a, rho_hat)
        norm = norm_s if self.adapt_on == "s" else float(np.linalg.norm(self.tracking_error(x)[0]))
        signals = {"s": s, "rho_hat": np.array([rho_hat])} if log else NO_SIGNALS
        return ControlOutput(tau, self._adaptation(z, phi, norm, norm_a), signals)

    def _compute_designed(self, x: ControlInput, z: np.ndarray, log: bool) -> ControlOutput:
        s, a = self._designed(x)
        b_hat = z[:3]
        speed = math.sqrt(x.v @ x.v)
        phi = np.array([1.0, speed, speed * speed])
        rho_hat = np.minimum(self.eta * float(b_hat @ phi), self._rho_cap)
        tau, sigma_rate = self._designed_torque(x, a, s, rho_hat, z[3:])
        excess = min(max(float(np.max(np.abs(s) * self._inv_layer)) - 1.0, 0.0), 1.0)
        weights = self.b_hat0 * phi
        total = float(weights.sum())
        growth = self.gamma * weights * (excess / total) if total > 0.0 else np.zeros(3)
        derivative = np.concatenate([growth - self.leakage * (b_hat - self.b_hat0), sigma_rate])
        return ControlOutput(tau, derivative, {"s": s, "rho_hat": rho_hat} if log else NO_SIGNALS)

    def _adaptation(self, z: np.ndarray, phi: np.ndarray, norm: float, norm_a: float) -> np.ndarray:
        """``b_hat' = gamma (||s|| ||A|| phi - sigma b_hat)``, with the dead zone and the clamp (paper form)."""
        rate = 0.0 if norm < self.dead_zone else norm * norm_a
        derivative = self.gamma * (rate * phi - self.sigma * z) if self.sigma else (self.gamma * rate) * phi
        if self.b_max is not None:
            derivative[(z >= self.b_max) & (derivative > 0.0)] = 0.0
        return derivative

    def project_state(self, z_next: np.ndarray, z: np.ndarray) -> np.ndarray:
        """Projected onto ``[0 (with sigma, or designed), b_max]`` when an add-on or the design needs it."""
        if self._project:
            clamp(z_next[:3], self._lower, self._upper, out=z_next[:3])
        return z_next
