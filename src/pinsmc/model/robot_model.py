"""RobotModel: a fixed-base Pinocchio model with its own data, taking the state explicitly.

Every method takes the configuration ``q`` (shape ``(nq,)``), velocity ``v`` and acceleration or torque
(shape ``(nv,)``) explicitly and returns fresh arrays, never a view into ``pin.Data``. Configurations live
on the model's manifold: a continuous joint has ``nq = 2`` (cos, sin) and ``nv = 1``, so positions are
compared with :meth:`difference` and advanced with :meth:`integrate`, never subtracted or added.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pinocchio as pin

from pinsmc.errors import ShapeError, SingularMassMatrixError, UnknownNameError, URDFStructureError
from pinsmc.model.limits import given_or_infinite, position_limits
from pinsmc.model.mimic import MimicRelation, aba_function, mimic_relations, potential_energy, symmetric_mass_matrix
from pinsmc.model.perturbation import Payload, PerturbationRecord, perturb_inertias


@dataclass(frozen=True)
class ModelSource:
    """Where a model came from, so that visuals (meshes) can be rebuilt from the same URDF."""

    urdf_xml: str
    urdf_path: str | None = None
    package_dirs: tuple[str, ...] = ()
    locked_joints: Mapping[str, float] = field(default_factory=dict)
    registry_name: str | None = None
    """The shipped or example-robot-data name the model was loaded by, if any."""


@dataclass(frozen=True)
class FrictionDefaults:
    """Joint friction coefficients shipped with a model (URDF ``<dynamics>`` or the side file)."""

    viscous: np.ndarray  # [N m s/rad] per velocity coordinate
    coulomb: np.ndarray  # [N m] per velocity coordinate


DOF_AXES = {3: ("x", "y", "theta"), 6: ("x", "y", "z", "rx", "ry", "rz")}
"""The velocity coordinates of a joint of several degrees of freedom, by their count: a planar joint's
``(vx, vy, wz)``, a floating joint's ``(v, omega)`` (Pinocchio's order)."""


def dof_names(joints: Iterable[tuple[str, int]]) -> list[str]:
    """One label per velocity coordinate, from each joint's ``(name, nv)``.

    The joint's name for a joint of one degree of freedom; ``name:x``, ``name:y``, ``name:theta`` for a planar
    one (see :data:`DOF_AXES`).
    """
    labels: list[str] = []
    for name, nv in joints:
        if nv == 1:
            labels.append(name)
        else:
            labels.extend(f"{name}:{axis}" for axis in DOF_AXES.get(nv, tuple(str(i + 1) for i in range(nv))))
    return labels


class RobotModel:
    """A fixed-base rigid-body model: kinematics, dynamics and the configuration manifold.

    Build it with :func:`pinsmc.load_robot`. Each instance owns its ``pin.Data``; two RobotModel objects
    never share one, so a controller's nominal model and the plant's true model stay independent.
    """

    def __init__(self, model: pin.Model, *, name: str, source: ModelSource,
                 friction: FrictionDefaults | None = None,
                 reference_configurations: Mapping[str, np.ndarray] | None = None,
                 perturbation: PerturbationRecord | None = None) -> None:
        if model.nv == 0:
            raise URDFStructureError(f"robot {name!r} has no degree of freedom to control (nv = 0); expected at "
                                     "least one revolute, continuous or prismatic joint")
        self._model = model
        self._data = model.createData()
        self._mimics = mimic_relations(model)
        followers = {r.joint for r in self._mimics}
        self._joint_names = [str(n) for n in model.names[1:] if str(n) not in followers]
        self._aba = aba_function(model)
        self.name = name
        self.source = source
        self.friction = friction or FrictionDefaults(np.zeros(model.nv), np.zeros(model.nv))
        self.reference_configurations = dict(reference_configurations or {})
        self.perturbation = perturbation
        self._euclidean = model.nq == model.nv  # every joint is a vector space: q1 - q0 is exact
        self._neutral = pin.neutral(model)

    # ----------------------------------------------------------------------------- description
    @property
    def pin_model(self) -> pin.Model:
        """The underlying Pinocchio model (shared, not copied: do not modify it)."""
        return self._model

    @property
    def nq(self) -> int:
        """Size of a configuration vector."""
        return int(self._model.nq)

    @property
    def nv(self) -> int:
        """Number of degrees of freedom (size of velocity, acceleration and torque vectors)."""
        return int(self._model.nv)

    @property
    def joint_names(self) -> list[str]:
        """Names of the independent joints (the degrees of freedom), in the order of the velocity vector."""
        return list(self._joint_names)

    @property
    def dof_names(self) -> list[str]:
        """One label per velocity coordinate (``nv`` of them): :func:`dof_names` of the joints.

        Equal to :attr:`joint_names` unless a joint has several degrees of freedom: a planar joint ``glide``
        gives ``glide:x``, ``glide:y``, ``glide:theta``.
        """
        model = self._model
        return dof_names((name, int(model.joints[model.getJointId(name)].nv)) for name in self._joint_names)

    @property
    def body_joint_names(self) -> list[str]:
        """Names of every joint that carries a body, in Pinocchio's order (mimic joints included)."""
        return [str(n) for n in self._model.names[1:]]

    @property
    def mimic_joints(self) -> list[MimicRelation]:
        """The joints that follow another (``q = multiplier * q_mimicked + offset``); not degrees of freedom."""
        return list(self._mimics)

    @property
    def has_continuous_joints(self) -> bool:
        """True when some configuration coordinates are not plain angles (``nq != nv``)."""
        return not self._euclidean

    @property
    def position_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper configuration limits, shape ``(nq,)`` each [rad or m].

        ``-inf, inf`` where the URDF gives no range (``lower == upper``, :mod:`pinsmc.model.limits`).
        """
        return position_limits(self._model)

    @property
    def velocity_limit(self) -> np.ndarray:
        """Joint velocity limits, shape ``(nv,)`` [rad/s or m/s] (``inf`` where the URDF gives none, or 0)."""
        return given_or_infinite(self._model.velocityLimit)

    @property
    def effort_limit(self) -> np.ndarray:
        """Joint effort limits, shape ``(nv,)`` [N m or N] (``inf`` where the URDF gives none, or 0).

        An effort of 0 reads as "not given": no saturation rather than an actuator without torque.
        """
        return given_or_infinite(self._model.effortLimit)

    @property
    def armature(self) -> np.ndarray:
        """Rotor inertia reflected to each joint, shape ``(nv,)`` [kg m^2]."""
        return self._model.armature.copy()

    @property
    def gravity_vector(self) -> np.ndarray:
        """Gravity acceleration in the world frame, shape ``(3,)`` [m/s^2]."""
        return self._model.gravity.linear.copy()

    @property
    def link_masses(self) -> dict[str, float]:
        """Mass carried by each joint's body (fixed children merged; mimic joints included), by joint name [kg]."""
        return {name: float(self._model.inertias[i].mass) for i, name in enumerate(self.body_joint_names, 1)}

    @property
    def total_mass(self) -> float:
        """Total mass of the moving bodies [kg]."""
        return float(sum(self.link_masses.values()))

    def joint_index(self, name: str) -> int:
        """Velocity index of the one-DOF joint ``name``; raises UnknownNameError listing the joints."""
        if name not in self._joint_names:
            raise UnknownNameError("joint", name, self.joint_names)
        return int(self._model.joints[self._model.getJointId(name)].idx_v)

    def neutral(self) -> np.ndarray:
        """The neutral configuration (all angles zero), shape ``(nq,)``."""
        return self._neutral.copy()

    def random_configuration(self, rng: np.random.Generator) -> np.ndarray:
        """A configuration drawn uniformly within the limits (angles of continuous joints in [-pi, pi])."""
        lower, upper = self.position_limits
        lower = np.where(np.isfinite(lower), lower, -np.pi)
        upper = np.where(np.isfinite(upper), upper, np.pi)
        theta = rng.uniform(-np.pi, np.pi, self.nv)
        if self._euclidean:
            return rng.uniform(lower, upper)
        return self.configuration_from_coordinates(theta)

    def configuration_from_coordinates(self, theta: np.ndarray) -> np.ndarray:
        """Map joint coordinates (angles, shape ``(nv,)``) to a configuration: ``integrate(neutral, theta)``."""
        theta = self._vector("theta", theta, self.nv)
        if self._euclidean:
            return theta.copy()
        return pin.integrate(self._model, self._neutral, theta)

    def coordinates_from_configuration(self, q: np.ndarray) -> np.ndarray:
        """Joint coordinates (angles in (-pi, pi] for continuous joints) of a configuration, ``(nv,)``."""
        q = self._vector("q", q, self.nq)
        if self._euclidean:
            return q.copy()
        return pin.difference(self._model, self._neutral, q)

    # ----------------------------------------------------------------------------- manifold
    def difference(self, q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
        """Tangent vector ``q1 (-) q0``, shape ``(nv,)``: the velocity that takes q0 to q1 in unit time."""
        q0 = self._vector("q0", q0, self.nq)
        q1 = self._vector("q1", q1, self.nq)
        if self._euclidean:
            return q1 - q0
        return pin.difference(self._model, q0, q1)

    def integrate(self, q: np.ndarray, v: np.ndarray, dt: float = 1.0) -> np.ndarray:
        """Configuration reached from ``q`` moving with constant velocity ``v`` for ``dt`` [s]."""
        q = self._vector("q", q, self.nq)
        v = self._vector("v", v, self.nv)
        if self._euclidean:
            return q + v * dt
        return pin.integrate(self._model, q, v * dt)

    # ----------------------------------------------------------------------------- dynamics
    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """Joint-space inertia matrix M(q), full symmetric, shape ``(nv, nv)`` [kg m^2]."""
        return symmetric_mass_matrix(self._model, self._data, self._vector("q", q, self.nq))

    def coriolis_matrix(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Coriolis/centrifugal matrix C(q, v) with Mdot - 2C skew-symmetric, shape ``(nv, nv)``."""
        q = self._vector("q", q, self.nq)
        v = self._vector("v", v, self.nv)
        return pin.computeCoriolisMatrix(self._model, self._data, q, v).copy()

    def gravity(self, q: np.ndarray) -> np.ndarray:
        """Generalized gravity torque G(q), shape ``(nv,)`` [N m]."""
        q = self._vector("q", q, self.nq)
        return pin.computeGeneralizedGravity(self._model, self._data, q).copy()

    def nonlinear_effects(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """C(q, v) v + G(q), shape ``(nv,)`` [N m]."""
        q = self._vector("q", q, self.nq)
        v = self._vector("v", v, self.nv)
        return pin.nonLinearEffects(self._model, self._data, q, v).copy()

    def forward_dynamics(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Joint acceleration solving M(q) a + C(q, v) v + G(q) = tau, shape ``(nv,)`` [rad/s^2]."""
        q = self._vector("q", q, self.nq)
        v = self._vector("v", v, self.nv)
        tau = self._vector("tau", tau, self.nv)
        a = self._aba(self._model, self._data, q, v, tau).copy()
        if not np.all(np.isfinite(a)):
            self._raise_singular(q)
        return a

    def inverse_dynamics(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """Joint torque M(q) a + C(q, v) v + G(q), shape ``(nv,)`` [N m]."""
        q = self._vector("q", q, self.nq)
        v = self._vector("v", v, self.nv)
        a = self._vector("a", a, self.nv)
        return pin.rnea(self._model, self._data, q, v, a).copy()

    def kinetic_energy(self, q: np.ndarray, v: np.ndarray) -> float:
        """Kinetic energy 1/2 v^T M(q) v, rotor inertia included [J]."""
        v = self._vector("v", v, self.nv)
        return 0.5 * float(v @ self.mass_matrix(q) @ v)

    def potential_energy(self, q: np.ndarray) -> float:
        """Gravitational potential energy relative to the world origin [J]."""
        q = self._vector("q", q, self.nq)
        return potential_energy(self._model, self._data, q)

    def frame_placement(self, q: np.ndarray, frame: str) -> pin.SE3:
        """World placement of ``frame`` at configuration ``q`` (a copy)."""
        q = self._vector("q", q, self.nq)
        frame_id = self.frame_id(frame)
        pin.framesForwardKinematics(self._model, self._data, q)
        return pin.SE3(self._data.oMf[frame_id])

    def frame_id(self, frame: str) -> int:
        """Index of ``frame``; raises UnknownNameError listing the frames.

        A link and a joint may share a name in a URDF: the name then means the link's (body) frame.
        """
        matches = [i for i, f in enumerate(self._model.frames) if f.name == frame]
        if not matches:
            raise UnknownNameError("frame", frame, [f.name for f in self._model.frames])
        bodies = [i for i in matches if self._model.frames[i].type == pin.FrameType.BODY]
        return (bodies or matches)[0]

    def check_mass_matrix(self, q: np.ndarray) -> None:
        """Raise SingularMassMatrixError when M(q) is not positive definite."""
        try:
            np.linalg.cholesky(self.mass_matrix(q))
        except np.linalg.LinAlgError:
            self._raise_singular(q)

    # ----------------------------------------------------------------------------- derived models
    def perturbed(self, *, mass_scale: float | Mapping[str, float] = 1.0,
                  inertia_scale: float | Mapping[str, float] = 1.0,
                  com_offset: Any = None, payload: Payload | None = None,
                  mass_spread: float = 0.0, inertia_spread: float = 0.0, com_spread: float = 0.0,
                  seed: int | None = None) -> RobotModel:
        """A new model with perturbed inertial parameters: the "true" robot of a robustness study.

        See :func:`pinsmc.model.perturbation.perturb_inertias` for the meaning of each argument; the returned
        model's ``perturbation`` attribute records exactly what changed.
        """
        model, record = perturb_inertias(
            self._model, self.body_joint_names, self.frame_id, mass_scale=mass_scale, inertia_scale=inertia_scale,
            com_offset=com_offset, payload=payload, mass_spread=mass_spread, inertia_spread=inertia_spread,
            com_spread=com_spread, seed=seed)
        return self.with_pin_model(model, record)

    def with_pin_model(self, model: pin.Model, perturbation: PerturbationRecord | None) -> RobotModel:
        """A sibling RobotModel on another Pinocchio model (same name, source and friction defaults)."""
        return RobotModel(model, name=self.name, source=self.source, friction=self.friction,
                          reference_configurations=self.reference_configurations, perturbation=perturbation)

    # ----------------------------------------------------------------------------- helpers
    def _vector(self, name: str, value: np.ndarray, size: int) -> np.ndarray:
        array = np.asarray(value, dtype=float)
        if array.shape != (size,):
            raise ShapeError(f"{name}: expected shape ({size},) for robot {self.name!r}, "
                             f"received shape {array.shape}")
        return array

    def _raise_singular(self, q: np.ndarray) -> None:
        masses = self.link_masses
        light = [name for name, m in masses.items() if m <= 0.0]
        hint = (f"; joints carrying no mass: {', '.join(light)} (give their links mass or rotor inertia "
                "via the side file's [armature] table)") if light else ""
        raise SingularMassMatrixError(
            f"mass matrix of robot {self.name!r} is singular or not positive definite at "
            f"q={np.round(q, 6).tolist()}{hint}")

    def __repr__(self) -> str:
        return (f"RobotModel({self.name!r}, nq={self.nq}, nv={self.nv}, "
                f"joints={self.joint_names}, total_mass={self.total_mass:.3f} kg)")
