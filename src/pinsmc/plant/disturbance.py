"""External joint-torque disturbance d(t)."""

from __future__ import annotations

import math

from pinsmc.plant.effect import Effect, Stage
from pinsmc.signals import as_signal


class Disturbance(Effect):
    """``tau_joint -> tau_joint + d(t)`` [N m]: an external torque helping (+) the actuators.

    Args:
        torque: a constant, a :class:`pinsmc.signals.Sine` (e.g. paper 000's optional
            ``Sine(amplitude=0.5, frequency=2, phase=[0, pi/2])`` = ``[0.5 sin 2t, 0.5 cos 2t]``) or a function
            ``t -> (nv,)`` array. Paper 001 writes ``+ d`` on the left-hand side: pass ``-d`` for its sign.
    """

    stage = Stage.DISTURBANCE

    def __init__(self, torque: object, start: float = 0.0, end: float = math.inf) -> None:
        super().__init__(start, end)
        self.torque = torque

    def _bind(self, robot) -> None:
        self.torque = as_signal(self.torque, robot.nv, "Disturbance.torque")

    def apply(self, t, q, v, tau):
        return tau + self.torque(t)
