"""Computed torque (inverse dynamics + PD) on the nominal model."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from pinsmc.controllers.base import DEFAULT_PERIOD, NO_SIGNALS, ControlInput, Controller, ControlOutput
from pinsmc.controllers.registry import register
from pinsmc.errors import check_vector
from pinsmc.model import RobotModel


@register
class ComputedTorque(Controller):
    """``tau = M0(q) (q_d'' - kd e' - kp e) + C0(q, q') q' + G0(q)``, ``e = q (-) q_d``.

    M0, C0, G0 are the nominal model's (one RNEA call). With a perfect model the error obeys
    ``e'' + kd e' + kp e = 0``: critically damped for ``kd = 2 sqrt(kp)``.

    Args:
        robot: the nominal model.
        period: the control period [s] the law runs at.
        kp: proportional gain per joint, scalar or ``(nv,)``, positive [1/s^2].
        kd: derivative gain per joint, scalar or ``(nv,)``, positive [1/s].
    """

    name = "computed_torque"

    def __init__(self, robot: RobotModel, *, period: float = DEFAULT_PERIOD, kp: object = 100.0,
                 kd: object = 20.0) -> None:
        super().__init__(robot, period=period)
        self.kp = check_vector("kp", kp, robot.nv, positive=True)
        self.kd = check_vector("kd", kd, robot.nv, positive=True)
        self._empty = np.zeros(0)

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        e, de = (x.q - x.q_ref, x.v - x.v_ref) if self._euclidean else self.tracking_error(x)
        a = x.a_ref - self.kd * de - self.kp * e
        tau = pin.rnea(self._model, self._data, x.q, x.v, a)
        return ControlOutput(tau, self._empty, NO_SIGNALS)  # the error is logged by the simulator
