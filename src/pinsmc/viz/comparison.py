"""A comparison page: every controller's run of one scenario side by side, time-synced, on one timeline.

Each run gets its robot (and reference ghost) and end-effector trace, placed in a row (balanced rows of at
most :data:`MAX_PER_ROW`, further rows behind) facing the camera, its name above it and, if it diverged, a
``DIVERGED @ t s`` banner under it from then on (the robot stays at its last finite state). One clock and
the fault banners of the scenario are shared. All runs are decimated to the same frame times
``k / fps`` (:func:`pinsmc.viz.compute_playback`), so frame ``k`` of every robot is the same simulated
time, and the robots of all runs are one object tree (each mesh embedded once however many runs there
are) moved by one animation clip: meshcat's single "Animations" panel plays, pauses and scrubs them all.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from pinsmc.errors import InvalidParameterError
from pinsmc.io import atomic_write
from pinsmc.viz._deps import meshcat
from pinsmc.viz.commands import (
    FIELD_OF_VIEW,
    HUD,
    ROOT,
    VIEW_DIRECTION,
    Command,
    Framing,
    Label,
    _set_object,
    _set_property,
    _set_transform,
    _view_commands,
    animation,
    frame_points,
    frame_scene,
    ground_object,
    hud_labels,
    hud_object,
    hud_tracks,
    robot_nodes,
    robot_tracks,
    scene_points,
    trace_object,
)
from pinsmc.viz.playback import Playback, compute_playback
from pinsmc.viz.threejs import ObjectJSON
from pinsmc.viz.visuals import build_visual_model

RUNS = f"{ROOT}/runs"
MAX_PER_ROW = 6
SCREEN_ASPECT = 1.4
"""Width / height of the screen the initial view is framed for (a browser window is wider than high)."""


def run_prefix(index: int) -> str:
    """Prefix of the node names of run ``index`` (``r0__robot__<item>`` ...)."""
    return f"r{index}__"


def layout(framings: list[Framing]) -> list[np.ndarray]:
    """World offsets [m] of the runs: balanced rows (at most :data:`MAX_PER_ROW`) across the view, then behind."""
    spacing = 1.3 * max(f.radius for f in framings)
    direction = VIEW_DIRECTION / np.linalg.norm(VIEW_DIRECTION)
    across = np.cross(-direction, [0.0, 0.0, 1.0])
    across /= np.linalg.norm(across)
    back = -np.array([direction[0], direction[1], 0.0]) / np.linalg.norm(direction[:2])
    n = len(framings)
    rows = math.ceil(n / MAX_PER_ROW)
    per_row = math.ceil(n / rows)  # balanced rows: 7 runs are 4 + 3, not 6 + 1
    offsets = []
    for i in range(n):
        row, column = divmod(i, per_row)
        in_row = min(per_row, n - row * per_row)
        offsets.append((column - (in_row - 1) / 2) * spacing * across + row * 1.25 * spacing * back)
    return offsets


def comparison_commands(results: Mapping[str, Any], fps: float = 30.0, *, robot: Any = None,
                        ghost: bool = True, autoplay: bool = True, loop: bool = False) -> list[Command]:
    """The commands of the comparison scene of ``results`` (label -> result of the same robot)."""
    meshcat()
    if not results:
        raise InvalidParameterError("results: expected at least one run to compare, received none")
    labels = list(results)
    robots = [robot if robot is not None else r.load_robot() for r in results.values()]
    names = {(r.name, r.nq) for r in robots}
    if len(names) != 1:
        raise InvalidParameterError(f"results: expected runs of one robot, received robots {sorted(names)}")
    visuals = build_visual_model(robots[0])
    playbacks = [compute_playback(r, fps, robot=rb, visual_model=visuals, ghost=ghost)
                 for r, rb in zip(results.values(), robots, strict=True)]
    own = [frame_scene(p) for p in playbacks]
    offsets = layout(own)
    framing = fit_row(frame_points(np.concatenate([scene_points(p) + o for p, o in zip(playbacks, offsets,
                                                                                    strict=True)])), own, offsets)
    longest = max(playbacks, key=lambda p: p.n_frames)

    builder = ObjectJSON("runs")
    groups = []
    for i, (playback, offset) in enumerate(zip(playbacks, offsets, strict=True)):
        groups.append(builder.group(f"run_{i}", _translation(offset),
                                    robot_nodes(builder, playback, visuals, run_prefix(i))))
    runs = builder.to_json(builder.group("runs", None, groups))

    hud = [label for label in hud_labels(longest, framing) if label.name != "diverged"]
    radius = max(f.radius for f in own)  # name plates at one height
    for i, (label, playback, offset, frame) in enumerate(zip(labels, playbacks, offsets, own, strict=True)):
        hud.extend(run_labels(i, label, playback, Framing(frame.center + offset, radius, framing.eye,
                                                          framing.right, framing.up), framing.radius))

    commands = _view_commands(framing)  # the world axes would mark one run only: hidden
    commands += [_set_property("/Axes", "visible", False), _set_object(f"{ROOT}/ground", ground_object(framing)),
                 _set_object(RUNS, runs)]
    for i, (playback, offset) in enumerate(zip(playbacks, offsets, strict=True)):
        commands += [_set_object(f"{ROOT}/trace_{i}", trace_object(playback)),
                     _set_transform(f"{ROOT}/trace_{i}", _translation(offset))]
    commands.append(_set_object(HUD, hud_object(hud, longest)))
    tracks = [track for i, p in enumerate(playbacks) for track in robot_tracks(p, visuals, run_prefix(i))]
    commands.append({"type": "set_animation", "path": "",
                     "animations": [animation(RUNS, "pinsmc-runs-clip", float(fps), tracks),
                                    animation(HUD, "pinsmc-hud-clip", float(fps), hud_tracks(hud, longest))],
                     "options": {"play": bool(autoplay), "repetitions": math.inf if loop else 1}})
    return commands


def fit_row(framing: Framing, own: list[Framing], offsets: list[np.ndarray]) -> Framing:
    """``framing`` moved closer: the bounding sphere of a wide row wastes the screen's height.

    The camera distance is chosen so that the row's half-width fits a screen :data:`SCREEN_ASPECT` times wider
    than high, and every run's own sphere fits vertically.
    """
    half_width = max(abs(float((f.center + o - framing.center) @ framing.right)) + f.radius
                     for f, o in zip(own, offsets, strict=True))
    radius = min(framing.radius, max(max(f.radius for f in own), half_width / SCREEN_ASPECT))
    eye = framing.eye / np.linalg.norm(framing.eye) * radius / math.sin(FIELD_OF_VIEW / 2)
    return Framing(framing.center, radius, eye, framing.right, framing.up)


def run_labels(index: int, label: str, playback: Playback, framing: Framing, scene_radius: float) -> list[Label]:
    """The name of run ``index`` above its robot and, if it diverged, a banner under it from then on."""
    width = min(0.3 * scene_radius, 1.1 * framing.radius)  # no wider than the gap to the next run
    items = [Label(f"name_{index}", framing.hud_transform(0.0, 0.95), ((-math.inf, math.inf),),
                   label, width, font_size=44)]
    if playback.status == "diverged":
        at = playback.diverged_at if playback.diverged_at is not None else playback.end_time
        items.append(Label(f"diverged_{index}", framing.hud_transform(0.0, -0.9), ((playback.end_time, math.inf),),
                           f"DIVERGED @ {at:.3f} s", width, font_size=40))
    return items


def comparison_caption(results: Mapping[str, Any]) -> str:
    """One line naming the runs with their status (shown at the bottom left of the page)."""
    parts = []
    for label, result in results.items():
        at = getattr(result, "diverged_at", None)
        parts.append(f"{label}: {result.status}" + (f" at {at:.3f} s" if at is not None else ""))
    return "; ".join(parts)


def export_comparison_html(results: Mapping[str, Any], path: str | os.PathLike[str], fps: float = 30.0, *,
                           robot: Any = None, ghost: bool = True, autoplay: bool = True, loop: bool = False,
                           title: str | None = None, viewer_script: str | os.PathLike[str] | None = None) -> Path:
    """Write the comparison page of ``results`` (label -> result, one robot) to ``path``; return the path.

    Options as for :func:`pinsmc.viz.export_html`; ``viewer_script`` (e.g. ``out/meshcat.js``) makes the page
    load a shared viewer script instead of embedding it.
    """
    from pinsmc.viz.export import static_html, viewer_src_for

    commands = comparison_commands(results, fps, robot=robot, ghost=ghost, autoplay=autoplay, loop=loop)
    first = next(iter(results.values()))
    metadata = getattr(first, "metadata", {}) or {}
    title = title or f"pinsmc: {metadata.get('scenario') or metadata.get('robot', 'robot')}, {len(results)} runs"
    page = static_html(commands, title, viewer_src=viewer_src_for(path, viewer_script),
                       caption=comparison_caption(results))
    data = page.encode("utf-8")
    return atomic_write(path, lambda stream: stream.write(data))


def _translation(offset: np.ndarray) -> np.ndarray:
    transform = np.eye(4)
    transform[:3, 3] = offset
    return transform
