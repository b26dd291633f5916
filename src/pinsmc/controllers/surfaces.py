"""The mathematics the laws share: checks of their common parameters, ``sig``, norms, the nominal-model map.

Notation (docs/glossary.md): ``sig^a(x) = sign(x) |x|^a`` element-wise, ``e = q (-) q_d``, ``e' = q' - q_d'``.
"""

from __future__ import annotations

import math
import numbers

import numpy as np
import pinocchio as pin

from pinsmc.controllers.base import ControlInput
from pinsmc.errors import InvalidParameterError, check_vector


def nominal_torque(model: pin.Model, data: pin.Data, x: ControlInput, a: np.ndarray) -> np.ndarray:
    """``M0(q) a + C0(q, q') q' + G0(q)`` [N m]: the acceleration ``a`` [rad/s^2] mapped through the nominal model."""
    return pin.rnea(model, data, x.q, x.v, a)


def check_direction(name: str, value: object, size: int) -> np.ndarray:
    """A per-joint actuator direction: non-zero finite gains, scalar broadcast to ``(size,)``."""
    direction = check_vector(name, value, size)
    if not np.all(direction != 0):
        raise InvalidParameterError(f"{name}: expected non-zero gains (+1 or -1), received {direction.tolist()}")
    return direction


def check_signs(name: str, value: object, size: int) -> np.ndarray:
    """A per-joint sign vector: +1 or -1, scalar broadcast to ``(size,)``."""
    signs = check_vector(name, value, size)
    if not np.all(np.abs(signs) == 1.0):
        raise InvalidParameterError(f"{name}: expected +1 or -1 per joint, received {signs.tolist()}")
    return signs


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
