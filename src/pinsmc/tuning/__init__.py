"""Gain design: the parameters of the designed sliding-mode laws from the robot, the period and the uncertainty.

``design(controller, robot, dt)`` returns a :class:`Design` (parameters, a reason for each, a TOML snippet);
``workspace(robot)`` summarises M, M^-1 and G over configurations inside the joint limits;
``check_gains`` lists the sampled-data bounds given gains violate. The mathematics: docs/design.md.
"""

from pinsmc.tuning.checks import check_gains
from pinsmc.tuning.design import DEFAULT_UNCERTAINTY, DESIGNABLE, Design, design
from pinsmc.tuning.posture import quiet_posture, sinusoid_amplitudes
from pinsmc.tuning.workspace import Workspace, workspace

__all__ = ["DEFAULT_UNCERTAINTY", "DESIGNABLE", "Design", "Workspace", "check_gains", "design", "quiet_posture",
           "sinusoid_amplitudes", "workspace"]
