"""Actuator dead zone: commands inside a band give no torque."""

from __future__ import annotations

import math

import numpy as np

from pinsmc.errors import InvalidParameterError, echo
from pinsmc.plant.effect import Effect, Stage, per_joint


class DeadZone(Effect):
    """``dz(tau)_i = sign(tau_i) max(|tau_i| - band_i, 0)`` [N m]: no torque for ``|tau_i| <= band_i``.

    The continuous (offset) dead zone of a drive with static friction or a driver threshold: outside the band
    the output is the command less the band. It acts first on the torque path, before saturation.

    Args:
        band: half-width per joint [N m] (scalar, array or ``{joint: value}``; joints not named: 0).
    """

    stage = Stage.DEAD_ZONE
    constant_while_active = True

    def __init__(self, band: object, start: float = 0.0, end: float = math.inf) -> None:
        super().__init__(start, end)
        self.band = band

    def _bind(self, robot) -> None:
        band = per_joint(robot, "DeadZone.band", self.band, 0.0)
        if not np.all(band >= 0):
            raise InvalidParameterError(f"DeadZone.band: expected half-widths >= 0 [N m], received {echo(band)}")
        self.band = band

    def apply(self, t, q, v, tau):
        return np.sign(tau) * np.maximum(np.abs(tau) - self.band, 0.0)
