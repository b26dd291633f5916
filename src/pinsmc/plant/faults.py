"""Actuator faults, each from its onset time ``start`` [s]: loss of effectiveness, bias, stuck actuator."""

from __future__ import annotations

import math

import numpy as np

from pinsmc.errors import InvalidParameterError, echo
from pinsmc.plant.effect import Effect, Stage, per_joint
from pinsmc.signals import as_signal


class LossOfEffectiveness(Effect):
    """Multiplicative fault ``tau -> Phi tau``, ``Phi = diag(effectiveness)``, ``0 <= phi_i <= 1``.

    Args:
        effectiveness: remaining fraction per joint (0.7 is a 30 % loss), array or ``{joint: phi}``
            (joints not named keep 1).
        start: onset time [s].
    """

    stage = Stage.EFFECTIVENESS
    is_fault = True
    fault_name = "loss of effectiveness"
    constant_while_active = True

    def __init__(self, effectiveness: object, start: float = 0.0, end: float = math.inf) -> None:
        super().__init__(start, end)
        self.effectiveness = effectiveness

    def _bind(self, robot) -> None:
        phi = per_joint(robot, "LossOfEffectiveness.effectiveness", self.effectiveness, 1.0)
        if not np.all((phi >= 0.0) & (phi <= 1.0)):
            raise InvalidParameterError(f"LossOfEffectiveness.effectiveness: expected values in [0, 1], "
                                        f"received {echo(phi)}")
        self.effectiveness = phi

    def apply(self, t, q, v, tau):
        return self.effectiveness * tau


class BiasFault(Effect):
    """Additive fault ``tau -> tau + f(t)`` [N m].

    Args:
        bias: a constant (scalar or per joint), a :class:`pinsmc.signals.Sine` (paper 000:
            ``Sine(offset=[2, 1], amplitude=1, frequency=1, phase=[0, pi/2])`` is ``[2 + sin t, 1 + cos t]``)
            or a function ``t -> (nv,)`` array.
        start: onset time [s].
    """

    stage = Stage.BIAS
    is_fault = True
    fault_name = "bias fault"

    def __init__(self, bias: object, start: float = 0.0, end: float = math.inf) -> None:
        super().__init__(start, end)
        self.bias = bias

    def _bind(self, robot) -> None:
        self.bias = as_signal(self.bias, robot.nv, "BiasFault.bias")

    def apply(self, t, q, v, tau):
        return tau + self.bias(t)


class StuckActuator(Effect):
    """Lock-in-place fault: actuator ``joint`` delivers the constant ``value`` [N m] whatever it is told.

    Args:
        joint: joint name or velocity index.
        value: torque the stuck actuator delivers [N m] (0 models a dead actuator).
        start: onset time [s].
    """

    stage = Stage.STUCK
    is_fault = True
    fault_name = "stuck actuator"
    constant_while_active = True

    def __init__(self, joint: str | int, value: float = 0.0, start: float = 0.0,
                 end: float = math.inf) -> None:
        super().__init__(start, end)
        if not math.isfinite(value):
            raise InvalidParameterError(f"StuckActuator.value: expected a finite torque [N m], "
                                        f"received {value!r}")
        self.joint = joint
        self.value = float(value)

    def _bind(self, robot) -> None:
        if isinstance(self.joint, str):
            self._index = robot.joint_index(self.joint)
        elif 0 <= int(self.joint) < robot.nv:
            self._index = int(self.joint)
        else:
            raise InvalidParameterError(f"StuckActuator.joint: expected a joint name or an index in "
                                        f"[0, {robot.nv}), received {echo(self.joint)}")

    def apply(self, t, q, v, tau):
        out = tau.copy()
        out[self._index] = self.value
        return out
