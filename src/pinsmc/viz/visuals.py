"""The robot's visual geometry, rebuilt from its URDF and placed by the robot's own (reduced) kinematics.

:func:`build_visual_model` reads the URDF kept in ``robot.source`` with Pinocchio
(``pin.buildGeomFromUrdfString`` with ``pin.GeometryType.VISUAL``, ``package://`` meshes resolved through
``robot.source.package_dirs``) on the *full* model, then welds every joint the robot does not have (its
locked joints at their recorded positions, a floating root at the origin) with the geometry overload of
``pin.buildReducedModel``. That overload moves each visual of a welded link onto the kept parent joint with
the locked placement folded in, so the reduced geometry model indexes the same joints as
``robot.pin_model`` and is placed by ``pin.updateGeometryPlacements`` on the robot's configuration
vectors, continuous joints (``nq != nv``) included.

Meshes are read through coal's loader (the vertices Pinocchio already holds, scaled by the URDF ``scale``)
and kept once per ``(file, scale)``: two visuals of one mesh (the Panda's fingers, the reference ghost)
share it. Nothing here imports meshcat.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from pinsmc.errors import InvalidParameterError, RobotFileNotFoundError, URDFParseError
from pinsmc.model.mimic import mimic_relations
from pinsmc.model.reduction import reduce_model, set_joint_position
from pinsmc.model.robot_model import RobotModel


@dataclass(frozen=True)
class MeshShape:
    """A triangle mesh in its link's visual frame [m], scale applied: ``vertices (n, 3)``, ``faces (m, 3)``."""

    vertices: np.ndarray
    faces: np.ndarray
    source: str


@dataclass(frozen=True)
class MeshFile:
    """A mesh file the loader could not turn into triangles, embedded as a file (``dae``, ``stl``, ``obj``)."""

    path: str
    format: str
    scale: tuple[float, float, float]


@dataclass(frozen=True)
class Primitive:
    """A URDF shape and its size [m].

    ``box``: lengths (x, y, z); ``sphere``: (radius,); ``cylinder``, ``capsule``, ``cone``: (radius,
    length along the visual frame's z axis).
    """

    kind: str
    size: tuple[float, ...]


Shape = MeshShape | MeshFile | Primitive


@dataclass(frozen=True)
class VisualItem:
    """One visual element of one link.

    Attributes:
        name: a node name unique in the model, made of ``[A-Za-z0-9_-]`` (three.js track names).
        geometry_name: Pinocchio's name of the geometry object (``<link>_<index>``).
        frame: the frame (URDF link) the visual belongs to.
        offset: the visual's placement relative to ``frame``, a 4x4 homogeneous matrix.
        shape: key of the shape in :attr:`VisualModel.shapes`.
        color: RGBA in [0, 1] from the URDF material (Pinocchio's default grey without one).
    """

    name: str
    geometry_name: str
    frame: str
    offset: np.ndarray
    shape: str
    color: tuple[float, float, float, float]


class VisualModel:
    """The visual elements of a robot and their world placements at any configuration of that robot."""

    def __init__(self, robot: RobotModel, geometry_model: pin.GeometryModel, items: tuple[VisualItem, ...],
                 shapes: dict[str, Shape], geometry_ids: tuple[int, ...]) -> None:
        self.robot = robot
        self.geometry_model = geometry_model
        self.items = items
        self.shapes = shapes
        self._ids = geometry_ids
        self._data = robot.pin_model.createData()
        self._geometry_data = pin.GeometryData(geometry_model)

    def placements(self, q: np.ndarray) -> np.ndarray:
        """World placements of the items at configuration ``q`` (shape ``(nq,)``): ``(K, 4, 4)``."""
        q = np.asarray(q, dtype=float)
        if q.shape != (self.robot.nq,):
            raise InvalidParameterError(f"q: expected shape ({self.robot.nq},) for robot {self.robot.name!r}, "
                                        f"received shape {q.shape}")
        model = self.robot.pin_model
        pin.forwardKinematics(model, self._data, q)
        pin.updateGeometryPlacements(model, self._data, self.geometry_model, self._geometry_data)
        out = np.empty((len(self._ids), 4, 4))
        for k, gid in enumerate(self._ids):
            out[k] = self._geometry_data.oMg[gid].homogeneous
        return out

    def __repr__(self) -> str:
        return f"VisualModel({self.robot.name!r}, items={len(self.items)}, shapes={len(self.shapes)})"


def build_visual_model(robot: RobotModel) -> VisualModel:
    """The visual model of ``robot`` (meshes through ``robot.source.package_dirs``); see the module doc."""
    source = robot.source
    try:
        full = pin.buildModelFromXML(source.urdf_xml, mimic=bool(robot.mimic_joints))
    except (RuntimeError, ValueError) as exc:
        raise URDFParseError(f"robot {robot.name!r}: Pinocchio could not rebuild the URDF model: {exc}") from exc
    try:
        geometry = pin.buildGeomFromUrdfString(full, source.urdf_xml, pin.GeometryType.VISUAL,
                                               package_dirs=[str(d) for d in source.package_dirs])
    except (RuntimeError, ValueError) as exc:
        raise RobotFileNotFoundError(
            f"robot {robot.name!r}: could not load its visual meshes ({exc}). Searched package dirs: "
            f"{list(source.package_dirs)}; pass package_dirs=[...] to load_robot.") from exc
    reduced, geometry = _reduce(full, geometry, robot)
    items: list[VisualItem] = []
    shapes: dict[str, Shape] = {}
    ids: list[int] = []
    used: set[str] = set()
    for gid, obj in enumerate(geometry.geometryObjects):
        key, shape = _shape(obj)
        if shape is None:
            continue
        shapes.setdefault(key, shape)
        frame = reduced.frames[obj.parentFrame]
        if frame.parentJoint != obj.parentJoint:
            raise InvalidParameterError(f"robot {robot.name!r}: visual {obj.name!r} hangs on frame "
                                        f"{frame.name!r} of another joint")
        offset = (frame.placement.inverse() * obj.placement).homogeneous
        items.append(VisualItem(name=_unique(_node_name(obj.name), used), geometry_name=str(obj.name),
                                frame=str(frame.name), offset=offset, shape=key,
                                color=tuple(float(c) for c in obj.meshColor)))  # type: ignore[arg-type]
        ids.append(gid)
    return VisualModel(robot, geometry, tuple(items), shapes, tuple(ids))


def _reduce(full: pin.Model, geometry: pin.GeometryModel,
            robot: RobotModel) -> tuple[pin.Model, pin.GeometryModel]:
    """Weld the joints of ``full`` that ``robot`` does not have; check the result matches the robot."""
    kept = set(robot.body_joint_names)
    lock = [j for j in range(1, full.njoints) if str(full.names[j]) not in kept]
    reduced = full
    if lock:
        q_lock = pin.neutral(full)
        followers = {r.joint for r in mimic_relations(full)}  # their position follows their mimicked joint's
        for joint, value in robot.source.locked_joints.items():
            if full.existJointName(joint) and joint not in followers:
                set_joint_position(full.joints[full.getJointId(joint)], q_lock, float(value))
        reduced, geometry = reduce_model(full, lock, q_lock, geometry)
    mine = [str(n) for n in reduced.names]
    theirs = [str(n) for n in robot.pin_model.names]
    if mine != theirs or reduced.nq != robot.nq:
        raise InvalidParameterError(
            f"robot {robot.name!r}: the URDF in robot.source rebuilds joints {mine[1:]} (nq={reduced.nq}), "
            f"but the robot has {theirs[1:]} (nq={robot.nq})")
    return reduced, geometry


def _shape(obj: pin.GeometryObject) -> tuple[str, Shape | None]:
    import coal

    geom = obj.geometry
    scale = tuple(float(s) for s in np.asarray(obj.meshScale).ravel())
    if isinstance(geom, coal.BVHModelBase) and geom.num_tris > 0:
        vertices = np.asarray(geom.vertices(), dtype=np.float32).reshape(-1, 3)
        faces = np.array([_triangle(geom.tri_indices(k)) for k in range(geom.num_tris)], dtype=np.uint32)
        return f"mesh:{obj.meshPath}|{scale}", MeshShape(vertices, faces.reshape(-1, 3), str(obj.meshPath))
    if isinstance(geom, coal.Box):
        size = tuple(2.0 * float(h) for h in geom.halfSide)
        return f"box:{size}", Primitive("box", size)
    if isinstance(geom, coal.Sphere):
        return f"sphere:{geom.radius}", Primitive("sphere", (float(geom.radius),))
    for kind in ("Cylinder", "Capsule", "Cone"):
        if isinstance(geom, getattr(coal, kind)):
            size = (float(geom.radius), 2.0 * float(geom.halfLength))
            return f"{kind.lower()}:{size}", Primitive(kind.lower(), size)
    path = str(obj.meshPath)
    suffix = Path(path).suffix.lower().lstrip(".")
    if path and suffix in ("dae", "stl", "obj") and Path(path).is_file():
        return f"file:{path}|{scale}", MeshFile(path, suffix, scale)  # type: ignore[arg-type]
    import warnings

    warnings.warn(f"pinsmc.viz: visual {obj.name!r} has a shape meshcat cannot show "
                  f"({type(geom).__name__}); it is left out", stacklevel=3)
    return "", None


def _triangle(tri: object) -> tuple[int, int, int]:
    return tri[0], tri[1], tri[2]  # type: ignore[index]


def _node_name(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_-]", "_", name) or "visual"


def _unique(name: str, used: set[str]) -> str:
    candidate, k = name, 1
    while candidate in used:
        candidate, k = f"{name}_{k}", k + 1
    used.add(candidate)
    return candidate
