"""Control direction: actuator wiring ``B = diag(+-1)`` (paper 001's unknown control direction)."""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from pinsmc.errors import InvalidParameterError, echo
from pinsmc.plant.effect import Effect, Stage, per_joint


class Wiring(Effect):
    """``tau -> B tau`` with ``B = diag(signs)``; a miswired actuator has sign -1.

    Args:
        signs: per joint, +1 (healthy) or -1 (reversed), as an array or ``{joint: -1}``
            (joints not named stay +1). Any non-zero gain is accepted for a general ``B``.
    """

    stage = Stage.WIRING
    is_fault = True
    fault_name = "reversed wiring"
    constant_while_active = True

    def __init__(self, signs: object, start: float = 0.0, end: float = math.inf) -> None:
        super().__init__(start, end)
        self.signs = signs

    def _bind(self, robot) -> None:
        signs = per_joint(robot, "Wiring.signs", self.signs, 1.0)
        if not np.all(signs != 0) or not np.all(np.isfinite(signs)):
            raise InvalidParameterError(f"Wiring.signs: expected non-zero finite gains (+1 or -1), "
                                        f"received {echo(signs)}")
        self.signs = signs

    @classmethod
    def describes_fault(cls, description: Mapping[str, object]) -> bool:
        """A wiring is a fault unless every gain is +1 (``B = I`` is the healthy wiring)."""
        gains = description.get("signs", description.get("direction"))
        return gains is None or not _all_plus_one(gains)

    def apply(self, t, q, v, tau):
        return self.signs * tau


def _all_plus_one(gains: object) -> bool:
    values = list(gains.values()) if isinstance(gains, Mapping) else np.atleast_1d(np.asarray(gains, float)).tolist()
    return all(float(g) == 1.0 for g in values)
