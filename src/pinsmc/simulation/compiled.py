"""The compiled plant step: a sampled run's held samples integrated in C++ (the ``_plant_step`` extension).

In sampled mode the controller runs in Python once per sample; everything between two samples (the effects on
the torque path, the integrator's sub-steps with four ABA calls each for RK4, continuous joints through
Pinocchio's integrate) can run in one C++ call, :meth:`CompiledStep.sample`, with the same numbers as the Python
path to the last bit. A run takes the Python path instead, and its result's metadata says why
(``plant_step`` and ``plant_step_reason``), when:

* the extension is not built (no C++ compiler at install time; said once on stderr), or was built against
  another Pinocchio version than the one running;
* ``PINSMC_PLANT_STEP=python`` is set (the reference path, for comparisons);
* the run is in continuous mode or uses an error-controlled solver (the controller acts inside every stage);
* the plant's robot has mimic joints (its forward dynamics is a CRBA solve in numpy, :mod:`pinsmc.model.mimic`);
* the plant has an actuation chain (computation delay, rate limit, first-order lag: :mod:`pinsmc.plant.actuation`);
* an effect has no compiled form (:data:`COMPILED_EFFECTS`: a class of its own, a smooth Coulomb term whose
  ``tanh`` numpy and C++ compute differently in the last bit).
"""

from __future__ import annotations

import importlib
import os
import sys
from collections.abc import Callable
from typing import Any

import numpy as np
import pinocchio as pin  # loads Pinocchio's shared library, which the extension links

from pinsmc.model.mimic import has_mimic
from pinsmc.plant import (
    BiasFault,
    Disturbance,
    Effect,
    Friction,
    LossOfEffectiveness,
    Plant,
    Saturation,
    StuckActuator,
    Wiring,
)
from pinsmc.simulation.log import Log

ENVIRONMENT = "PINSMC_PLANT_STEP"
"""Environment variable: ``python`` makes every run take the Python path."""

INTERFACE = 2
"""The extension's calls this module makes (its ``INTERFACE``): a module built from older source is not used."""



def _load() -> tuple[Any, str]:
    """The extension, or None, and why it cannot run here ("" when it can): the Python path is said once then."""
    try:
        extension = importlib.import_module("pinsmc.simulation._plant_step")
    except ModuleNotFoundError as error:
        return None, f"the compiled plant step is not built ({error})"
    except ImportError as error:  # built, but it does not load here (numpy's C API, Pinocchio's library)
        return None, f"the compiled plant step does not load ({error}); reinstall pinsmc to rebuild it"
    built = getattr(extension, "INTERFACE", 1)
    if built != INTERFACE:
        return None, (f"the compiled plant step was built from other pinsmc source (interface {built}, this pinsmc "
                      f"calls {INTERFACE}); reinstall pinsmc to rebuild it")
    if extension.PINOCCHIO_VERSION != pin.__version__:
        return None, (f"the compiled plant step was built against Pinocchio {extension.PINOCCHIO_VERSION}, "
                      f"this is {pin.__version__}; reinstall pinsmc to rebuild it")
    return extension, ""


_extension: Any
_extension, _MISSING = _load()
_said = False


def _add(step: Any, effect: Effect) -> None:
    """Give ``effect`` (bound to the plant's robot) to the C++ step ``step`` as its compiled form."""
    start, end = effect.start, effect.end
    if isinstance(effect, Saturation):
        limit = np.asarray(effect.limit, float)
        step.add_saturation(-limit, limit, start, end)
    elif isinstance(effect, Wiring):
        step.add_gain(np.asarray(effect.signs, float), start, end)
    elif isinstance(effect, LossOfEffectiveness):
        step.add_gain(np.asarray(effect.effectiveness, float), start, end)
    elif isinstance(effect, StuckActuator):
        step.add_stuck(effect._index, effect.value, start, end)
    elif isinstance(effect, BiasFault):
        step.add_signal(effect.bias, True, start, end)
    elif isinstance(effect, Disturbance):
        step.add_signal(effect.torque, False, start, end)
    elif isinstance(effect, Friction):
        step.add_friction(np.asarray(effect.viscous, float), np.asarray(effect.coulomb, float), start, end)
    else:  # pragma: no cover - compiled_form returns None for it first
        raise TypeError(type(effect).__name__)


COMPILED_EFFECTS: dict[type[Effect], Callable[[Effect], bool]] = {
    Saturation: lambda e: True,
    Wiring: lambda e: True,
    LossOfEffectiveness: lambda e: True,
    StuckActuator: lambda e: True,
    BiasFault: lambda e: True,
    Disturbance: lambda e: True,
    Friction: lambda e: e.velocity_scale == 0.0,  # type: ignore[attr-defined]
}
"""The effect classes the C++ step carries (their exact class: a subclass may act otherwise), each with the test
of a bound effect that it carries."""


class CompiledStep:
    """The plant's step over one held sample in C++, for one run (integrator, ``dt`` [s], sub-steps per sample)."""

    def __init__(self, plant: Plant, integrator: str, dt: float, substeps: int) -> None:
        robot = plant.robot
        archive = pin.serialization.StreamBuffer()  # the model's binary archive: exact, and quick to write and read
        pin.serialization.saveToBinary(robot.pin_model, archive)
        self._step = _extension.PlantStep(archive.tobytes(), integrator, dt, substeps, robot.has_continuous_joints)
        for effect in plant.effects:
            _add(self._step, effect)

    def sample(self, t0: float, t1: float, q: np.ndarray, v: np.ndarray,
               tau_cmd: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(tau_applied, q, v)``: the actuator output at ``t0`` [N m] and the state at the sample's end.

        The same numbers as :meth:`pinsmc.plant.Plant.hold` over ``[t0, t1)`` followed by the integrator's
        sub-steps from ``(q, v)`` at ``t0``.
        """
        return self._step.sample(t0, t1, q, v, tau_cmd)

    def logged(self, log: Log) -> Callable[..., tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """:meth:`sample` for a run that writes ``log`` as it goes: ``call(k, row, t0, t1, q, v, tau_cmd)``.

        Besides ``(tau_applied, q, v)`` it writes the commanded and applied torque of control sample ``k``
        (:meth:`Log.feed`) and, for ``row >= 0``, row ``row``'s q, v and torques (those of :meth:`Log.record`)
        into ``log``'s arrays (:meth:`Log.compiled_rows`), with no Python in between.
        """
        self._step.log_into(*log.compiled_rows())
        return self._step.sample_logged  # type: ignore[no-any-return]


def missing() -> str | None:
    """Why the extension cannot run here (not built, or built against another Pinocchio), or None."""
    return _MISSING or None


def python_reason(plant: Plant, sampled: bool) -> str | None:
    """Why a run of ``plant`` takes the Python path (None: the compiled step can run it)."""
    if os.environ.get(ENVIRONMENT, "").strip().lower() == "python":
        return f"{ENVIRONMENT}=python"
    if not sampled:
        return "continuous mode (the controller acts inside every integrator stage)"
    if _MISSING:
        _say_once(_MISSING)
        return _MISSING
    if has_mimic(plant.robot.pin_model):
        return "mimic joints (forward dynamics by a CRBA solve in numpy)"
    if not plant.actuation.is_ideal:
        return "the actuation chain (computation delay, rate limit, lag) has no compiled form"
    for effect in plant.effects:
        carries = COMPILED_EFFECTS.get(type(effect))
        if carries is None:
            return f"the effect {type(effect).__name__} has no compiled form"
        if not carries(effect):
            return f"the effect {type(effect).__name__} with these parameters has no compiled form"
    return None


def compiled_step(plant: Plant, sampled: bool, integrator: str, dt: float,
                  substeps: int) -> tuple[CompiledStep | None, str | None]:
    """The compiled step for a run, or None and the reason the run takes the Python path."""
    reason = python_reason(plant, sampled)
    if reason is not None:
        return None, reason
    return CompiledStep(plant, integrator, dt, substeps), None


def _say_once(message: str) -> None:
    global _said
    if not _said:
        _said = True
        print(f"pinsmc: {message}; runs take the Python path (the same numbers, slower)", file=sys.stderr)

