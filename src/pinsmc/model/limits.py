"""The URDF's joint limits as pinsmc reads them: a placeholder that gives no limit is no limit.

URDF exporters often write ``<limit lower="0" upper="0" effort="0" velocity="0"/>`` (the attributes'
defaults) on joints whose limits nobody entered: example-robot-data's double pendulums do. Read literally,
such a revolute joint could not move and its actuator could give no torque. pinsmc reads a range with
``lower == upper`` as "no range given" (unlimited) and an effort or velocity limit of 0 as "none given"
(``inf``), so the workspace, the designed gains and the test postures see the joint's whole circle
(docs/validation.md, "Limits that give no limit") [C]. ``pinsmc inspect`` says so for each such joint.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin


def position_limits(model: pin.Model) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper configuration limits, shape ``(nq,)`` each [rad or m].

    ``-inf, inf`` on the coordinates of a joint whose URDF range is empty (``lower == upper``); continuous
    joints keep Pinocchio's bounds of their ``(cos, sin)`` pair.
    """
    lower, upper = model.lowerPositionLimit.copy(), model.upperPositionLimit.copy()
    for index in unranged_joints(model):
        joint = model.joints[index]
        span = slice(joint.idx_q, joint.idx_q + joint.nq)
        lower[span], upper[span] = -np.inf, np.inf
    return lower, upper


def unranged_joints(model: pin.Model) -> list[int]:
    """Indices of the joints (``nq == nv``, i.e. revolute or prismatic) whose URDF range is empty."""
    found = []
    for index in range(1, model.njoints):
        joint = model.joints[index]
        if joint.nq == joint.nv and joint.nq > 0:
            span = slice(joint.idx_q, joint.idx_q + joint.nq)
            if np.all(model.lowerPositionLimit[span] == model.upperPositionLimit[span]):
                found.append(index)
    return found


def given_or_infinite(limit: np.ndarray) -> np.ndarray:
    """A copy of an effort [N m] or velocity [rad/s] limit with ``inf`` where the URDF gives 0 (none)."""
    limit = np.array(limit, dtype=float)
    limit[limit <= 0] = np.inf
    return limit
