"""One-step integrators of the plant on its configuration manifold.

Positions advance with ``integrate(q, v dt)`` (plain addition when every joint is a vector space), so
continuous joints stay on their circle. RK4 here is the classical scheme with stage velocities as the
tangent increments (exact RK4 for revolute and continuous joints, whose groups commute).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from pinsmc.errors import UnknownNameError

Acceleration = Callable[[float, np.ndarray, np.ndarray], np.ndarray]
Advance = Callable[[np.ndarray, np.ndarray], np.ndarray]
"""``advance(q, dq)``: the configuration reached from q by the tangent increment dq."""


def rk4_step(accel: Acceleration, advance: Advance, t: float, q: np.ndarray, v: np.ndarray,
             h: float) -> tuple[np.ndarray, np.ndarray]:
    """Classical fourth-order Runge-Kutta step of length ``h`` [s] for ``q'' = accel(t, q, v)``.

    Written for a second-order system: with ``v2 = v + h/2 a1``, ``v3 = v + h/2 a2``, ``v4 = v + h a3``
    the position update ``h/6 (v + 2 v2 + 2 v3 + v4)`` equals ``h v + h^2/6 (a1 + a2 + a3)``, which
    needs fewer array operations (the same numbers up to rounding).
    """
    half = 0.5 * h
    a1 = accel(t, q, v)
    v2 = v + half * a1
    a2 = accel(t + half, advance(q, half * v), v2)
    v3 = v + half * a2
    a3 = accel(t + half, advance(q, half * v2), v3)
    a4 = accel(t + h, advance(q, h * v3), v + h * a3)
    a23 = a2 + a3
    a123 = a1 + a23
    return advance(q, h * v + (h * h / 6.0) * a123), v + (h / 6.0) * (a123 + a23 + a4)


def semi_implicit_euler_step(accel: Acceleration, advance: Advance, t: float, q: np.ndarray,
                             v: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Symplectic (semi-implicit) Euler: ``v+ = v + h a(q, v)``, ``q+ = q (+) h v+``."""
    v_next = v + h * accel(t, q, v)
    return advance(q, h * v_next), v_next


INTEGRATORS: dict[str, Callable[..., tuple[np.ndarray, np.ndarray]]] = {
    "rk4": rk4_step,
    "semi_implicit_euler": semi_implicit_euler_step,
}


def get_integrator(name: str) -> Callable[..., tuple[np.ndarray, np.ndarray]]:
    """The integrator step called ``name``; raises UnknownNameError listing the known ones."""
    if name not in INTEGRATORS:
        raise UnknownNameError("integrator", name, INTEGRATORS)
    return INTEGRATORS[name]
