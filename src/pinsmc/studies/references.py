"""The two papers' reference trajectories, as their scenario files give them (docs/paper000.md, docs/paper001.md)."""

from __future__ import annotations

from pinsmc.references.base import Reference
from pinsmc.scenarios import load_scenario


def feng_benchmark() -> Reference:
    """Feng, Yu & Man (2002): ``q_r1 = 1.25 - 1.4 e^-t + 0.35 e^-4t``, ``q_r2 = 1.25 + e^-t - 0.25 e^-4t`` [rad].

    Start the arm at ``q(0) = (1.0, 1.5)``, ``q'(0) = 0`` (``feng2002`` scenario).
    """
    return load_scenario("feng2002").reference()


def paper000_reference() -> Reference:
    """Paper 000, eqs. 35-36 (our reading [C], docs/paper000.md): ``q_d1 = sum_k a_k sin(c_k t)``, ``q_d2 = -q_d1``.

    ``a = (1, 1, 0.01, 1, 0.01, 0.001)`` [rad], ``c = (0.1, 0.2, 0.4, 0.8, 1.6, 3.2)`` [rad/s].
    """
    return load_scenario("paper000").reference()


def paper001_reference() -> Reference:
    """Paper 001 (our choice [C], docs/paper001.md): ``q_d,i = 0.5 sin(t)`` [rad] on each of the 3 joints."""
    return load_scenario("paper001").reference()
