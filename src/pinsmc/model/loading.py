"""load_robot: a URDF file, a URDF XML string, a shipped arm or an example-robot-data robot -> RobotModel."""

from __future__ import annotations

import contextlib
import os
import re
import sys
import tempfile
from collections.abc import Iterable, Iterator, Mapping, Sequence
from pathlib import Path

import numpy as np
import pinocchio as pin

from pinsmc.errors import (
    FloatingBaseError,
    InvalidParameterError,
    RobotFileNotFoundError,
    UnknownNameError,
    URDFParseError,
    URDFStructureError,
    echo,
)
from pinsmc.model.mimic import mimic_relations
from pinsmc.model.reduction import joint_position, reduce_model, set_joint_position
from pinsmc.model.robot_model import FrictionDefaults, ModelSource, RobotModel
from pinsmc.model.side_file import SideFile, legacy_side_file, read_side_file, side_file_path
from pinsmc.model.validation import check_dynamics, check_urdf, decode

ROBOTS_DIR = Path(__file__).resolve().parent.parent / "robots"
"""The arms shipped with pinsmc (``two_link``, ``three_link``): the repository's ``robots/`` folder."""

_FLOATING_JOINTS = ("JointModelFreeFlyer", "JointModelPlanar")
BOM = "\ufeff"
"""A byte-order mark: dropped from the start of a URDF string, as from a file."""


def shipped_robot_names() -> list[str]:
    """Names of the arms shipped in ``robots/``."""
    return sorted(p.stem for p in ROBOTS_DIR.glob("*.urdf"))


def example_robot_data_names() -> list[str]:
    """Names of example-robot-data robots described by a URDF (fixed- and floating-base)."""
    from example_robot_data.robots_loader import ROBOTS

    return sorted(name for name, loader in ROBOTS.items() if loader.urdf_filename)


def load_robot(source: str | bytes | os.PathLike[str], *, lock_joints: Mapping[str, float] | Sequence[str] = (),
               package_dirs: Iterable[str | os.PathLike[str]] = (),
               side_file: str | os.PathLike[str] | bool = True, fix_base: bool = False,
               name: str | None = None, allow_unphysical_inertia: bool = False) -> RobotModel:
    """Load a fixed-base robot.

    Args:
        source: a URDF path, a URDF XML string or its UTF-8 bytes (a byte-order mark is dropped), the name of a
            shipped arm (``"two_link"``, ``"three_link"``) or of an example-robot-data robot (``"panda"``,
            ``"ur5"``, ...). A xacro file (``arm.urdf.xacro``) is refused: expand it first.
        lock_joints: joints to weld, as ``{name: position [rad or m]}`` (a continuous joint's angle), or a
            list of names locked at the robot's reference posture (its SRDF default, else zero). The result is
            a reduced model.
        package_dirs: extra folders searched for ``package://`` meshes (used by the viewers).
        side_file: the TOML side file: ``True`` looks for ``<stem>.side.toml`` next to the URDF, a
            path names one, ``False`` ignores it (see :mod:`pinsmc.model.side_file`).
        fix_base: weld a floating base (URDF ``floating``/``planar`` root joint, or a floating-base
            example-robot-data robot) to the world at the origin instead of rejecting the model.
        name: the model's name (default: the URDF's robot name, or the name given as ``source``).
        allow_unphysical_inertia: accept moving links whose inertia tensor has a negative principal moment or
            breaks the triangle inequality (placeholder data in many published URDFs); the mass matrix must
            still be finite and positive definite. See docs/validation.md.

    Raises:
        URDFError: (a subclass) when the URDF is not a robot pinsmc can simulate; the message names the link or
            joint, the value and what is expected (docs/validation.md lists every check).
    """
    urdf_path, xml, dirs, srdf, floating_loader = _resolve_source(source)
    dirs = dirs + [_existing_dir(d) for d in package_dirs]
    if floating_loader and not fix_base:
        raise FloatingBaseError(
            f"robot {str(source)!r} has a floating base; pinsmc simulates fixed-base arms. Pass "
            "fix_base=True to weld its base to the world at the origin.")
    origin = _origin(xml, urdf_path)
    checked = check_urdf(xml, origin, check_inertia=not allow_unphysical_inertia)
    model = _build_model(xml, origin, checked.mimics)
    model = _fix_base(model, fix_base, origin)
    references = _reference_configurations(model, srdf)
    sides = _side_file(side_file, urdf_path)
    _apply_side_file(model, sides)
    locked = _locked_positions(model, lock_joints, references)
    if locked:
        model, references = _reduce(model, locked, references)
    check_dynamics(model, origin)
    robot_name = name or (str(source) if _is_name(source) else checked.name or "robot")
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
def _origin(xml: str, urdf_path: Path | None) -> str:
    """How messages name the URDF: its path, else the start of the XML string."""
    if urdf_path is not None:
        return str(urdf_path)
    text = " ".join(xml.split())
    return text if len(text) <= 60 else text[:57] + "..."


_FILE_SUFFIXES = (".urdf", ".xml", ".xacro")


def _is_name(source: str | bytes | os.PathLike[str]) -> bool:
    if isinstance(source, os.PathLike | bytes | bytearray):
        return False
    return "<" not in source and "/" not in source and not source.endswith(_FILE_SUFFIXES)


def _resolve_source(source: str | bytes | os.PathLike[str]) -> tuple[Path | None, str, list[Path], Path | None,
                                                                     bool]:
    """Return (urdf path or None, xml text, package dirs, srdf path or None, floating-base loader)."""
    if isinstance(source, bytes | bytearray):  # a URDF's bytes, as read from a file
        return None, decode(bytes(source), "given as bytes"), [], None, False
    text = str(source)
    if not isinstance(source, os.PathLike) and text.removeprefix(BOM).lstrip().startswith("<"):
        return None, text.removeprefix(BOM), [], None, False
    if _is_name(source):
        return _resolve_name(text)
    path = Path(text).expanduser()
    if not path.is_file():
        raise RobotFileNotFoundError(f"source: URDF file {echo(str(path))} does not exist")
    if path.name.endswith(".xacro"):
        raise URDFParseError(f"source: {echo(str(path))} is a xacro file (macros that generate a URDF), not a URDF; "
                             "expand it first (ROS's 'xacro robot.urdf.xacro > robot.urdf') and load the result")
    return path.resolve(), _read(path), [path.resolve().parent], None, False


def _resolve_name(name: str) -> tuple[Path | None, str, list[Path], Path | None, bool]:
    shipped = ROBOTS_DIR / f"{name}.urdf"
    if shipped.is_file():
        return shipped, _read(shipped), [ROBOTS_DIR], None, False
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
    return urdf, _read(urdf), [model_dir.parent.parent, model_dir], \
        srdf if srdf and srdf.is_file() else None, bool(loader.free_flyer)


def _read(path: Path) -> str:
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise RobotFileNotFoundError(f"source: URDF file {echo(str(path))} cannot be read ({exc.strerror})") from exc
    return decode(data, str(path))


def _existing_dir(directory: str | os.PathLike[str]) -> Path:
    path = Path(directory).expanduser()
    if not path.is_dir():
        raise RobotFileNotFoundError(f"package_dirs: folder {str(path)!r} does not exist")
    return path.resolve()


# --------------------------------------------------------------------------------------- building
def _build_model(xml: str, origin: str, mimics: Sequence[tuple[str, str]]) -> pin.Model:
    """Pinocchio's model of a checked URDF; urdfdom's complaints (printed on fd 2) become the error message."""
    with _captured_stderr() as captured:
        try:
            model = pin.buildModelFromXML(xml, mimic=bool(mimics))
        except (RuntimeError, ValueError) as error:
            model, failure = None, error
    complaints = _urdfdom_reasons(captured.text)
    if model is not None:
        if complaints:  # urdfdom skipped an element it could not read (an inertial, a visual) and went on
            raise URDFParseError(f"URDF {origin}: urdfdom could not read part of it: {'; '.join(complaints)}")
        sys.stderr.write(captured.text)  # anything else it said (warnings) is passed on
        return model
    reason = "; ".join(complaints or _pinocchio_reasons(str(failure))) or str(failure)
    if mimics and "mimic joint is not in the kinematic tree" in reason:
        with _captured_stderr():
            order = [str(n) for n in pin.buildModelFromXML(xml).names]  # the same tree, mimic joints independent
        early = [f"{joint!r} (mimics {leader!r})" for joint, leader in mimics
                 if order.index(joint) < order.index(leader)]
        if early:
            raise URDFStructureError(f"URDF {origin}: mimic joint(s) {', '.join(early)} come before the joint they "
                                     "mimic in Pinocchio's depth-first order, which Pinocchio cannot model; expected "
                                     "each mimicked joint earlier in the tree than its mimic joints")
    raise URDFParseError(f"URDF {origin}: Pinocchio could not build a model: {reason}") from failure


class _Captured:
    text = ""


@contextlib.contextmanager
def _captured_stderr() -> Iterator[_Captured]:
    """Collect what C++ code writes on file descriptor 2 during the block (into ``captured.text``)."""
    captured = _Captured()
    sys.stderr.flush()
    try:
        saved = os.dup(2)
    except OSError:  # no stderr at all (a detached process): nothing to capture
        yield captured
        return
    try:
        with tempfile.TemporaryFile() as sink:
            os.dup2(sink.fileno(), 2)
            try:
                yield captured
            finally:
                os.dup2(saved, 2)
                sink.seek(0)
                captured.text = sink.read().decode("utf-8", "replace")
    finally:
        os.close(saved)


def _urdfdom_reasons(text: str) -> list[str]:
    """The ``Error: ...`` lines urdfdom printed, without their source locations."""
    return [" ".join(m.split()) for m in re.findall(r"Error:\s*(.*?)\s*(?:\n\s*at line [^\n]*|$)", text, re.M)]


def _pinocchio_reasons(text: str) -> list[str]:
    """The ``message:`` and ``hint:`` of a Pinocchio exception (its file and function lines dropped)."""
    parts = re.findall(r"^(?:message|hint):\s*\n?(.*)$", text, re.M)
    return [" ".join(p.split()) for p in parts if p.strip()] if parts else []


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
    return reduce_model(model, floating, pin.neutral(model))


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
    followers = {r.joint: r for r in mimic_relations(model)}
    for joint, value in table.items():
        if joint not in names:
            raise UnknownNameError("joint", joint, names, hint=f"Check the side file table [{key}]")
        if joint in followers:
            raise InvalidParameterError(f"side file [{key}]: joint {joint!r} is a mimic joint ({followers[joint]}), "
                                        f"not a degree of freedom; give the value to {followers[joint].mimicked!r}")
        index = model.joints[model.getJointId(joint)]
        vector[index.idx_v:index.idx_v + index.nv] = value
    return vector


# --------------------------------------------------------------------------------------- locking
def _locked_positions(model: pin.Model, lock_joints: Mapping[str, float] | Sequence[str],
                      references: Mapping[str, np.ndarray]) -> dict[str, float]:
    """Positions of the joints to weld; a locked joint's mimic joints are locked with it, where they follow."""
    names = [str(n) for n in model.names[1:]]
    followers = {r.joint: r for r in mimic_relations(model)}
    if isinstance(lock_joints, str):
        lock_joints = [lock_joints]
    if isinstance(lock_joints, Mapping):
        requested = dict(lock_joints)
    else:
        posture = next(iter(references.values()), pin.neutral(model))
        requested = {}
        for joint in lock_joints:
            if joint in names and joint not in followers:
                requested[joint] = joint_position(model.joints[model.getJointId(joint)], posture)
            elif joint not in followers:
                requested[joint] = 0.0
    for joint, value in requested.items():
        if joint not in names:
            raise UnknownNameError("joint", joint, names, hint="Check lock_joints")
        if joint in followers:
            continue
        index = model.joints[model.getJointId(joint)]
        if index.nv != 1:
            raise InvalidParameterError(f"lock_joints: joint {joint!r} has {index.nv} degrees of freedom; only "
                                        "one-degree-of-freedom joints (revolute, continuous, prismatic) can be locked")
        if not np.isfinite(float(value)):
            raise InvalidParameterError(f"lock_joints: position of {joint!r} must be finite, received {echo(value)}")
    locked = {joint: float(value) for joint, value in requested.items() if joint not in followers}
    for relation in followers.values():
        if relation.mimicked in locked:
            follows = relation.multiplier * locked[relation.mimicked] + relation.offset
            given = requested.get(relation.joint, follows)
            if not np.isfinite(float(given)) or abs(float(given) - follows) > 1e-9 * max(1.0, abs(follows)):
                raise InvalidParameterError(f"lock_joints: joint {relation.joint!r} mimics ({relation}), so it is "
                                            f"locked at {follows:g}; received {echo(given)}")
            locked[relation.joint] = follows
        elif relation.joint in lock_joints:
            raise InvalidParameterError(f"lock_joints: joint {relation.joint!r} mimics {relation.mimicked!r} "
                                        f"({relation}); lock {relation.mimicked!r} instead (its mimic joints follow)")
    return locked


def _reduce(model: pin.Model, locked: Mapping[str, float],
            references: Mapping[str, np.ndarray]) -> tuple[pin.Model, dict[str, np.ndarray]]:
    q_locked = next(iter(references.values()), pin.neutral(model)).copy()
    followers = {r.joint for r in mimic_relations(model)}
    for joint, value in locked.items():
        if joint not in followers:  # a mimic joint's position follows from its mimicked joint's
            index = model.joints[model.getJointId(joint)]
            set_joint_position(index, q_locked, value)
    joint_ids = [model.getJointId(joint) for joint in locked]
    reduced = reduce_model(model, joint_ids, q_locked)
    kept = [model.getJointId(str(n)) for n in reduced.names[1:]]
    reduced_refs = {}
    for key, q_full in references.items():
        reduced_refs[key] = np.concatenate([
            q_full[model.joints[j].idx_q:model.joints[j].idx_q + model.joints[j].nq] for j in kept])
    return reduced, reduced_refs
