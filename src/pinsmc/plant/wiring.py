"""Control direction: actuator wiring ``B = diag(+-1)`` (paper 001's unknown control direction)."""

from __future__ import annotations

import math
from collections.abc import Mapping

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
    fault_name = "reversed wiring"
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

    @property
    def healthy(self) -> bool:
        """True when every gain is +1 (``B = I``): the wiring is then no fault."""
        return _all_plus_one(self.direction)

    @classmethod
    def describes_fault(cls, description: Mapping[str, object]) -> bool:
        """A wiring is a fault unless every gain is +1 (``B = I`` is the healthy wiring)."""
        gains = description.get("signs", description.get("direction"))
        return gains is None or not _all_plus_one(gains)

    def apply(self, t, q, v, tau):
        return self.direction * tau


def _all_plus_one(gains: object) -> bool:
    values = list(gains.values()) if isinstance(gains, Mapping) else np.atleast_1d(np.asarray(gains, float)).tolist()
    return all(float(g) == 1.0 for g in values)
