"""Controllers by name: ``make("computed_torque", robot, kp=100.0)``; also accepts user classes."""

from __future__ import annotations

import inspect
from typing import TYPE_CHECKING, Any, TypeVar

from pinsmc.errors import InvalidParameterError, UnknownNameError

if TYPE_CHECKING:
    from pinsmc.controllers.base import Controller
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


def parameter_names(name: str) -> list[str]:
    """The keyword parameters controller ``name`` accepts."""
    cls = _lookup(name)
    return [p for p in inspect.signature(cls.__init__).parameters if p not in ("self", "robot")]


def make(name: str | type[Controller], robot: RobotModel, dt: float | None = None, **params: Any) -> Controller:
    """Build controller ``name`` (or a Controller class) on the nominal ``robot`` with ``params``.

    The sliding-mode laws default to their designed form: the gains not given come from
    :func:`pinsmc.tuning.design` for the control period ``dt`` [s], at once when ``dt`` is given, else when
    :func:`pinsmc.simulate` first runs the controller (its control period). Given parameters always win.
    With ``dt`` the controller is also checked against the sampled-data bounds
    (:class:`pinsmc.errors.GainWarning`). Unknown parameters are an error naming them and listing those accepted.
    """
    cls = name if isinstance(name, type) else _lookup(name)
    accepted = [p for p in inspect.signature(cls.__init__).parameters if p not in ("self", "robot")]
    unknown = sorted(set(params) - set(accepted))
    if unknown:
        raise InvalidParameterError(f"{cls.name or cls.__name__}: unknown parameter(s) {unknown}; "
                                    f"accepted: {accepted}")
    controller = cls(robot, **params)
    if dt is not None:
        controller.fix_period(dt)
    return controller


def _lookup(name: str) -> type[Controller]:
    if name not in REGISTRY:
        raise UnknownNameError("controller", name, REGISTRY)
    return REGISTRY[name]
