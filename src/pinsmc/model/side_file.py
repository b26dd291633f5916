"""The TOML side file: what a URDF cannot carry (rotor inertia, friction defaults, gravity).

A side file sits next to its URDF, named ``<stem>.side.toml`` (``two_link.urdf`` -> ``two_link.side.toml``),
so that a scenario ``myarm.toml`` beside ``myarm.urdf`` is never taken for one. Its keys are only those
below; a file with a scenario's tables (``[robot]``, ``[simulation]``, ``[reference]``, ``[[controllers]]``)
is refused as a side file, and a scenario loader refuses a side file (see
:func:`looks_like_side_file`). A ``<stem>.toml`` beside the URDF holding only side-file keys (the old
name) is an error asking for the rename, never silently ignored::

    description = "Feng, Yu & Man (2002) two-link arm"
    gravity = [0.0, 0.0, -9.8]          # [m/s^2], world frame

    [armature]                          # rotor inertia reflected to the joint [kg m^2]
    shoulder = 5.0

    [friction.viscous]                  # [N m s/rad]
    shoulder = 1.0

    [friction.coulomb]                  # [N m]
    shoulder = 2.0

Every key is checked: an unknown key is an error naming it, the file and the keys allowed.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from pinsmc.errors import InvalidParameterError, URDFParseError, echo

_TOP_KEYS = {"description", "gravity", "armature", "friction"}
_FRICTION_KEYS = {"viscous", "coulomb"}
SUFFIX = ".side.toml"
SCENARIO_TABLES = ("robot", "simulation", "reference", "controllers")
"""Tables that make a TOML file a scenario."""


def side_file_path(urdf: Path) -> Path:
    """Where the side file of ``urdf`` is looked for: ``<stem>.side.toml`` beside it."""
    return urdf.with_name(urdf.stem + SUFFIX)


def looks_like_side_file(content: dict) -> bool:
    """True for parsed TOML with side-file keys only (and at least one of armature, friction, gravity)."""
    return bool(content) and set(content) <= _TOP_KEYS and bool(set(content) & {"armature", "friction", "gravity"})


def legacy_side_file(urdf: Path) -> Path | None:
    """``<stem>.toml`` beside ``urdf`` when it holds a side file under the old name (else None)."""
    old = urdf.with_suffix(".toml")
    if not old.is_file():
        return None
    try:
        content = tomllib.loads(old.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError):
        return None
    return old if looks_like_side_file(content) else None


@dataclass(frozen=True)
class SideFile:
    """The parsed contents of a side file; joint-keyed tables map joint names to numbers."""

    path: Path | None = None
    description: str = ""
    gravity: tuple[float, float, float] | None = None
    armature: dict[str, float] = field(default_factory=dict)
    viscous_friction: dict[str, float] = field(default_factory=dict)
    coulomb_friction: dict[str, float] = field(default_factory=dict)


def read_side_file(path: Path) -> SideFile:
    """Parse and validate a side file; raise URDFParseError naming the file and key on any problem."""
    try:
        with path.open("rb") as stream:
            content = tomllib.load(stream)
    except tomllib.TOMLDecodeError as exc:
        raise URDFParseError(f"side file {path}: invalid TOML: {exc}") from exc
    tables = [key for key in SCENARIO_TABLES if key in content]
    if tables:
        raise URDFParseError(f"side file {path}: this looks like a scenario (it has {', '.join(tables)}), not a "
                             f"URDF's side file; run it with 'pinsmc run {path}'. A side file is named "
                             f"<urdf stem>{SUFFIX} and holds only {', '.join(sorted(_TOP_KEYS))}")
    _reject_unknown(content, _TOP_KEYS, path, "")
    friction = content.get("friction", {})
    if not isinstance(friction, dict):
        raise URDFParseError(f"side file {path}: key 'friction' must be a table, received {echo(friction)}")
    _reject_unknown(friction, _FRICTION_KEYS, path, "friction.")
    gravity = content.get("gravity")
    if gravity is not None:
        if not (isinstance(gravity, list) and len(gravity) == 3
                and all(isinstance(g, int | float) for g in gravity)):
            raise URDFParseError(f"side file {path}: key 'gravity' must be 3 numbers [m/s^2], "
                                 f"received {echo(gravity)}")
        gravity = tuple(float(g) for g in gravity)
    description = content.get("description", "")
    if not isinstance(description, str):
        raise URDFParseError(f"side file {path}: key 'description' must be a string")
    return SideFile(
        path=path,
        description=description,
        gravity=gravity,
        armature=_joint_table(content.get("armature", {}), path, "armature"),
        viscous_friction=_joint_table(friction.get("viscous", {}), path, "friction.viscous"),
        coulomb_friction=_joint_table(friction.get("coulomb", {}), path, "friction.coulomb"),
    )


def _reject_unknown(table: dict, allowed: set[str], path: Path, prefix: str) -> None:
    for key in table:
        if key not in allowed:
            raise URDFParseError(f"side file {path}: unknown key '{prefix}{key}'; allowed keys: "
                                 f"{', '.join(prefix + k for k in sorted(allowed))}")


def _joint_table(table: object, path: Path, key: str) -> dict[str, float]:
    if not isinstance(table, dict):
        raise URDFParseError(f"side file {path}: key '{key}' must be a table of joint = number")
    values: dict[str, float] = {}
    for joint, value in table.items():
        if isinstance(value, bool) or not isinstance(value, int | float) or value < 0:
            raise InvalidParameterError(f"side file {path}: '{key}.{joint}' must be a non-negative number, "
                                        f"received {echo(value)}")
        values[joint] = float(value)
    return values
