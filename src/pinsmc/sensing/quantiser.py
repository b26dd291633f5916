"""Encoder quantisation: a position read to a whole number of counts."""

from __future__ import annotations

import copy
import math

import numpy as np

from pinsmc.errors import InvalidParameterError, echo
from pinsmc.model import RobotModel
from pinsmc.plant.effect import positive_per_joint
from pinsmc.sensing.window import Windowed


class Quantiser(Windowed):
    """``Q(q)_i = resolution_i rint(q_i / resolution_i)``: the nearest whole count (ties to even).

    The reading's error is bounded, ``|Q(q)_i - q_i| <= resolution_i / 2``, and ``Q`` is a staircase of steps
    ``resolution_i``. An incremental encoder that truncates its count reads ``resolution / 2`` lower on
    average: a constant offset its homing removes, left out here.

    Args:
        resolution: one count per joint [rad] ([m] for a prismatic joint): a scalar, an array or
            ``{joint: value}``; or
        counts_per_revolution: counts per turn per joint (``resolution = 2 pi / counts``), e.g. ``2**16`` for a
            16-bit encoder. Exactly one of the two.
    """

    def __init__(self, resolution: object = None, counts_per_revolution: object = None, start: float = 0.0,
                 end: float = math.inf) -> None:
        super().__init__(start, end)
        if (resolution is None) == (counts_per_revolution is None):
            raise InvalidParameterError(f"Quantiser: expected exactly one of resolution [rad] and "
                                        f"counts_per_revolution, received resolution={echo(resolution)}, "
                                        f"counts_per_revolution={echo(counts_per_revolution)}")
        self.resolution = resolution
        self.counts_per_revolution = counts_per_revolution

    def bind(self, robot: RobotModel) -> Quantiser:
        """A copy with ``resolution`` resolved per joint, shape ``(nv,)`` [rad]."""
        bound = copy.copy(self)
        if self.counts_per_revolution is not None:
            counts = positive_per_joint(robot, "Quantiser.counts_per_revolution", self.counts_per_revolution,
                                        "counts")
            bound.resolution = 2.0 * math.pi / counts
        else:
            bound.resolution = positive_per_joint(robot, "Quantiser.resolution", self.resolution,
                                                  "resolutions [rad]")
        return bound

    def apply(self, q: np.ndarray) -> np.ndarray:
        """The reading of positions ``q`` [rad]."""
        step = self.resolution
        return step * np.rint(q / step)

    def describe(self) -> dict[str, object]:
        """A JSON-friendly description."""
        return {"type": "Quantiser", "resolution": np.asarray(self.resolution, dtype=float).tolist(),
                **self.window()}
