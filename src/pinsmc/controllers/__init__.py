"""Controllers on the nominal model, reachable by name through one registry.

Contract: a :class:`Controller` is complete when built (its gains and its control period ``period`` [s]
fixed by its constructor); it owns explicit, resettable internal state, laid out by name; ``compute(x, z)``
returns the torque, the derivative of ``z`` and (on request) signals to log, using only the nominal model
given at construction. It never imports or sees the plant.

Two families: the designed laws (``smc``, ``asmc``, ``ntsmc``, ``antsmc``, ``monitoring_smc``,
``direction_asmc``), robot-independent in acceleration space with gains designed from the robot, the
period and the stated uncertainty (docs/design.md); and the papers' literal torque-level laws
(``han_smc``, ``han_asmc``, ``nussbaum_asmc``, ``han_direction_asmc``, ``feng_ntsmc``,
``mpe2021_antsmc``) with the papers' numbers as defaults (docs/paper000.md, docs/paper001.md).
"""

from pinsmc.controllers.antsmc import ANTSMC
from pinsmc.controllers.asmc import AdaptiveSlidingModeControl
from pinsmc.controllers.base import DEFAULT_PERIOD, ControlInput, Controller, ControlOutput
from pinsmc.controllers.computed_torque import ComputedTorque
from pinsmc.controllers.design import DEFAULT_UNCERTAINTY, DESIGNED, Design
from pinsmc.controllers.direction_asmc import DirectionASMC
from pinsmc.controllers.feng_ntsmc import FengNTSMC
from pinsmc.controllers.han_asmc import HanASMC
from pinsmc.controllers.han_direction_asmc import HanDirectionASMC
from pinsmc.controllers.han_smc import HanSMC
from pinsmc.controllers.monitoring import MonitoringSMC
from pinsmc.controllers.mpe2021_antsmc import MPE2021ANTSMC
from pinsmc.controllers.ntsmc import NTSMC
from pinsmc.controllers.nussbaum import NussbaumASMC
from pinsmc.controllers.open_loop import OpenLoop
from pinsmc.controllers.registry import available, design, designable, make, parameter_names, register
from pinsmc.controllers.sensor_design import SensorDesign, SensorSpec
from pinsmc.controllers.smc import SlidingModeControl
from pinsmc.controllers.state import StateLayout

__all__ = [
    "ANTSMC",
    "DEFAULT_PERIOD",
    "DEFAULT_UNCERTAINTY",
    "DESIGNED",
    "MPE2021ANTSMC",
    "NTSMC",
    "AdaptiveSlidingModeControl",
    "ComputedTorque",
    "ControlInput",
    "ControlOutput",
    "Controller",
    "Design",
    "DirectionASMC",
    "FengNTSMC",
    "HanASMC",
    "HanDirectionASMC",
    "HanSMC",
    "MonitoringSMC",
    "NussbaumASMC",
    "OpenLoop",
    "SensorDesign",
    "SensorSpec",
    "SlidingModeControl",
    "StateLayout",
    "available",
    "design",
    "designable",
    "make",
    "parameter_names",
    "register",
]
