"""The mesh files a robot's URDF names for its visuals, and which of them cannot be found.

Found as Pinocchio finds them when it builds the visual model (what the 3-D playback shows): ``package://P/f``
(and ``model://``) is ``D/P/f`` for the first folder ``D`` of the robot's package dirs, then of
``ROS_PACKAGE_PATH`` and of ``AMENT_PREFIX_PATH`` (its ``share`` folders), holding it; a relative path is
looked up in the same folders; ``file://f`` and an absolute path are ``f`` itself. Checking costs a parse of
the URDF and a file lookup per mesh: a run can know before it starts that its playback would fail.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from pinsmc.model.robot_model import RobotModel

_SCHEMES = ("package://", "model://")


@dataclass(frozen=True)
class MeshFile:
    """A ``<mesh filename=...>`` of a link's visual, and the file it resolves to (``None``: not found)."""

    link: str
    filename: str
    path: Path | None


def search_folders(package_dirs: Sequence[str | os.PathLike[str]]) -> list[Path]:
    """The folders searched for meshes, in order: ``package_dirs``, ``ROS_PACKAGE_PATH``, ``AMENT_PREFIX_PATH``."""
    folders = [Path(d) for d in package_dirs]
    folders += [Path(d) for d in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if d]
    folders += [Path(d) / "share" for d in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if d]
    return folders


def resolve_mesh(filename: str, folders: Sequence[Path]) -> Path | None:
    """The file ``filename`` names (see the module doc), or ``None`` when no folder holds it."""
    if filename.startswith(_SCHEMES):
        relative = filename.split("://", 1)[1]
    elif filename.startswith("file://"):
        path = Path(filename.removeprefix("file://"))
        return path if path.is_file() else None
    elif "://" in filename:
        return None  # a scheme Pinocchio does not read (http://, ...)
    elif Path(filename).is_absolute():
        return Path(filename) if Path(filename).is_file() else None
    else:
        relative = filename
    for folder in folders:
        candidate = folder / relative
        if candidate.is_file():
            return candidate
    return None


def visual_meshes(robot: RobotModel) -> list[MeshFile]:
    """Every mesh file of the robot's visuals, with the file it resolves to through its package dirs."""
    folders = search_folders(robot.source.package_dirs)
    meshes = []
    for link in ET.fromstring(robot.source.urdf_xml).iter("link"):
        for visual in link.findall("visual"):
            for mesh in visual.iter("mesh"):
                filename = mesh.get("filename", "")
                meshes.append(MeshFile(str(link.get("name")), filename, resolve_mesh(filename, folders)))
    return meshes


def missing_meshes(robot: RobotModel) -> list[MeshFile]:
    """The visual meshes that cannot be found (the playback of ``pinsmc.viz`` would fail on them)."""
    return [mesh for mesh in visual_meshes(robot) if mesh.path is None]


def describe_missing(robot: RobotModel, missing: Sequence[MeshFile], shown: int = 3) -> str:
    """``link 'l1': 'package://arm/l1.stl' (and 2 more), searched in [...]; the folder to add`` for a message."""
    listed = ", ".join(f"link {m.link!r}: {m.filename!r}" for m in missing[:shown])
    more = f" (and {len(missing) - shown} more)" if len(missing) > shown else ""
    searched = [str(f) for f in search_folders(robot.source.package_dirs)]
    packages = sorted({m.filename.split("://", 1)[1].split("/")[0] for m in missing if m.filename.startswith(_SCHEMES)})
    holds = f"the folder that holds {', '.join(repr(p + '/') for p in packages)}" if packages else "their folder"
    return f"{listed}{more}, searched in {searched}; add {holds} to the package dirs"
