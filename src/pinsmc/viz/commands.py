"""meshcat commands (lowered dicts) that draw a :class:`~pinsmc.viz.playback.Playback`.

Scene, under ``/meshcat/pinsmc`` (translated so that the scene's centre sits at the viewer's orbit target):

* ``robot``: one node per visual item on ``q`` (``robot__<item>``, the URDF colours) and on ``q_ref``
  (``ghost__<item>``, translucent green);
* ``trace``: the end-effector path at ``q`` (blue, turning red at the first fault onset and darker red at
  each later one), at ``q_ref`` (green) and a red dot where the end effector was at each fault onset;
* ``hud``: text planes facing the initial camera: the simulated time (top left, ``t = 1.2 s``) and, from
  each fault onset on, a banner ``FAULT @ 2.00 s`` with the fault in words under it and a red lamp (top
  right); a diverged run ends with ``DIVERGED @ ... s``.

Two layouts carry the same nodes and transforms. :func:`static_commands` (HTML export, notebooks) puts
each of ``robot`` and ``hud`` in *one* ``set_object`` whose geometries are shared by uuid, so each mesh is
embedded once, and moves the nodes with one ``set_animation`` whose tracks address them by name.
:class:`LiveScene` (a running meshcat server) gives every node its own ``set_object`` so that per-frame
``set_transform`` and ``set_property`` commands can address it. :func:`animation_transforms` reads the
transforms back out of the commands.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from pinsmc.viz._deps import meshcat
from pinsmc.viz.playback import Playback
from pinsmc.viz.threejs import ObjectJSON, color_hex, decode_typed_array, matrix, typed_array
from pinsmc.viz.visuals import VisualModel

ROOT = "/meshcat/pinsmc"
ROBOT = f"{ROOT}/robot"
TRACE = f"{ROOT}/trace"
GROUND = f"{ROOT}/ground"
HUD = f"{ROOT}/hud"
CAMERA = "/Cameras/default/rotated/<object>"

GHOST_RGBA = (0.15, 0.8, 0.35, 0.3)
TRACE_RGB = (0.12, 0.47, 0.71)
REFERENCE_RGB = (0.15, 0.65, 0.3)
GROUND_RGB = (0.55, 0.57, 0.6)
FAULT_RGB = ((0.84, 0.15, 0.16), (0.6, 0.05, 0.1), (0.4, 0.0, 0.05))
VIEW_DIRECTION = np.array([0.55, -1.0, 0.45])
"""From the scene centre towards the initial camera (world frame)."""
FIELD_OF_VIEW = math.radians(75.0)
"""meshcat's default camera: vertical field of view."""
CLOCK_STEPS = (0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 30.0, 60.0, 120.0, 300.0, 600.0)
MAX_CLOCK_LABELS = 150
SWITCH_LEAD = 1e-3
"""HUD switches happen this many frames early, so that seeking to exactly a switch time shows the new
state despite float32 key times."""

Command = dict[str, Any]


def robot_node(item: str) -> str:
    """Node name of visual item ``item`` on the robot."""
    return f"robot__{item}"


def ghost_node(item: str) -> str:
    """Node name of visual item ``item`` on the reference ghost."""
    return f"ghost__{item}"


# ------------------------------------------------------------------------------------------ framing
@dataclass(frozen=True)
class Framing:
    """Where the scene is and where the initial camera looks from (world frame, metres)."""

    center: np.ndarray
    radius: float
    eye: np.ndarray
    """Camera position relative to ``center``."""
    right: np.ndarray
    up: np.ndarray
    """Screen directions of the initial view (unit vectors, world frame)."""

    def hud_transform(self, x: float, y: float) -> np.ndarray:
        """Placement of a camera-facing plane ``x`` radii right and ``y`` radii up of the centre."""
        transform = np.eye(4)
        normal = self.eye / np.linalg.norm(self.eye)
        transform[:3, 0], transform[:3, 1], transform[:3, 2] = self.right, self.up, normal
        transform[:3, 3] = self.center + self.radius * (x * self.right + y * self.up)
        return transform


def scene_points(playback: Playback) -> np.ndarray:
    """Every point the scene of ``playback`` draws (robot and ghost nodes, traces), ``(n, 3)`` [m]."""
    points = [playback.trace, playback.trace_reference, playback.robot[:, :, :3, 3].reshape(-1, 3)]
    if playback.ghost is not None:
        points.append(playback.ghost[:, :, :3, 3].reshape(-1, 3))
    return np.concatenate([p for p in points if p.size])


def frame_points(cloud: np.ndarray) -> Framing:
    """A framing that keeps ``cloud`` ``(n, 3)`` [m] (and the ground under it) in view."""
    low, high = cloud.min(axis=0), cloud.max(axis=0)
    center = 0.5 * (low + high)
    radius = float(np.linalg.norm(cloud - center, axis=1).max())
    radius = 1.15 * radius + 0.1
    direction = VIEW_DIRECTION / np.linalg.norm(VIEW_DIRECTION)
    eye = direction * radius / math.sin(FIELD_OF_VIEW / 2)
    z = np.array([0.0, 0.0, 1.0])
    right = np.cross(-direction, z)
    right /= np.linalg.norm(right)
    up = np.cross(direction, right)
    return Framing(center, radius, eye, right, up)


def frame_scene(playback: Playback) -> Framing:
    """A framing that keeps the robot, the ghost and the traces in view."""
    return frame_points(scene_points(playback))


# ------------------------------------------------------------------------------------------ HUD
@dataclass(frozen=True)
class Label:
    """A HUD element visible during ``windows`` (simulated-time intervals ``[start, end)`` [s])."""

    name: str
    transform: np.ndarray
    windows: tuple[tuple[float, float], ...]
    text: str = ""
    width: float = 0.0
    font_size: int = 48
    lamp_radius: float = 0.0

    def visible(self, t: float) -> bool:
        """Whether the element shows at simulated time ``t``."""
        return any(start - 1e-9 <= t < end - 1e-9 for start, end in self.windows)

    def node(self, builder: ObjectJSON) -> dict[str, Any]:
        """The element's three.js node (a text plane, or a lamp sphere)."""
        if self.lamp_radius > 0:
            return builder.sphere(self.lamp_radius, FAULT_RGB[0], self.transform)
        return builder.text(self.text, self.width, self.transform, self.font_size)


def clock_step(duration: float, fps: float) -> float:
    """Resolution of the displayed time [s].

    The finest of :data:`CLOCK_STEPS` giving at most :data:`MAX_CLOCK_LABELS` labels and no finer than a
    frame.
    """
    for step in CLOCK_STEPS:
        if step >= 1.0 / fps - 1e-12 and duration / step <= MAX_CLOCK_LABELS:
            return step
    return max(duration / MAX_CLOCK_LABELS, CLOCK_STEPS[-1])


def hud_labels(playback: Playback, framing: Framing) -> list[Label]:
    """The clock labels, fault banners (with lamps) and the divergence banner."""
    t0, t1 = playback.start_time, playback.end_time
    end = t1 + 1.0 / playback.fps + 1e-9
    step = clock_step(t1 - t0, playback.fps)
    digits = len(f"{step:g}".partition(".")[2])
    width = 0.55 * framing.radius
    labels = []
    for k in range(int(math.floor((t1 - t0) / step + 1e-9)) + 1):
        start = t0 + k * step
        labels.append(Label(f"clock_{k:03d}", framing.hud_transform(-0.95, 1.0),
                            ((start if k else -math.inf, start + step if start + step < end else math.inf),),
                            f"t = {start:.{digits}f} s", width))
    for i, fault in enumerate(playback.faults):
        window = ((fault.start, fault.end),)
        y = 1.0 - 0.3 * i
        labels.append(Label(f"fault_{i}", framing.hud_transform(0.95, y), window, fault.label, width))
        labels.append(Label(f"fault_{i}_kind", framing.hud_transform(0.95, y - 0.11), window, fault.name,
                            0.8 * width, font_size=40))
        labels.append(Label(f"fault_{i}_lamp", framing.hud_transform(0.55, y), window,
                            lamp_radius=0.035 * framing.radius))
    if playback.status == "diverged":
        at = playback.diverged_at if playback.diverged_at is not None else t1
        labels.append(Label("diverged", framing.hud_transform(0.0, -1.0), ((t1, math.inf),),
                            f"DIVERGED @ {at:.3f} s", width))
    return labels


# ------------------------------------------------------------------------------------------ pieces
def _set_object(path: str, obj: dict[str, Any]) -> Command:
    return {"type": "set_object", "path": path, "object": obj}


def _set_transform(path: str, transform: np.ndarray) -> Command:
    return {"type": "set_transform", "path": path, "matrix": matrix(transform)}


def _set_property(path: str, key: str, value: Any) -> Command:
    return {"type": "set_property", "path": path, "property": key, "value": value}


def _view_commands(framing: Framing) -> list[Command]:
    shift = np.eye(4)
    shift[:3, 3] = -framing.center
    ex, ey, ez = (float(x) for x in framing.eye)
    # The camera node is rotated: world (x, y, z) is (x, z, -y) there. meshcat's own grid is hidden (our
    # ground grid lies at the robot's base, z = 0). The scene root comes last so that a server, which
    # replays its tree to a late browser in creation order, sends the view first.
    return [_set_property(CAMERA, "position", [ex, ez, -ey]), _set_property("/Grid", "visible", False),
            _set_transform("/Axes", shift), _set_transform(ROOT, shift)]


def grid_step(extent: float) -> float:
    """Spacing of the ground grid [m]: the finest of 0.05, 0.1, 0.25, 0.5, 1 ... m giving at most 24 cells."""
    for step in (0.05, 0.1, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0):
        if extent / step <= 24:
            return step
    return extent / 24


def ground_object(framing: Framing) -> dict[str, Any]:
    """A square grid of lines in the plane z = 0 (the robot's base), under the framed scene."""
    half = 1.4 * framing.radius
    step = grid_step(2 * half)
    cx, cy = (round(float(c) / step) * step for c in framing.center[:2])
    n = int(math.ceil(half / step))
    ticks = np.arange(-n, n + 1) * step
    segments = []
    for tick in ticks:
        segments += [[cx + tick, cy - n * step, 0.0], [cx + tick, cy + n * step, 0.0],
                     [cx - n * step, cy + tick, 0.0], [cx + n * step, cy + tick, 0.0]]
    builder = ObjectJSON("ground")
    return builder.to_json(builder.line(np.array(segments), GROUND_RGB, "ground", segments=True))


def _item_material(color: Sequence[float]) -> dict[str, Any]:
    material: dict[str, Any] = {"type": "MeshPhongMaterial", "color": color_hex(color), "shininess": 30}
    if color[3] < 1.0:
        material.update(opacity=float(color[3]), transparent=True)
    return material


def _ghost_material() -> dict[str, Any]:
    # Pushed back in depth: where the ghost coincides with the robot (perfect tracking) the robot hides it
    # instead of z-fighting with it; the ghost shows where the reference is away from the robot.
    return {"type": "MeshPhongMaterial", "color": color_hex(GHOST_RGBA), "opacity": GHOST_RGBA[3],
            "transparent": True, "depthWrite": False, "shininess": 10, "polygonOffset": True,
            "polygonOffsetFactor": 2.0, "polygonOffsetUnits": 8.0}



def _item_nodes(visuals: VisualModel, playback: Playback) -> list[tuple[str, str, Any, dict[str, Any], int]]:
    """(node name, shape key, shape, material, item index) of every robot and ghost node."""
    nodes = []
    for k, item in enumerate(visuals.items):
        nodes.append((robot_node(item.name), item.shape, visuals.shapes[item.shape], _item_material(item.color), k))
    if playback.ghost is not None:
        for k, item in enumerate(visuals.items):
            nodes.append((ghost_node(item.name), item.shape, visuals.shapes[item.shape], _ghost_material(), k))
    return nodes


def _node_transform(playback: Playback, node: str, k: int, frame: int) -> np.ndarray:
    source = playback.ghost if node.startswith("ghost__") else playback.robot
    assert source is not None
    return source[frame, k]


def trace_object(playback: Playback) -> dict[str, Any]:
    """The static trace lines and fault-onset markers (one object)."""
    builder = ObjectJSON("trace")
    children = [builder.line(playback.trace_reference, REFERENCE_RGB, "reference")]
    times, points = playback.trace_times, playback.trace
    cuts = [0] + [int(np.searchsorted(times, f.start)) for f in playback.faults] + [len(times)]
    for i in range(len(cuts) - 1):
        lo, hi = max(0, cuts[i] - 1), cuts[i + 1]
        if hi - lo >= 2:
            color = TRACE_RGB if i == 0 else FAULT_RGB[min(i - 1, len(FAULT_RGB) - 1)]
            children.append(builder.line(points[lo:hi], color, f"segment_{i}"))
    for i, fault in enumerate(playback.faults):
        j = min(int(np.searchsorted(times, fault.start)), len(times) - 1)
        marker = np.eye(4)
        marker[:3, 3] = points[j]
        children.append(builder.sphere(0.012 + 0.01 * _scale(playback), FAULT_RGB[0], marker, f"onset_{i}"))
    return builder.to_json(builder.group("trace", None, children))


def _scale(playback: Playback) -> float:
    return float(np.ptp(playback.trace, axis=0).max()) if playback.trace.size else 0.0


# ------------------------------------------------------------------------------------------ static
def static_commands(playback: Playback, visuals: VisualModel, *, autoplay: bool = True,
                    loop: bool = False) -> list[Command]:
    """Commands of the self-contained scene with its animation (HTML export and notebooks)."""
    framing = frame_scene(playback)
    labels = hud_labels(playback, framing)
    builder = ObjectJSON("robot")
    robot = builder.to_json(builder.group("robot", None, robot_nodes(builder, playback, visuals)))
    commands = _view_commands(framing)
    commands += [_set_object(GROUND, ground_object(framing)), _set_object(ROBOT, robot),
                 _set_object(TRACE, trace_object(playback)), _set_object(HUD, hud_object(labels, playback))]
    commands.append(animation_command(playback, visuals, labels, autoplay=autoplay, loop=loop))
    return commands


def robot_nodes(builder: ObjectJSON, playback: Playback, visuals: VisualModel, prefix: str = "") -> list[Any]:
    """One group per robot and ghost node (named ``prefix + node``), placed at frame 0, meshes shared."""
    return [builder.group(prefix + name, _node_transform(playback, name, k, 0), [builder.shape(key, shape, material)])
            for name, key, shape, material, k in _item_nodes(visuals, playback)]


def hud_object(labels: Sequence[Label], playback: Playback) -> dict[str, Any]:
    """The HUD: one group per label, visible as at the first frame."""
    builder = ObjectJSON("hud")
    t0 = playback.start_time
    return builder.to_json(builder.group(
        "hud", None, [builder.group(label.name, None, [label.node(builder)], label.visible(t0))
                      for label in labels]))


def robot_tracks(playback: Playback, visuals: VisualModel, prefix: str = "") -> list[dict[str, Any]]:
    """Per robot and ghost node, its position and quaternion at every frame (float32, times in frames)."""
    frames = np.arange(playback.n_frames, dtype=np.float32)
    tracks = []
    for name, _key, _shape, _material, k in _item_nodes(visuals, playback):
        source = playback.ghost if name.startswith("ghost__") else playback.robot
        assert source is not None
        position, quaternion = _position_quaternion(source[:, k])
        tracks.append({"name": f"{prefix}{name}.position", "type": "vector3", "times": typed_array(frames),
                       "values": typed_array(position.astype(np.float32).ravel())})
        tracks.append({"name": f"{prefix}{name}.quaternion", "type": "quaternion", "times": typed_array(frames),
                       "values": typed_array(quaternion.astype(np.float32).ravel())})
    return tracks


def hud_tracks(labels: Sequence[Label], playback: Playback) -> list[dict[str, Any]]:
    """Per HUD label, its visibility switches over ``playback``'s frames."""
    tracks = []
    last = float(playback.n_frames - 1)
    for label in labels:
        times, values = _switches(label, playback)
        times.append(last)
        values.append(label.visible(playback.end_time))
        tracks.append({"name": f"{label.name}.visible", "type": "boolean",
                       "times": typed_array(np.array(times, dtype=np.float32)), "values": values})
    return tracks


def animation(path: str, uuid: str, fps: float, tracks: list[dict[str, Any]]) -> dict[str, Any]:
    """One entry of ``set_animation``: a clip of ``tracks`` on the object at ``path``."""
    return {"path": f"{path}/<object>", "clip": {"fps": fps, "name": "default", "uuid": uuid, "tracks": tracks}}


def animation_command(playback: Playback, visuals: VisualModel, labels: Sequence[Label], *,
                      autoplay: bool = True, loop: bool = False) -> Command:
    """One ``set_animation``: node transforms per frame, HUD visibility switches (times in frames)."""
    return {"type": "set_animation", "path": "",
            "animations": [animation(ROBOT, "pinsmc-robot-clip", playback.fps, robot_tracks(playback, visuals)),
                           animation(HUD, "pinsmc-hud-clip", playback.fps, hud_tracks(labels, playback))],
            "options": {"play": bool(autoplay), "repetitions": math.inf if loop else 1}}


def _switches(label: Label, playback: Playback) -> tuple[list[float], list[bool]]:
    """Frame times (fractional) at which ``label`` turns on or off, starting with its state at frame 0."""
    t0, fps = playback.start_time, playback.fps
    times, values = [0.0], [label.visible(t0)]
    for start, end in label.windows:
        for t, on in ((start, True), (end, False)):
            frame = (t - t0) * fps - SWITCH_LEAD
            if 0.0 < frame <= playback.n_frames - 1:
                times.append(frame)
                values.append(on)
    order = np.argsort(times, kind="stable")
    return [float(times[i]) for i in order], [bool(values[i]) for i in order]


def _position_quaternion(transforms: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Translations ``(F, 3)`` and quaternions ``(F, 4)`` (x, y, z, w; sign-continuous) of ``(F, 4, 4)``."""
    position = transforms[:, :3, 3]
    js_quaternion = meshcat().animation.js_quaternion  # (x, y, z, w), three.js's order
    quaternion = np.array([js_quaternion(t) for t in transforms], dtype=float).reshape(-1, 4)
    for i in range(1, len(quaternion)):
        if float(quaternion[i] @ quaternion[i - 1]) < 0.0:
            quaternion[i] = -quaternion[i]
    return position, quaternion


def animation_transforms(commands: Iterable[Command]) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Read the animation back out of ``commands``.

    Returns the frame times from the start [s] and the ``(F, 4, 4)`` world transform of every robot and
    ghost node at each frame, as the browser applies them (float32 on the wire).
    """
    animation = next(c for c in commands if c["type"] == "set_animation")
    clip = next(a["clip"] for a in animation["animations"] if a["path"] == f"{ROBOT}/<object>")
    parts: dict[str, dict[str, np.ndarray]] = {}
    times = np.zeros(0)
    for track in clip["tracks"]:
        node, prop = track["name"].rsplit(".", 1)
        parts.setdefault(node, {})[prop] = decode_typed_array(track["values"]).astype(float)
        times = decode_typed_array(track["times"]).astype(float) / float(clip["fps"])
    out = {}
    for node, values in parts.items():
        position = values["position"].reshape(-1, 3)
        quaternion = values["quaternion"].reshape(-1, 4)
        transforms = np.tile(np.eye(4), (len(position), 1, 1))
        for i, (p, q) in enumerate(zip(position, quaternion, strict=True)):
            transforms[i, :3, :3] = pin.Quaternion(q[3], q[0], q[1], q[2]).normalized().matrix()
            transforms[i, :3, 3] = p
        out[node] = transforms
    return times, out


# ------------------------------------------------------------------------------------------ live
class LiveScene:
    """The scene as separately addressable nodes, for streaming to a meshcat server frame by frame."""

    def __init__(self, playback: Playback, visuals: VisualModel) -> None:
        self.playback = playback
        self.visuals = visuals
        self.framing = frame_scene(playback)
        self.labels = hud_labels(playback, self.framing)
        self._nodes = _item_nodes(visuals, playback)
        self._shown: dict[str, bool] = {}

    def setup_commands(self) -> list[Command]:
        """Clear the previous playback, draw every node at frame 0."""
        view = _view_commands(self.framing)
        commands = [*view[:-1], {"type": "delete", "path": ROOT}, view[-1]]
        for name, key, shape, material, _k in self._nodes:
            builder = ObjectJSON(name)
            commands.append(_set_object(f"{ROBOT}/{name}", builder.to_json(builder.shape(key, shape, material))))
        commands.append(_set_object(GROUND, ground_object(self.framing)))
        commands.append(_set_object(TRACE, trace_object(self.playback)))
        for label in self.labels:
            builder = ObjectJSON(label.name)
            commands.append(_set_object(f"{HUD}/{label.name}", builder.to_json(label.node(builder))))
        self._shown = {}
        return commands + self.frame_commands(0)

    def frame_commands(self, frame: int) -> list[Command]:
        """Transforms of every node at ``frame`` and the HUD elements that switch on or off."""
        commands = [_set_transform(f"{ROBOT}/{name}", _node_transform(self.playback, name, k, frame))
                    for name, _key, _shape, _material, k in self._nodes]
        t = float(self.playback.frame_times[frame])
        for label in self.labels:
            visible = label.visible(t)
            if self._shown.get(label.name) != visible:
                commands.append(_set_property(f"{HUD}/{label.name}", "visible", visible))
                self._shown[label.name] = visible
        return commands
