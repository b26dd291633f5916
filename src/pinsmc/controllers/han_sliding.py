"""The sliding-mode laws of Han, Tran & Tran (Appl. Sci. 2021, 11, 3919): their shared surface and gain.

Equation numbers are the paper's, as docs/paper001.md states them. Shared by every law of the family
(han_smc, han_asmc, nussbaum_asmc, han_direction_asmc)::

    e = q (-) q_d,    s = e' + lambda e                                           (6)
    u_m = M(q) (q_d'' - lambda e') + C(q, q') (q_d' - lambda e) + G(q) - k s       (10, B = I)

``C(q, q') (q_d' - lambda e)`` is the Coriolis matrix applied to a vector other than ``q'``; since
``q_d' - lambda e = q' - s``, it is evaluated as ``rnea(q, q', q_d'' - lambda e') - C(q, q') s``: one
RNEA and one Coriolis matrix (Pinocchio's, with ``M' - 2C`` skew-symmetric, as the proofs of (16) and
(25) require) on the controller's own nominal model.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
import pinocchio as pin

from pinsmc.controllers.base import ControlInput, Controller
from pinsmc.controllers.design import LINEAR_BOUND
from pinsmc.errors import InvalidParameterError, check_number, check_vector
from pinsmc.model.workspace import workspace

BAND_RULES = ("decrease", "freeze")


class HanSlidingMode(Controller):
    """The sliding surface (6) and the model part of the law (10) with ``B = I``; not registered.

    :meth:`configure_surface` takes ``lam`` (the surface's slope [1/s]), ``k`` (the gain on ``s`` in (10)
    [N m s/rad]) and ``boundary_layer`` (0, the paper: ``sign(s)``; positive: ``tanh(s / boundary_layer)``,
    our option [C], a layer on ``s`` [rad/s]).
    """

    def configure_surface(self, lam: object, k: object, boundary_layer: object) -> None:
        """Validate and store the surface's slope, the gain on ``s`` and the switching function's layer."""
        self.lam = check_vector("lam", lam, self.nv, positive=True)
        self.k = check_vector("k", k, self.nv, positive=True)
        self.boundary_layer = check_number("boundary_layer", boundary_layer)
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
        """``sign(s)``, or ``tanh(s / boundary_layer)`` when the layer is positive."""
        if self.boundary_layer > 0.0:
            return np.tanh(s / self.boundary_layer)
        return np.sign(s)

    def gain_warnings(self, period: float) -> list[str]:
        """``k T max_q (M^-1)_jj <= 1`` per joint: the torque-level gain on ``s`` under a zero-order hold."""
        inverse = workspace(self.robot).inverse_diag_max
        value = self.k * period * inverse
        names = self.robot.joint_names
        return [f"{self.name}: joint {names[j]!r} (index {j}) violates the sampled-data bound "
                f"k period (M^-1)_jj <= {LINEAR_BOUND:g}: k = {self.k[j]:g} N m s/rad, period = {period:g} s, "
                f"max (M^-1)_jj = {inverse[j]:.4g} 1/(kg m^2) gives {value[j]:.3g}; the joint is too light for "
                "these gains at this period (use a designed law, or pinsmc tune)"
                for j in np.flatnonzero(value > LINEAR_BOUND)]


class HanAdaptiveGain(HanSlidingMode):
    """The adaptive switching gain of eq. 13, shared by han_asmc, nussbaum_asmc and han_direction_asmc; not registered.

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
        kappa1: the numerator of the adaptation rate, positive, scalar or ``(nv,)`` (paper: ``1e-2 diag(2.5,
            2.5, 1)``); only ``kappa1 / kappa2`` [N m/rad] enters [N m/rad].
        kappa2: its denominator, positive, scalar or ``(nv,)`` (paper: ``5e-4``) [-].
        eta_hat0: ``eta_hat(0)`` [N m], non-negative (paper's literal default: 0).
        band_rule: ``"decrease"`` or ``"freeze"`` [-].
        mu: floor of the decrease rule [N m], non-negative (our choice, default 0).
        band_period: ``T`` [s] of the sampling-aware band, 0 (default) for the paper's fixed band.
        band_factor: ``c`` of the sampling-aware band, positive [-]. Default 1: the row sums of ``|M^-1|``
            already bound the per-sample jump of ``s``; Plestan's 4 (derived for ``s' = -K sign(s)``) is
            wider and, measured on the 3-link arm, lets the gains fall below the friction (RMS error
            7.8e-3 rad against 2.1e-3 with 1).
    """

    ADAPTIVE_STATES: ClassVar[tuple[str, ...]] = ("eta_hat",)

    def configure_gain(self, eps1: object, kappa1: object, kappa2: object, eta_hat0: object, band_rule: object,
                       mu: object, band_period: object, band_factor: object) -> None:
        """Validate and store the adaptation law's parameters."""
        self.eps1 = check_number("eps1", eps1, positive=True)
        self.kappa1 = check_vector("kappa1", kappa1, self.nv, positive=True)
        self.kappa2 = check_vector("kappa2", kappa2, self.nv, positive=True)
        self.eta_hat0 = check_vector("eta_hat0", eta_hat0, self.nv, nonnegative=True)
        if band_rule not in BAND_RULES:
            raise InvalidParameterError(f"band_rule: expected one of {list(BAND_RULES)}, received {band_rule!r}")
        self.band_rule = str(band_rule)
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
