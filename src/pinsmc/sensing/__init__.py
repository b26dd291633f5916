"""The measurement chain between the plant and the controller.

Noise, encoder quantisation, delay and velocity estimation (true velocity, backward difference, first-order
filter, Levant's robust exact differentiator).

The controller reads only the measured state; the simulator logs the true state and the measured one
(``q_measured``, ``v_measured``). docs/sensing.md has the chain's mathematics and the estimators' bounds.
"""

from pinsmc.sensing.chain import (
    ESTIMATORS,
    MeasurementChain,
    Sensor,
    encoder,
    measurement_chain,
    velocity_estimator,
)
from pinsmc.sensing.delay import MeasurementDelay
from pinsmc.sensing.levant import LevantDifferentiator
from pinsmc.sensing.noise import MeasurementNoise
from pinsmc.sensing.quantiser import Quantiser
from pinsmc.sensing.velocity import BackwardDifference, FirstOrderFilter, TrueVelocity, VelocityEstimator

__all__ = [
    "ESTIMATORS",
    "BackwardDifference",
    "FirstOrderFilter",
    "LevantDifferentiator",
    "MeasurementChain",
    "MeasurementDelay",
    "MeasurementNoise",
    "Quantiser",
    "Sensor",
    "TrueVelocity",
    "VelocityEstimator",
    "encoder",
    "measurement_chain",
    "velocity_estimator",
]
