"""Paper 000's scenarios (ANTSMC vs NTSMC on Feng's two-link arm, Section 5, eqs. 32-44) as plain data.

Mathematics and tags from ``/work/shared/seeds/EQUATIONS.md`` ("Paper 000"): [V] verbatim, [R] reconstructed,
[C] our choice. The true plant is the URDF arm (m1 = 0.5 kg, m2 = 1.5 kg [V]); the controllers' nominal
model is the same arm with both masses at 80 % (m1_hat = 0.4, m2_hat = 1.2 kg, eq. 37 [C]; lengths and rotor
inertias exact). Use::

    case = paper000_case("antsmc", faults=True)
    result = case.run()
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pinsmc.controllers import antsmc as _antsmc  # noqa: F401  (registers "antsmc")
from pinsmc.controllers import ntsmc as _ntsmc  # noqa: F401  (registers "ntsmc")
from pinsmc.controllers.base import Controller
from pinsmc.controllers.registry import make
from pinsmc.errors import UnknownNameError
from pinsmc.model import RobotModel, load_robot
from pinsmc.plant import BiasFault, Disturbance, LossOfEffectiveness, Plant, Saturation
from pinsmc.references.base import Reference
from pinsmc.references.papers import feng_benchmark, paper000_reference
from pinsmc.signals import Sine
from pinsmc.simulation import SimulationResult, simulate

ROBOT = "two_link"
MASS_ESTIMATE = 0.8
"""Nominal-to-true mass ratio of both links (eq. 37 [C])."""
TAU_MAX = 50.0
"""Actuator saturation per joint [N m] (eqs. 38-41 [C]; the URDF's effort limit)."""
COMMON = {"p": 5, "q": 3, "beta": 1.0, "delta": 1e-5}
"""Parameters shared by the three controllers (eqs. 38-41 [C])."""
CONTROLLERS: dict[str, tuple[str, dict[str, Any]]] = {
    "ntsmc1": ("ntsmc", {"bound": (1.0, 2.0, 3.0)}),  # the low bound
    "ntsmc2": ("ntsmc", {"bound": (10.0, 20.0, 30.0)}),  # the high bound
    "antsmc": ("antsmc", {"b_hat0": (0.1, 0.2, 0.3), "gamma": (50.0, 50.0, 50.0)}),
}
"""Label -> (registry name, parameters beyond :data:`COMMON`)."""
FAULT_START = 10.0
"""Onset of the actuator faults [s] (eqs. 42-44 [C])."""
EFFECTIVENESS = (0.8, 0.7)
"""``Phi = diag(0.8, 0.7)``."""
BIAS = Sine(offset=(2.0, 1.0), amplitude=1.0, frequency=1.0, phase=(0.0, math.pi / 2))
"""``f(t) = [2 + sin t, 1 + cos t]`` [N m]."""
DISTURBANCE = Sine(amplitude=0.5, frequency=2.0, phase=(0.0, math.pi / 2))
"""The optional ``d(t) = [0.5 sin 2t, 0.5 cos 2t]`` [N m] from the fault onset."""
INITIAL_OFFSET = (0.5, -0.5)
"""``q(0) = q_d(0) + (0.5, -0.5)`` rad, ``q'(0) = 0`` [C]."""
DURATION, DT = 20.0, 5e-4
"""Horizon [s] and step [s] of Section 5 [V]."""
FENG_Q0 = (1.0, 1.5)
"""Feng's benchmark start ``q(0)`` [rad], ``q'(0) = 0`` [V]."""


@dataclass(frozen=True, eq=False)
class Scenario:
    """One closed-loop case: everything :func:`pinsmc.simulate` needs, ready to run."""

    name: str
    plant: Plant
    controller: Controller
    reference: Reference
    q0: np.ndarray
    v0: np.ndarray
    duration: float = DURATION
    dt: float = DT
    dt_control: float = DT
    mode: str = "sampled"
    notes: dict[str, Any] = field(default_factory=dict)

    def simulate_kwargs(self) -> dict[str, Any]:
        """The keyword arguments of :func:`pinsmc.simulate` besides plant, controller and reference."""
        return {"duration": self.duration, "dt": self.dt, "dt_control": self.dt_control, "q0": self.q0,
                "v0": self.v0, "mode": self.mode}

    def run(self, **overrides: Any) -> SimulationResult:
        """Simulate the case (``overrides`` replace :meth:`simulate_kwargs` entries)."""
        return simulate(self.plant, self.controller, self.reference, **{**self.simulate_kwargs(), **overrides})


def true_robot() -> RobotModel:
    """The plant's arm: the URDF (m1 = 0.5, m2 = 1.5 kg, r1 = 1, r2 = 0.8 m, J1 = J2 = 5 kg m^2, g = 9.8)."""
    return load_robot(ROBOT)


def nominal_robot() -> RobotModel:
    """The controllers' model: both masses at :data:`MASS_ESTIMATE` of the true ones (0.4 and 1.2 kg)."""
    return true_robot().perturbed(mass_scale=MASS_ESTIMATE)


def make_controller(label: str, robot: RobotModel | None = None, **overrides: Any) -> Controller:
    """Controller ``label`` ("ntsmc1", "ntsmc2", "antsmc") on ``robot`` (default: the nominal model)."""
    if label not in CONTROLLERS:
        raise UnknownNameError("paper 000 controller", label, CONTROLLERS)
    name, params = CONTROLLERS[label]
    return make(name, robot or nominal_robot(), **{**COMMON, **params, **overrides})


def paper000_case(controller: str = "antsmc", faults: bool = False, *, disturbance: bool = False,
                  mode: str = "sampled", **overrides: Any) -> Scenario:
    """Section 5: controller ``label`` tracking eqs. 35-36 for 20 s at 0.5 ms, optionally with faults.

    Args:
        controller: "ntsmc1", "ntsmc2" or "antsmc" (see :data:`CONTROLLERS`).
        faults: add ``Phi = diag(0.8, 0.7)`` and ``f(t) = [2 + sin t, 1 + cos t]`` from 10 s.
        disturbance: also add ``d(t) = [0.5 sin 2t, 0.5 cos 2t]`` from 10 s (optional in the paper).
        mode: "sampled" (zero-order hold at the step, RK4 plant) or "continuous".
        overrides: controller parameters replacing the paper's.
    """
    effects: list[Any] = [Saturation(TAU_MAX)]
    if faults:
        effects += [LossOfEffectiveness(EFFECTIVENESS, start=FAULT_START), BiasFault(BIAS, start=FAULT_START)]
    if disturbance:
        effects.append(Disturbance(DISTURBANCE, start=FAULT_START))
    reference = paper000_reference()
    q0 = reference.sample(0.0).position + np.asarray(INITIAL_OFFSET)
    name = f"paper000/{controller}" + ("/faults" if faults else "") + ("/disturbance" if disturbance else "")
    return Scenario(name, Plant(true_robot(), effects), make_controller(controller, **overrides), reference,
                    q0, np.zeros(2), mode=mode)


def feng_case(controller: str = "ntsmc1", *, duration: float = 10.0, saturation: bool = False,
              mode: str = "sampled", **overrides: Any) -> Scenario:
    """Feng, Yu & Man (2002)'s benchmark: exponential reference, ``q(0) = (1.0, 1.5)``, ``q'(0) = 0``.

    Same arm and nominal model as paper 000; no actuator limit unless ``saturation`` (Feng has none).
    """
    plant = Plant(true_robot(), [Saturation(TAU_MAX)] if saturation else [])
    return Scenario(f"feng2002/{controller}", plant, make_controller(controller, **overrides), feng_benchmark(),
                    np.asarray(FENG_Q0, dtype=float), np.zeros(2), duration=duration, mode=mode)
