"""The reference-trajectory contract: joint coordinates and their first two derivatives at time t."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import NamedTuple

import numpy as np


class ReferenceSample(NamedTuple):
    """A reference at one instant, in joint coordinates.

    ``position`` has shape ``(nv,)`` (angles [rad]; the simulator maps it onto the configuration
    manifold with ``integrate(neutral, position)`` for continuous joints), ``velocity`` [rad/s] and
    ``acceleration`` [rad/s^2] too.
    """

    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray


class Reference(ABC):
    """A desired joint trajectory ``q_d(t)``, ``q_d'(t)``, ``q_d''(t)``; ``size`` is the number of joints."""

    size: int

    @abstractmethod
    def sample(self, t: float) -> ReferenceSample:
        """Position [rad], velocity [rad/s] and acceleration [rad/s^2] at time ``t`` [s]."""

    def sample_grid(self, times: np.ndarray) -> ReferenceSample:
        """The reference at every time of ``times`` (shape ``(N,)``): arrays of shape ``(N, size)``."""
        samples = [self.sample(float(t)) for t in times]
        return ReferenceSample(*(np.array([s[i] for s in samples]).reshape(len(samples), self.size)
                                 for i in range(3)))

    def describe(self) -> dict[str, object]:
        """A JSON-friendly description."""
        params = {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in vars(self).items()
                  if not k.startswith("_")}
        return {"type": type(self).__name__, **params}
