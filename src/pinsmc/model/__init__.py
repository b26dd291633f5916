"""Robot models: URDF loading, the RobotModel wrapper around Pinocchio, and perturbed "true" models.

Contract: every RobotModel method takes the state explicitly and returns fresh arrays; configurations
are compared with ``difference`` and advanced with ``integrate`` (continuous joints have nq != nv).
"""

from pinsmc.model.loading import example_robot_data_names, load_robot, shipped_robot_names
from pinsmc.model.perturbation import Payload, PerturbationRecord
from pinsmc.model.robot_model import FrictionDefaults, ModelSource, RobotModel

__all__ = [
    "FrictionDefaults",
    "ModelSource",
    "Payload",
    "PerturbationRecord",
    "RobotModel",
    "example_robot_data_names",
    "load_robot",
    "shipped_robot_names",
]
