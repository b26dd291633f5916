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
"""

from __future__ import annotations

import warnings
from abc import ABC, abstractmethod
from collections.abc import Mapping
from typing import Any, ClassVar, NamedTuple

import numpy as np
import pinocchio as pin

from pinsmc.errors import GainWarning, InvalidParameterError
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
    discrete-time adaptation law (then set ``continuous = False`` if it has no continuous form), and
    :meth:`jump` for discrete transitions of the state.
    """

    name: ClassVar[str] = ""
    continuous: ClassVar[bool] = True
    ADAPTIVE_STATES: ClassVar[tuple[str, ...]] = ()
    """Names of the internal states that are adaptive estimates (checked for wind-up after a run)."""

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

    def logged_states(self) -> tuple[str, ...]:
        """The internal states the simulator logs as signals (default: all of :meth:`state_layout`).

        A controller leaves out bookkeeping that only its own update reads (e.g. least-squares sums).
        """
        return tuple(self.state_layout())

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

    def prepare(self, dt: float) -> None:
        """Get ready to run with control period ``dt`` [s]: called by :func:`pinsmc.simulate` before a run.

        Controllers whose gains are designed from the period (see :mod:`pinsmc.tuning`) complete their
        design here, and controllers check their gains against the sampled-data bounds, warning with
        :class:`pinsmc.errors.GainWarning`. The default only checks.
        """
        self.warn_about_gains(dt)

    def fix_period(self, dt: float) -> None:
        """Get ready for period ``dt`` [s] now and keep it (``make(..., dt=...)``); the default is :meth:`prepare`."""
        self.prepare(dt)

    def warn_about_gains(self, dt: float) -> None:
        """One :class:`pinsmc.errors.GainWarning` per sampled-data bound the gains break at ``dt`` [s]."""
        from pinsmc.tuning import check_gains

        form = getattr(self, "form", "paper")  # a law with a single form is its paper's
        for message in check_gains(self.name, form, self.parameters(), self.robot, dt):
            warnings.warn(message, GainWarning, stacklevel=4)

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
        """The controller's parameters, JSON-friendly (for logs and result metadata)."""
        return {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in vars(self).items()
                if not k.startswith("_") and k not in ("robot", "state", "nv")}

    def __repr__(self) -> str:
        return f"{type(self).__name__}(robot={self.robot.name!r})"


FORMS = ("designed", "paper")
"""``"designed"``: the robot-independent acceleration-space law, gains from :mod:`pinsmc.tuning` (default);
``"paper"``: the paper's literal torque-level law with the paper's numbers (docs/design.md)."""


def clamp(x: np.ndarray, lower: float | np.ndarray, upper: float | np.ndarray,
          out: np.ndarray | None = None) -> np.ndarray:
    """The values of ``np.clip(x, lower, upper)`` (NaN stays NaN) at a third of its cost on ``(nv,)``."""
    if out is None:
        return np.minimum(np.maximum(x, lower), upper)
    return np.minimum(np.maximum(x, lower, out=out), upper, out=out)


def sat(x: np.ndarray) -> np.ndarray:
    """The unit saturation ``clip(x, -1, 1)`` of a boundary layer, element-wise."""
    return clamp(x, -1.0, 1.0)


class TwoForms(Controller):
    """Base of a law with a ``"paper"`` and a ``"designed"`` form (see :data:`FORMS`); not registered.

    A subclass lists the defaults of its paper form in ``PAPER_DEFAULTS`` and the parameters of its designed
    form in ``DESIGNED``, calls :meth:`setup_form` from ``__init__`` with the parameters the caller gave (the
    ones not ``None``), and implements :meth:`configure` (validate and store a complete parameter set).

    Designed parameters the caller leaves out come from :func:`pinsmc.tuning.design` for the control period:
    ``make(name, robot, dt=...)`` designs at once; otherwise the design waits for :meth:`prepare`, which
    :func:`pinsmc.simulate` calls with its control period (and designs again if a later run uses another
    period). Given parameters always win. :meth:`parameters` returns exactly the values in use, so
    ``make(name, robot, **controller.parameters())`` rebuilds the controller.
    """

    PAPER_DEFAULTS: ClassVar[dict[str, Any]] = {}
    DESIGNED: ClassVar[tuple[str, ...]] = ()

    def setup_form(self, form: str, given: Mapping[str, Any]) -> None:
        """Check ``given`` against ``form``; configure now (paper form, or all designed gains given)."""
        if form not in FORMS:
            raise InvalidParameterError(f"form: expected one of {list(FORMS)}, received {form!r}")
        self.form = form
        accepted = set(self.PAPER_DEFAULTS) if form == "paper" else set(self.DESIGNED)
        foreign = sorted(set(given) - accepted)
        if foreign:
            raise InvalidParameterError(f"{self.name}: parameter(s) {foreign} do not belong to form={form!r}; "
                                        f"it accepts {sorted(accepted)}")
        self._given = dict(given)
        self._params: dict[str, Any] | None = None
        self.designed_for: float | None = None
        self._period_fixed = False
        if form == "paper":
            self._apply({**self.PAPER_DEFAULTS, **given})
        elif accepted <= set(given):
            self._apply(dict(given))

    def _apply(self, params: dict[str, Any]) -> None:
        self.configure(params)
        self._params = params

    @abstractmethod
    def configure(self, params: dict[str, Any]) -> None:
        """Validate and store a complete parameter set of the current form."""

    @property
    def configured(self) -> bool:
        """True once every parameter is known (the designed form may wait for the control period)."""
        return self._params is not None

    def fix_period(self, dt: float) -> None:
        """Design the missing gains for period ``dt`` [s] now and keep them (``make(..., dt=...)``)."""
        self._period_fixed = False
        self.prepare(dt)
        self._period_fixed = True

    def prepare(self, dt: float) -> None:
        """Complete the design for period ``dt`` [s] if gains are missing; warn if the gains break a bound.

        After :meth:`fix_period` the design is kept, and a run at another period warns instead.
        """
        missing = self.form == "designed" and not set(self.DESIGNED) <= set(self._given)
        if missing and self.designed_for != dt and not self._period_fixed:
            from pinsmc.tuning import design

            self._apply({**design(self.name, self.robot, dt).params, **self._given})
            self.designed_for = dt
            self._state = None
        elif self.designed_for is not None and self.designed_for != dt:
            warnings.warn(f"{self.name}: gains designed for dt={self.designed_for} s, run at dt={dt} s "
                          "(give no dt to make() to design for the run's period)", GainWarning, stacklevel=3)
        self.warn_about_gains(dt)

    def require_configured(self) -> None:
        """Raise a clear error when the designed gains are still waiting for the control period."""
        if self._params is None:
            raise InvalidParameterError(
                f"{self.name}: the designed gains need the control period; give it with "
                f"make({self.name!r}, robot, dt=...), call prepare(dt), or run the controller through simulate()")

    def parameters(self) -> dict[str, Any]:
        """The parameters in use (with ``form``), JSON-friendly; empty until configured."""
        if self._params is None:
            return {"form": self.form}
        values = {"form": self.form, **{key: getattr(self, key, value) for key, value in self._params.items()}}
        return {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in values.items()}
