"""Commands within the actuators' effort limits, and anti-windup of the states they drive [C] (docs/design.md).

A designed law commands ``tau = T (M0(q) (q_d'' + a_fb) + h0(q, q'))`` with ``T`` a fixed diagonal map of
+-1 or ``B^-1`` (the known or the estimated direction) and ``a_fb`` its feedback [rad/s^2]. When some
``|tau_i|`` exceeds the effort limit ``L_i`` [N m], the whole feedback is scaled by one factor::

    tau(k) = tau_ff + k (tau - tau_ff),   tau_ff = T rnea(q, q', q_d''),   k in [0, 1] the largest that fits

so the demanded motion keeps its direction (a per-joint clip does not: with most joints clipped, the
coupling of the clipped ones whips the free, light ones), at the acceleration the actuators allow. ``k`` is
found in closed form: ``|tau_ff_i + k d_i| <= L_i`` is one bound per joint, and only the joints over their
limit at ``k = 1`` bind. When ``tau_ff`` itself does not fit, the whole acceleration is scaled the same way
on top of ``T h0``; what still does not fit (``h0`` alone) is clipped per joint.

Anti-windup is conditional integration: while the command is scaled or clipped, an integral or adaptive
state may shrink but not grow (:func:`hold_growth`). A clipped sample is no evidence about the direction:
the unknown-direction laws discount it (docs/unknown_direction.md).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from pinsmc.controllers.base import ControlInput
from pinsmc.model import RobotModel


def effort_bounds(robot: RobotModel) -> np.ndarray | None:
    """The effort limits [N m] per joint (``inf`` where none), or None when no joint has one."""
    limits = np.asarray(robot.effort_limit, dtype=float)
    return limits.copy() if np.isfinite(limits).any() else None


def scaled_within(base: np.ndarray, tau: np.ndarray, limit: np.ndarray) -> np.ndarray:
    """``base + k (tau - base)`` with the largest ``k`` in ``[0, 1]`` that fits ``limit`` (``|base| <= limit``).

    The joint that binds sits exactly at its limit (a saturated command, as the metrics count it).
    """
    over = np.flatnonzero(np.abs(tau) > limit)
    if not over.size:
        return tau
    step = tau[over] - base[over]
    room = np.copysign(limit[over], step) - base[over]
    ratios = room / step
    binding = int(np.argmin(ratios))
    k = min(max(float(ratios[binding]), 0.0), 1.0)
    scaled = np.minimum(np.maximum(base + k * (tau - base), -limit), limit)
    scaled[over[binding]] = np.copysign(limit[over[binding]], step[binding])
    return scaled


def limit_command(model: pin.Model, data: pin.Data, x: ControlInput, tau: np.ndarray, limit: np.ndarray,
                  transform: np.ndarray | None) -> np.ndarray:
    """``tau`` [N m] brought within ``limit`` as the module docstring says (``tau`` itself when it fits).

    ``transform`` is the law's diagonal map ``T`` (None: the identity).
    """
    if np.all(np.abs(tau) <= limit):
        return tau
    base = pin.rnea(model, data, x.q, x.v, x.a_ref)
    if transform is not None:
        base = base * transform
    if np.any(np.abs(base) > limit):  # the reference's own acceleration does not fit: scale all of it
        base = pin.rnea(model, data, x.q, x.v, np.zeros_like(x.v))
        if transform is not None:
            base = base * transform
        if np.any(np.abs(base) > limit):
            return np.minimum(np.maximum(base, -limit), limit)
    return scaled_within(base, tau, limit)


def at_limit(tau: np.ndarray, limit: np.ndarray | None) -> bool:
    """Whether a command [N m] sits at an effort limit on some joint (it was scaled or clipped)."""
    return limit is not None and bool(np.any(np.abs(tau) >= limit))


def hold_growth(rate: np.ndarray, value: np.ndarray, clipped: bool) -> np.ndarray:
    """Conditional integration: ``rate`` itself, or while ``clipped`` only where it shrinks ``|value|``.

    ``value`` is the state's distance from its resting value (an integral, or an estimate minus its start).
    """
    if not clipped:
        return rate
    return np.where(rate * value < 0.0, rate, 0.0)
