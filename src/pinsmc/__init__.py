"""pinsmc: robust (sliding-mode) control of URDF robot arms on Pinocchio.

Layers, imported only downward: model -> plant and controllers -> simulation -> metrics -> the faces
(plots, CLI, viewers), which load matplotlib and meshcat lazily (docs/architecture.md).
"""

from pinsmc import controllers, errors, metrics, references
from pinsmc.errors import PinsmcError
from pinsmc.model import Payload, RobotModel, load_robot
from pinsmc.plant import (
    BiasFault,
    Disturbance,
    Friction,
    LossOfEffectiveness,
    Plant,
    Saturation,
    StuckActuator,
    Wiring,
)
from pinsmc.signals import Sine
from pinsmc.simulation import RunSettings, SimulationResult, simulate

__version__ = "0.1.0"

__all__ = [
    "BiasFault",
    "Disturbance",
    "Friction",
    "LossOfEffectiveness",
    "Payload",
    "PinsmcError",
    "Plant",
    "RobotModel",
    "RunSettings",
    "Saturation",
    "Sine",
    "SimulationResult",
    "StuckActuator",
    "Wiring",
    "controllers",
    "errors",
    "load_robot",
    "metrics",
    "references",
    "simulate",
]
