"""The papers reproduced by pinsmc, one module each: scenarios (plant, controller, reference, settings) as data.

* :mod:`pinsmc.papers.paper000`: ANTSMC vs NTSMC (Feng, Yu & Man 2002) on the two-link arm, with actuator
  faults; also Feng's own benchmark.
"""

from pinsmc.papers.paper000 import (
    CONTROLLERS,
    Scenario,
    feng_case,
    make_controller,
    nominal_robot,
    paper000_case,
    true_robot,
)

__all__ = ["CONTROLLERS", "Scenario", "feng_case", "make_controller", "nominal_robot", "paper000_case",
           "true_robot"]
