"""Closed-loop simulation: sampled (zero-order hold) or continuous, with logs and a status.

Contract: :func:`simulate` never returns non-finite arrays; a blow-up ends the run with status
``"diverged"``, the time it was detected and the last finite state.
"""

from pinsmc.simulation.integrators import INTEGRATORS
from pinsmc.simulation.result import ControlRate, SimulationResult
from pinsmc.simulation.settings import RunSettings
from pinsmc.simulation.simulator import simulate
from pinsmc.simulation.variable_step import METHODS as VARIABLE_STEP_METHODS

__all__ = ["INTEGRATORS", "VARIABLE_STEP_METHODS", "ControlRate", "RunSettings", "SimulationResult", "simulate"]
