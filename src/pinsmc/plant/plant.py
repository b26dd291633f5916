"""Plant: the true robot and the effects on its torque path; gives the joint acceleration."""

from __future__ import annotations

import bisect
import math
from collections.abc import Callable, Sequence
from typing import NamedTuple

import numpy as np

from pinsmc.errors import InvalidParameterError
from pinsmc.model import RobotModel
from pinsmc.model.mimic import aba_function
from pinsmc.plant.actuation import Actuation
from pinsmc.plant.effect import Effect
from pinsmc.plant.saturation import Saturation


class HeldCommand(NamedTuple):
    """A command under zero-order hold: the plant's ``(t, q, v) -> q''`` and the actuator output at the start."""

    acceleration: Callable[[float, np.ndarray, np.ndarray], np.ndarray]
    tau_applied: np.ndarray


class Plant:
    """The "true" system a controller drives: a RobotModel plus effects (friction, faults, wiring, ...).

    Effects act in the order of their stage (see :mod:`pinsmc.plant.effect`), then the rigid body
    responds: ``M(q) q'' + C(q, q') q' + G(q) = tau_joint``.

    Args:
        robot: the true model (typically ``nominal.perturbed(...)``).
        effects: the effects; each is checked and resolved for ``robot`` here.
        actuation: the actuation chain in front of the effects (computation delay, rate limit, first-order
            lag; :mod:`pinsmc.plant.actuation`); default: the ideal actuator.
    """

    def __init__(self, robot: RobotModel, effects: Sequence[Effect] = (), actuation: Actuation | None = None) -> None:
        if not isinstance(robot, RobotModel):
            raise InvalidParameterError(f"robot: expected a RobotModel, received {type(robot).__name__}")
        for effect in effects:
            if not isinstance(effect, Effect):
                raise InvalidParameterError(f"effects: expected Effect objects, received "
                                            f"{type(effect).__name__}")
        if actuation is not None and not isinstance(actuation, Actuation):
            raise InvalidParameterError(f"actuation: expected an Actuation, received {type(actuation).__name__}")
        self.actuation: Actuation = (actuation or Actuation()).bind(robot)
        """The actuation chain, resolved for ``robot``."""
        ordered = sorted((e.bind(robot) for e in effects), key=lambda e: e.stage)  # stable within a stage
        self.robot = robot
        self.effects: tuple[Effect, ...] = tuple(ordered)
        self._actuator = tuple(e for e in ordered if e.stage.on_actuator)
        self._environment = tuple(e for e in ordered if not e.stage.on_actuator)
        self._model = robot.pin_model
        self._data = self._model.createData()
        self._aba = aba_function(self._model)  # pin.aba, or a CRBA solve for a model with mimic joints
        limits: list[np.ndarray] = [np.asarray(e.limit, float) for e in ordered if isinstance(e, Saturation)]
        self.saturation_limit: np.ndarray = np.min(limits, axis=0) if limits else np.full(robot.nv, np.inf)
        """The tightest saturation limit of the plant's Saturation effects, ``inf`` if none [N m]."""

    @property
    def nq(self) -> int:
        """Configuration size of the true robot."""
        return self.robot.nq

    @property
    def nv(self) -> int:
        """Degrees of freedom of the true robot."""
        return self.robot.nv

    def actuator_torque(self, t: float, q: np.ndarray, v: np.ndarray, tau_cmd: np.ndarray) -> np.ndarray:
        """What the actuators deliver for the command ``tau_cmd`` [N m] at time ``t`` [s]."""
        return _apply(self._actuator, t, q, v, tau_cmd)

    def joint_torque(self, t: float, q: np.ndarray, v: np.ndarray, tau_applied: np.ndarray) -> np.ndarray:
        """Total joint torque: the actuator output with friction and disturbances added [N m]."""
        return _apply(self._environment, t, q, v, tau_applied)

    def torques(self, t: float, q: np.ndarray, v: np.ndarray, tau_cmd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The actuator output and the total joint torque [N m] for ``tau_cmd``, in one pass over the effects."""
        applied = _apply(self._actuator, t, q, v, tau_cmd)
        return applied, _apply(self._environment, t, q, v, applied)

    def response(self, q: np.ndarray, v: np.ndarray, tau_joint: np.ndarray) -> np.ndarray:
        """Joint acceleration ``q''`` [rad/s^2] of the rigid body under the total joint torque ``tau_joint``."""
        return self._aba(self._model, self._data, q, v, tau_joint)

    def acceleration(self, t: float, q: np.ndarray, v: np.ndarray, tau_cmd: np.ndarray) -> np.ndarray:
        """Joint acceleration ``q''`` [rad/s^2] under the command ``tau_cmd`` [N m]."""
        return self._aba(self._model, self._data, q, v, _apply(self.effects, t, q, v, tau_cmd))

    @property
    def has_environment_effects(self) -> bool:
        """True when friction or a disturbance acts (the joint torque differs from the actuator output)."""
        return bool(self._environment)

    def hold(self, t0: float, t1: float, q: np.ndarray, v: np.ndarray, tau_cmd: np.ndarray) -> HeldCommand:
        """The plant under a command held constant over ``[t0, t1)`` (zero-order hold), from state ``(q, v)``.

        The leading actuator effects that are constant while active and do not switch inside the interval
        (saturation, wiring, loss of effectiveness, stuck actuators) are applied once here instead of at
        every integrator stage; the acceleration is the same as :meth:`acceleration` with ``tau_cmd``, and
        ``tau_applied`` the actuator output at ``t0``.
        """
        tau: np.ndarray = tau_cmd
        rest: tuple[Effect, ...] = ()
        for i, effect in enumerate(self.effects):
            switches = t0 < effect.start < t1 or t0 < effect.end < t1
            if not (effect.constant_while_active and effect.stage.on_actuator) or switches:
                rest = self.effects[i:]
                break
            if effect.start <= t0 < effect.end:
                tau = effect.apply(t0, q, v, tau)
        model, data, aba = self._model, self._data, self._aba
        if not rest:
            return HeldCommand(lambda t, q_, v_: aba(model, data, q_, v_, tau), tau)
        applied = _apply([e for e in rest if e.stage.on_actuator], t0, q, v, tau)
        return HeldCommand(lambda t, q_, v_: aba(model, data, q_, v_, _apply(rest, t, q_, v_, tau)), applied)

    def hold_schedule(self) -> HoldSchedule:
        """:meth:`hold` for one run over increasing intervals, each chain of effects sorted out once."""
        return HoldSchedule(self)

    def energy(self, q: np.ndarray, v: np.ndarray) -> float:
        """Mechanical energy (kinetic + potential) of the true robot [J]."""
        return self.robot.kinetic_energy(q, v) + self.robot.potential_energy(q)

    def describe(self) -> list[dict[str, object]]:
        """The effects, JSON-friendly, in the order they act."""
        return [e.describe() for e in self.effects]

    def __repr__(self) -> str:
        return f"Plant({self.robot.name!r}, effects=[{', '.join(type(e).__name__ for e in self.effects)}])"


def _apply(effects: Sequence[Effect], t: float, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """``tau`` after each effect of ``effects`` active at ``t``, in order."""
    for effect in effects:
        if effect.start <= t < effect.end:
            tau = effect.apply(t, q, v, tau)
    return tau


class HoldSchedule:
    """:meth:`Plant.hold` for one run: the effect chain is sorted out once per activation interval.

    The effects switch only at their ``start`` and ``end``, known before the run. Between two switch times
    the chain of a held sample is always the same: the constant leading actuator effects active at ``t0``,
    applied once, then the others active there, applied at every stage with no window test. That chain is kept
    until the next switch time comes within one interval of ``t1``; samples that close to a switch use
    :meth:`Plant.hold` itself (each stage tests each window), so the numbers are the same to the last bit.
    Call :meth:`hold` with increasing, equally long intervals (a simulation's samples).
    """

    def __init__(self, plant: Plant) -> None:
        self._plant = plant
        self._rigid = plant._model, plant._data, plant._aba  # Plant.response's arguments, looked up once
        self._switches = sorted({b for e in plant.effects for b in (e.start, e.end) if math.isfinite(b)})
        self._from, self._until = math.inf, -math.inf  # [from, until): where the kept chain holds
        self._once: tuple[Effect, ...] = ()
        self._stages: tuple[Effect, ...] = ()
        self._actuator_stages: tuple[Effect, ...] = ()

    def hold(self, t0: float, t1: float, q: np.ndarray, v: np.ndarray, tau_cmd: np.ndarray) -> HeldCommand:
        """As :meth:`Plant.hold` over ``[t0, t1)``."""
        if not (self._from <= t0 and t1 + (t1 - t0) < self._until) and not self._keep_chain(t0, t1):
            return self._plant.hold(t0, t1, q, v, tau_cmd)
        tau: np.ndarray = tau_cmd
        for effect in self._once:
            tau = effect.apply(t0, q, v, tau)
        model, data, aba = self._rigid
        stages = self._stages
        if not stages:
            return HeldCommand(lambda t, q_, v_: aba(model, data, q_, v_, tau), tau)
        applied = tau
        for effect in self._actuator_stages:
            applied = effect.apply(t0, q, v, applied)
        return HeldCommand(lambda t, q_, v_: aba(model, data, q_, v_, _apply_all(stages, t, q_, v_, tau)), applied)

    def _keep_chain(self, t0: float, t1: float) -> bool:
        """Sort out the chain from ``t0`` when no switch time lies in ``(t0, t1 + (t1 - t0)]``; False otherwise."""
        following = self._switches[bisect.bisect_right(self._switches, t0):]
        until = following[0] if following else math.inf
        if until <= t1 + (t1 - t0):
            return False
        active = [e for e in self._plant.effects if e.start <= t0 < e.end]
        lead = next((i for i, e in enumerate(active) if not (e.constant_while_active and e.stage.on_actuator)),
                    len(active))
        self._once, self._stages = tuple(active[:lead]), tuple(active[lead:])
        self._actuator_stages = tuple(e for e in self._stages if e.stage.on_actuator)
        self._from, self._until = t0, until
        return True


def _apply_all(effects: Sequence[Effect], t: float, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """``tau`` after every effect of ``effects`` (all known to be active at ``t``), in order."""
    for effect in effects:
        tau = effect.apply(t, q, v, tau)
    return tau
