"""Mimic joints: a joint whose position is ``multiplier * q_mimicked + offset`` (a gear, a parallel gripper).

Pinocchio 4 models them (``JointModelMimic``): the velocity vector holds the independent joints only, and CRBA,
RNEA, the Coriolis matrix and kinematics account for the coupling. ABA, ``computeMinverse`` and the energy
algorithms refuse such models, so this module provides the same quantities through CRBA (a Cholesky solve):
:func:`aba`, :func:`minverse`, :func:`potential_energy`. Models without mimic joints use Pinocchio's fast paths.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin


@dataclass(frozen=True)
class MimicRelation:
    """``joint`` follows ``mimicked``: ``q_joint = multiplier * q_mimicked + offset`` [rad or m]."""

    joint: str
    mimicked: str
    multiplier: float
    offset: float

    def __str__(self) -> str:
        return f"{self.joint} = {self.multiplier:g} * {self.mimicked} {'-' if self.offset < 0 else '+'} " \
               f"{abs(self.offset):g}"


def mimic_relations(model: pin.Model) -> list[MimicRelation]:
    """The mimic joints of ``model`` with their relation, in joint order."""
    relations = []
    for follower, leader in zip(model.mimicking_joints, model.mimicked_joints, strict=True):
        joint = model.joints[int(follower)].extract()
        relations.append(MimicRelation(str(model.names[int(follower)]), str(model.names[int(leader)]),
                                       float(joint.scaling), float(joint.offset)))
    return relations


def has_mimic(model: pin.Model) -> bool:
    """True when some joint of ``model`` mimics another (Pinocchio's ABA then refuses the model)."""
    return len(model.mimicking_joints) > 0


def symmetric_mass_matrix(model: pin.Model, data: pin.Data, q: np.ndarray) -> np.ndarray:
    """M(q) from CRBA with both triangles filled, shape ``(nv, nv)`` [kg m^2] (mimic couplings included).

    With mimic joints CRBA runs on fresh data: Pinocchio 4.1's CRBA of a model whose mimic joint carries
    further joints depends on what the data held before (the coupling term 0.126 instead of 0.0775 kg m^2 on
    the arm of ``tests/test_mimic.py::test_a_mimic_joint_with_joints_after_it``; fresh data gives RNEA's).
    """
    if has_mimic(model):
        data = model.createData()
    upper = np.triu(pin.crba(model, data, q))
    return upper + np.triu(upper, 1).T


def _aba_by_crba(model: pin.Model, data: pin.Data, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """Forward dynamics ``M(q)^-1 (tau - C(q, v) v - G(q))`` through CRBA and RNEA [rad/s^2]."""
    bias = pin.rnea(model, data, q, v, np.zeros(model.nv))
    mass = symmetric_mass_matrix(model, data, q)
    try:
        factor = np.linalg.cholesky(mass)
    except np.linalg.LinAlgError:
        return np.full(model.nv, np.nan)  # as ABA does on a singular model; callers report it
    return np.linalg.solve(factor.T, np.linalg.solve(factor, tau - bias))


def _minverse_by_crba(model: pin.Model, data: pin.Data, q: np.ndarray) -> np.ndarray:
    return np.linalg.inv(symmetric_mass_matrix(model, data, q))


def aba_function(model: pin.Model) -> Callable[[pin.Model, pin.Data, np.ndarray, np.ndarray, np.ndarray],
                                               np.ndarray]:
    """``pin.aba`` for ``model``, or its CRBA equivalent when the model has mimic joints."""
    return _aba_by_crba if has_mimic(model) else pin.aba


def minverse_function(model: pin.Model) -> Callable[[pin.Model, pin.Data, np.ndarray], np.ndarray]:
    """``pin.computeMinverse`` (full symmetric) for ``model``, or the inverse of CRBA's M with mimic joints."""
    return _minverse_by_crba if has_mimic(model) else pin.computeMinverse


def potential_energy(model: pin.Model, data: pin.Data, q: np.ndarray) -> float:
    """Gravitational potential energy ``-sum_i m_i g . c_i(q)`` relative to the world origin [J]."""
    if not has_mimic(model):
        return float(pin.computePotentialEnergy(model, data, q))
    pin.forwardKinematics(model, data, q)
    gravity = model.gravity.linear
    return -sum(float(model.inertias[i].mass * gravity @ (data.oMi[i].act(model.inertias[i].lever)))
                for i in range(1, model.njoints))
