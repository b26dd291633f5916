"""The shared core of the nonsingular terminal sliding-mode controllers of paper 000 (NTSMC and ANTSMC).

Notation (docs/paper000.md): ``sig^a(x) = sign(x) |x|^a`` element-wise, ``e = q (-) q_d``, ``e' = q' - q_d'``,
``r = p_num / q_den`` with p_num, q_den positive odd integers and ``1 < r < 2`` (the paper's p and q):

* manifold (eq. 5): ``s = e + beta^-1 sig^r(e')``;
* nominal part (eq. 6): ``tau0 = M0 q_d'' + C0 q' + G0 - (1/r) M0 beta sig^(2-r)(e')``, one RNEA call
  ``rnea(q, q', q_d'' - (1/r) beta sig^(2-r)(e'))`` on the nominal model;
* input matrix (eq. 7): ``A = r beta^-1 diag(|e'_i|^(r-1)) M0^-1``, so that ``s' = A (tau1 + rho)``;
* robust part (eq. 8, Remark 4): ``tau1 = -(s^T A)^T / D * ||s|| ||A|| rho`` with ``D`` one of the
  :data:`CHATTERING_FORMS`, and ``||A||`` the induced 2-norm.

All exponents are positive (``r - 1`` and ``2 - r`` lie in (0, 1)), so every power is finite at ``e' = 0``;
there ``A`` loses rank (``A = 0`` when ``e' = 0``), and the chattering form turns the 0/0 of the literal law
into 0.

The designed form [C] (docs/design.md) keeps the manifold and works in acceleration::

    a = q_d'' - (1/r) beta sig^(2-r)(e') - rho sat(s / boundary_layer) - k s,   tau = M0(q) a + h0(q, q')

so that ``s' = r beta^-1 diag(|e'|^(r-1)) (d - rho sat(s / boundary_layer))`` for a matched uncertainty d
[rad/s^2]: ``rho`` [rad/s^2], ``boundary_layer`` [rad] and the linear stiffness ``k`` [1/s^2] per joint,
``beta`` from the layer's damping.
"""

from __future__ import annotations

import math
import numbers

import numpy as np
import pinocchio as pin

from pinsmc.controllers.base import ControlInput, TwoForms, sat
from pinsmc.errors import InvalidParameterError, check_number, check_positive, check_vector

CHATTERING_FORMS = ("squared", "piecewise", "unit_vector")
"""Chattering-removal forms of ``tau1`` (Remark 4), with ``n = ||s^T A||`` and ``g = ||s|| ||A|| rho``:

* ``"squared"`` (default, the public Feng reproductions): ``tau1 = -(s^T A)^T g / (n + delta)^2``;
* ``"piecewise"``: ``tau1 = -(s^T A)^T g / max(n, delta)^2`` (the paper's law outside ``n < delta``);
* ``"unit_vector"`` [C]: ``tau1 = -rho (s^T A)^T / (n + delta)``, the unit-vector law; it keeps
  ``s^T s' < 0`` outside the layer because ``|s^T A rho| <= n ||rho||`` (the paper's extra factor
  ``||s|| ||A|| / n >= 1``, singular where A loses rank, is dropped).
"""


def check_exponents(p_num: object, q_den: object) -> tuple[int, int]:
    """Validate the terminal exponents: p_num, q_den positive odd integers with ``1 < p_num / q_den < 2``."""
    for name, value in (("p_num", p_num), ("q_den", q_den)):
        if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value <= 0 or value % 2 == 0:
            raise InvalidParameterError(f"{name}: expected a positive odd integer, received {value!r}")
    p_int, q_int = int(p_num), int(q_den)  # type: ignore[call-overload]
    if not 1 < p_int / q_int < 2:
        raise InvalidParameterError(f"p_num, q_den: expected 1 < p_num / q_den < 2, received p_num={p_int}, "
                                    f"q_den={q_int} (p_num / q_den = {p_int / q_int:.4g})")
    return p_int, q_int


def check_chattering_form(chattering_form: object) -> str:
    """Validate the chattering-removal option (one of :data:`CHATTERING_FORMS`)."""
    if chattering_form not in CHATTERING_FORMS:
        raise InvalidParameterError(f"chattering_form: expected one of {', '.join(map(repr, CHATTERING_FORMS))}, "
                                    f"received {chattering_form!r}")
    return str(chattering_form)


def sig(x: np.ndarray, a: float) -> np.ndarray:
    """``sign(x) |x|^a`` element-wise (finite at 0 for ``a > 0``)."""
    return np.sign(x) * np.abs(x) ** a


def spectral_norm(a: np.ndarray) -> float:
    """The induced 2-norm (largest singular value); closed form for 1x1 and 2x2 matrices."""
    if a.shape == (2, 2):
        (a11, a12), (a21, a22) = a.tolist()
        frob = a11 * a11 + a12 * a12 + a21 * a21 + a22 * a22
        det = a11 * a22 - a12 * a21
        return math.sqrt(0.5 * (frob + math.sqrt(max(frob * frob - 4.0 * det * det, 0.0))))
    if a.shape == (1, 1):
        return abs(float(a[0, 0]))
    return float(np.linalg.svd(a, compute_uv=False)[0])


class TerminalSlidingMode(TwoForms):
    """Base of NTSMC and ANTSMC: the manifold, the paper's terms and the designed form (not registered).

    The paper's ``tau0``, ``A`` and ``tau1``; the designed acceleration-space law.

    :meth:`configure_manifold` takes ``p_num``, ``q_den`` (terminal exponents, positive odd integers,
    ``1 < p_num / q_den < 2``) and ``beta`` (manifold gain per joint, positive); the paper form also
    ``delta`` (Remark 4's constant, positive) and ``chattering_form`` (one of :data:`CHATTERING_FORMS`),
    the designed form ``boundary_layer`` [rad] per joint.
    """

    def configure_manifold(self, params: dict) -> None:
        """Validate and store the manifold (and the paper's chattering removal, or the designed layer)."""
        self.p_num, self.q_den = check_exponents(params["p_num"], params["q_den"])
        self.beta = check_vector("beta", params["beta"], self.nv, positive=True)
        if self.form == "paper":
            self.delta = check_positive("delta", params["delta"])
            self.chattering_form = check_chattering_form(params["chattering_form"])
        else:
            self.boundary_layer = check_vector("boundary_layer", params["boundary_layer"], self.nv, positive=True)
            self.integral_rate = check_number("integral_rate", params["integral_rate"])
            self.k = check_vector("k", params["k"], self.nv, nonnegative=True)
            self.velocity_layer = check_vector("velocity_layer", params["velocity_layer"], self.nv, nonnegative=True)
            self._inv_layer = 1.0 / self.boundary_layer
            self._integral_size = self.nv if self.integral_rate > 0.0 else 0
        r = self.p_num / self.q_den
        self._r_minus_1 = r - 1.0
        self._two_minus_r = 2.0 - r
        self._inv_beta = 1.0 / self.beta
        self._ff_gain = self.beta / r  # (1/r) beta
        if self.form == "designed":  # slope of the velocity term below the velocity layer
            self._slope = self._ff_gain * np.where(self.velocity_layer > 0, self.velocity_layer, 1.0) ** (1.0 - r)
        self._a_gain = r / self.beta  # diagonal of r beta^-1
        self._empty = np.zeros(0)

    def _sliding(self, x: ControlInput) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, float]:
        """``s``, ``tau0``, ``(s^T A)^T``, ``||s||`` and ``||A||`` at ``x``."""
        e, de = self.tracking_error(x)
        ade = np.abs(de)
        power = ade ** self._r_minus_1  # |e'|^(r-1), 0 at e' = 0
        s = e + self._inv_beta * (de * power)  # sig^r(e') = e' |e'|^(r-1)
        accel = x.a_ref - self._ff_gain * np.copysign(ade ** self._two_minus_r, de)  # sig^(2-r)(e')
        tau0 = pin.rnea(self._model, self._data, x.q, x.v, accel)
        m_inv = pin.computeMinverse(self._model, self._data, x.q)  # full symmetric (Python binding)
        a = (self._a_gain * power)[:, None] * m_inv
        return s, tau0, a.T @ s, math.sqrt(s @ s), spectral_norm(a)

    def _robust(self, sta: np.ndarray, norm_s: float, norm_a: float, rho: float) -> np.ndarray:
        """``tau1`` for the bound ``rho`` [N m] in the chosen chattering form."""
        n = math.sqrt(sta @ sta)
        if self.chattering_form == "squared":
            factor = norm_s * norm_a * rho / (n + self.delta) ** 2
        elif self.chattering_form == "piecewise":
            factor = norm_s * norm_a * rho / max(n, self.delta) ** 2
        else:
            factor = rho / (n + self.delta)
        return -factor * sta

    def _designed(self, x: ControlInput) -> tuple[np.ndarray, np.ndarray]:
        """``s`` [rad] and the acceleration before the switching term, ``q_d'' - (1/r) beta sig^(2-r)(e')``.

        Below ``|e'| = velocity_layer`` the velocity term continues linearly, with the slope it has there:
        ``sig^(2-r)`` has an infinite slope at 0, which a sampled loop turns into a period-2 oscillation.
        """
        e, de = self.tracking_error(x)
        ade = np.abs(de)
        s = e + self._inv_beta * (de * ade ** self._r_minus_1)
        term = np.where(ade < self.velocity_layer, self._slope * de,
                        self._ff_gain * np.copysign(ade ** self._two_minus_r, de))
        return s, x.a_ref - term

    def _designed_torque(self, x: ControlInput, a: np.ndarray, s: np.ndarray, rho: np.ndarray,
                         sigma: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The designed torque [N m] and the conditional integrator's derivative [rad/s].

        ``tau = M0(q) (a - rho sat(S / boundary_layer) - k S) + h0(q, q')`` with ``S = s + k0 sigma``, and
        ``sigma' = -k0 sigma + boundary_layer sat(S / boundary_layer)`` [rad/s].

        ``sigma`` stays within ``boundary_layer / k0`` by construction and moves only inside the layer
        (Seshagiri & Khalil 2005): on the layer's equilibrium ``s = 0`` however large the constant part of
        the uncertainty (below ``rho``). Without the integrator (``k0 = 0``) ``S = s``.
        """
        big_s = s + self.integral_rate * sigma if self._integral_size else s
        unit = sat(big_s * self._inv_layer)
        sigma_rate = self.boundary_layer * unit - self.integral_rate * sigma if self._integral_size else self._empty
        return pin.rnea(self._model, self._data, x.q, x.v, a - rho * unit - self.k * big_s), sigma_rate
