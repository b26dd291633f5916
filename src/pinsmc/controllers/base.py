"""The controller contract: explicit internal state, an output and the state's derivative.

A controller is a dynamic system in the manner of python-control's I/O systems::

    tau = h(t, x, z)        z' = f(t, x, z)        (x: time, state and reference, a ControlInput)

so the simulator can either integrate ``z`` with the plant inside every integrator stage (continuous
mode) or advance it once per sample (sampled mode, :meth:`Controller.update`, forward Euler by default;
a controller with a genuinely discrete law overrides it). A law with discrete transitions (a direction
switch, an estimator's update) is a hybrid system, flow plus jump: :meth:`Controller.jump` maps the state
at an instant, and both modes apply it before the law is evaluated there (docs/unknown_direction.md,
"The hybrid formulation"). The controller works on its own nominal :class:`~pinsmc.model.RobotModel`
only; it never sees the plant.

A controller is complete when built: its gains, its control period and its state layout are fixed by its
constructor, and nothing that runs it changes them.
"""

from __future__ import annotations

import inspect
import warnings
from abc import ABC, abstractmethod
from collections.abc import Mapping
from typing import Any, ClassVar, NamedTuple

import numpy as np
import pinocchio as pin

from pinsmc.controllers.state import EMPTY, StateLayout
from pinsmc.errors import GainWarning, InvalidParameterError, check_positive
from pinsmc.model import RobotModel
from pinsmc.model.mimic import minverse_function

DEFAULT_PERIOD = 1e-3
"""The library's default control period [s] (1 kHz): of ``make``, ``design``, scenario files and the CLI."""


class ControlInput(NamedTuple):
    """What a controller measures at time ``t`` [s]: the state and the reference.

    ``q`` and ``q_ref`` are configurations (shape ``(nq,)``); ``v``, ``v_ref`` [rad/s] and ``a_ref``
    [rad/s^2] have shape ``(nv,)``.
    """

    t: float
    q: np.ndarray
    v: np.ndarray
    q_ref: np.ndarray
    v_ref: np.ndarray
    a_ref: np.ndarray


class ControlOutput(NamedTuple):
    """The commanded torque [N m], the derivative of the internal state, and the logged signals."""

    tau: np.ndarray
    state_derivative: np.ndarray
    signals: Mapping[str, np.ndarray]


NO_SIGNALS: Mapping[str, np.ndarray] = {}


class Controller(ABC):
    """Base of every controller; a subclass writes its control law in :meth:`compute`.

    Subclasses set ``name`` (the registry name), call ``super().__init__(robot, period=period)``, fix their
    gains in ``__init__`` and set ``self.layout`` (a :class:`~pinsmc.controllers.state.StateLayout`) when
    they have internal state, with initial values from :meth:`initial_state`. They may override
    :meth:`update` for a discrete-time adaptation law (then set ``continuous = False`` if it has no
    continuous form), :meth:`jump` for discrete transitions of the state, and :meth:`gain_warnings` for the
    sampled-data bounds their gains must keep.

    :meth:`parameters` returns the value of every constructor parameter, so
    ``make(name, robot, **controller.parameters())`` rebuilds the controller.
    """

    name: ClassVar[str] = ""
    continuous: ClassVar[bool] = True
    designed: ClassVar[bool] = False
    """True for a law whose gains are designed from the robot and the control period (``design``)."""
    ADAPTIVE_STATES: ClassVar[tuple[str, ...]] = ()
    """Names of the internal states that are adaptive estimates (checked for wind-up after a run)."""
    layout: StateLayout = EMPTY

    def __init__(self, robot: RobotModel, *, period: float = DEFAULT_PERIOD) -> None:
        if not isinstance(robot, RobotModel):
            raise InvalidParameterError(f"robot: expected a RobotModel (the nominal model), "
                                        f"received {type(robot).__name__}")
        self.robot = robot
        self.nv = robot.nv
        self.period = check_positive("period", period)
        self._model = robot.pin_model
        self._data = self._model.createData()  # our own: never shared with the robot or a plant
        self._minverse = minverse_function(self._model)  # pin.computeMinverse, or via CRBA with mimic joints
        self._euclidean = not robot.has_continuous_joints
        self._state: np.ndarray | None = None

    @property
    def state(self) -> np.ndarray:
        """The internal state used by the stateful :meth:`step` (initial until stepped)."""
        if self._state is None:
            self._state = self.initial_state()
        return self._state

    @state.setter
    def state(self, value: np.ndarray) -> None:
        self._state = np.array(value, dtype=float)

    # ---------------------------------------------------------------------------------- state
    def state_layout(self) -> dict[str, int]:
        """Names and sizes of the internal states, in the order they sit in the state vector."""
        return dict(self.layout.sizes)

    def logged_states(self) -> tuple[str, ...]:
        """The internal states the simulator logs as signals (default: all of :meth:`state_layout`).

        A controller leaves out bookkeeping that only its own update reads (e.g. least-squares sums).
        """
        return tuple(self.state_layout())

    def initial_state(self) -> np.ndarray:
        """The internal state at t = 0 (a fresh array)."""
        return np.zeros(sum(self.state_layout().values()))

    def reset(self) -> None:
        """Restore the internal state of the stateful :meth:`step` to its initial value."""
        self._state = None

    def split_state(self, z: np.ndarray) -> dict[str, np.ndarray]:
        """The state vector cut into its named parts (copies), for logging."""
        layout = self.layout if self.layout.sizes == self.state_layout() else StateLayout(**self.state_layout())
        return layout.split(z)

    # ---------------------------------------------------------------------------------- the law
    @abstractmethod
    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        """The torque and the state derivative at ``x`` with internal state ``z``.

        With ``log=True`` also return the signals worth logging (sliding variables, estimates, ...);
        otherwise return :data:`NO_SIGNALS`. Must not modify ``z``.
        """

    def update(self, x: ControlInput, z: np.ndarray, output: ControlOutput, dt: float) -> np.ndarray:
        """The internal state one sample of ``dt`` [s] later (sampled mode): forward Euler by default.

        The simulator applies :meth:`project_state` to the result; an override need not.
        """
        if z.size == 0:
            return z
        return z + dt * output.state_derivative

    def jump(self, x: ControlInput, z: np.ndarray, dt: float) -> np.ndarray:
        """The state right after the instant ``x``, applying any discrete transition: default, no jump.

        The jump map of a hybrid law (flow ``z' = f(t, x, z)`` from :meth:`compute`, jump ``z+ = g(x, z-)``,
        in the sense of Goebel, Sanfelice & Teel, *Hybrid Dynamical Systems*, 2012). Both simulation modes
        call it at every sample (sampled) or at the end of every integration step (continuous, i.e. at the
        start of the next), before :meth:`compute` is evaluated there; ``dt`` [s] is the time since the
        previous call (the control period or the step). Must not modify ``z``; return ``z`` itself when
        nothing jumps.
        """
        return z

    def project_state(self, z_next: np.ndarray, z: np.ndarray) -> np.ndarray:
        """The bounds of the internal state: ``z_next`` (one sample or integration step after ``z``) projected.

        Both simulation modes call it after every sample (sampled) or step (continuous), so adaptive
        estimates obey the same projections however the loop is run. The default keeps ``z_next``.
        """
        return z_next

    # ---------------------------------------------------------------------------------- the period
    def gain_warnings(self, period: float) -> list[str]:
        """The sampled-data bounds the gains break when the law runs every ``period`` [s]: one message each."""
        return []

    def check_period(self, period: float, *, sampled: bool = True) -> None:
        """Warn (:class:`pinsmc.errors.GainWarning`) about running every ``period`` [s]; change nothing.

        A designed law run in sampled mode at a period other than its own gets a warning, not an error: a
        study of the period's effect runs exactly that on purpose. Every gain bound broken at ``period``
        gets one warning more.
        """
        if self.designed and sampled and not np.isclose(period, self.period, rtol=1e-9, atol=0.0):
            warnings.warn(f"{self.name}: gains designed for period={self.period:g} s, run every {period:g} s "
                          f"(make({self.name!r}, robot, period={period:g}) designs them for that period)",
                          GainWarning, stacklevel=3)
        for message in self.gain_warnings(period):
            warnings.warn(message, GainWarning, stacklevel=3)

    def step(self, x: ControlInput, dt: float) -> np.ndarray:
        """Stateful use: jump at ``x``, the torque for ``x`` from that state, then advance it by ``dt`` [s]."""
        z = self.jump(x, self.state, dt)
        output = self.compute(x, z)
        self.state = self.project_state(self.update(x, z, output, dt), z)
        return output.tau

    # ---------------------------------------------------------------------------------- helpers
    def tracking_error(self, x: ControlInput) -> tuple[np.ndarray, np.ndarray]:
        """``e = q (-) q_d`` (on the manifold) and ``e' = q' - q_d'``, shape ``(nv,)`` each."""
        if self._euclidean:
            e = x.q - x.q_ref
        else:
            e = pin.difference(self._model, x.q_ref, x.q)
        return e, x.v - x.v_ref

    def parameters(self) -> dict[str, Any]:
        """Every constructor parameter's value in use (JSON-friendly): ``make(name, robot, **parameters())``."""
        names = [p for p in inspect.signature(type(self).__init__).parameters if p not in ("self", "robot")]
        values = {name: getattr(self, name) for name in names}
        return {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in values.items()}

    def __repr__(self) -> str:
        return f"{type(self).__name__}(robot={self.robot.name!r}, period={self.period:g})"


def clamp(x: np.ndarray, lower: float | np.ndarray, upper: float | np.ndarray,
          out: np.ndarray | None = None) -> np.ndarray:
    """The values of ``np.clip(x, lower, upper)`` (NaN stays NaN) at a third of its cost on ``(nv,)``."""
    if out is None:
        return np.minimum(np.maximum(x, lower), upper)
    return np.minimum(np.maximum(x, lower, out=out), upper, out=out)


def sat(x: np.ndarray) -> np.ndarray:
    """The unit saturation ``clip(x, -1, 1)`` of a boundary layer, element-wise."""
    return clamp(x, -1.0, 1.0)


