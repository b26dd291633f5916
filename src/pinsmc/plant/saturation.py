"""Torque saturation: each actuator clips its command to +-limit."""

from __future__ import annotations

import math

import numpy as np

from pinsmc.errors import InvalidParameterError, echo
from pinsmc.plant.effect import Effect, Stage, per_joint


class Saturation(Effect):
    """``sat(tau)_i = clip(tau_i, -limit_i, limit_i)``.

    Args:
        limit: per-joint limit [N m] (scalar, array or ``{joint: value}``); default: the URDF effort
            limits of the plant's robot (joints without one are not clipped).
    """

    stage = Stage.SATURATION
    constant_while_active = True

    def __init__(self, limit: object = None, start: float = 0.0, end: float = math.inf) -> None:
        super().__init__(start, end)
        self.limit = limit

    def _bind(self, robot) -> None:
        limit = robot.effort_limit if self.limit is None else per_joint(robot, "Saturation.limit",
                                                                         self.limit, math.inf, infinite=True)
        if not np.all(limit > 0):
            raise InvalidParameterError(f"Saturation.limit: expected positive limits [N m], "
                                        f"received {echo(limit)}")
        self.limit = limit
        self._lower = -limit

    def apply(self, t, q, v, tau):
        return np.minimum(np.maximum(tau, self._lower), self.limit)  # np.clip costs 3x more on (nv,)
