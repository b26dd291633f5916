"""A straightforward numpy port of the two-link closed-loop step, as a user would write it from the paper.

Closed-form M, C, G of Feng's arm (docs/paper000.md), computed torque, RK4 plant with ``np.linalg.solve``.
"""

from __future__ import annotations

import numpy as np

M1, M2, R1, R2, J1, J2, G = 0.5, 1.5, 1.0, 0.8, 5.0, 5.0, 9.8


def mass(q):
    c2 = np.cos(q[1])
    m11 = (M1 + M2) * R1**2 + M2 * R2**2 + 2 * M2 * R1 * R2 * c2 + J1
    m12 = M2 * R2**2 + M2 * R1 * R2 * c2
    return np.array([[m11, m12], [m12, M2 * R2**2 + J2]])


def coriolis(q, v):
    h = M2 * R1 * R2 * np.sin(q[1])
    return np.array([[-h * v[1], -h * (v[0] + v[1])], [h * v[0], 0.0]])


def gravity(q):
    return G * np.array([(M1 + M2) * R1 * np.cos(q[0]) + M2 * R2 * np.cos(q[0] + q[1]),
                         M2 * R2 * np.cos(q[0] + q[1])])


def accel(q, v, tau, true_scale):
    return np.linalg.solve(true_scale * mass(q), tau - true_scale * (coriolis(q, v) @ v + gravity(q)))


def step(q, v, q_ref, v_ref, a_ref, kp, kd, h, true_scale=1.0):
    """One closed-loop step: computed torque on the nominal model, RK4 on the (scaled) true model."""
    e, de = q - q_ref, v - v_ref
    tau = mass(q) @ (a_ref - kd * de - kp * e) + coriolis(q, v) @ v + gravity(q)
    k1v, k1a = v, accel(q, v, tau, true_scale)
    k2v, k2a = v + h / 2 * k1a, accel(q + h / 2 * k1v, v + h / 2 * k1a, tau, true_scale)
    k3v, k3a = v + h / 2 * k2a, accel(q + h / 2 * k2v, v + h / 2 * k2a, tau, true_scale)
    k4v, k4a = v + h * k3a, accel(q + h * k3v, v + h * k3a, tau, true_scale)
    return (q + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v), v + h / 6 * (k1a + 2 * k2a + 2 * k3a + k4a), tau)
