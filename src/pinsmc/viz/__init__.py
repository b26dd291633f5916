"""meshcat playback of a :class:`pinsmc.SimulationResult` on its robot (install the ``viz`` extra).

Three ways to watch a run, all drawing the same scene from the same per-frame transforms:

* :func:`play` - live, in a meshcat server started on 127.0.0.1 only (:class:`LiveServer`), paced in
  real time by the viewer (never by the simulator);
* :func:`show_inline` - in a Jupyter cell, an IPython display object (an iframe with the animation);
* :func:`export_html` - a self-contained HTML file with meshcat's playback controls that opens with no
  server (``file.html#t=1.5`` opens it paused at 1.5 s); with ``viewer_script="out/meshcat.js"`` the pages
  of a folder share one copy of meshcat's viewer script instead of embedding it;
* :func:`export_comparison_html` - one page playing several runs (the controllers of a scenario) side by
  side, time-synced, on one timeline.

The scene: the robot with its own URDF visuals (meshes through ``package://`` and
``robot.source.package_dirs``, or the URDF's boxes, cylinders and spheres), locked joints welded where
they were locked; a translucent green "ghost" at the reference ``q_ref`` (hidden where it coincides
with the robot, so it shows the tracking error); the end-effector trace (blue, red after the first
fault onset) with the reference trace (green); and, facing the camera, the simulated time and, from each
fault onset (``start`` of the fault effects in ``metadata["plant_effects"]``) on, a ``FAULT @ t s``
banner with the fault in words and a red lamp, plus a red dot on the trace where the fault began.

Frames: the log is decimated to ``fps``; frame ``k`` shows the logged sample nearest to
``t[0] + k / fps`` (:func:`compute_playback`, a pure function whose transforms are what every viewer
sends; :func:`animation_transforms` reads them back from an export's commands).

File sizes of :func:`export_html` (measured, 30 fps): two-link arm 0.95 MB for a 2 s run, 1.17 MB for
10 s; Panda 3.2 MB for 2 s, 3.5 MB for 10 s (meshcat's viewer script is 0.85 MB of each; every mesh is
embedded once, see :mod:`pinsmc.viz.export`).

meshcat is imported inside the functions only: ``import pinsmc`` and ``import pinsmc.viz`` do not load
it, and without it the functions raise :class:`pinsmc.errors.MissingDependencyError`.
"""

from pinsmc.viz.commands import LiveScene, animation_transforms, static_commands
from pinsmc.viz.comparison import comparison_commands, export_comparison_html
from pinsmc.viz.export import (
    VIEWER_SCRIPT,
    export_html,
    result_html,
    scene_commands,
    show_inline,
    static_html,
    write_viewer_script,
)
from pinsmc.viz.live import LiveServer, LiveServerError, PlaybackReport, default_server, play
from pinsmc.viz.playback import Playback, compute_playback, default_ee_frame
from pinsmc.viz.visuals import VisualItem, VisualModel, build_visual_model

__all__ = [
    "VIEWER_SCRIPT",
    "LiveScene",
    "LiveServer",
    "LiveServerError",
    "Playback",
    "PlaybackReport",
    "VisualItem",
    "VisualModel",
    "animation_transforms",
    "build_visual_model",
    "comparison_commands",
    "compute_playback",
    "default_ee_frame",
    "default_server",
    "export_comparison_html",
    "export_html",
    "play",
    "result_html",
    "scene_commands",
    "show_inline",
    "static_commands",
    "static_html",
    "write_viewer_script",
]
