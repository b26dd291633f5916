"""Open-loop torque: a constant or a function of time, for passive and identification runs."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from pinsmc.controllers.base import DEFAULT_PERIOD, NO_SIGNALS, ControlInput, Controller, ControlOutput
from pinsmc.controllers.registry import register
from pinsmc.model import RobotModel
from pinsmc.signals import as_signal


@register
class OpenLoop(Controller):
    """``tau = u(t)``, ignoring the state: zero by default (the unforced robot).

    Args:
        robot: the nominal model (only its size is used).
        period: the control period [s] the law runs at.
        torque: a constant [N m] (scalar or ``(nv,)``), a :class:`pinsmc.signals.Sine`, or ``t -> (nv,)``.
    """

    name = "open_loop"

    def __init__(self, robot: RobotModel, *, period: float = DEFAULT_PERIOD, torque: object = 0.0) -> None:
        super().__init__(robot, period=period)
        self.torque: Callable[[float], np.ndarray] = as_signal(torque, robot.nv, "torque")
        self._empty = np.zeros(0)

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        return ControlOutput(np.array(self.torque(x.t), dtype=float), self._empty, NO_SIGNALS)

    def parameters(self) -> dict[str, object]:
        return {"period": self.period, "torque": repr(self.torque)}
