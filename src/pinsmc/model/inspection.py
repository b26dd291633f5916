"""A robot's vital statistics and sanity warnings (what ``pinsmc inspect`` prints; docs/validation.md)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from pinsmc.model.limits import unranged_joints
from pinsmc.model.meshes import describe_missing, missing_meshes
from pinsmc.model.robot_model import RobotModel


@dataclass(frozen=True)
class JointSummary:
    """One joint: its kind, limits [rad or m, rad/s, N m], the mass its body carries [kg], rotor inertia [kg m^2].

    ``kind`` is ``"revolute"``, ``"prismatic"``, ``"continuous"`` (an unbounded angle: Pinocchio stores it as
    ``(cos, sin)``; ``lower``/``upper`` are then ``-inf``/``inf``) or Pinocchio's joint name for others.
    """

    name: str
    kind: str
    lower: float
    upper: float
    velocity_limit: float
    effort_limit: float
    body_mass: float
    armature: float
    principal_inertia: tuple[float, float, float]


@dataclass(frozen=True)
class RobotSummary:
    """DOF, joints, total mass and warnings of a model."""

    name: str
    nq: int
    nv: int
    total_mass: float
    gravity: tuple[float, float, float]
    joints: list[JointSummary]
    warnings: list[str] = field(default_factory=list)
    mimics: list[str] = field(default_factory=list)
    """The mimic relations, e.g. ``"finger2 = 1 * finger1 + 0"`` [rad or m]."""
    fixed_mass: float = 0.0
    """Mass welded to the world [kg]: the fixed base and the links fixed to it, left out of ``total_mass``."""


def summarize(robot: RobotModel) -> RobotSummary:
    """Summarize ``robot`` and flag suspicious inertial data (zero or implausible inertias, no limits)."""
    model = robot.pin_model
    lower, upper = robot.position_limits
    unranged = set(unranged_joints(model))
    joints, warnings = [], []
    for name in robot.joint_names:
        i = model.getJointId(name)
        joint = model.joints[i]
        inertia = model.inertias[i]
        principal = np.linalg.eigvalsh(inertia.inertia)
        index_q, index_v = joint.idx_q, joint.idx_v
        kind = joint_kind(joint.shortname())
        low, high = (-np.inf, np.inf) if kind == "continuous" else (float(lower[index_q]), float(upper[index_q]))
        joints.append(JointSummary(name, kind, low, high,
                                   float(robot.velocity_limit[index_v]), float(robot.effort_limit[index_v]),
                                   float(inertia.mass), float(robot.armature[index_v]),
                                   (float(principal[0]), float(principal[1]), float(principal[2]))))
        warnings += _inertia_warnings(name, float(inertia.mass), principal, float(robot.armature[index_v]))
        if not np.isfinite(robot.effort_limit[index_v]):
            warnings.append(f"{name}: no effort limit in the URDF (Saturation() will not clip this joint)")
        if i in unranged:
            raw = float(model.lowerPositionLimit[index_q])
            warnings.append(f"{name}: the URDF gives no range (lower = upper = {raw:g}): read as unlimited")
    warnings += _coaxial_warnings(model)
    missing = missing_meshes(robot)
    if missing:
        warnings.append(f"{len(missing)} visual mesh file(s) cannot be found, so a 3-D playback cannot be drawn: "
                        f"{describe_missing(robot, missing)}")
    g = robot.gravity_vector
    return RobotSummary(robot.name, robot.nq, robot.nv, robot.total_mass, (float(g[0]), float(g[1]), float(g[2])),
                        joints, warnings, [str(r) for r in robot.mimic_joints], float(model.inertias[0].mass))


def joint_kind(shortname: str) -> str:
    """``"revolute"``, ``"prismatic"`` or ``"continuous"`` from Pinocchio's joint model name, else that name.

    Pinocchio spells them ``JointModelRX`` / ``JointModelRevoluteUnaligned``, ``JointModelPY`` /
    ``JointModelPrismaticUnaligned`` and ``JointModelRUBZ`` / ``JointModelRevoluteUnboundedUnaligned``.
    """
    name = shortname.removeprefix("JointModel")
    if name.startswith(("RUB", "RevoluteUnbounded")):
        return "continuous"
    if name in ("RX", "RY", "RZ") or name.startswith("RevoluteUnaligned"):
        return "revolute"
    if name in ("PX", "PY", "PZ") or name.startswith("PrismaticUnaligned"):
        return "prismatic"
    return name


COAXIAL_DISTANCE = 1e-3
"""[m]: a revolute joint whose axis is parallel to its parent joint's and this close to it turns about the same
line; a correct arm does not chain two such joints (a CAD export with a misplaced joint frame does) [C]."""


def _coaxial_warnings(model: pin.Model) -> list[str]:
    """A warning per rotating joint that turns about the same line as its parent joint, at the neutral posture."""
    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))
    lines = {}
    for i in range(1, model.njoints):
        if model.joints[i].nv != 1:
            continue
        angular = np.asarray(data.joints[i].S).reshape(6, -1)[3:, 0]
        if np.linalg.norm(angular) > 0.5:  # revolute or continuous (a prismatic joint's is zero)
            lines[i] = (data.oMi[i].rotation @ angular / np.linalg.norm(angular), data.oMi[i].translation.copy())
    warnings = []
    for i, (axis, point) in lines.items():
        parent = int(model.parents[i])
        if parent not in lines:
            continue
        parent_axis, parent_point = lines[parent]
        offset = point - parent_point
        distance = float(np.linalg.norm(offset - (offset @ parent_axis) * parent_axis))
        if np.linalg.norm(np.cross(axis, parent_axis)) < 1e-6 and distance < COAXIAL_DISTANCE:
            warnings.append(f"{model.names[i]}: turns about the same line as its parent joint {model.names[parent]} "
                            f"({distance * 1e3:.2g} mm apart at the neutral posture): fine for a gripper's drive "
                            "on a wrist, but two arm joints never do (a misplaced joint frame in an export?)")
    return warnings


def _inertia_warnings(name: str, mass: float, principal: np.ndarray, armature: float) -> list[str]:
    warnings = []
    if mass <= 0.0 and armature <= 0.0:
        warnings.append(f"{name}: the body carries no mass and the joint no rotor inertia (singular M)")
    if mass > 0.0 and np.all(principal <= 0.0):
        warnings.append(f"{name}: zero rotational inertia with mass {mass:.4g} kg (a point mass; fine only "
                        "if intended)")
    if np.any(principal < -1e-12):
        warnings.append(f"{name}: negative principal inertia {principal.min():.3g} kg m^2 (not physical)")
    a, b, c = sorted(principal)
    if c > a + b + 1e-9 * max(c, 1e-12):
        warnings.append(f"{name}: principal inertias {a:.3g}, {b:.3g}, {c:.3g} kg m^2 violate the triangle "
                        "inequality (not a physical rigid body)")
    if mass > 0.0 and c > 0.0 and c / mass > 10.0:
        warnings.append(f"{name}: inertia/mass ratio {c / mass:.3g} m^2 (a body over 3 m in size?)")
    return warnings
