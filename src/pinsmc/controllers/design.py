"""What the designed laws share: the design record, the stated uncertainty, and the constants of the design.

Each designed law designs its own gains (its ``design`` class method, next to its law); this module holds
only what several of them use. Every constant is one of our choices [C], explained in docs/design.md.
"""

from __future__ import annotations

import warnings
from abc import abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from pinsmc.controllers.actuator_limits import at_limit, effort_bounds, limit_command
from pinsmc.controllers.base import DEFAULT_PERIOD, ControlInput, Controller
from pinsmc.controllers.reaching import PARTS as REACHING_PARTS
from pinsmc.controllers.reaching import profile, reaching_accelerations, reaching_duration, shifted_input, with_reaching
from pinsmc.controllers.sampled_loop import peak_error_gain
from pinsmc.errors import GainWarning, InvalidParameterError, check_number, check_positive
from pinsmc.model import RobotModel
from pinsmc.model.workspace import Workspace, workspace

if TYPE_CHECKING:
    from pinsmc.references.base import Reference

DEFAULT_UNCERTAINTY = 0.5
"""Default uncertainty: half of the model torque (the gravity load over the workspace) [C]."""
EFFORT_SHARE = 0.1
"""Besides the gravity load, every joint carries an uncertainty of this share of its effort limit (friction,
actuator effects: a few per cent of the rated torque), scaled by ``uncertainty`` [C]."""
ACCELERATION_FLOOR = 1.0
"""[rad/s^2]: the same for a joint without an effort limit, directly as an acceleration [C]."""
AUTHORITY_SHARE = 1.0
"""The switching gain is at most this share of what the joint's actuator can accelerate it [C]."""
CEILING = 4.0
"""Adaptive estimates stay within ``[0, CEILING x their designed value]`` (and the effort bound) [C]."""
ADAPTATION = 2.0
"""[1/s]: an estimate grows at most by this many designed values per second [C]."""
LEAKAGE = 0.2
"""[1/s]: the pull of an adaptive estimate back towards its designed value [C]."""
PREDICTION_HORIZON = 10.0
"""[s]: the stretch of a given reference whose largest acceleration the predicted accuracy covers [C]."""
ACCURACY_ASSUMPTIONS = ("each joint inside its boundary layer (no reaching phase, no saturation), the direction "
                        "right, the plant's acceleration the commanded one plus a matched uncertainty d with "
                        "|d_i| <= the stated bound, constant over each period (zero-order hold, its delay included); "
                        "adaptive gains at their designed (smallest) value")
"""What the predicted accuracy of a design assumes."""
WORKSPACE_OPTIONS = ("samples", "seed")
"""The options of :func:`pinsmc.model.workspace.workspace` that ``design`` passes on."""


class Designed:
    """The default of a designed gain: its value comes from the law's ``design`` (shown as ``designed``)."""

    _instance: ClassVar[Designed | None] = None

    def __new__(cls) -> Designed:
        if cls._instance is None:
            cls._instance = super().__new__(cls)
        return cls._instance

    def __repr__(self) -> str:
        return "designed"

    def __reduce__(self) -> str:
        return "DESIGNED"


DESIGNED = Designed()
"""The default of every designed gain."""


@dataclass(frozen=True)
class Design:
    """Designed gains: ``controllers.make(controller, robot, period=period, **params)`` builds the controller.

    Attributes:
        controller: the registry name.
        period: the control period [s] the gains are designed for.
        params: gain name -> value (lists for per-joint values), JSON- and TOML-friendly.
        reasons: gain name -> a short note on how it was chosen.
        uncertainty: the stated (or default) uncertainty fraction.
        robot: the robot's name.
        accuracy: the predicted largest tracking error per joint [rad]: the l1 norm of the sampled loop's
            response from a matched uncertainty to ``e`` times ``disturbance`` (under :data:`ACCURACY_ASSUMPTIONS`).
        disturbance: the bound on the matched uncertainty per joint the prediction is for [rad/s^2].
    """

    controller: str
    period: float
    params: dict[str, Any]
    reasons: dict[str, str]
    uncertainty: float
    robot: str = ""
    workspace: Workspace | None = field(default=None, repr=False, compare=False)
    accuracy: list[float] = field(default_factory=list)
    disturbance: list[float] = field(default_factory=list)

    def controller_table(self, label: str | None = None) -> dict[str, Any]:
        """The ``[[controllers]]`` table of a scenario: type, label, period and every gain."""
        return {"label": label or self.controller, "type": self.controller, "period": self.period, **self.params}

    def to_toml(self, label: str | None = None) -> str:
        """The design as one ``[[controllers]]`` table, each gain commented with its reason."""
        lines = [f"# designed by pinsmc for robot {self.robot!r}, period = {self.period:g} s, "
                 f"uncertainty = {self.uncertainty:g}", "[[controllers]]",
                 f'label = "{label or self.controller}"', f'type = "{self.controller}"',
                 f"period = {self.period!r}  # [s] the control period the gains are designed for"]
        if self.accuracy:
            lines.insert(1, f"# predicted max |e| per joint [rad]: {_toml_value(rounded(self.accuracy))} for |d| <= "
                            f"{_toml_value(rounded(self.disturbance))} rad/s^2")
        for key, value in self.params.items():
            lines.append(f"{key} = {_toml_value(value)}  # {self.reasons.get(key, '')}")
        return "\n".join(lines) + "\n"


def _largest_acceleration(reference: Reference | None, nv: int, period: float) -> np.ndarray:
    """``max |q_d''|`` per joint over :data:`PREDICTION_HORIZON` [rad/s^2] (zeros without a reference)."""
    if reference is None:
        return np.zeros(nv)
    if reference.size != nv:
        raise InvalidParameterError(f"reference: expected size {nv} (the robot's nv), received {reference.size}")
    times = np.arange(0.0, PREDICTION_HORIZON, min(period, 1e-2))
    return np.abs(reference.sample_grid(times).acceleration).max(axis=0)


def _two_digits_down(value: float) -> float:
    """``value`` rounded down to two significant digits."""
    unit = 10.0 ** (np.floor(np.log10(value)) - 1)
    return float(np.floor(value / unit) * unit)


def _toml_value(value: Any) -> str:
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return repr(float(value)) if isinstance(value, float) else repr(value)


def rounded(values: Any) -> list[float]:
    """Per-joint values to four significant digits, as a list (what a design writes)."""
    return [float(f"{v:.4g}") for v in np.asarray(values, float)]


def rounded1(value: float) -> float:
    """One value to four significant digits."""
    return float(f"{value:.4g}")


def uncertainty_bound(space: Workspace, uncertainty: float) -> tuple[np.ndarray, str]:
    """The stated uncertainty as an acceleration bound [rad/s^2] per joint, capped by the actuator's authority."""
    authority = space.acceleration_authority
    finite = np.isfinite(authority)
    base = np.where(finite, EFFORT_SHARE * np.where(finite, authority, 0.0), ACCELERATION_FLOOR)
    demand = uncertainty * (space.gravity_acceleration_max + base)
    bound = np.where(finite, np.minimum(demand, AUTHORITY_SHARE * np.where(finite, authority, 0.0)), demand)
    return bound, (f"[rad/s^2] = {uncertainty:g} x (max_q |M^-1(q)| |G(q)| + {EFFORT_SHARE:g} effort / max M_ii) "
                   f"over {space.samples} configurations, capped at {AUTHORITY_SHARE:g} x effort / max M_ii")


class DesignedLaw(Controller):
    """Base of a law whose gains are designed from the robot, the control period and the uncertainty.

    A subclass lists its designed gains in ``GAINS`` (constructor parameters defaulting to :data:`DESIGNED`),
    implements :meth:`design_gains` (the gains and their reasons for a workspace, a period and the
    uncertainty bound [rad/s^2] per joint) and :meth:`configure` (validate and store a complete set of
    gains), and calls :meth:`setup` from ``__init__``. Given gains always win over designed ones.
    """

    designed = True
    GAINS: ClassVar[tuple[str, ...]] = ()

    def setup(self, uncertainty: float, given: Mapping[str, Any]) -> None:
        """Design the gains not given (``DESIGNED``) for this robot and period, then configure the law."""
        self.uncertainty = check_number("uncertainty", uncertainty)
        self._effort_bounds = effort_bounds(self.robot)
        chosen = {name: value for name, value in given.items() if value is not DESIGNED}
        known: Workspace | None = None
        if any(given.get(name, DESIGNED) is DESIGNED for name in self.GAINS):
            designed = self.design(self.robot, self.period, uncertainty=self.uncertainty)
            chosen, known = {**designed.params, **chosen}, designed.workspace
        space = known if known is not None else workspace(self.robot)
        self.configure(chosen)
        self.layout = with_reaching(self.layout, self.nv)  # after the law's own parts: their slices stay
        self._reaching_parts = self.layout.parts
        self._reaching_acceleration = reaching_accelerations(space.effort_limit, space.mass_diag_max)

    def start_reaching(self, x: ControlInput, z: np.ndarray) -> np.ndarray:
        """The state after the first instant ``x`` takes the error over as the reaching offset; else ``z`` itself.

        :mod:`pinsmc.controllers.reaching`; a law that overrides :meth:`jump` calls it first.
        """
        parts = self._reaching_parts
        if z[parts.reaching_clock][0]:
            return z
        e, de = self.tracking_error(x)
        jumped = z.copy()
        jumped[parts.reaching] = np.concatenate([e, de])
        jumped[parts.reaching_clock] = (1.0, x.t, reaching_duration(e, de, self._reaching_acceleration))
        return jumped

    def reaching_input(self, x: ControlInput, z: np.ndarray) -> ControlInput:
        """``x`` with the reference moved by the reaching offset while it lasts; ``x`` itself afterwards."""
        _, start, duration = z[self._reaching_parts.reaching_clock].tolist()
        elapsed = x.t - start
        if not elapsed < duration:  # no offset (started on the reference, or not started), or reached
            return x
        initial = z[self._reaching_parts.reaching].reshape(2, self.nv)
        r, dr, ddr = profile(elapsed, duration, initial[0], initial[1])
        return shifted_input(self._model, x, r, dr, ddr, self._euclidean)

    def jump(self, x: ControlInput, z: np.ndarray, dt: float) -> np.ndarray:
        """The reaching offset taken over at the first instant (:meth:`start_reaching`)."""
        return self.start_reaching(x, z)

    def logged_states(self) -> tuple[str, ...]:
        """The law's own states (not the reaching offset's)."""
        return tuple(name for name in self.state_layout() if name not in REACHING_PARTS)

    def within_limits(self, x: ControlInput, tau: np.ndarray, transform: np.ndarray | None = None) -> np.ndarray:
        """The command ``tau`` [N m] within the robot's effort limits, its feedback scaled as a whole.

        ``transform``: the law's diagonal map from the nominal torque to the command (None: the identity);
        see :mod:`pinsmc.controllers.actuator_limits`. Returns ``tau`` itself when it fits.
        """
        if self._effort_bounds is None:
            return tau
        return limit_command(self._model, self._data, x, tau, self._effort_bounds, transform)

    def clipped(self, tau: np.ndarray) -> bool:
        """Whether the command ``tau`` [N m] (of :meth:`within_limits`) sits at an effort limit."""
        return at_limit(tau, self._effort_bounds)

    @classmethod
    def design(cls, robot: RobotModel, period: float = DEFAULT_PERIOD, *, uncertainty: float | None = None,
               reference: Reference | None = None, tolerance: float | None = None, **options: Any) -> Design:
        """The gains of this law for ``robot`` run every ``period`` [s], with the reason for each.

        The design also predicts the tracking error its gains give (``Design.accuracy``, per joint [rad]) for
        the stated uncertainty, the reference and the period, under :data:`ACCURACY_ASSUMPTIONS`.

        Args:
            robot: the nominal model the controller will use.
            period: the control period [s].
            uncertainty: the matched uncertainty as a fraction of the model torque (default
                :data:`DEFAULT_UNCERTAINTY`), mapped to an acceleration bound per joint through the
                workspace's ``|M^-1|`` ranges.
            reference: the trajectory to track: the uncertainty also scales its acceleration, so the bound
                on ``d`` grows by ``uncertainty x max |q_d''|`` over :data:`PREDICTION_HORIZON` (default: none,
                a reference at rest).
            tolerance: the largest tracking error wanted [rad]: a :class:`pinsmc.errors.GainWarning` when
                the prediction exceeds it on a joint, naming a period whose design would meet it.
            options: ``samples`` and ``seed`` of :func:`pinsmc.model.workspace.workspace`.
        """
        unknown = sorted(set(options) - set(WORKSPACE_OPTIONS))
        if unknown:
            raise InvalidParameterError(f"design: unknown option(s) {unknown}; accepted: {list(WORKSPACE_OPTIONS)}")
        period = check_positive("period", period)
        u = DEFAULT_UNCERTAINTY if uncertainty is None else check_number("uncertainty", uncertainty)
        wanted = None if tolerance is None else check_positive("tolerance", tolerance)
        space = workspace(robot, **options)
        bound, bound_reason = uncertainty_bound(space, u)
        disturbance = bound + u * _largest_acceleration(reference, robot.nv, period)
        params, reasons = cls.design_gains(space, period, bound, bound_reason)
        accuracy = cls._accuracy(robot, period, u, params, disturbance)
        design = Design(cls.name, period, params, reasons, u, robot.name, space, rounded(accuracy),
                        rounded(disturbance))
        if wanted is not None and accuracy.max() > wanted:
            joint = int(np.argmax(accuracy))
            faster = cls._period_meeting(robot, space, period, u, bound, bound_reason, disturbance, wanted)
            advice = (f"period = {faster:.3g} s ({1.0 / faster:.4g} Hz) would meet it" if faster is not None else
                      "no period down to 1e-3 x this one meets it")
            warnings.warn(f"{cls.name}: the design predicts max |e| = {accuracy[joint]:.3g} rad on joint "
                          f"{robot.joint_names[joint]!r} (index {joint}) at period = {period:g} s, above the "
                          f"tolerance {wanted:g} rad; {advice}", GainWarning, stacklevel=2)
        return design

    @classmethod
    def _accuracy(cls, robot: RobotModel, period: float, uncertainty: float, params: dict[str, Any],
                  disturbance: np.ndarray) -> np.ndarray:
        """The predicted largest ``|e_i|`` [rad] of the law with gains ``params`` under ``|d_i| <= disturbance_i``."""
        law = cls(robot, period=period, uncertainty=uncertainty, **params)  # type: ignore[call-arg]
        return np.array([disturbance[j] * peak_error_gain(law.sampled_loop(1.0, joint=j, resting=True), period)
                         for j in range(robot.nv)])

    @classmethod
    def _period_meeting(cls, robot: RobotModel, space: Workspace, period: float, uncertainty: float,
                        bound: np.ndarray, bound_reason: str, disturbance: np.ndarray, tolerance: float
                        ) -> float | None:
        """A period [s] (two significant digits, rounded down) whose design's prediction is within ``tolerance``."""
        candidate = period
        while candidate > 1e-3 * period:
            params, _ = cls.design_gains(space, candidate, bound, bound_reason)
            worst = float(cls._accuracy(robot, candidate, uncertainty, params, disturbance).max())
            if worst <= tolerance:
                return candidate
            step = min(0.95, 0.98 * float(np.sqrt(tolerance / worst)))  # the first-order laws' error goes as T^2
            candidate = _two_digits_down(candidate * max(step, 0.1))
        return None

    def sampled_loop(self, scale: float, period: float | None = None, joint: int = 0,
                     resting: bool = False) -> np.ndarray:
        """Joint ``joint``'s linearised loop over one held period (:mod:`pinsmc.controllers.sampled_loop`).

        At the largest switching gain the law can reach, or (``resting``) at its smallest.
        """
        raise NotImplementedError

    @classmethod
    @abstractmethod
    def design_gains(cls, space: Workspace, period: float, bound: np.ndarray,
                     bound_reason: str) -> tuple[dict[str, Any], dict[str, str]]:
        """The gains (name -> value) and their reasons, for the uncertainty ``bound`` [rad/s^2] per joint."""

    @abstractmethod
    def configure(self, gains: dict[str, Any]) -> None:
        """Validate and store a complete set of gains."""


LINEAR_BOUND = 1.0
"""A per-joint linear gain g [1/s] (acceleration per rad/s) is flagged when ``g T`` exceeds it (instability
sets in at 2 for a first-order loop under a zero-order hold; 1 keeps a margin)."""
TERMINAL_BOUND = 0.5
"""A terminal layer is flagged when its natural frequency times the period ``T`` exceeds this."""


def bound_messages(law: str, robot: RobotModel, value: np.ndarray, bound: float, text: str, period: float,
                   detail: str = "") -> list[str]:
    """One message per joint whose ``value`` (the left side of the bound ``text <= bound``) exceeds ``bound``."""
    names = robot.joint_names
    return [f"{law}: joint {names[j]!r} (index {j}) violates the sampled-data bound {text} <= {bound:g}: "
            f"{value[j]:.3g} at period = {period:g} s{detail}" for j in np.flatnonzero(value > bound)]
