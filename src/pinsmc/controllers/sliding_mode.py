"""Paper 001's sliding-mode controllers (Han, Tran & Tran, Appl. Sci. 2021, 11, 3919), for any n-DOF arm.

Equation numbers are the paper's, as EQUATIONS.md ("Paper 001") reconstructs them. Shared by every
controller of the family (SMC, ASMC, and the Nussbaum and direction-estimating variants)::

    e = q (-) q_d,    s = e' + lambda e                                           (6)
    u_m = M(q) (q_d'' - lambda e') + C(q, q') (q_d' - lambda e) + G(q) - k s       (10, B = I)

``C(q, q') (q_d' - lambda e)`` is the Coriolis matrix applied to a vector other than ``q'``; since
``q_d' - lambda e = q' - s``, it is evaluated as ``rnea(q, q', q_d'' - lambda e') - C(q, q') s``: one
RNEA and one Coriolis matrix (Pinocchio's, with ``M' - 2C`` skew-symmetric, as the proofs of (16) and
(25) require) on the controller's own nominal model.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from pinsmc.controllers.base import NO_SIGNALS, ControlInput, Controller, ControlOutput
from pinsmc.controllers.registry import register
from pinsmc.errors import InvalidParameterError, check_number, check_vector
from pinsmc.model import RobotModel

BAND_RULES = ("decrease", "freeze")


def check_direction(name: str, value: object, size: int) -> np.ndarray:
    """A per-joint actuator direction: non-zero finite gains, scalar broadcast to ``(size,)``."""
    direction = check_vector(name, value, size)
    if not np.all(direction != 0):
        raise InvalidParameterError(f"{name}: expected non-zero gains (+1 or -1), received {direction.tolist()}")
    return direction


class SlidingModeBase(Controller):
    """The sliding surface (6) and the model part of the law (10) with ``B = I``; not registered.

    Args:
        robot: the nominal model (paper 001: the controller knows M, C, G exactly).
        lam: ``lambda`` of the surface (6) [1/s], scalar or ``(nv,)``, positive.
        k: ``k`` of (10) [N m s/rad], scalar or ``(nv,)``, positive.
        smoothing: 0 (default, the paper) uses ``sign(s)``; a positive value [rad/s] replaces it by
            ``tanh(s / smoothing)`` (our option, not the paper's: it trades chattering for a boundary layer).
    """

    def __init__(self, robot: RobotModel, *, lam: object, k: object, smoothing: float) -> None:
        super().__init__(robot)
        self.lam = check_vector("lam", lam, self.nv, positive=True)
        self.k = check_vector("k", k, self.nv, positive=True)
        self.smoothing = check_number("smoothing", smoothing)
        self._empty = np.zeros(0)

    def surface(self, x: ControlInput) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``e``, ``e'`` and ``s = e' + lambda e`` (eq. 6), shape ``(nv,)`` each."""
        e, de = self.tracking_error(x)
        return e, de, de + self.lam * e

    def model_torque(self, x: ControlInput, de: np.ndarray, s: np.ndarray) -> np.ndarray:
        """``M (q_d'' - lambda e') + C(q, q') (q_d' - lambda e) + G - k s`` [N m] (eq. 10 with B = I)."""
        model, data = self._model, self._data
        tau = pin.rnea(model, data, x.q, x.v, x.a_ref - self.lam * de)  # M a_r + C(q, q') q' + G
        tau -= pin.computeCoriolisMatrix(model, data, x.q, x.v) @ s  # C (q' - s) = C (q_d' - lambda e)
        tau -= self.k * s
        return tau

    def switch(self, s: np.ndarray) -> np.ndarray:
        """``sign(s)``, or ``tanh(s / smoothing)`` when smoothing > 0."""
        if self.smoothing > 0.0:
            return np.tanh(s / self.smoothing)
        return np.sign(s)


@register
class SlidingModeControl(SlidingModeBase):
    """SMC of paper 001, eqs. 6-11.

    ::

        s = e' + lambda e                                                            (6)
        u_eq = B^-1 [M (q_d'' - lambda e') + C(q, q') (q_d' - lambda e) + G - k s]    (10)
        u_r = -B^-1 eta sign(s)                                                      (11)
        u = u_eq + u_r                                                               (9)

    The paper's parameters: ``lam``, ``k``, ``eta`` (Table 2: ``lambda = 10``, ``k = 3``,
    ``eta = 15 diag(2, 1, 1)``) and the known ``B`` (``direction``, the identity in its simulation 1).
    Our choice: ``smoothing`` (off by default). No internal state.

    Args:
        robot: the nominal model.
        lam: ``lambda`` [1/s], positive, scalar or ``(nv,)``.
        k: [N m s/rad], positive.
        eta: switching gain [N m], positive; the paper asks ``eta_i >= |d_i|`` (friction and disturbance).
        direction: the known ``B = diag(direction)``, non-zero (default 1: correctly wired).
        smoothing: see :class:`SlidingModeBase`.
    """

    name = "smc"

    def __init__(self, robot: RobotModel, *, lam: object = 10.0, k: object = 3.0, eta: object = 15.0,
                 direction: object = 1.0, smoothing: float = 0.0) -> None:
        super().__init__(robot, lam=lam, k=k, smoothing=smoothing)
        self.eta = check_vector("eta", eta, self.nv, positive=True)
        self.direction = check_direction("direction", direction, self.nv)
        self._inverse_b = 1.0 / self.direction

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        _, de, s = self.surface(x)
        tau = (self.model_torque(x, de, s) - self.eta * self.switch(s)) * self._inverse_b
        return ControlOutput(tau, self._empty, {"s": s} if log else NO_SIGNALS)


class AdaptiveSlidingModeBase(SlidingModeBase):
    """The adaptive switching gain of paper 001, eq. 13, shared by ASMC and its variants; not registered.

    ::

        ||s||_inf >= eps1:  eta_hat_i' = (kappa1_i / kappa2_i) |s_i|                   (13) [R]
        ||s||_inf <  eps1:  eta_hat_i' = -(kappa1_i / kappa2_i) |s_i|, floored at mu    "decrease" [C]
                            eta_hat_i' = 0                                              "freeze"   [C]

    The in-band rule is not recoverable from the paper: ``"decrease"`` (Plestan et al. 2010 style, the
    default) or ``"freeze"``. ``band_period = T > 0`` (our option, off by default) widens the band per
    joint to a sampling-aware band in the manner of Plestan et al. (``eps = 4 K T``)::

        eps_i = max(eps1, c T sum_j |M^-1(q)|_ij eta_hat_j),    c = band_factor (default 1)

    Under a zero-order hold the switching terms move ``s`` by about ``T M^-1 eta_hat sign(s)`` per sample;
    the inertia couples the joints (on the 3-link arm ``(M^-1)_33 = 9.2`` while ``1 / M_33 = 1.5`` at
    ``q = 0``), so the row sums of ``|M^-1|`` are used, not ``1 / M_ii``. A fixed band below that chattering
    never lets the gain decrease, and the gain feeds its own chattering: measured on the 3-link arm at
    1 kHz with Table 2's gains, the literal ASMC's ``eta_hat`` is (6.4, 8.3, 4.6) N m at the paper's 10 s
    but (21, 52, 27) at 20 s and (115, 332, 176) at 30 s, and tracking is lost (RMS 0.8 rad over 50-60 s);
    with ``band_period = 1e-3`` it stays below 4 N m for 60 s (EQUATIONS.md's light arms and the UR5 wrist
    run away within seconds). The test then reads ``max_i |s_i| / eps_i >= 1``, which is the paper's
    ``||s||_inf >= eps1`` when every ``eps_i = eps1``.

    Args:
        eps1: band [rad/s], positive (paper: 1e-3).
        kappa1, kappa2: positive, scalar or ``(nv,)``; only the ratio enters (paper: ``1e-2 diag(2.5,
            2.5, 1)`` and ``5e-4``).
        eta_hat0: ``eta_hat(0)`` [N m], non-negative (paper's literal default: 0).
        band_rule: ``"decrease"`` or ``"freeze"``.
        mu: floor of the decrease rule [N m], non-negative (our choice, default 0).
        band_period: ``T`` [s] of the sampling-aware band, 0 (default) for the paper's fixed band.
        band_factor: ``c`` of the sampling-aware band, positive. Default 1: the row sums of ``|M^-1|``
            already bound the per-sample jump of ``s``; Plestan's 4 (derived for ``s' = -K sign(s)``) is
            wider and, measured on the 3-link arm, lets the gains fall below the friction (RMS error
            7.8e-3 rad against 2.1e-3 with 1).
    """

    def __init__(self, robot: RobotModel, *, lam: object, k: object, eps1: float, kappa1: object,
                 kappa2: object, eta_hat0: object, band_rule: str, mu: float, band_period: float,
                 band_factor: float, smoothing: float) -> None:
        super().__init__(robot, lam=lam, k=k, smoothing=smoothing)
        self.eps1 = check_number("eps1", eps1, positive=True)
        self.kappa1 = check_vector("kappa1", kappa1, self.nv, positive=True)
        self.kappa2 = check_vector("kappa2", kappa2, self.nv, positive=True)
        self.eta_hat0 = check_vector("eta_hat0", eta_hat0, self.nv, nonnegative=True)
        if band_rule not in BAND_RULES:
            raise InvalidParameterError(f"band_rule: expected one of {list(BAND_RULES)}, received {band_rule!r}")
        self.band_rule = band_rule
        self.mu = check_number("mu", mu)
        self.band_period = check_number("band_period", band_period)
        self.band_factor = check_number("band_factor", band_factor, positive=True)
        self._band_scale = self.band_factor * self.band_period
        self._rate = self.kappa1 / self.kappa2
        self._decrease = band_rule == "decrease"
        self._zeros = np.zeros(self.nv)

    def gain_rate(self, q: np.ndarray, s: np.ndarray, eta_hat: np.ndarray) -> np.ndarray:
        """``eta_hat'`` of eq. 13 with the in-band rule [N m/s]."""
        abs_s = np.abs(s)
        if self.band_period > 0.0:
            upper = np.abs(np.triu(self._minverse(self._model, self._data, q)))  # the part always filled
            spread = upper @ eta_hat + eta_hat @ upper - upper.diagonal() * eta_hat  # |M^-1| eta_hat
            outside = (abs_s / np.maximum(self.eps1, self._band_scale * spread)).max() >= 1.0
        else:
            outside = abs_s.max() >= self.eps1
        if outside:
            return self._rate * abs_s
        if self._decrease:
            return np.where(eta_hat > self.mu, -self._rate * abs_s, 0.0)
        return self._zeros

    def floor_gain(self, eta_before: np.ndarray, eta_after: np.ndarray) -> np.ndarray:
        """Keep a decreasing gain from crossing the floor ``mu`` within a sample (sampled mode)."""
        return np.maximum(eta_after, np.minimum(eta_before, self.mu))


@register
class AdaptiveSlidingModeControl(AdaptiveSlidingModeBase):
    """ASMC of paper 001, eqs. 9-21: the SMC with an adaptive switching gain.

    ::

        u = B^-1 [M (q_d'' - lambda e') + C(q, q') (q_d' - lambda e) + G - k s]
            - B^-1 eta_hat sign(s)                                                   (9, 10, 12)
        eta_hat' as in eq. 13 (see AdaptiveSlidingModeBase)

    The paper's parameters: ``lam``, ``k``, ``eps1``, ``kappa1``, ``kappa2`` (Table 2) and the known ``B``
    (``direction``). Our choices, each a parameter: ``eta_hat0`` (0, the literal default), ``band_rule``
    (``"decrease"``), ``mu`` (0), ``band_period`` (0: off), ``smoothing`` (0: off). State: ``eta_hat``.
    In sampled mode the gain advances by forward Euler, and the decrease rule stops at ``mu``.
    """

    name = "asmc"

    def __init__(self, robot: RobotModel, *, lam: object = 10.0, k: object = 3.0, eps1: float = 1e-3,
                 kappa1: object = 1e-2, kappa2: object = 5e-4, eta_hat0: object = 0.0,
                 band_rule: str = "decrease", mu: float = 0.0, band_period: float = 0.0,
                 band_factor: float = 1.0, direction: object = 1.0, smoothing: float = 0.0) -> None:
        super().__init__(robot, lam=lam, k=k, eps1=eps1, kappa1=kappa1, kappa2=kappa2, eta_hat0=eta_hat0,
                         band_rule=band_rule, mu=mu, band_period=band_period, band_factor=band_factor,
                         smoothing=smoothing)
        self.direction = check_direction("direction", direction, self.nv)
        self._inverse_b = 1.0 / self.direction

    def state_layout(self) -> dict[str, int]:
        return {"eta_hat": self.nv}

    def initial_state(self) -> np.ndarray:
        return self.eta_hat0.copy()

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        _, de, s = self.surface(x)
        tau = (self.model_torque(x, de, s) - z * self.switch(s)) * self._inverse_b
        return ControlOutput(tau, self.gain_rate(x.q, s, z), {"s": s} if log else NO_SIGNALS)

    def update(self, x: ControlInput, z: np.ndarray, output: ControlOutput, dt: float) -> np.ndarray:
        return self.floor_gain(z, z + dt * output.state_derivative)
