"""The papers reproduced by pinsmc: their cases, built from the shipped scenario files, and their claims.

* :mod:`pinsmc.papers.paper000`: ANTSMC vs NTSMC (Feng, Yu & Man 2002) on the two-link arm, with actuator
  faults; also Feng's own benchmark.
* :mod:`pinsmc.papers.paper001`: SMC, ASMC and the Nussbaum-ASMC on the 3-DOF arm with friction and wrong
  wiring, plus our unknown-direction laws and a UR5 extension; :mod:`pinsmc.papers.wiring_matrix`: every wiring.
"""

from pinsmc.papers import paper000, paper001
from pinsmc.papers.case import Case, make_case
from pinsmc.papers.paper000 import feng_case, nominal_robot, paper000_case, true_robot
from pinsmc.papers.paper001 import paper001_case, ur5_case

__all__ = ["Case", "feng_case", "make_case", "nominal_robot", "paper000", "paper000_case", "paper001",
           "paper001_case", "true_robot", "ur5_case"]
