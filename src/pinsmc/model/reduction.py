"""Welding joints of a Pinocchio model: a one-DOF joint's position, and ``buildReducedModel`` made name-safe.

Used to lock joints (``load_robot(..., lock_joints=...)``), to weld a floating base (``fix_base``) and to
rebuild the visual model of a locked robot (:mod:`pinsmc.viz`), so that all three agree (docs/validation.md).
"""

from __future__ import annotations

from typing import Any, overload

import numpy as np
import pinocchio as pin

from pinsmc.errors import URDFStructureError

_LINK_SUFFIX = "\x00link"
"""Appended, during a reduction only, to a link's frame whose name another frame has (no URDF name holds a NUL)."""


def joint_position(joint: Any, q: np.ndarray) -> float:
    """A one-DOF joint's position in ``q`` [rad or m]: its coordinate, or a continuous joint's angle."""
    if joint.nq == 2:  # continuous: (cos, sin)
        return float(np.arctan2(q[joint.idx_q + 1], q[joint.idx_q]))
    return float(q[joint.idx_q])


def set_joint_position(joint: Any, q: np.ndarray, value: float) -> None:
    """Write a one-DOF joint's position ``value`` [rad or m] into ``q`` (a continuous joint's cos and sin)."""
    coordinates = [np.cos(value), np.sin(value)] if joint.nq == 2 else [value]
    q[joint.idx_q:joint.idx_q + joint.nq] = coordinates


@overload
def reduce_model(model: pin.Model, joint_ids: list[int], q: np.ndarray) -> pin.Model: ...


@overload
def reduce_model(model: pin.Model, joint_ids: list[int], q: np.ndarray,
                 geometry: pin.GeometryModel) -> tuple[pin.Model, pin.GeometryModel]: ...


def reduce_model(model: pin.Model, joint_ids: list[int], q: np.ndarray,
                 geometry: pin.GeometryModel | None = None) -> Any:
    """``pin.buildReducedModel`` (with ``geometry`` too when given), also when frames share a name.

    A URDF may name a link like a joint (the SO-100's ``gripper``) or like a fixed joint. Pinocchio 3-4 looks
    frames up by name alone while reducing and stops at the ambiguity ("Several frames match the filter"), so
    the links' frames whose name another frame has are renamed for the reduction and named back after it.
    Any other refusal of Pinocchio's is a :class:`~pinsmc.errors.URDFStructureError` naming the joints.
    """
    counts: dict[str, int] = {}
    for frame in model.frames:
        counts[frame.name] = counts.get(frame.name, 0) + 1
    shared = [i for i, frame in enumerate(model.frames)
              if frame.type == pin.FrameType.BODY and counts[frame.name] > 1]
    if shared:
        model = model.copy()
        for i in shared:
            frame = model.frames[i]
            frame.name += _LINK_SUFFIX
            model.frames[i] = frame
    try:
        reduced = (pin.buildReducedModel(model, joint_ids, q) if geometry is None
                   else pin.buildReducedModel(model, geometry, joint_ids, q))
    except ValueError as error:
        names = [str(model.names[j]) for j in joint_ids]
        raise URDFStructureError(f"URDF {model.name!r}: Pinocchio cannot weld joints {names}: {error}; expected "
                                 "names that tell links, joints and frames apart") from None
    welded = reduced if geometry is None else reduced[0]
    for i, frame in enumerate(welded.frames):
        if frame.name.endswith(_LINK_SUFFIX):
            frame.name = frame.name.removesuffix(_LINK_SUFFIX)
            welded.frames[i] = frame
    return reduced
