"""The terms Feng, Yu & Man's NTSMC and the ANTSMC of its 2021 follow-up share (docs/paper000.md).

With ``e = q (-) q_d``, ``e' = q' - q_d'``, ``r = p_num / q_den`` (p_num, q_den positive odd integers,
``1 < r < 2``: the papers' p and q) and the nominal model M0, C0, G0:

* manifold (eq. 5): ``s = e + beta^-1 sig^r(e')``;
* nominal part (eq. 6): ``tau0 = M0 q_d'' + C0 q' + G0 - (1/r) M0 beta sig^(2-r)(e')``, one RNEA call
  ``rnea(q, q', q_d'' - (1/r) beta sig^(2-r)(e'))`` on the nominal model;
* input matrix (eq. 7): ``A = r beta^-1 diag(|e'_i|^(r-1)) M0^-1``, so that ``s' = A (tau1 + rho)``;
* robust part (eq. 8, Remark 4): ``tau1 = -(s^T A)^T / D * ||s|| ||A|| rho`` with ``D`` one of the
  :data:`CHATTERING_FORMS`, and ``||A||`` the induced 2-norm.

All exponents are positive (``r - 1`` and ``2 - r`` lie in (0, 1)), so every power is finite at ``e' = 0``;
there ``A`` loses rank (``A = 0`` when ``e' = 0``), and the chattering form turns the 0/0 of the literal law
into 0.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from pinsmc.controllers.base import ControlInput, Controller
from pinsmc.controllers.surfaces import check_exponents, spectral_norm
from pinsmc.errors import InvalidParameterError, check_positive, check_vector

CHATTERING_FORMS = ("squared", "piecewise", "unit_vector")
"""Chattering-removal forms of ``tau1`` (Remark 4), with ``n = ||s^T A||`` and ``g = ||s|| ||A|| rho``:

* ``"squared"`` (default, the public Feng reproductions): ``tau1 = -(s^T A)^T g / (n + delta)^2``;
* ``"piecewise"``: ``tau1 = -(s^T A)^T g / max(n, delta)^2`` (the paper's law outside ``n < delta``);
* ``"unit_vector"`` [C]: ``tau1 = -rho (s^T A)^T / (n + delta)``, the unit-vector law; it keeps
  ``s^T s' < 0`` outside the layer because ``|s^T A rho| <= n ||rho||`` (the paper's extra factor
  ``||s|| ||A|| / n >= 1``, singular where A loses rank, is dropped).
"""


def check_chattering_form(chattering_form: object) -> str:
    """Validate the chattering-removal option (one of :data:`CHATTERING_FORMS`)."""
    if chattering_form not in CHATTERING_FORMS:
        raise InvalidParameterError(f"chattering_form: expected one of {', '.join(map(repr, CHATTERING_FORMS))}, "
                                    f"received {chattering_form!r}")
    return str(chattering_form)


class PaperTerminalSlidingMode(Controller):
    """The manifold, ``tau0``, ``A`` and ``tau1`` of the papers' terminal laws; not registered.

    :meth:`configure_manifold` takes ``p_num``, ``q_den``, ``beta`` (the manifold's gain per joint, positive),
    ``delta`` (Remark 4's constant, positive) and ``chattering_form``.
    """

    def configure_manifold(self, p_num: object, q_den: object, beta: object, delta: object,
                           chattering_form: object) -> None:
        """Validate and store the manifold and the chattering removal."""
        self.p_num, self.q_den = check_exponents(p_num, q_den)
        self.beta = check_vector("beta", beta, self.nv, positive=True)
        self.delta = check_positive("delta", delta)
        self.chattering_form = check_chattering_form(chattering_form)
        r = self.p_num / self.q_den
        self._r_minus_1, self._two_minus_r = r - 1.0, 2.0 - r
        self._inv_beta = 1.0 / self.beta
        self._ff_gain = self.beta / r  # (1/r) beta
        self._a_gain = r / self.beta  # diagonal of r beta^-1
        self._empty = np.zeros(0)

    def sliding(self, x: ControlInput) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, float]:
        """``s``, ``tau0``, ``(s^T A)^T``, ``||s||`` and ``||A||`` at ``x``."""
        e, de = self.tracking_error(x)
        ade = np.abs(de)
        power = ade ** self._r_minus_1  # |e'|^(r-1), 0 at e' = 0
        s = e + self._inv_beta * (de * power)  # sig^r(e') = e' |e'|^(r-1)
        accel = x.a_ref - self._ff_gain * np.copysign(ade ** self._two_minus_r, de)  # sig^(2-r)(e')
        tau0 = pin.rnea(self._model, self._data, x.q, x.v, accel)
        m_inv = self._minverse(self._model, self._data, x.q)  # full symmetric (Python binding)
        a = (self._a_gain * power)[:, None] * m_inv
        return s, tau0, a.T @ s, math.sqrt(s @ s), spectral_norm(a)

    def robust(self, sta: np.ndarray, norm_s: float, norm_a: float, rho: float) -> np.ndarray:
        """``tau1`` for the bound ``rho`` [N m] in the chosen chattering form."""
        n = math.sqrt(sta @ sta)
        if self.chattering_form == "squared":
            factor = norm_s * norm_a * rho / (n + self.delta) ** 2
        elif self.chattering_form == "piecewise":
            factor = norm_s * norm_a * rho / max(n, self.delta) ** 2
        else:
            factor = rho / (n + self.delta)
        return -factor * sta
