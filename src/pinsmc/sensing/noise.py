"""Measurement noise: white Gaussian noise on the position and the velocity readings, from a seeded generator."""

from __future__ import annotations

import copy
import math

import numpy as np

from pinsmc.errors import InvalidParameterError, echo
from pinsmc.model import RobotModel
from pinsmc.plant.effect import per_joint
from pinsmc.sensing.window import Windowed


class MeasurementNoise(Windowed):
    """``q_i + position_std_i n_i``, ``v_i + velocity_std_i m_i`` with ``n, m`` standard normal, independent.

    At every control sample the chain's generator (``numpy.random.default_rng(seed)``, one per run) draws
    ``n`` then ``m``, ``nv`` numbers each, whether or not the window is active: the noise of a sample depends
    on the seed and the sample's index only.

    Args:
        position_std: standard deviation per joint [rad] ([m] for a prismatic joint).
        velocity_std: standard deviation per joint [rad/s].
    """

    def __init__(self, position_std: object = 0.0, velocity_std: object = 0.0, start: float = 0.0,
                 end: float = math.inf) -> None:
        super().__init__(start, end)
        self.position_std = position_std
        self.velocity_std = velocity_std

    def bind(self, robot: RobotModel) -> MeasurementNoise:
        """A copy with the deviations resolved per joint, shape ``(nv,)``."""
        bound = copy.copy(self)
        for name in ("position_std", "velocity_std"):
            value = per_joint(robot, f"MeasurementNoise.{name}", getattr(self, name), 0.0)
            if not np.all(value >= 0):
                raise InvalidParameterError(f"MeasurementNoise.{name}: expected deviations >= 0, received "
                                            f"{echo(value)}")
            setattr(bound, name, value)
        return bound

    def draw(self, rng: np.random.Generator, nv: int) -> tuple[np.ndarray, np.ndarray]:
        """One sample's position noise [rad] and velocity noise [rad/s]."""
        n = rng.standard_normal(nv)
        m = rng.standard_normal(nv)
        return np.asarray(self.position_std) * n, np.asarray(self.velocity_std) * m

    def describe(self) -> dict[str, object]:
        """A JSON-friendly description."""
        return {"type": "MeasurementNoise", "position_std": np.asarray(self.position_std, float).tolist(),
                "velocity_std": np.asarray(self.velocity_std, float).tolist(), **self.window()}
