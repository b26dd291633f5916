"""RunSettings: the timing, the integrator, its tolerances and the logging of one run, checked in one place.

:func:`pinsmc.simulate` takes a :class:`RunSettings` (or builds one from its keywords), and a scenario's
``[simulation]`` table is one: the table's keys, their kinds and defaults are this class's fields, and its values
are checked here (docs/simulation.md#run-settings).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from numbers import Real
from typing import Any, Literal

from pinsmc.errors import SettingsError, UnknownNameError
from pinsmc.simulation.budget import RunSize, check_run_size
from pinsmc.simulation.integrators import INTEGRATORS

Mode = Literal["sampled", "continuous"]
MODES: tuple[str, ...] = ("sampled", "continuous")
ERROR_CONTROLLED = ("RK45", "DOP853", "LSODA", "Radau")
"""scipy's error-controlled solvers (continuous mode only; :mod:`pinsmc.simulation.variable_step`)."""
FIXED_STEP = tuple(INTEGRATORS)
"""The fixed-step plant integrators (:mod:`pinsmc.simulation.integrators`)."""
DEFAULT_DT = 1e-3
"""Default plant step [s]."""
DEFAULT_RTOL = 1e-6
DEFAULT_ATOL = 1e-8
_WHOLE = 1e-9  # relative slack of "a whole multiple of dt"
_WHOLE_PERIODS = 1e-6  # absolute slack, in periods, of "a whole number of periods"


@dataclass(frozen=True)
class RunSettings:
    """How one run is simulated; invalid values raise :class:`~pinsmc.errors.SettingsError` naming the field.

    Attributes:
        duration: simulated time [s], a whole number of control periods (of steps ``dt`` in continuous mode).
        dt: plant step [s] of the fixed-step integrators; with an error-controlled ``integrator``, the spacing of
            the output grid (the log and the torque at every grid point) [s].
        period: control period [s] of the sampled mode, a whole multiple of ``dt``; ``None``: ``dt``. Unused in
            continuous mode, where the controller is evaluated inside every integration stage.
        mode: ``"sampled"`` (zero-order hold) or ``"continuous"``.
        integrator: ``"rk4"`` or ``"semi_implicit_euler"`` (sampled), ``"rk4"`` or one of scipy's error-controlled
            ``"RK45"``, ``"DOP853"``, ``"LSODA"``, ``"Radau"`` (continuous).
        rtol, atol: relative and absolute tolerances of an error-controlled solver.
        max_step: its largest step [s] (``inf`` for none); ``None``: ``dt``, so that no step jumps over a sign
            change of a switching law by more than one output sample.
        log_every: log every k-th control sample (sampled) or grid point (continuous).
    """

    duration: float
    dt: float = DEFAULT_DT
    period: float | None = None
    mode: Mode = "sampled"
    integrator: str = "rk4"
    rtol: float = DEFAULT_RTOL
    atol: float = DEFAULT_ATOL
    max_step: float | None = None
    log_every: int = 1

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "duration", _time("duration", self.duration))
        set_(self, "dt", _time("dt", self.dt))
        if self.period is not None:
            set_(self, "period", _time("period", self.period))
        if self.mode not in MODES:
            raise SettingsError(f"expected 'sampled' or 'continuous', received {self.mode!r}", key="mode")
        _check_integrator(self.integrator, self.mode)
        set_(self, "rtol", _positive("rtol", self.rtol))
        set_(self, "atol", _positive("atol", self.atol))
        if self.max_step is not None:
            if not (_is_number(self.max_step) and self.max_step > 0):
                raise SettingsError(f"expected a positive number of seconds or inf, received {self.max_step!r}",
                                    key="max_step")
            set_(self, "max_step", float(self.max_step))
        if not (isinstance(self.log_every, int) and not isinstance(self.log_every, bool) and self.log_every >= 1):
            raise SettingsError(f"expected a whole number >= 1, received {self.log_every!r}", key="log_every")
        if not math.isfinite(self.duration / self.dt):
            raise SettingsError(f"{self.dt:g} s makes duration / dt overflow; choose a step of a reasonable size",
                                key="dt")
        period = self.control_period
        substeps = period / self.dt
        if round(substeps) < 1 or abs(substeps - round(substeps)) > _WHOLE * substeps:
            raise SettingsError(f"expected a whole multiple of dt={self.dt:g} s, received {period:g} s "
                                f"({substeps:.6g} steps)", key="period")
        periods = self.duration / period
        if round(periods) < 1 or abs(periods - round(periods)) > _WHOLE_PERIODS:
            name = "period" if self.period is not None and self.mode == "sampled" else "dt"
            raise SettingsError(f"{self.duration:g} s is not a whole number of {name} = {period:g} s periods "
                                f"({periods:.6g}): the run would end at {round(periods) * period:g} s. Choose a "
                                f"duration that is a multiple of {name}, or a {name} that divides it", key="duration")

    # ------------------------------------------------------------------------------------ derived
    @property
    def control_period(self) -> float:
        """The controller's period [s]: ``period`` (default ``dt``) when sampled, ``dt`` in continuous mode."""
        return self.period if self.period is not None and self.mode == "sampled" else self.dt

    @property
    def substeps(self) -> int:
        """Plant steps per control period."""
        return round(self.control_period / self.dt)

    @property
    def samples(self) -> int:
        """Control periods in the run (steps ``dt`` in continuous mode)."""
        return round(self.duration / self.control_period)

    @property
    def error_controlled(self) -> bool:
        """Whether ``integrator`` is one of scipy's error-controlled solvers."""
        return self.integrator in ERROR_CONTROLLED

    @property
    def solver_max_step(self) -> float:
        """The error-controlled solver's largest step [s]: ``max_step``, default ``dt``."""
        return self.dt if self.max_step is None else self.max_step

    def replace(self, **changes: Any) -> RunSettings:
        """A copy with ``changes`` (field name -> value), checked again."""
        return dataclasses.replace(self, **changes)

    def check_size(self, nq: int, nv: int) -> RunSize:
        """The run's estimated memory on a robot of ``nq``, ``nv``; SettingsError (key ``duration``) over the limit."""
        return check_run_size(self.duration, self.dt, self.control_period, self.mode, self.log_every, nq, nv)

    def describe(self) -> dict[str, Any]:
        """The settings as a result's metadata records them (``period`` resolved)."""
        return {"mode": self.mode, "integrator": self.integrator, "dt": self.dt, "period": self.control_period,
                "duration": self.duration, "log_every": self.log_every}


FIELDS = tuple(f.name for f in dataclasses.fields(RunSettings))
"""The names of the settings, in order: the keys of a scenario's ``[simulation]`` table."""


def setting_of(error: BaseException) -> str | None:
    """The field a settings error is about (a :class:`SettingsError`'s key, an unknown integrator), else None."""
    if isinstance(error, SettingsError):
        return error.key
    if isinstance(error, UnknownNameError) and error.kind in FIELDS:
        return error.kind
    return None


def _is_number(value: Any) -> bool:
    return isinstance(value, Real) and not isinstance(value, bool)


def _time(name: str, value: Any) -> float:
    if not (_is_number(value) and math.isfinite(value) and value > 0):
        raise SettingsError(f"expected a positive finite time [s], received {value!r}", key=name)
    return float(value)


def _positive(name: str, value: Any) -> float:
    if not (_is_number(value) and math.isfinite(value) and value > 0):
        raise SettingsError(f"expected a finite positive number, received {value!r}", key=name)
    return float(value)


def _check_integrator(integrator: object, mode: str) -> None:
    if integrator not in (*FIXED_STEP, *ERROR_CONTROLLED):
        raise UnknownNameError("integrator", integrator, [*FIXED_STEP, *ERROR_CONTROLLED])
    if integrator in ERROR_CONTROLLED and mode != "continuous":
        raise SettingsError(f"{integrator!r} (error-controlled) needs mode='continuous'; sampled mode steps the "
                            f"plant with {' or '.join(repr(n) for n in FIXED_STEP)}", key="integrator")
    if mode == "continuous" and integrator in FIXED_STEP and integrator != "rk4":
        raise SettingsError(f"continuous mode integrates the controller with the plant by 'rk4' or one of "
                            f"{sorted(ERROR_CONTROLLED)}; received {integrator!r}", key="integrator")
