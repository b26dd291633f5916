"""Closed-loop simulation: sampled (zero-order hold) or continuous, with logs and a status.

Contract: :func:`simulate` never returns non-finite arrays; a blow-up ends the run with status
``"diverged"``, the time it was detected and the last finite state.
"""

from pinsmc.simulation.integrators import INTEGRATORS
from pinsmc.simulation.result import SimulationResult
from pinsmc.simulation.simulator import simulate

__all__ = ["INTEGRATORS", "SimulationResult", "simulate"]
