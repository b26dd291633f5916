"""The reproduction of the two papers: their cases, claims and report.

The cases are built from the scenario files in ``studies/data``. The library (model, plant, controllers,
references, simulation, metrics) knows nothing of the papers; importing this package reads no file.

* :mod:`pinsmc.studies.paper000`: ANTSMC vs NTSMC (Feng, Yu & Man 2002) on the two-link arm, with actuator
  faults; also Feng's own benchmark.
* :mod:`pinsmc.studies.paper001`: SMC, ASMC and the Nussbaum-ASMC on the 3-DOF arm with friction and wrong
  wiring, plus our robust variants and a UR5 extension.
"""

from pinsmc.studies import paper000, paper001
from pinsmc.studies.case import Case, make_case
from pinsmc.studies.paper000 import feng_case, nominal_robot, paper000_case, true_robot
from pinsmc.studies.paper001 import paper001_case, ur5_case

__all__ = ["Case", "feng_case", "make_case", "nominal_robot", "paper000", "paper000_case", "paper001",
           "paper001_case", "true_robot", "ur5_case"]
