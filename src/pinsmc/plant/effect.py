"""The base of every plant effect: one method on the torque path and an activation window.

The plant applies its effects in a fixed order, by stage (see :class:`Stage`), whatever the order in
which they were given:

    tau_cmd --dead zone--> --saturation--> sat(tau) --wiring B--> B sat(tau) --loss of effectiveness Phi-->
    --stuck actuators--> --bias f(t)--> tau_applied          (what the actuators deliver)
    tau_joint = tau_applied - friction(q') + disturbance(t)  (what the rigid body feels)

This is paper 000's ``tau_act = Phi(t) sat(tau) + f(t)`` (docs/plant.md) with paper 001's ``B u`` and
``F(q') + d(t)``; B, Phi and sat are diagonal, so their relative order only matters for asymmetric limits.
Effects of the same stage act in the order given.
"""

from __future__ import annotations

import copy
import math
from abc import ABC, abstractmethod
from collections.abc import Mapping
from enum import IntEnum
from typing import TYPE_CHECKING, Self

import numpy as np

from pinsmc.errors import InvalidParameterError, ShapeError, echo

if TYPE_CHECKING:
    from pinsmc.model import RobotModel


class Stage(IntEnum):
    """Where an effect sits on the torque path (lower acts first)."""

    DEAD_ZONE = 5
    SATURATION = 10
    WIRING = 20
    EFFECTIVENESS = 30
    STUCK = 40
    BIAS = 50
    FRICTION = 60
    DISTURBANCE = 70

    @property
    def on_actuator(self) -> bool:
        """True for stages that shape the actuator output (before friction and disturbance)."""
        return self < Stage.FRICTION


class Effect(ABC):
    """One effect on the torque path, active for ``start <= t < end`` [s].

    A subclass sets ``stage``, resolves its per-joint parameters in :meth:`_bind` and writes
    :meth:`apply`; the plant calls ``apply`` only while the effect is active.
    """

    stage: Stage
    is_fault: bool = False
    """True for the kinds of effect that can be actuator faults (loss of effectiveness, bias, stuck actuator,
    wrong wiring): their onsets are marked in figures and playbacks (see :meth:`describes_fault`)."""
    fault_name: str = ""
    """The fault in words, for figures and playbacks (e.g. ``"loss of effectiveness"``)."""
    constant_while_active: bool = False
    """True when ``apply`` depends on neither time nor state inside the window (only on ``tau``): the
    plant may then apply it once per held sample instead of at every integrator stage."""

    def __init__(self, start: float = 0.0, end: float = math.inf) -> None:
        if not (math.isfinite(start) and start >= 0.0):
            raise InvalidParameterError(f"{type(self).__name__}.start: expected a finite time >= 0 [s], "
                                        f"received {start!r}")
        if not end > start:
            raise InvalidParameterError(f"{type(self).__name__}.end: expected a time after start={start} "
                                        f"[s], received {end!r}")
        self.start = float(start)
        self.end = float(end)

    def bind(self, robot: RobotModel) -> Self:
        """A copy with its parameters checked and resolved for ``robot`` (shapes ``(nv,)``)."""
        bound = copy.copy(self)
        bound._bind(robot)
        return bound

    def _bind(self, robot: RobotModel) -> None:  # noqa: B027 - an optional hook
        """Resolve defaults and per-joint parameters against ``robot``; override when needed."""

    def active(self, t: float) -> bool:
        """Whether the effect acts at time ``t`` [s]."""
        return self.start <= t < self.end

    @abstractmethod
    def apply(self, t: float, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Return the torque after this effect [N m]; must not modify ``tau`` in place."""

    @classmethod
    def describes_fault(cls, description: Mapping[str, object]) -> bool:
        """Whether the effect described by ``description`` (:meth:`describe`) is a fault (default: ``is_fault``)."""
        return cls.is_fault

    def describe(self) -> dict[str, object]:
        """A JSON-friendly description (type, window and parameters)."""
        params = {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in vars(self).items()
                  if not k.startswith("_") and not callable(v)}
        return {"type": type(self).__name__, **params}


def per_joint(robot: RobotModel, name: str, value: object, default: float, infinite: bool = False) -> np.ndarray:
    """Resolve a per-joint parameter: a scalar, an ``(nv,)`` array, or ``{joint name: value}``.

    NaN is refused, and so is an infinite value unless ``infinite`` (a limit that does not clip).
    """
    if isinstance(value, Mapping):
        array = np.full(robot.nv, float(default))
        for joint, item in value.items():
            array[robot.joint_index(joint)] = float(item)
    else:
        array = np.array(value, dtype=float)
        if array.ndim == 0:
            array = np.full(robot.nv, float(array))
        if array.shape != (robot.nv,):
            raise ShapeError(f"{name}: expected a scalar, shape ({robot.nv},) or {{joint: value}} for robot "
                             f"{robot.name!r}, received shape {array.shape}")
    if np.any(np.isnan(array)) or (not infinite and not np.all(np.isfinite(array))):
        raise InvalidParameterError(f"{name}: expected {'numbers' if infinite else 'finite numbers'}, received "
                                    f"{echo(value)}")
    return array


def positive_per_joint(robot: RobotModel, name: str, value: object, what: str, default: float = math.nan,
                       infinite: bool = False) -> np.ndarray:
    """:func:`per_joint`, every joint's value positive (``what``: the values in words, with their unit)."""
    array = per_joint(robot, name, value, default, infinite)
    if not np.all(array > 0):
        raise InvalidParameterError(f"{name}: expected positive {what} for every joint, received {echo(value)}")
    return array
