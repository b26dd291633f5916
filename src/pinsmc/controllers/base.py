"""The controller contract: explicit internal state, an output and the state's derivative.

A controller is a dynamic system in the manner of python-control's I/O systems::

    tau = h(t, x, z)        z' = f(t, x, z)        (x: time, state and reference, a ControlInput)

so the simulator can either integrate ``z`` with the plant inside every integrator stage (continuous
mode) or advance it once per sample (sampled mode, :meth:`Controller.update`, forward Euler by default;
a controller with a genuinely discrete law overrides it). The controller works on its own nominal
:class:`~pinsmc.model.RobotModel` only; it never sees the plant.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from typing import Any, ClassVar, NamedTuple

import numpy as np
import pinocchio as pin

from pinsmc.errors import InvalidParameterError
from pinsmc.model import RobotModel
from pinsmc.model.mimic import minverse_function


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

    Subclasses set ``name`` (the registry name), declare their internal states in :meth:`state_layout`
    (name -> size) with initial values in :meth:`initial_state`, and may override :meth:`update` for a
    discrete-time adaptation law (then set ``continuous = False`` if it has no continuous form).
    """

    name: ClassVar[str] = ""
    continuous: ClassVar[bool] = True

    def __init__(self, robot: RobotModel) -> None:
        if not isinstance(robot, RobotModel):
            raise InvalidParameterError(f"robot: expected a RobotModel (the nominal model), "
                                        f"received {type(robot).__name__}")
        self.robot = robot
        self.nv = robot.nv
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
        return {}

    def initial_state(self) -> np.ndarray:
        """The internal state at t = 0 (a fresh array)."""
        return np.zeros(sum(self.state_layout().values()))

    def reset(self) -> None:
        """Restore the internal state to its initial value."""
        self._state = None

    def split_state(self, z: np.ndarray) -> dict[str, np.ndarray]:
        """The state vector cut into its named parts (copies), for logging."""
        parts, start = {}, 0
        for key, size in self.state_layout().items():
            parts[key] = z[start:start + size].copy()
            start += size
        return parts

    # ---------------------------------------------------------------------------------- the law
    @abstractmethod
    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        """The torque and the state derivative at ``x`` with internal state ``z``.

        With ``log=True`` also return the signals worth logging (sliding variables, estimates, ...);
        otherwise return :data:`NO_SIGNALS`. Must not modify ``z``.
        """

    def update(self, x: ControlInput, z: np.ndarray, output: ControlOutput, dt: float) -> np.ndarray:
        """The internal state one sample of ``dt`` [s] later (sampled mode): forward Euler by default."""
        if z.size == 0:
            return z
        return z + dt * output.state_derivative

    def step(self, x: ControlInput, dt: float) -> np.ndarray:
        """Stateful use: the torque for ``x`` from ``self.state``, then advance the state by ``dt`` [s]."""
        output = self.compute(x, self.state)
        self.state = self.update(x, self.state, output, dt)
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
        """The controller's parameters, JSON-friendly (for logs and result metadata)."""
        return {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in vars(self).items()
                if not k.startswith("_") and k not in ("robot", "state", "nv")}

    def __repr__(self) -> str:
        return f"{type(self).__name__}(robot={self.robot.name!r})"
