"""Control direction: actuator wiring ``B = diag(+-1)`` (paper 001's unknown control direction)."""

from __future__ import annotations

import math

import numpy as np

from pinsmc.errors import InvalidParameterError
from pinsmc.plant.effect import Effect, Stage, per_joint


class Wiring(Effect):
    """``tau -> B tau`` with ``B = diag(direction)``; a miswired actuator has direction -1.

    Args:
        direction: per joint, +1 (healthy) or -1 (reversed), as an array or ``{joint: -1}``
            (joints not named stay +1). Any non-zero gain is accepted for a general ``B``.
    """

    stage = Stage.WIRING
    is_fault = True
    constant_while_active = True

    def __init__(self, direction: object, start: float = 0.0, end: float = math.inf) -> None:
        super().__init__(start, end)
        self.direction = direction

    def _bind(self, robot) -> None:
        direction = per_joint(robot, "Wiring.direction", self.direction, 1.0)
        if not np.all(direction != 0) or not np.all(np.isfinite(direction)):
            raise InvalidParameterError(f"Wiring.direction: expected non-zero finite gains (+1 or -1), "
                                        f"received {direction.tolist()}")
        self.direction = direction

    def apply(self, t, q, v, tau):
        return self.direction * tau
