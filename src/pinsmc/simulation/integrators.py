"""One-step integrators of the plant on its configuration manifold.

Positions advance with ``integrate(q, v dt)`` (plain addition when every joint is a vector space), so
continuous joints stay on their circle. RK4 here is the classical scheme with stage velocities as the
tangent increments (exact RK4 for revolute and continuous joints, whose groups commute). On a joint whose
group does not commute (planar) it is of second order only: halving the step divides its gap to an
error-controlled reference by 4.0 (``tests/test_variable_step.py``).

An integrator is made once per run for its step ``h`` (``INTEGRATORS[name](h)``): the step's constants
are then 0-d arrays, which numpy multiplies into an ``(nv,)`` array at the cost of an array product
(a Python float costs about 1.6x that; the numbers are the same to the last bit).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from pinsmc.errors import UnknownNameError

Acceleration = Callable[[float, np.ndarray, np.ndarray], np.ndarray]
Advance = Callable[[np.ndarray, np.ndarray], np.ndarray]
"""``advance(q, dq)``: the configuration reached from q by the tangent increment dq."""
Step = Callable[[Acceleration, Advance, float, np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]
"""``step(accel, advance, t, q, v) -> (q, v)`` one step later."""


def rk4(h: float) -> Step:
    """Classical fourth-order Runge-Kutta step of length ``h`` [s] for ``q'' = accel(t, q, v)``.

    Written for a second-order system: with ``v2 = v + h/2 a1``, ``v3 = v + h/2 a2``, ``v4 = v + h a3``
    the position update ``h/6 (v + 2 v2 + 2 v3 + v4)`` equals ``h v + h^2/6 (a1 + a2 + a3)``, which
    needs fewer array operations (the same numbers up to rounding).
    """
    half_h = 0.5 * h
    half, full, sixth, squared_sixth = np.array(half_h), np.array(h), np.array(h / 6.0), np.array(h * h / 6.0)

    def rk4_step(accel: Acceleration, advance: Advance, t: float, q: np.ndarray,
                 v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        a1 = accel(t, q, v)
        v2 = v + half * a1
        a2 = accel(t + half_h, advance(q, half * v), v2)
        v3 = v + half * a2
        a3 = accel(t + half_h, advance(q, half * v2), v3)
        a4 = accel(t + h, advance(q, full * v3), v + full * a3)
        a23 = a2 + a3
        a123 = a1 + a23
        return advance(q, full * v + squared_sixth * a123), v + sixth * (a123 + a23 + a4)

    return rk4_step


def semi_implicit_euler(h: float) -> Step:
    """Symplectic (semi-implicit) Euler of step ``h`` [s]: ``v+ = v + h a(q, v)``, ``q+ = q (+) h v+``."""
    full = np.array(h)

    def semi_implicit_euler_step(accel: Acceleration, advance: Advance, t: float, q: np.ndarray,
                                 v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        v_next = v + full * accel(t, q, v)
        return advance(q, full * v_next), v_next

    return semi_implicit_euler_step


INTEGRATORS: dict[str, Callable[[float], Step]] = {
    "rk4": rk4,
    "semi_implicit_euler": semi_implicit_euler,
}


def get_integrator(name: str, h: float) -> Step:
    """The step of length ``h`` [s] of the integrator ``name``; raises UnknownNameError listing the known ones."""
    if name not in INTEGRATORS:
        raise UnknownNameError("integrator", name, INTEGRATORS)
    return INTEGRATORS[name](h)
