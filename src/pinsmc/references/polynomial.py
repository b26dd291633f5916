"""Point-to-point motion with a quintic polynomial (zero velocity and acceleration at both ends)."""

from __future__ import annotations

import numpy as np

from pinsmc.errors import ShapeError, check_positive
from pinsmc.references.base import Reference, ReferenceSample


class PointToPoint(Reference):
    """From ``start`` to ``goal`` [rad] in ``duration`` [s] beginning at ``t0`` [s], then hold ``goal``.

    Uses ``s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5``, ``tau = (t - t0) / duration``: rest-to-rest with zero
    acceleration at both ends.
    """

    def __init__(self, start: object, goal: object, duration: float, t0: float = 0.0) -> None:
        self.start = np.asarray(start, dtype=float).ravel()
        self.goal = np.asarray(goal, dtype=float).ravel()
        if self.start.shape != self.goal.shape:
            raise ShapeError(f"goal: expected shape {self.start.shape} like start, received {self.goal.shape}")
        self.size = self.start.size
        self.duration = check_positive("duration", duration)
        self.t0 = float(t0)

    def sample(self, t: float) -> ReferenceSample:
        tau = min(max((t - self.t0) / self.duration, 0.0), 1.0)
        s = tau**3 * (10 - 15 * tau + 6 * tau**2)
        ds = 30 * tau**2 * (1 - tau) ** 2 / self.duration
        dds = 60 * tau * (1 - 3 * tau + 2 * tau**2) / self.duration**2
        delta = self.goal - self.start
        return ReferenceSample(self.start + s * delta, ds * delta, dds * delta)
