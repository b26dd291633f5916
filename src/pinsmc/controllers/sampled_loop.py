"""A designed law's linearised loop under the zero-order hold, and its gain margin (docs/design.md).

Inside the boundary layer each designed law is linear in the error, joint by joint. With the plant's
acceleration a multiple ``kappa`` of the commanded one (``e'' = kappa a``: a uniform model error scales the
whole acceleration, feedback terms included), the hold of period ``T`` and the law's own integrators
advanced by forward Euler (as the sampled simulation does), one period maps ``x = (e, e', integral)`` by a
matrix ``F(kappa)``. The loop is stable while the spectral radius of ``F`` is below 1; its gain margin is
the largest ``kappa`` up to which it stays so (``kappa = 1``: the nominal model).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from pinsmc.errors import InvalidParameterError


def hold_matrices(period: float) -> tuple[np.ndarray, np.ndarray]:
    """The double integrator ``e'' = a`` over one period ``T`` of a held ``a``: ``x+ = A x + B a``, ``x = (e, e')``."""
    return np.array([[1.0, period], [0.0, 1.0]]), np.array([0.5 * period * period, period])


def loop_matrix(feedback: np.ndarray, integral: np.ndarray | None, period: float, scale: float,
                delay: int = 0) -> np.ndarray:
    """``F`` of the loop ``a = feedback . (e, e', z)`` with ``z+ = z + T integral . (e, e')`` (if any).

    With a computation ``delay`` of ``d`` samples the plant receives the command of ``d`` samples ago
    (``e'' = kappa a_{k-d}`` over period ``k``, as :class:`pinsmc.plant.Actuation` delays it), and the state
    is ``x = (e, e', z, a_{k-1}, ..., a_{k-d})``: the ``d`` commands on their way.

    Args:
        feedback: the law's gains on ``(e, e')`` and, with an integrator, on its state ``z`` [1/s^2, 1/s, ...].
        integral: what the integrator integrates, as a row over ``(e, e')``, or None for none.
        period: the hold's period ``T`` [s].
        scale: ``kappa``, the plant's acceleration per commanded one [-].
        delay: the computation delay ``d`` [samples], a whole number >= 0.
    """
    if isinstance(delay, bool) or not isinstance(delay, int | np.integer) or delay < 0:
        raise InvalidParameterError(f"loop_matrix delay: expected a whole number of samples >= 0, received {delay!r}")
    a_matrix, b_vector = hold_matrices(period)
    size = 2 if integral is None else 3
    matrix = np.zeros((size + delay, size + delay))
    matrix[:2, :2] = a_matrix
    if delay == 0:
        matrix[:2, :size] += scale * np.outer(b_vector, feedback)
    else:
        matrix[:2, size + delay - 1] = scale * b_vector  # the command of d samples ago reaches the plant
        matrix[size, :size] = feedback  # a_k, the newest command on its way
        for i in range(1, delay):
            matrix[size + i, size + i - 1] = 1.0  # each command a sample older
    if integral is not None:
        matrix[2, :2] = period * np.asarray(integral, float)
        matrix[2, 2] = 1.0
    return matrix


def peak_error_gain(matrix: np.ndarray, period: float, *, tolerance: float = 1e-9, steps: int = 200_000) -> float:
    """The largest ``|e|`` [rad] a disturbance ``|d(t)| <= 1`` [rad/s^2] can give the loop ``matrix`` (``F``).

    ``d`` enters the plant's acceleration, ``e'' = kappa a + d``, constant over each period (the hold's
    samples): ``x+ = F x + B d`` with ``B`` of :func:`hold_matrices`. The worst ``d`` follows the sign of the
    impulse response, so the peak is its l1 norm, ``sum_k |e_k|`` after a unit ``d`` over one period (summed
    until the response has decayed below ``tolerance`` of its sum).
    """
    radius = spectral_radius(matrix)
    if radius >= 1.0:
        return float("inf")
    x = np.zeros(matrix.shape[0])
    x[:2] = hold_matrices(period)[1]
    units = np.array([1.0, period, 1.0 / period][:x.size])  # (e, e', int e) in units of e
    total = 0.0
    for _ in range(steps):
        total += abs(x[0])
        x = matrix @ x
        if np.abs(x * units).max() < tolerance * (1.0 - radius) * total:  # what is left adds < tolerance
            break
    return total


def spectral_radius(matrix: np.ndarray) -> float:
    """The largest eigenvalue modulus of ``matrix``."""
    return float(np.max(np.abs(np.linalg.eigvals(matrix))))


def gain_margin(loop: Callable[[float], np.ndarray], *, largest: float = 1e3, tolerance: float = 1e-9) -> float:
    """The largest ``kappa >= 1`` up to which ``loop(kappa)`` is stable (spectral radius below 1).

    Scans ``kappa`` geometrically from 1 to ``largest`` for the first unstable value, then bisects to a
    relative ``tolerance``; ``inf`` when the loop is stable up to ``largest``.
    """
    if spectral_radius(loop(1.0)) >= 1.0:
        raise InvalidParameterError("loop: unstable at kappa = 1 (the nominal model); it has no gain margin")
    stable, grid = 1.0, np.geomspace(1.0, largest, 400)[1:]
    for kappa in grid:
        if spectral_radius(loop(float(kappa))) >= 1.0:
            unstable = float(kappa)
            break
        stable = float(kappa)
    else:
        return float("inf")
    while unstable - stable > tolerance * stable:
        middle = 0.5 * (stable + unstable)
        if spectral_radius(loop(middle)) < 1.0:
            stable = middle
        else:
            unstable = middle
    return stable
