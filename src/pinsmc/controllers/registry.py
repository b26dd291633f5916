"""Controllers by name, the one list of laws: ``make("smc", robot, period=2e-3)``; also accepts user classes."""

from __future__ import annotations

import inspect
from typing import TYPE_CHECKING, Any, TypeVar

from pinsmc.errors import InvalidParameterError, UnknownNameError

if TYPE_CHECKING:
    from pinsmc.controllers.base import Controller
    from pinsmc.controllers.design import Design
    from pinsmc.model import RobotModel

REGISTRY: dict[str, type[Controller]] = {}
C = TypeVar("C", bound="type[Controller]")


def register(cls: C) -> C:
    """Class decorator: make a Controller subclass reachable by its ``name``."""
    if not cls.name:
        raise InvalidParameterError(f"{cls.__name__}.name: a registered controller needs a name")
    REGISTRY[cls.name] = cls
    return cls


def available() -> list[str]:
    """The registered controller names."""
    return sorted(REGISTRY)


def designable() -> list[str]:
    """The registered laws whose gains are designed from the robot and the period (``design``)."""
    return sorted(name for name, cls in REGISTRY.items() if cls.designed)


def parameter_names(name: str) -> list[str]:
    """The keyword parameters controller ``name`` accepts."""
    cls = _lookup(name)
    return [p for p in inspect.signature(cls.__init__).parameters if p not in ("self", "robot")]


def make(name: str | type[Controller], robot: RobotModel, *, sensing: Any = None, actuation: Any = None,
         budget: float | None = None, **params: Any) -> Controller:
    """Build controller ``name`` (or a Controller class) on the nominal ``robot``, complete.

    ``period`` [s] is the control period the controller is built for (default
    :data:`pinsmc.controllers.base.DEFAULT_PERIOD`); a designed law's gains not given are designed for it
    (:func:`design`), for the stated sensor when ``sensing`` is given (a measurement chain or a
    :class:`~pinsmc.controllers.sensor_design.SensorSpec`, with ``actuation`` and ``budget``: see
    :func:`design`). Given parameters always win. Unknown parameters are an error naming them and listing
    those accepted.
    """
    if sensing is not None:
        if isinstance(name, type):
            name = name.name
        chosen = design(name, robot, params.get("period"), uncertainty=params.get("uncertainty"), sensing=sensing,
                        actuation=actuation, budget=budget)
        params = {**chosen.params, **params}
    elif actuation is not None or budget is not None:
        raise InvalidParameterError("make: actuation and budget belong to a design for a sensor; give sensing too")
    cls = name if isinstance(name, type) else _lookup(name)
    accepted = [p for p in inspect.signature(cls.__init__).parameters if p not in ("self", "robot")]
    unknown = sorted(set(params) - set(accepted))
    if unknown:
        raise InvalidParameterError(f"{cls.name or cls.__name__}: unknown parameter(s) {unknown}; "
                                    f"accepted: {accepted}")
    return cls(robot, **params)


def design(name: str, robot: RobotModel, period: float | None = None, *, uncertainty: float | None = None,
           sensing: Any = None, actuation: Any = None, budget: float | None = None, **options: Any) -> Design:
    """The designed gains of law ``name`` for ``robot`` run every ``period`` [s], each with its reason.

    ``make(name, robot, period=period, **design(...).params)`` builds the same controller as
    ``make(name, robot, period=period, uncertainty=uncertainty)``. ``options``: ``reference`` and
    ``tolerance`` (the predicted accuracy, :meth:`DesignedLaw.design`), ``samples`` and ``seed`` of the
    workspace (:func:`pinsmc.model.workspace.workspace`).

    With ``sensing`` (a measurement chain, with the ``actuation`` chain, or a
    :class:`~pinsmc.controllers.sensor_design.SensorSpec`) the design also chooses the bandwidth and the velocity
    estimator so that the torque's RMS above 10 Hz stays within ``budget`` (a share of each joint's effort,
    default 0.05): a :class:`~pinsmc.controllers.sensor_design.SensorDesign`
    (:func:`pinsmc.controllers.sensor_design.design_for_sensor`).
    """
    from pinsmc.controllers.base import DEFAULT_PERIOD

    if name not in REGISTRY or not REGISTRY[name].designed:
        raise UnknownNameError("designable controller", name, designable())
    if sensing is not None:
        from pinsmc.controllers.sensor_design import BUDGET, design_for_sensor

        return design_for_sensor(REGISTRY[name], robot,  # type: ignore[arg-type]
                                 DEFAULT_PERIOD if period is None else period, sensing,
                                 actuation=actuation, budget=BUDGET if budget is None else budget,
                                 uncertainty=uncertainty, **options)
    if actuation is not None or budget is not None:
        raise InvalidParameterError("design: actuation and budget belong to a design for a sensor; give sensing too")
    return REGISTRY[name].design(robot, DEFAULT_PERIOD if period is None else period,  # type: ignore[attr-defined]
                                 uncertainty=uncertainty, **options)


def _lookup(name: str) -> type[Controller]:
    if name not in REGISTRY:
        raise UnknownNameError("controller", name, REGISTRY)
    return REGISTRY[name]
