"""Paper 000's cases: ANTSMC vs NTSMC on Feng's two-link arm (Section 5, eqs. 32-44).

They are built from the shipped scenarios ``paper000``, ``paper000_faults`` and ``feng2002``
(``src/pinsmc/studies/data``), which hold every number with its tag (docs/paper000.md):
[V] verbatim, [R] reconstructed, [C] our choice.

The true plant is the URDF arm (m1 = 0.5 kg, m2 = 1.5 kg [V]); the controllers' model has both masses at 80 %
(eq. 37 [C]). Use::

    result = paper000_case("antsmc", faults=True).run()
"""

from __future__ import annotations

import math
from typing import Any

from pinsmc.model import RobotModel
from pinsmc.plant import Disturbance
from pinsmc.scenarios import load_scenario
from pinsmc.signals import Sine
from pinsmc.studies.case import Case, make_case

LABELS = ("ntsmc1", "ntsmc2", "antsmc")
"""The three controllers of Section 5: NTSMC with a low and a high bound, and ANTSMC."""
FAULT_START = 10.0
"""Onset of the actuator faults [s] (eqs. 42-44 [C]), as in ``paper000_faults``."""
DISTURBANCE = Sine(amplitude=0.5, frequency=2.0, phase=(0.0, math.pi / 2))
"""The optional ``d(t) = [0.5 sin 2t, 0.5 cos 2t]`` [N m] from the fault onset [C] (not in the shipped files)."""


def true_robot() -> RobotModel:
    """The plant's arm: the URDF (m1 = 0.5, m2 = 1.5 kg, r1 = 1, r2 = 0.8 m, J1 = J2 = 5 kg m^2, g = 9.8)."""
    return load_scenario("paper000").true_robot()


def nominal_robot() -> RobotModel:
    """The controllers' model: both masses at 80 % of the true ones (0.4 and 1.2 kg)."""
    return load_scenario("paper000").nominal_robot()


def paper000_case(controller: str = "antsmc", faults: bool = False, *, disturbance: bool = False,
                  mode: str = "sampled", **overrides: Any) -> Case:
    """Section 5: controller ``label`` tracking eqs. 35-36 for 20 s at 0.5 ms, optionally with faults.

    Args:
        controller: "ntsmc1", "ntsmc2" or "antsmc".
        faults: the ``paper000_faults`` scenario (Phi = diag(0.8, 0.7), f(t) = [2 + sin t, 1 + cos t] from 10 s).
        disturbance: also add :data:`DISTURBANCE` from 10 s.
        mode: "sampled" (zero-order hold at the step, RK4 plant) or "continuous".
        overrides: controller parameters replacing the paper's.
    """
    extra = [Disturbance(DISTURBANCE, start=FAULT_START)] if disturbance else []
    return make_case("paper000_faults" if faults else "paper000", controller, extra_effects=extra, mode=mode,
                     **overrides)


def feng_case(controller: str = "ntsmc1", *, duration: float | None = None, mode: str = "sampled",
              **overrides: Any) -> Case:
    """Feng, Yu & Man (2002)'s benchmark (``feng2002``): exponential reference, q(0) = (1.0, 1.5), q'(0) = 0."""
    return make_case("feng2002", controller, mode=mode, duration=duration, **overrides)
