"""Levant's robust exact differentiator (first order), sampled at the control period.

Continuous form (A. Levant, "Robust exact differentiation via sliding mode technique", Automatica 34(3),
1998, 379-384; in the recursive form of A. Levant, "Higher-order sliding modes, differentiation and
output-feedback control", Int. J. Control 76(9/10), 2003, 924-941, with ``n = 1``)::

    z0' = -lambda1 L^(1/2) |z0 - f|^(1/2) sign(z0 - f) + z1
    z1' = -lambda0 L sign(z0 - f)

for a signal ``f`` whose second derivative is bounded, ``|f''| <= L``. Levant's constants
``lambda0 = 1.1, lambda1 = 1.5`` (2003) make ``z1 = f'`` after a finite time in the absence of noise. With a
measurement error ``|f_measured - f| <= eps`` and a sampling step ``tau`` the accuracy is (Levant 1998, Theorems 2
and 3; 2003, Theorem 7)::

    |z1 - f'| <= mu1 (eps L)^(1/2) + nu1 L tau

with constants ``mu1``, ``nu1`` that depend on ``lambda0``, ``lambda1`` only (not given in closed form). The
order, ``eps^(1/2)``, is the best any differentiator exact on signals of bounded ``f''`` can reach.

Sampled (explicit Euler at ``T``, as a drive runs it): at sample ``k`` with the measured ``f_k``,
``e = z0 - f_k``; ``z0 <- z0 + T (z1 - lambda1 L^(1/2) |e|^(1/2) sign(e))``; ``z1 <- z1 - T lambda0 L sign(e)``;
the estimate is the new ``z1``. The run starts at ``z0 = p_0``, ``z1 = w_0``.
"""

from __future__ import annotations

import copy
import math

import numpy as np

from pinsmc.errors import check_positive
from pinsmc.plant.effect import positive_per_joint
from pinsmc.sensing.velocity import Estimate, VelocityEstimator

LAMBDA0 = 1.1
"""Levant's (2003) constant of the ``sign`` term, ``lambda0`` [-]."""
LAMBDA1 = 1.5
"""Levant's (2003) constant of the square-root term, ``lambda1`` [-]."""


class LevantDifferentiator(VelocityEstimator):
    """Levant's first-order robust exact differentiator of the measured position (see the module).

    Args:
        acceleration_bound: ``L`` per joint [rad/s^2], a bound on the joint's acceleration ``|q''|`` (too low and
            the estimate lags a fast joint; too high and the noise's share ``(eps L)^(1/2)`` grows).
        lambda0, lambda1: the differentiator's constants [-] (Levant 2003: 1.1, 1.5).
    """

    name = "levant"

    def __init__(self, acceleration_bound: object, lambda0: float = LAMBDA0, lambda1: float = LAMBDA1,
                 start: float = 0.0, end: float = math.inf) -> None:
        super().__init__(start, end)
        self.acceleration_bound = acceleration_bound
        self.lambda0 = check_positive("LevantDifferentiator.lambda0", lambda0)
        self.lambda1 = check_positive("LevantDifferentiator.lambda1", lambda1)

    def bind(self, robot):
        bound = copy.copy(self)
        bound.acceleration_bound = positive_per_joint(robot, "LevantDifferentiator.acceleration_bound",
                                                      self.acceleration_bound, "bounds [rad/s^2]")
        return bound

    def run(self, position, velocity, period):
        bound = np.asarray(self.acceleration_bound, dtype=float)
        return _Levant(position, velocity, period, self.lambda1 * np.sqrt(bound), self.lambda0 * bound)


class _Levant(Estimate):
    def __init__(self, position: np.ndarray, velocity: np.ndarray, period: float, root_gain: np.ndarray,
                 sign_gain: np.ndarray) -> None:
        self.z0 = position.copy()  # the position's estimate [rad]
        self.z1 = velocity.copy()  # the velocity's estimate [rad/s]
        self.period = period
        self.root_gain = root_gain  # lambda1 L^(1/2) [rad^(1/2)/s]
        self.sign_gain = sign_gain  # lambda0 L [rad/s^2]

    def __call__(self, position, velocity):
        e = self.z0 - position
        sign = np.sign(e)
        self.z0 = self.z0 + self.period * (self.z1 - self.root_gain * np.sqrt(np.abs(e)) * sign)
        self.z1 = self.z1 - self.period * self.sign_gain * sign
        return self.z1
