"""Controllers on the nominal model, reachable by name through one registry.

Contract: a :class:`Controller` owns explicit, resettable internal state; ``compute(x, z)`` returns the
torque, the derivative of ``z`` and (on request) signals to log, using only the nominal model given at
construction. It never imports or sees the plant.
"""

from pinsmc.controllers.antsmc import ANTSMC
from pinsmc.controllers.base import ControlInput, Controller, ControlOutput
from pinsmc.controllers.computed_torque import ComputedTorque
from pinsmc.controllers.direction_estimating import DirectionEstimatingASMC
from pinsmc.controllers.monitoring import MonitoringSMC
from pinsmc.controllers.ntsmc import NTSMC
from pinsmc.controllers.nussbaum import NussbaumASMC
from pinsmc.controllers.open_loop import OpenLoop
from pinsmc.controllers.registry import available, make, parameter_names, register
from pinsmc.controllers.sliding_mode import AdaptiveSlidingModeControl, SlidingModeControl

__all__ = [
    "ANTSMC",
    "NTSMC",
    "AdaptiveSlidingModeControl",
    "DirectionEstimatingASMC",
    "MonitoringSMC",
    "NussbaumASMC",
    "SlidingModeControl",
    "ComputedTorque",
    "ControlInput",
    "ControlOutput",
    "Controller",
    "OpenLoop",
    "available",
    "make",
    "parameter_names",
    "register",
]
