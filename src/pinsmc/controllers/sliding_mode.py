"""Paper 001's sliding-mode controllers (Han, Tran & Tran, Appl. Sci. 2021, 11, 3919), for any n-DOF arm.

Equation numbers are the paper's, as docs/paper001.md states them. Shared by every
controller of the family (SMC, ASMC, and the Nussbaum and direction-estimating variants)::

    e = q (-) q_d,    s = e' + lambda e                                           (6)
    u_m = M(q) (q_d'' - lambda e') + C(q, q') (q_d' - lambda e) + G(q) - k s       (10, B = I)

``C(q, q') (q_d' - lambda e)`` is the Coriolis matrix applied to a vector other than ``q'``; since
``q_d' - lambda e = q' - s``, it is evaluated as ``rnea(q, q', q_d'' - lambda e') - C(q, q') s``: one
RNEA and one Coriolis matrix (Pinocchio's, with ``M' - 2C`` skew-symmetric, as the proofs of (16) and
(25) require) on the controller's own nominal model.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
import pinocchio as pin

from pinsmc.controllers.base import NO_SIGNALS, ControlInput, Controller, ControlOutput, TwoForms, clamp, sat
from pinsmc.controllers.registry import register
from pinsmc.errors import InvalidParameterError, check_number, check_vector
from pinsmc.model import RobotModel

BAND_RULES = ("decrease", "freeze")
CEILING_OF_FIXED = 1.0
"""The integral of the fixed-gain SMC may ask for up to one ``eta`` through ``k`` [C]."""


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


class DesignedSlidingMode(TwoForms):
    """The designed (acceleration-space) first-order sliding mode shared by smc and asmc; not registered.

    ::

        s = e' + 2 lam e + lam^2 int(e)            (integral = True; else s = e' + lam e)
        a = q_d'' - 2 lam e' - lam^2 e - k s - eta sat(s / boundary_layer)
        tau = B^-1 (M0(q) a + h0(q, q'))           (one RNEA on the nominal model)

    Every gain is in closed-loop units: ``lam`` [1/s], ``k`` [1/s], ``eta`` [rad/s^2], ``boundary_layer``
    [rad/s]; docs/design.md derives them from the robot and the period [C].
    """

    def configure_surface(self, params: dict[str, Any]) -> None:
        """Validate the designed surface and linear gains, and the known direction."""
        self.lam = check_vector("lam", params["lam"], self.nv, positive=True)
        self.k = check_vector("k", params["k"], self.nv, positive=True)
        self.boundary_layer = check_vector("boundary_layer", params["boundary_layer"], self.nv, positive=True)
        self.integral = bool(params["integral"])
        self.known_direction = check_direction("known_direction", params["known_direction"], self.nv)
        self._inverse_b = 1.0 / self.known_direction
        self._inv_layer = 1.0 / self.boundary_layer
        self._two_lam, self._lam2 = 2.0 * self.lam, self.lam * self.lam
        self._integral_size = self.nv if self.integral else 0

    def designed_surface(self, x: ControlInput, integral: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``e``, ``s`` and the acceleration ``a`` before the switching term [rad/s^2]."""
        e, de = self.tracking_error(x)
        if self.integral:
            s = de + self._two_lam * e + self._lam2 * integral
            a = x.a_ref - self._two_lam * de - self._lam2 * e - self.k * s
        else:
            s = de + self.lam * e
            a = x.a_ref - self.lam * de - self.k * s
        return e, s, a

    def torque(self, x: ControlInput, a: np.ndarray) -> np.ndarray:
        """``B^-1 (M0(q) a + h0(q, q'))`` [N m]."""
        return pin.rnea(self._model, self._data, x.q, x.v, a) * self._inverse_b

    def integral_limit(self, eta_max: np.ndarray) -> np.ndarray:
        """``|int(e)|`` bound [rad s]: the integral never asks for more than ``eta_max`` through ``k``."""
        return eta_max / (self.k * self._lam2)


@register
class SlidingModeControl(SlidingModeBase, DesignedSlidingMode):
    """SMC: paper 001's law (eqs. 6-11, ``form="paper"``) or its designed acceleration-space form (default).

    ``form="paper"``, the paper's torque-level law with Table 2's numbers as defaults::

        s = e' + lambda e                                                            (6)
        u_eq = B^-1 [M (q_d'' - lambda e') + C(q, q') (q_d' - lambda e) + G - k s]    (10)
        u_r = -B^-1 eta sign(s)                                                      (11)
        u = u_eq + u_r                                                               (9)

    The paper's parameters: ``lam`` [1/s], ``k`` [N m s/rad], ``eta`` [N m] (Table 2: ``lambda = 10``,
    ``k = 3``, ``eta = 15 diag(2, 1, 1)``) and the known ``B`` (``known_direction``, the identity in its
    simulation 1). Our choice [C]: ``boundary_layer`` [rad/s] (0, off: ``sign(s)``; positive: ``tanh(s /
    boundary_layer)``).

    ``form="designed"`` [C] (docs/design.md): the law of :class:`DesignedSlidingMode` with ``lam`` [1/s],
    ``k`` [1/s], ``eta`` [rad/s^2], ``boundary_layer`` [rad/s], ``integral`` and ``known_direction``; the
    gains left out come from :func:`pinsmc.tuning.design`. State: ``integral`` (``int(e)`` [rad s]) when
    ``integral`` is on, else none.
    """

    name = "smc"
    PAPER_DEFAULTS = {"lam": 10.0, "k": 3.0, "eta": 15.0, "known_direction": 1.0, "boundary_layer": 0.0}
    DESIGNED = ("lam", "k", "eta", "boundary_layer", "integral", "known_direction")

    def __init__(self, robot: RobotModel, *, form: str = "designed", lam: object = None, k: object = None,
                 eta: object = None, boundary_layer: object = None, integral: object = None,
                 known_direction: object = None) -> None:
        Controller.__init__(self, robot)
        given = {"lam": lam, "k": k, "eta": eta, "boundary_layer": boundary_layer, "integral": integral,
                 "known_direction": known_direction}
        given = {key: value for key, value in given.items() if value is not None}
        if form == "designed":
            given.setdefault("known_direction", 1.0)
        self.setup_form(form, given)

    def configure(self, params: dict[str, Any]) -> None:
        if self.form == "paper":
            SlidingModeBase.__init__(self, self.robot, lam=params["lam"], k=params["k"],
                                     smoothing=check_number("boundary_layer", params["boundary_layer"]))
            self.known_direction = check_direction("known_direction", params["known_direction"], self.nv)
            self._inverse_b = 1.0 / self.known_direction
            self._integral_size = 0
        else:
            self.configure_surface(params)
        self.eta = check_vector("eta", params["eta"], self.nv, positive=True)
        self._empty = np.zeros(0)
        self._integral_bound = (self.integral_limit(CEILING_OF_FIXED * self.eta) if self.form == "designed"
                                else np.zeros(0))

    def state_layout(self) -> dict[str, int]:
        self.require_configured()
        return {"integral": self._integral_size} if self._integral_size else {}

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        self.require_configured()
        if self.form == "paper":
            _, de, s = self.surface(x)
            tau = (self.model_torque(x, de, s) - self.eta * self.switch(s)) * self._inverse_b
            return ControlOutput(tau, self._empty, {"s": s} if log else NO_SIGNALS)
        e, s, a = self.designed_surface(x, z)
        tau = self.torque(x, a - self.eta * sat(s * self._inv_layer))
        return ControlOutput(tau, e if self.integral else self._empty, {"s": s} if log else NO_SIGNALS)

    def project_state(self, z_next: np.ndarray, z: np.ndarray) -> np.ndarray:
        if z_next.size:
            clamp(z_next, -self._integral_bound, self._integral_bound, out=z_next)
        return z_next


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
    with ``band_period = 1e-3`` it stays below 4 N m for 60 s (the reconstruction's light arms and the UR5 wrist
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

    ADAPTIVE_STATES: ClassVar[tuple[str, ...]] = ("eta_hat",)  # ASMC, the Nussbaum law, direction_asmc (paper)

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
class AdaptiveSlidingModeControl(AdaptiveSlidingModeBase, DesignedSlidingMode):
    """ASMC: paper 001's law (eqs. 9-21, ``form="paper"``) or its designed acceleration-space form (default).

    ``form="paper"``: the SMC with the adaptive switching gain of eq. 13::

        u = B^-1 [M (q_d'' - lambda e') + C(q, q') (q_d' - lambda e) + G - k s]
            - B^-1 eta_hat sign(s)                                                   (9, 10, 12)
        eta_hat' as in eq. 13 (see AdaptiveSlidingModeBase)

    The paper's parameters: ``lam``, ``k``, ``eps1``, ``kappa1``, ``kappa2`` (Table 2) and the known ``B``
    (``known_direction``). Our choices, each a parameter [C]: ``eta_hat0`` (0, the literal default),
    ``band_rule`` (``"decrease"``), ``mu`` (0), ``band_period`` (0: off), ``boundary_layer`` (0: off).
    State: ``eta_hat``; the decrease rule stops at ``mu`` (in :meth:`project_state`, both simulation modes).

    ``form="designed"`` [C] (docs/design.md): the law of :class:`DesignedSlidingMode` with the switching gain
    ``eta_hat`` [rad/s^2] adapted per joint outside the boundary layer, pulled back by leakage::

        eta_hat_i' = adaptation eta_hat0_i sat(|s_i| / boundary_layer_i - 1)^+ - leakage (eta_hat_i - eta_hat0_i)

    and projected onto ``[0, eta_max]``. Parameters: ``lam``, ``k``, ``boundary_layer``, ``integral``,
    ``known_direction`` as for smc, ``eta_hat0`` and ``eta_max`` [rad/s^2], ``adaptation`` and ``leakage``
    [1/s]. State: ``eta_hat`` and (with ``integral``) ``integral``.
    """

    name = "asmc"
    PAPER_DEFAULTS = {"lam": 10.0, "k": 3.0, "eps1": 1e-3, "kappa1": 1e-2, "kappa2": 5e-4, "eta_hat0": 0.0,
                      "band_rule": "decrease", "mu": 0.0, "band_period": 0.0, "band_factor": 1.0,
                      "known_direction": 1.0, "boundary_layer": 0.0}
    DESIGNED = ("lam", "k", "boundary_layer", "integral", "known_direction", "eta_hat0", "eta_max", "adaptation",
                "leakage")

    def __init__(self, robot: RobotModel, *, form: str = "designed", lam: object = None, k: object = None,
                 eps1: object = None, kappa1: object = None, kappa2: object = None, eta_hat0: object = None,
                 band_rule: object = None, mu: object = None, band_period: object = None,
                 band_factor: object = None, known_direction: object = None, boundary_layer: object = None,
                 integral: object = None, eta_max: object = None, adaptation: object = None,
                 leakage: object = None) -> None:
        Controller.__init__(self, robot)
        given = {"lam": lam, "k": k, "eps1": eps1, "kappa1": kappa1, "kappa2": kappa2, "eta_hat0": eta_hat0,
                 "band_rule": band_rule, "mu": mu, "band_period": band_period, "band_factor": band_factor,
                 "known_direction": known_direction, "boundary_layer": boundary_layer, "integral": integral,
                 "eta_max": eta_max, "adaptation": adaptation, "leakage": leakage}
        given = {key: value for key, value in given.items() if value is not None}
        if form == "designed":
            given.setdefault("known_direction", 1.0)
        self.setup_form(form, given)

    def configure(self, params: dict[str, Any]) -> None:
        self.known_direction = check_direction("known_direction", params["known_direction"], self.nv)
        if self.form == "paper":
            AdaptiveSlidingModeBase.__init__(
                self, self.robot, lam=params["lam"], k=params["k"], eps1=params["eps1"], kappa1=params["kappa1"],
                kappa2=params["kappa2"], eta_hat0=params["eta_hat0"], band_rule=params["band_rule"],
                mu=params["mu"], band_period=params["band_period"], band_factor=params["band_factor"],
                smoothing=check_number("boundary_layer", params["boundary_layer"]))
            self._inverse_b = 1.0 / self.known_direction
            self._integral_size = 0
            return
        self.configure_surface(params)
        self.eta_hat0 = check_vector("eta_hat0", params["eta_hat0"], self.nv, nonnegative=True)
        self.eta_max = check_vector("eta_max", params["eta_max"], self.nv, positive=True)
        if np.any(self.eta_max < self.eta_hat0):
            raise InvalidParameterError(f"eta_max: expected values >= eta_hat0={self.eta_hat0.tolist()}, "
                                        f"received {self.eta_max.tolist()}")
        self.adaptation = check_number("adaptation", params["adaptation"])
        self.leakage = check_number("leakage", params["leakage"])
        self._growth = self.adaptation * self.eta_hat0
        self._integral_bound = self.integral_limit(self.eta_max)

    def state_layout(self) -> dict[str, int]:
        self.require_configured()
        layout = {"eta_hat": self.nv}
        if self._integral_size:
            layout["integral"] = self._integral_size
        return layout

    def initial_state(self) -> np.ndarray:
        self.require_configured()
        return np.concatenate([self.eta_hat0, np.zeros(self._integral_size)])

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        self.require_configured()
        if self.form == "paper":
            _, de, s = self.surface(x)
            tau = (self.model_torque(x, de, s) - z * self.switch(s)) * self._inverse_b
            return ControlOutput(tau, self.gain_rate(x.q, s, z), {"s": s} if log else NO_SIGNALS)
        n = self.nv
        eta_hat = z[:n]
        e, s, a = self.designed_surface(x, z[n:])
        ratio = np.abs(s) * self._inv_layer
        tau = self.torque(x, a - eta_hat * sat(s * self._inv_layer))
        rate = self._growth * clamp(ratio - 1.0, 0.0, 1.0) - self.leakage * (eta_hat - self.eta_hat0)
        derivative = np.concatenate([rate, e]) if self.integral else rate
        return ControlOutput(tau, derivative, {"s": s} if log else NO_SIGNALS)

    def project_state(self, z_next: np.ndarray, z: np.ndarray) -> np.ndarray:
        n = self.nv
        if self.form == "paper":
            return self.floor_gain(z, z_next)
        clamp(z_next[:n], 0.0, self.eta_max, out=z_next[:n])
        if self.integral:
            clamp(z_next[n:], -self._integral_bound, self._integral_bound, out=z_next[n:])
        return z_next
