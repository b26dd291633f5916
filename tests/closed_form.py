"""Closed-form dynamics of the papers' arms (docs/paper000.md, docs/paper001.md), the known answers of the tests."""

from __future__ import annotations

import numpy as np

# Feng's two-link arm (paper 000): point masses, rotor inertias J1, J2, g = 9.8.
M1, M2, R1, R2, J1, J2, G_FENG = 0.5, 1.5, 1.0, 0.8, 5.0, 5.0, 9.8


def two_link_mass(q: np.ndarray) -> np.ndarray:
    c2 = np.cos(q[1])
    m11 = (M1 + M2) * R1**2 + M2 * R2**2 + 2 * M2 * R1 * R2 * c2 + J1
    m12 = M2 * R2**2 + M2 * R1 * R2 * c2
    return np.array([[m11, m12], [m12, M2 * R2**2 + J2]])


def two_link_coriolis_times_v(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    h = M2 * R1 * R2 * np.sin(q[1])
    return np.array([-h * (v[1] ** 2 + 2 * v[0] * v[1]), h * v[0] ** 2])


def two_link_gravity(q: np.ndarray) -> np.ndarray:
    c1, c12 = np.cos(q[0]), np.cos(q[0] + q[1])
    return G_FENG * np.array([(M1 + M2) * R1 * c1 + M2 * R2 * c12, M2 * R2 * c12])


# The 3-DOF arm of paper 001 (our reconstruction): uniform rods, m = 2 kg, l = 1 m, g = 9.81.
m, l, G3 = np.array([2.0, 2.0, 2.0]), np.array([1.0, 1.0, 1.0]), 9.81
lc, I = l / 2, m * l**2 / 12
A = m[1] * l[0] * lc[1] + m[2] * l[0] * l[1]
BC = m[2] * l[0] * lc[2]
CC = m[2] * l[1] * lc[2]


def three_link_mass(q: np.ndarray) -> np.ndarray:
    c2, c3, c23 = np.cos(q[1]), np.cos(q[2]), np.cos(q[1] + q[2])
    m11 = (I.sum() + m[0] * lc[0] ** 2 + m[1] * (l[0] ** 2 + lc[1] ** 2)
           + m[2] * (l[0] ** 2 + l[1] ** 2 + lc[2] ** 2) + 2 * A * c2 + 2 * BC * c23 + 2 * CC * c3)
    m12 = I[1] + I[2] + m[1] * lc[1] ** 2 + m[2] * (l[1] ** 2 + lc[2] ** 2) + A * c2 + BC * c23 + 2 * CC * c3
    m13 = I[2] + m[2] * lc[2] ** 2 + BC * c23 + CC * c3
    m22 = I[1] + I[2] + m[1] * lc[1] ** 2 + m[2] * (l[1] ** 2 + lc[2] ** 2) + 2 * CC * c3
    m23 = I[2] + m[2] * lc[2] ** 2 + CC * c3
    m33 = I[2] + m[2] * lc[2] ** 2
    return np.array([[m11, m12, m13], [m12, m22, m23], [m13, m23, m33]])


def three_link_coriolis(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    s2, s3, s23 = np.sin(q[1]), np.sin(q[2]), np.sin(q[1] + q[2])
    h2, h3 = A * s2 + BC * s23, BC * s23 + CC * s3
    d1, d2, d3 = v
    return np.array([
        [-h2 * d2 - h3 * d3, -h2 * (d1 + d2) - h3 * d3, -h3 * (d1 + d2 + d3)],
        [h2 * d1 - CC * s3 * d3, -CC * s3 * d3, -CC * s3 * (d1 + d2 + d3)],
        [h3 * d1 + CC * s3 * d2, CC * s3 * (d1 + d2), 0.0],
    ])


def three_link_gravity(q: np.ndarray) -> np.ndarray:
    c1, c12, c123 = np.cos(q[0]), np.cos(q[0] + q[1]), np.cos(q[0] + q[1] + q[2])
    return G3 * np.array([
        (m[0] * lc[0] + (m[1] + m[2]) * l[0]) * c1 + (m[1] * lc[1] + m[2] * l[1]) * c12 + m[2] * lc[2] * c123,
        (m[1] * lc[1] + m[2] * l[1]) * c12 + m[2] * lc[2] * c123,
        m[2] * lc[2] * c123,
    ])
