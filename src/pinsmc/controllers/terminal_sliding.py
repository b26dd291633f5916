"""The shared core of the nonsingular terminal sliding-mode controllers of paper 000 (NTSMC and ANTSMC).

Notation of ``/work/shared/seeds/EQUATIONS.md`` ("Paper 000"): ``sig^a(x) = sign(x) |x|^a`` element-wise,
``e = q (-) q_d``, ``e' = q' - q_d'``, ``r = p/q`` with p, q positive odd integers and ``1 < r < 2``:

* manifold (eq. 5): ``s = e + beta^-1 sig^r(e')``;
* nominal part (eq. 6): ``tau0 = M0 q_d'' + C0 q' + G0 - (q/p) M0 beta sig^(2-r)(e')``, one RNEA call
  ``rnea(q, q', q_d'' - (q/p) beta sig^(2-r)(e'))`` on the nominal model;
* input matrix (eq. 7): ``A = r beta^-1 diag(|e'_i|^(r-1)) M0^-1``, so that ``s' = A (tau1 + rho)``;
* robust part (eq. 8, Remark 4): ``tau1 = -(s^T A)^T / D * ||s|| ||A|| rho`` with ``D`` one of the
  :data:`SMOOTHING` forms, and ``||A||`` the induced 2-norm.

All exponents are positive (``r - 1`` and ``2 - r`` lie in (0, 1)), so every power is finite at ``e' = 0``;
there ``A`` loses rank (``A = 0`` when ``e' = 0``), and the smoothing turns the 0/0 of the unsmoothed law
into 0.
"""

from __future__ import annotations

import math
import numbers

import numpy as np
import pinocchio as pin

from pinsmc.controllers.base import ControlInput, Controller
from pinsmc.errors import InvalidParameterError, check_positive, check_vector
from pinsmc.model import RobotModel

SMOOTHING = ("squared", "piecewise", "boundary_layer")
"""Chattering-removal forms of ``tau1`` (Remark 4), with ``n = ||s^T A||`` and ``g = ||s|| ||A|| rho``:

* ``"squared"`` (default, the public Feng reproductions): ``tau1 = -(s^T A)^T g / (n + delta)^2``;
* ``"piecewise"``: ``tau1 = -(s^T A)^T g / max(n, delta)^2`` (the paper's law outside ``n < delta``);
* ``"boundary_layer"`` [C]: ``tau1 = -rho (s^T A)^T / (n + delta)``, the unit-vector law; it keeps
  ``s^T s' < 0`` outside the layer because ``|s^T A rho| <= n ||rho||`` (the paper's extra factor
  ``||s|| ||A|| / n >= 1``, singular where A loses rank, is dropped).
"""


def check_exponents(p: object, q: object) -> tuple[int, int]:
    """Validate the terminal exponents: p, q positive odd integers with ``1 < p/q < 2``."""
    for name, value in (("p", p), ("q", q)):
        if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value <= 0 or value % 2 == 0:
            raise InvalidParameterError(f"{name}: expected a positive odd integer, received {value!r}")
    p_int, q_int = int(p), int(q)  # type: ignore[call-overload]
    if not 1 < p_int / q_int < 2:
        raise InvalidParameterError(f"p, q: expected 1 < p/q < 2, received p={p_int}, q={q_int} "
                                    f"(p/q = {p_int / q_int:.4g})")
    return p_int, q_int


def check_smoothing(smoothing: object) -> str:
    """Validate the chattering-removal option (one of :data:`SMOOTHING`)."""
    if smoothing not in SMOOTHING:
        raise InvalidParameterError(f"smoothing: expected one of {', '.join(map(repr, SMOOTHING))}, "
                                    f"received {smoothing!r}")
    return str(smoothing)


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


class TerminalSlidingMode(Controller):
    """Base of NTSMC and ANTSMC: the manifold, ``tau0``, ``A`` and the smoothed ``tau1`` (not registered).

    Args:
        robot: the nominal model (M0, C0, G0).
        p, q: terminal exponents, positive odd integers, ``1 < p/q < 2``.
        beta: manifold gain per joint, scalar or ``(nv,)``, positive.
        delta: chattering-removal constant of Remark 4, positive.
        smoothing: one of :data:`SMOOTHING`.
    """

    def __init__(self, robot: RobotModel, *, p: int, q: int, beta: object, delta: float,
                 smoothing: str) -> None:
        super().__init__(robot)
        self.p, self.q = check_exponents(p, q)
        self.beta = check_vector("beta", beta, self.nv, positive=True)
        self.delta = check_positive("delta", delta)
        self.smoothing = check_smoothing(smoothing)
        r = self.p / self.q
        self._r_minus_1 = r - 1.0
        self._two_minus_r = 2.0 - r
        self._inv_beta = 1.0 / self.beta
        self._ff_gain = self.beta / r  # (q/p) beta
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
        m_inv = self._minverse(self._model, self._data, x.q)  # full symmetric (Python binding)
        a = (self._a_gain * power)[:, None] * m_inv
        return s, tau0, a.T @ s, math.sqrt(s @ s), spectral_norm(a)

    def _robust(self, sta: np.ndarray, norm_s: float, norm_a: float, rho: float) -> np.ndarray:
        """``tau1`` for the bound ``rho`` [N m] in the chosen smoothing form."""
        n = math.sqrt(sta @ sta)
        if self.smoothing == "squared":
            factor = norm_s * norm_a * rho / (n + self.delta) ** 2
        elif self.smoothing == "piecewise":
            factor = norm_s * norm_a * rho / max(n, self.delta) ** 2
        else:
            factor = rho / (n + self.delta)
        return -factor * sta
