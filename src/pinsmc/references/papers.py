"""The reference trajectories of the two papers (see ../shared/seeds/EQUATIONS.md)."""

from __future__ import annotations

import numpy as np

from pinsmc.references.exponential import ExponentialSum
from pinsmc.references.sines import MultiSine, Sinusoid


def feng_benchmark() -> ExponentialSum:
    """Feng, Yu & Man (2002): ``q_r1 = 1.25 - 1.4 e^-t + 0.35 e^-4t``, ``q_r2 = 1.25 + e^-t - 0.25 e^-4t`` [rad].

    Start the arm at ``q(0) = (1.0, 1.5)``, ``q'(0) = 0`` (verbatim in EQUATIONS.md).
    """
    return ExponentialSum(constant=[1.25, 1.25], coefficients=[[-1.4, 1.0], [0.35, -0.25]], rates=[1.0, 4.0])


def paper000_reference() -> MultiSine:
    """Paper 000, eqs. 35-36 (our reading, EQUATIONS.md [C]): ``q_d1 = sum_k a_k sin(c_k t)``, ``q_d2 = -q_d1``.

    ``a = (1, 1, 0.01, 1, 0.01, 0.001)`` [rad], ``b = -a``, ``c = (0.1, 0.2, 0.4, 0.8, 1.6, 3.2)`` [rad/s].
    """
    a = np.array([1.0, 1.0, 0.01, 1.0, 0.01, 0.001])
    b = np.array([-1.0, -1.0, -0.01, -1.0, -0.01, -0.001])
    c = np.array([0.1, 0.2, 0.4, 0.8, 1.6, 3.2])
    return MultiSine(np.stack([a, b], axis=1), c)


def paper001_reference(size: int = 3) -> Sinusoid:
    """Paper 001 (our choice, EQUATIONS.md [C]): ``q_d,i = 0.5 sin(t)`` [rad] on every joint."""
    return Sinusoid(amplitude=0.5, frequency=1.0, size=size)
