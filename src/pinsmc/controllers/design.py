"""What the designed laws share: the design record, the stated uncertainty, and the constants of the design.

Each designed law designs its own gains (its ``design`` class method, next to its law); this module holds
only what several of them use. Every constant is one of our choices [C], explained in docs/design.md.
"""

from __future__ import annotations

from abc import abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from pinsmc.controllers.base import DEFAULT_PERIOD, Controller
from pinsmc.errors import InvalidParameterError, check_number, check_positive
from pinsmc.model import RobotModel
from pinsmc.model.workspace import Workspace, workspace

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
    """

    controller: str
    period: float
    params: dict[str, Any]
    reasons: dict[str, str]
    uncertainty: float
    robot: str = ""
    workspace: Workspace | None = field(default=None, repr=False, compare=False)

    def controller_table(self, label: str | None = None) -> dict[str, Any]:
        """The ``[[controllers]]`` table of a scenario: type, label, period and every gain."""
        return {"label": label or self.controller, "type": self.controller, "period": self.period, **self.params}

    def to_toml(self, label: str | None = None) -> str:
        """The design as one ``[[controllers]]`` table, each gain commented with its reason."""
        lines = [f"# designed by pinsmc for robot {self.robot!r}, period = {self.period:g} s, "
                 f"uncertainty = {self.uncertainty:g}", "[[controllers]]",
                 f'label = "{label or self.controller}"', f'type = "{self.controller}"',
                 f"period = {self.period!r}  # [s] the control period the gains are designed for"]
        for key, value in self.params.items():
            lines.append(f"{key} = {_toml_value(value)}  # {self.reasons.get(key, '')}")
        return "\n".join(lines) + "\n"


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
        chosen = {name: value for name, value in given.items() if value is not DESIGNED}
        if any(given.get(name, DESIGNED) is DESIGNED for name in self.GAINS):
            chosen = {**self.design(self.robot, self.period, uncertainty=self.uncertainty).params, **chosen}
        self.configure(chosen)

    @classmethod
    def design(cls, robot: RobotModel, period: float = DEFAULT_PERIOD, *, uncertainty: float | None = None,
               **options: Any) -> Design:
        """The gains of this law for ``robot`` run every ``period`` [s], with the reason for each.

        Args:
            robot: the nominal model the controller will use.
            period: the control period [s].
            uncertainty: the matched uncertainty as a fraction of the model torque (default
                :data:`DEFAULT_UNCERTAINTY`), mapped to an acceleration bound per joint through the
                workspace's ``|M^-1|`` ranges.
            options: ``samples`` and ``seed`` of :func:`pinsmc.model.workspace.workspace`.
        """
        unknown = sorted(set(options) - set(WORKSPACE_OPTIONS))
        if unknown:
            raise InvalidParameterError(f"design: unknown option(s) {unknown}; accepted: {list(WORKSPACE_OPTIONS)}")
        period = check_positive("period", period)
        u = DEFAULT_UNCERTAINTY if uncertainty is None else check_number("uncertainty", uncertainty)
        space = workspace(robot, **options)
        bound, bound_reason = uncertainty_bound(space, u)
        params, reasons = cls.design_gains(space, period, bound, bound_reason)
        return Design(cls.name, period, params, reasons, u, robot.name, space)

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
