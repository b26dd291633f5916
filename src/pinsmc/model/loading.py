"""load_robot: a URDF file, a URDF XML string, a shipped arm or an example-robot-data robot -> RobotModel."""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path

import numpy as np
import pinocchio as pin

from pinsmc.errors import (
    FloatingBaseError,
    InvalidParameterError,
    RobotFileNotFoundError,
    UnknownNameError,
    URDFParseError,
)
from pinsmc.model.robot_model import FrictionDefaults, ModelSource, RobotModel
from pinsmc.model.side_file import SideFile, legacy_side_file, read_side_file, side_file_path

ROBOTS_DIR = Path(__file__).resolve().parent.parent / "robots"
"""The arms shipped with pinsmc (``two_link``, ``three_link``): the repository's ``robots/`` folder."""

_FLOATING_JOINTS = ("JointModelFreeFlyer", "JointModelPlanar")


def shipped_robot_names() -> list[str]:
    """Names of the arms shipped in ``robots/``."""
    return sorted(p.stem for p in ROBOTS_DIR.glob("*.urdf"))


def example_robot_data_names() -> list[str]:
    """Names of example-robot-data robots described by a URDF (fixed- and floating-base)."""
    from example_robot_data.robots_loader import ROBOTS

    return sorted(name for name, loader in ROBOTS.items() if loader.urdf_filename)


def load_robot(source: str | os.PathLike[str], *, lock_joints: Mapping[str, float] | Sequence[str] = (),
               package_dirs: Iterable[str | os.PathLike[str]] = (),
               side_file: str | os.PathLike[str] | bool = True, fix_base: bool = False,
               name: str | None = None) -> RobotModel:
    """Load a fixed-base robot.

    Args:
        source: a URDF path, a URDF XML string, the name of a shipped arm (``"two_link"``,
            ``"three_link"``) or of an example-robot-data robot (``"panda"``, ``"ur5"``, ...).
        lock_joints: joints to weld, as ``{name: position [rad or m]}``, or a list of names locked at the
            robot's reference posture (its SRDF default, else zero). The result is a reduced model.
        package_dirs: extra folders searched for ``package://`` meshes (used by the viewers).
        side_file: the TOML side file: ``True`` looks for ``<stem>.side.toml`` next to the URDF, a
            path names one, ``False`` ignores it (see :mod:`pinsmc.model.side_file`).
        fix_base: weld a floating base (URDF ``floating``/``planar`` root joint, or a floating-base
            example-robot-data robot) to the world at the origin instead of rejecting the model.
        name: the model's name (default: the URDF's robot name, or the name given as ``source``).
    """
    urdf_path, xml, dirs, srdf, floating_loader = _resolve_source(source)
    dirs = dirs + [_existing_dir(d) for d in package_dirs]
    if floating_loader and not fix_base:
        raise FloatingBaseError(
            f"robot {str(source)!r} has a floating base; pinsmc simulates fixed-base arms. Pass "
            "fix_base=True to weld its base to the world at the origin.")
    model = _build_model(xml, str(source) if urdf_path is None else str(urdf_path))
    model = _fix_base(model, fix_base, str(source))
    references = _reference_configurations(model, srdf)
    sides = _side_file(side_file, urdf_path)
    _apply_side_file(model, sides)
    locked = _locked_positions(model, lock_joints, references)
    if locked:
        model, references = _reduce(model, locked, references)
    robot_name = name or (str(source) if _is_name(source) else str(ET.fromstring(xml).get("name", "robot")))
    friction = FrictionDefaults(
        viscous=_joint_vector(model, sides.viscous_friction, "friction.viscous", model.damping),
        coulomb=_joint_vector(model, sides.coulomb_friction, "friction.coulomb", model.friction),
    )
    return RobotModel(model, name=robot_name,
                      source=ModelSource(xml, str(urdf_path) if urdf_path else None,
                                         tuple(str(d) for d in dirs), dict(locked),
                                         str(source) if _is_name(source) else None),
                      friction=friction, reference_configurations=references)


# --------------------------------------------------------------------------------------- sources
def _is_name(source: str | os.PathLike[str]) -> bool:
    text = str(source)
    return not isinstance(source, os.PathLike) and "<" not in text and "/" not in text \
        and not text.endswith((".urdf", ".xml"))


def _resolve_source(source: str | os.PathLike[str]) -> tuple[Path | None, str, list[Path], Path | None,
                                                             bool]:
    """Return (urdf path or None, xml text, package dirs, srdf path or None, floating-base loader)."""
    text = str(source)
    if not isinstance(source, os.PathLike) and text.lstrip().startswith("<"):
        return None, text, [], None, False
    if _is_name(source):
        return _resolve_name(text)
    path = Path(text).expanduser()
    if not path.is_file():
        raise RobotFileNotFoundError(f"source: URDF file {str(path)!r} does not exist")
    return path.resolve(), path.read_text(encoding="utf-8"), [path.resolve().parent], None, False


def _resolve_name(name: str) -> tuple[Path | None, str, list[Path], Path | None, bool]:
    shipped = ROBOTS_DIR / f"{name}.urdf"
    if shipped.is_file():
        return shipped, shipped.read_text(encoding="utf-8"), [ROBOTS_DIR], None, False
    from example_robot_data.robots_loader import ROBOTS
    from example_robot_data.utils import getModelPath

    loader = ROBOTS.get(name)
    if loader is None or not loader.urdf_filename:
        raise UnknownNameError("robot", name, shipped_robot_names() + example_robot_data_names(),
                               hint="Or pass a URDF path or a URDF XML string")
    relative = os.path.join(loader.path, loader.urdf_subpath, loader.urdf_filename)
    model_dir = Path(loader.model_path or getModelPath(relative))
    urdf = model_dir / relative
    srdf = model_dir / loader.path / loader.srdf_subpath / loader.srdf_filename \
        if loader.srdf_filename else None
    return urdf, urdf.read_text(encoding="utf-8"), [model_dir.parent.parent, model_dir], \
        srdf if srdf and srdf.is_file() else None, bool(loader.free_flyer)


def _existing_dir(directory: str | os.PathLike[str]) -> Path:
    path = Path(directory).expanduser()
    if not path.is_dir():
        raise RobotFileNotFoundError(f"package_dirs: folder {str(path)!r} does not exist")
    return path.resolve()


# --------------------------------------------------------------------------------------- building
def _build_model(xml: str, origin: str) -> pin.Model:
    try:
        root = ET.fromstring(xml)
    except ET.ParseError as exc:
        raise URDFParseError(f"URDF {origin}: malformed XML ({exc})") from exc
    if root.tag != "robot":
        raise URDFParseError(f"URDF {origin}: root element is <{root.tag}>, expected <robot>")
    for link in root.iter("link"):
        mass = link.find("inertial/mass")
        if mass is not None and float(mass.get("value", "0")) < 0:
            raise InvalidParameterError(f"URDF {origin}: link {link.get('name')!r} has mass "
                                        f"{mass.get('value')} kg, expected a non-negative mass")
    try:
        return pin.buildModelFromXML(xml)
    except (RuntimeError, ValueError) as exc:
        raise URDFParseError(f"URDF {origin}: Pinocchio could not build a model: {exc}") from exc


def _fix_base(model: pin.Model, fix_base: bool, origin: str) -> pin.Model:
    floating = [i for i in range(1, model.njoints)
                if model.joints[i].shortname() in _FLOATING_JOINTS and model.parents[i] == 0]
    if not floating:
        return model
    names = [model.names[i] for i in floating]
    if not fix_base:
        raise FloatingBaseError(
            f"URDF {origin}: root joint(s) {names} are floating; pinsmc simulates fixed-base arms. "
            "Replace the floating joint with a fixed joint in the URDF, or pass fix_base=True to weld "
            "the base to the world at the origin.")
    return pin.buildReducedModel(model, floating, pin.neutral(model))


def _reference_configurations(model: pin.Model, srdf: Path | None) -> dict[str, np.ndarray]:
    if srdf is None:
        return {}
    pin.loadReferenceConfigurations(model, str(srdf), False)
    configurations = model.referenceConfigurations
    return {str(entry.key()): np.array(entry.data()) for entry in configurations}


def _side_file(side_file: str | os.PathLike[str] | bool, urdf_path: Path | None) -> SideFile:
    if side_file is False:
        return SideFile()
    if side_file is True:
        if urdf_path is None:
            return SideFile()
        candidate = side_file_path(urdf_path)
        if candidate.is_file():
            return read_side_file(candidate)
        old = legacy_side_file(urdf_path)
        if old is not None:
            raise URDFParseError(f"side file {old}: side files are named <urdf stem>.side.toml (so that a scenario "
                                 f"{old.name} beside {urdf_path.name} is never read as one); rename it to "
                                 f"{candidate.name}")
        return SideFile()
    path = Path(side_file).expanduser()
    if not path.is_file():
        raise RobotFileNotFoundError(f"side_file: {str(path)!r} does not exist")
    return read_side_file(path)


def _apply_side_file(model: pin.Model, side: SideFile) -> None:
    if side.gravity is not None:
        model.gravity = pin.Motion(np.array(side.gravity), np.zeros(3))
    if side.armature:
        model.armature = _joint_vector(model, side.armature, "armature", model.armature)


def _joint_vector(model: pin.Model, table: Mapping[str, float], key: str,
                  default: np.ndarray) -> np.ndarray:
    vector = np.array(default, dtype=float).copy()
    names = [str(n) for n in model.names[1:]]
    for joint, value in table.items():
        if joint not in names:
            raise UnknownNameError("joint", joint, names, hint=f"Check the side file table [{key}]")
        index = model.joints[model.getJointId(joint)]
        vector[index.idx_v:index.idx_v + index.nv] = value
    return vector


# --------------------------------------------------------------------------------------- locking
def _locked_positions(model: pin.Model, lock_joints: Mapping[str, float] | Sequence[str],
                      references: Mapping[str, np.ndarray]) -> dict[str, float]:
    names = [str(n) for n in model.names[1:]]
    if isinstance(lock_joints, str):
        lock_joints = [lock_joints]
    if isinstance(lock_joints, Mapping):
        requested = dict(lock_joints)
    else:
        posture = next(iter(references.values()), pin.neutral(model))
        requested = {}
        for joint in lock_joints:
            if joint in names:
                requested[joint] = float(posture[model.joints[model.getJointId(joint)].idx_q])
            else:
                requested[joint] = 0.0
    for joint, value in requested.items():
        if joint not in names:
            raise UnknownNameError("joint", joint, names, hint="Check lock_joints")
        coordinates = model.joints[model.getJointId(joint)].nq
        if coordinates != 1:
            raise InvalidParameterError(f"lock_joints: joint {joint!r} has {coordinates} configuration coordinates; "
                                        "only one-coordinate joints can be locked at a value")
        if not np.isfinite(float(value)):
            raise InvalidParameterError(f"lock_joints: position of {joint!r} must be finite, received {value!r}")
    return {joint: float(value) for joint, value in requested.items()}


def _reduce(model: pin.Model, locked: Mapping[str, float],
            references: Mapping[str, np.ndarray]) -> tuple[pin.Model, dict[str, np.ndarray]]:
    q_locked = next(iter(references.values()), pin.neutral(model)).copy()
    for joint, value in locked.items():
        q_locked[model.joints[model.getJointId(joint)].idx_q] = value
    joint_ids = [model.getJointId(joint) for joint in locked]
    reduced = pin.buildReducedModel(model, joint_ids, q_locked)
    kept = [model.getJointId(str(n)) for n in reduced.names[1:]]
    reduced_refs = {}
    for key, q_full in references.items():
        reduced_refs[key] = np.concatenate([
            q_full[model.joints[j].idx_q:model.joints[j].idx_q + model.joints[j].nq] for j in kept])
    return reduced, reduced_refs
