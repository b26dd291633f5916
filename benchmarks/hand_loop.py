"""The least a Python closed loop on Pinocchio needs: the floor under pinsmc's computed-torque step.

One function, written for speed and nothing else: the PD + RNEA computed-torque law, the saturation,
a divergence test, the log rows (q, v, commanded and applied torque) and RK4 with four ABA calls, all
inline, constants as 0-d arrays (cheaper than Python floats in numpy products). It computes exactly
pinsmc's numbers (``bench_step`` checks the final q to the last bit) but none of its generality: no
effects after saturation, no controller state, no continuous joints, no logging choices.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

_LIMIT2 = 1e16


def run(nominal, true, position: np.ndarray, velocity: np.ndarray, acceleration: np.ndarray, kp: float,
        kd: float, limit: np.ndarray, dt: float) -> np.ndarray:
    """Track the sampled reference (rows ``0..N``, period ``dt`` [s]) from its start; returns the final q [rad]."""
    d_nominal, d_true = nominal.createData(), true.createData()
    rows, nv = velocity.shape
    log_q, log_v, log_tau, log_applied = (np.empty((rows, nv)) for _ in range(4))
    q, v = position[0].copy(), velocity[0].copy()
    kp_, kd_, lower = np.array(kp), np.array(kd), -limit
    half, full, sixth, squared_sixth = np.array(0.5 * dt), np.array(dt), np.array(dt / 6.0), np.array(dt * dt / 6.0)
    rnea, aba, maximum, minimum = pin.rnea, pin.aba, np.maximum, np.minimum
    last = rows - 1
    for k in range(rows):
        tau = rnea(nominal, d_nominal, q, v, acceleration[k] - kd_ * (v - velocity[k]) - kp_ * (q - position[k]))
        if not v.dot(v) + tau.dot(tau) < _LIMIT2:
            break
        applied = minimum(maximum(tau, lower), limit)
        log_q[k], log_v[k], log_tau[k], log_applied[k] = q, v, tau, applied
        if k == last:
            break
        a1 = aba(true, d_true, q, v, applied)
        v2 = v + half * a1
        a2 = aba(true, d_true, q + half * v, v2, applied)
        v3 = v + half * a2
        a3 = aba(true, d_true, q + half * v2, v3, applied)
        a4 = aba(true, d_true, q + full * v3, v + full * a3, applied)
        a23 = a2 + a3
        a123 = a1 + a23
        q, v = q + (full * v + squared_sixth * a123), v + sixth * (a123 + a23 + a4)
    return q
