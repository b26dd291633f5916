"""three.js object JSON (the payload of meshcat's ``set_object``), with each geometry and material once.

A :class:`ObjectJSON` collects the ``geometries``, ``materials`` and ``textures`` of one object tree by key,
so nodes that show the same mesh (a robot link and its ghost, the Panda's two fingers, the robots of a
comparison page) reference one geometry by uuid and the mesh is sent, and embedded in an export, once.

The geometries are lowered by the meshcat package (``meshcat.geometry.Box``, ``Sphere``, ``Cylinder``,
``pack_numpy_array``); what is ours is what meshcat lacks: the shared tree (meshcat sends one object per
``set_object``), deterministic UUIDs (so the same result always gives the same bytes), 16-bit mesh indices
and the raw float32 arrays of animation clips (``pack_numpy_array`` has no ``Uint16Array``), and the few
material fields meshcat's materials do not carry (polygon offset, depth write, render order).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

import numpy as np

from pinsmc.viz._deps import meshcat, umsgpack
from pinsmc.viz.visuals import MeshFile, MeshShape, Primitive, Shape

_TYPED_ARRAYS = {
    np.dtype(np.uint8): ("Uint8Array", 0x12),
    np.dtype(np.uint16): ("Uint16Array", 0x14),
    np.dtype(np.uint32): ("Uint32Array", 0x16),
    np.dtype(np.float32): ("Float32Array", 0x17),
}
"""numpy dtype -> (three.js typed array, msgpack extension code understood by meshcat's decoder)."""

_Y_TO_Z = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])
"""Rotation taking three.js's cylinder axis (y) onto the URDF's (z)."""


def typed_array(array: np.ndarray) -> Any:
    """``array`` (C order, flattened) as a msgpack extension decoded by meshcat into a typed array."""
    array = np.ascontiguousarray(array)
    _, code = _TYPED_ARRAYS[array.dtype]
    return umsgpack().Ext(code, array.tobytes())


def decode_typed_array(ext: Any) -> np.ndarray:
    """Inverse of :func:`typed_array` (used to read transforms back from commands)."""
    for dtype, (_, code) in _TYPED_ARRAYS.items():
        if code == ext.type:
            return np.frombuffer(ext.data, dtype=np.dtype(dtype))  # type: ignore[call-overload]
    raise ValueError(f"unknown typed-array extension code {ext.type:#x}")


def buffer_attribute(array: np.ndarray, item_size: int) -> dict[str, Any]:
    """A ``BufferAttribute`` JSON of ``array``: meshcat's ``pack_numpy_array`` (ours for 16-bit indices)."""
    array = np.asarray(array)
    if array.dtype == np.uint16:
        return {"itemSize": item_size, "type": "Uint16Array", "array": typed_array(array), "normalized": False}
    packed = np.ascontiguousarray(array.reshape(-1, item_size).T) if item_size > 1 else array.ravel()
    return dict(meshcat().geometry.pack_numpy_array(packed))


def lowered(geometry: Any, uid: str) -> dict[str, Any]:
    """A ``meshcat.geometry`` geometry lowered to three.js JSON under the deterministic ``uid``."""
    geometry.uuid = uid
    return dict(geometry.lower({}))


def matrix(transform: np.ndarray | None) -> list[float]:
    """A 4x4 homogeneous matrix in three.js's column-major order (identity for None)."""
    if transform is None:
        transform = np.eye(4)
    return [float(x) for x in np.asarray(transform, dtype=float).T.ravel()]


def color_hex(rgb: Iterable[float]) -> int:
    """An RGB triple in [0, 1] as three.js's ``0xRRGGBB`` integer."""
    r, g, b = (int(round(255 * min(1.0, max(0.0, float(c))))) for c in list(rgb)[:3])
    return (r << 16) | (g << 8) | b


class ObjectJSON:
    """The geometries, materials and textures of one object tree, each stored once under its key."""

    def __init__(self, prefix: str) -> None:
        self.prefix = prefix
        self._count = 0
        self._geometries: dict[str, dict[str, Any]] = {}
        self._materials: dict[str, dict[str, Any]] = {}
        self._textures: dict[str, dict[str, Any]] = {}

    def uuid(self, kind: str) -> str:
        """A fresh deterministic id."""
        self._count += 1
        return f"{self.prefix}-{kind}-{self._count}"

    def geometry(self, key: str, build: Callable[[str], dict[str, Any]]) -> str:
        """The uuid of geometry ``key``, built by ``build(uuid)`` the first time."""
        if key not in self._geometries:
            self._geometries[key] = build(self.uuid("geometry"))
        return self._geometries[key]["uuid"]

    def material(self, spec: dict[str, Any]) -> str:
        """The uuid of the material with these properties (one per distinct spec)."""
        key = repr(sorted(spec.items()))
        if key not in self._materials:
            self._materials[key] = {"uuid": self.uuid("material"), **spec}
        return self._materials[key]["uuid"]

    def texture(self, spec: dict[str, Any]) -> str:
        """The uuid of the texture with these properties (``_text`` textures are drawn by the browser)."""
        key = repr(sorted(spec.items()))
        if key not in self._textures:
            self._textures[key] = {"uuid": self.uuid("texture"), **spec}
        return self._textures[key]["uuid"]

    def to_json(self, root: dict[str, Any]) -> dict[str, Any]:
        """The object JSON of the tree ``root`` (what ``set_object`` carries)."""
        data: dict[str, Any] = {"metadata": {"version": 4.5, "type": "Object"},
                                "geometries": list(self._geometries.values()),
                                "materials": list(self._materials.values()), "object": root}
        if self._textures:
            data["textures"] = list(self._textures.values())
        return data

    # ---------------------------------------------------------------------------------- nodes
    def group(self, name: str, transform: np.ndarray | None = None, children: Iterable[dict[str, Any]] = (),
              visible: bool = True) -> dict[str, Any]:
        """A ``Group`` node."""
        return {"uuid": self.uuid("group"), "type": "Group", "name": name, "matrix": matrix(transform),
                "children": list(children), "visible": bool(visible)}

    def mesh(self, geometry: str, material: str, transform: np.ndarray | None = None, name: str = "",
             render_order: int | None = None) -> dict[str, Any]:
        """A ``Mesh`` node of a stored geometry and material."""
        node: dict[str, Any] = {"uuid": self.uuid("mesh"), "type": "Mesh", "name": name, "geometry": geometry,
                "material": material, "matrix": matrix(transform)}
        if render_order is not None:
            node["renderOrder"] = render_order
        return node

    def shape(self, key: str, shape: Shape, material: dict[str, Any], name: str = "") -> dict[str, Any]:
        """A node drawing ``shape`` (stored under ``key``) in the visual's own frame."""
        if isinstance(shape, MeshShape):
            return self.mesh(self.geometry(key, lambda uid: _mesh_geometry(uid, shape)),
                             self.material({**material, "flatShading": True, "side": 2}), name=name)
        if isinstance(shape, MeshFile):
            return self.mesh(self.geometry(key, lambda uid: _file_geometry(uid, shape)),
                             self.material({**material, "side": 2}), np.diag([*shape.scale, 1.0]), name=name)
        return self._primitive(key, shape, self.material(material), name)

    def line(self, points: np.ndarray, color: Iterable[float], name: str = "",
             segments: bool = False) -> dict[str, Any]:
        """A polyline through ``points`` ``(n, 3)`` [m] (1 px wide); with ``segments``, one line per point pair."""
        pts = np.asarray(points, dtype=np.float32).reshape(-1, 3)
        geometry = self.geometry(f"line:{self._count}", lambda uid: {
            "uuid": uid, "type": "BufferGeometry",
            "data": {"attributes": {"position": buffer_attribute(pts, 3)}}})
        material = self.material({"type": "LineBasicMaterial", "color": color_hex(color), "linewidth": 2})
        return {"uuid": self.uuid("line"), "type": "LineSegments" if segments else "Line", "name": name,
                "geometry": geometry, "material": material, "matrix": matrix(None)}

    def sphere(self, radius: float, color: Iterable[float], transform: np.ndarray | None = None,
               name: str = "") -> dict[str, Any]:
        """A small unlit sphere (markers, lamps)."""
        geometry = self.geometry(f"sphere:{radius:.6g}",
                                 lambda uid: lowered(meshcat().geometry.Sphere(float(radius)), uid))
        return self.mesh(geometry, self.material({"type": "MeshBasicMaterial", "color": color_hex(color)}),
                         transform, name=name)

    def text(self, text: str, width: float, transform: np.ndarray, font_size: int = 48,
             name: str = "") -> dict[str, Any]:
        """A square plane of side ``width`` [m] showing ``text`` (black, drawn on a browser canvas)."""
        texture = self.texture({"type": "_text", "text": text, "font_size": int(font_size),
                                "font_face": "sans-serif"})
        geometry = self.geometry(f"plane:{width:.6g}", lambda uid: {
            "uuid": uid, "type": "PlaneGeometry", "width": float(width), "height": float(width)})
        material = self.material({"type": "MeshBasicMaterial", "map": texture, "transparent": True,
                                  "side": 2, "depthTest": False, "depthWrite": False})
        return self.mesh(geometry, material, transform, name=name, render_order=10)

    def _primitive(self, key: str, shape: Primitive, material: str, name: str) -> dict[str, Any]:
        geometries = meshcat().geometry
        if shape.kind == "box":
            box = geometries.Box([float(x) for x in shape.size])
            return self.mesh(self.geometry(key, lambda uid: lowered(box, uid)), material, name=name)
        if shape.kind == "sphere":
            return self.mesh(self._sphere_geometry(shape.size[0]), material, name=name)
        radius, length = (float(x) for x in shape.size)
        top = 0.0 if shape.kind == "cone" else radius
        cylinder = self.geometry(f"cylinder:{top}:{radius}:{length}", lambda uid: lowered(
            geometries.Cylinder(length, radiusTop=top, radiusBottom=radius), uid))
        body = self.mesh(cylinder, material, _Y_TO_Z, name="" if shape.kind == "capsule" else name)
        if shape.kind != "capsule":
            return body
        caps = [self.mesh(self._sphere_geometry(radius), material, _translation([0, 0, s * length / 2]))
                for s in (-1.0, 1.0)]
        return self.group(name, None, [body, *caps])

    def _sphere_geometry(self, radius: float) -> str:
        return self.geometry(f"sphere-shape:{radius:.9g}",
                             lambda uid: lowered(meshcat().geometry.Sphere(float(radius)), uid))


def _mesh_geometry(uid: str, shape: MeshShape) -> dict[str, Any]:
    faces = shape.faces.astype(np.uint16 if shape.vertices.shape[0] < 65536 else np.uint32)
    return {"uuid": uid, "type": "BufferGeometry",
            "data": {"attributes": {"position": buffer_attribute(shape.vertices.astype(np.float32), 3)},
                     "index": buffer_attribute(faces.ravel(), 1)}}


def _file_geometry(uid: str, shape: MeshFile) -> dict[str, Any]:
    if shape.format == "stl":
        with open(shape.path, "rb") as stream:
            data: Any = typed_array(np.frombuffer(stream.read(), dtype=np.uint8))
    else:
        with open(shape.path, encoding="utf-8", errors="replace") as stream:
            data = stream.read()
    return {"uuid": uid, "type": "_meshfile_geometry", "format": shape.format, "data": data}


def _translation(xyz: Iterable[float]) -> np.ndarray:
    transform = np.eye(4)
    transform[:3, 3] = list(xyz)
    return transform
