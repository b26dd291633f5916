"""Joint friction: viscous plus Coulomb, with an optional smooth Coulomb term."""

from __future__ import annotations

import math

import numpy as np

from pinsmc.errors import InvalidParameterError, echo
from pinsmc.plant.effect import Effect, Stage, per_joint


class Friction(Effect):
    """``tau_joint -> tau_joint - (Fv q' + Fc sign(q'))`` (paper 001's ``F(q')``).

    Args:
        viscous: ``Fv`` per joint [N m s/rad]; default: the robot's friction defaults (side file or URDF
            ``<dynamics damping>``).
        coulomb: ``Fc`` per joint [N m]; default: the robot's defaults (side file or URDF ``friction``).
        velocity_scale: [rad/s] of the smooth form ``Fc tanh(q'/velocity_scale)``; 0 (default) uses
            ``sign(q')`` exactly.
    """

    stage = Stage.FRICTION

    def __init__(self, viscous: object = None, coulomb: object = None, velocity_scale: float = 0.0,
                 start: float = 0.0, end: float = math.inf) -> None:
        super().__init__(start, end)
        if not (math.isfinite(velocity_scale) and velocity_scale >= 0.0):
            raise InvalidParameterError(f"Friction.velocity_scale: expected a velocity >= 0 [rad/s], "
                                        f"received {velocity_scale!r}")
        self.viscous = viscous
        self.coulomb = coulomb
        self.velocity_scale = float(velocity_scale)

    def _bind(self, robot) -> None:
        self.viscous = robot.friction.viscous.copy() if self.viscous is None else \
            per_joint(robot, "Friction.viscous", self.viscous, 0.0)
        self.coulomb = robot.friction.coulomb.copy() if self.coulomb is None else \
            per_joint(robot, "Friction.coulomb", self.coulomb, 0.0)
        for name, value in (("viscous", self.viscous), ("coulomb", self.coulomb)):
            if not np.all(value >= 0):
                raise InvalidParameterError(f"Friction.{name}: expected non-negative coefficients, "
                                            f"received {echo(value)}")

    def torque(self, v: np.ndarray) -> np.ndarray:
        """The friction torque ``F(q')`` [N m] at joint velocity ``v`` [rad/s]."""
        if self.velocity_scale > 0.0:
            return self.viscous * v + self.coulomb * np.tanh(v / self.velocity_scale)
        return self.viscous * v + self.coulomb * np.sign(v)

    def apply(self, t, q, v, tau):
        return tau - self.torque(v)
