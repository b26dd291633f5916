"""References made of decaying exponentials, e.g. Feng, Yu & Man's benchmark."""

from __future__ import annotations

import numpy as np

from pinsmc.errors import ShapeError
from pinsmc.references.base import Reference, ReferenceSample


class ExponentialSum(Reference):
    """``q_d,i(t) = constant_i + sum_k coefficients[k, i] exp(-rates[k] t)``.

    Args:
        constant: final value per joint [rad].
        coefficients: shape ``(K, n)`` [rad].
        rates: shape ``(K,)`` [1/s].
    """

    def __init__(self, constant: object, coefficients: object, rates: object) -> None:
        self.constant = np.asarray(constant, dtype=float).ravel()
        self.size = self.constant.size
        self.coefficients = np.atleast_2d(np.asarray(coefficients, dtype=float))
        self.rates = np.asarray(rates, dtype=float).ravel()
        if self.coefficients.shape != (self.rates.size, self.size):
            raise ShapeError(f"coefficients: expected shape ({self.rates.size}, {self.size}), "
                             f"received {self.coefficients.shape}")

    def sample(self, t: float) -> ReferenceSample:
        grid = self.sample_grid(np.array([t], dtype=float))
        return ReferenceSample(grid.position[0], grid.velocity[0], grid.acceleration[0])

    def sample_grid(self, times: np.ndarray) -> ReferenceSample:
        t = np.asarray(times, dtype=float)[:, None, None]
        rates = self.rates[:, None]
        decay = np.exp(-rates * t) * self.coefficients  # (N, K, n)
        return ReferenceSample(self.constant + decay.sum(axis=1), -(rates * decay).sum(axis=1),
                               (rates * rates * decay).sum(axis=1))
