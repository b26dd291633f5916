"""Controllers on the nominal model, reachable by name through one registry.

Contract: a :class:`Controller` owns explicit, resettable internal state; ``compute(x, z)`` returns the
torque, the derivative of ``z`` and (on request) signals to log, using only the nominal model given at
construction. It never imports or sees the plant.
"""

from pinsmc.controllers.antsmc import ANTSMC
from pinsmc.controllers.base import ControlInput, ControlOutput, Controller
from pinsmc.controllers.computed_torque import ComputedTorque
from pinsmc.controllers.ntsmc import NTSMC
from pinsmc.controllers.open_loop import OpenLoop
from pinsmc.controllers.registry import available, make, parameter_names, register

__all__ = [
    "ANTSMC",
    "NTSMC",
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
