"""The robot's workspace in numbers: ranges of M(q), M(q)^-1 and G(q) over configurations inside the limits."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from pinsmc.model import RobotModel
from pinsmc.model.mimic import symmetric_mass_matrix


@dataclass(frozen=True)
class Workspace:
    """Per-joint ranges over ``samples`` configurations drawn uniformly inside the joint limits.

    Attributes:
        mass_diag_min, mass_diag_max: range of ``M_ii(q)`` [kg m^2], shape ``(nv,)``.
        inverse_diag_min, inverse_diag_max: range of ``(M^-1)_ii(q)`` [1/(kg m^2)], shape ``(nv,)``.
        inverse_abs_max: element-wise maximum of ``|M^-1(q)|``, shape ``(nv, nv)``: how strongly a torque on
            joint j accelerates joint i, at worst.
        gravity_abs_max: maximum of ``|G_i(q)|`` [N m], shape ``(nv,)``.
        gravity_acceleration_max: maximum of ``(|M^-1(q)| |G(q)|)_i`` [rad/s^2], shape ``(nv,)``: the largest
            acceleration the gravity load, moved to any joint's torque, could give joint i.
        effort_limit: the URDF effort limits [N m] (``inf`` where none), shape ``(nv,)``.
        samples, seed: how the configurations were drawn.
    """

    mass_diag_min: np.ndarray
    mass_diag_max: np.ndarray
    inverse_diag_min: np.ndarray
    inverse_diag_max: np.ndarray
    inverse_abs_max: np.ndarray
    gravity_abs_max: np.ndarray
    gravity_acceleration_max: np.ndarray
    effort_limit: np.ndarray
    samples: int
    seed: int

    @property
    def acceleration_authority(self) -> np.ndarray:
        """``effort_i / max_q M_ii(q)`` [rad/s^2]: the acceleration joint i's actuator alone is sure to give."""
        return self.effort_limit / self.mass_diag_max


def workspace(robot: RobotModel, *, samples: int = 64, seed: int = 0) -> Workspace:
    """Sample ``samples`` configurations (seeded) inside the joint limits and summarise M, M^-1 and G.

    Continuous joints are drawn over ``[-pi, pi]``; the neutral configuration is always included.
    """
    rng = np.random.default_rng(seed)
    model, data = robot.pin_model, robot.pin_model.createData()
    configurations = [robot.neutral()] + [robot.random_configuration(rng) for _ in range(max(samples, 1) - 1)]
    diag, inv_diag, inv_abs, gravity, reach = [], [], [], [], []
    for q in configurations:
        mass = symmetric_mass_matrix(model, data, q)
        inverse = np.linalg.inv(mass)
        diag.append(mass.diagonal())
        inv_diag.append(inverse.diagonal())
        inv_abs.append(np.abs(inverse))
        gravity.append(np.abs(pin.computeGeneralizedGravity(model, data, q)))
        reach.append(inv_abs[-1] @ gravity[-1])
    diag_a, inv_a = np.array(diag), np.array(inv_diag)
    return Workspace(mass_diag_min=diag_a.min(0), mass_diag_max=diag_a.max(0), inverse_diag_min=inv_a.min(0),
                     inverse_diag_max=inv_a.max(0), inverse_abs_max=np.max(inv_abs, axis=0),
                     gravity_abs_max=np.max(gravity, axis=0),
                     gravity_acceleration_max=np.max(reach, axis=0), effort_limit=robot.effort_limit,
                     samples=len(configurations), seed=seed)
