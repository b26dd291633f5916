"""Self-contained HTML playback of a result (a file, or an inline notebook cell): no server needed.

The page is meshcat's own viewer (``meshcat/viewer/dist/main.min.js``, the script meshcat's
``static_html()`` inlines) followed by the scene's commands (:func:`pinsmc.viz.commands.static_commands`),
each msgpack-encoded once and stored base64 in a data block, and a small script that feeds them to
``viewer.handle_command_bytearray`` synchronously and in order. meshcat 0.3.2's ``static_html()`` asks a
running ZMQ server for its scene tree and replays it through asynchronous ``fetch()`` calls; writing the
page here needs no server and keeps the order (the animation is bound after the objects it moves).

The page opens playing; meshcat's "Animations" panel (top right, "Open Controls") has play, pause,
reset, a time scrubber and the playback speed. A URL hash ``#t=SECONDS`` opens it paused at that time
from the start, and ``pinsmcSeek(seconds)`` in the browser console seeks.

Sizes (measured at 30 fps with pinsmc's tests' runs): meshcat's viewer script is 0.85 MB of every file.
Each mesh is embedded once, as float32 vertices and 16-bit indices, base64-encoded (x 4/3): the Panda's
10 visual meshes (11 visuals: the two fingers share one, and the ghost shares them all) are 1.6 MB, 2.2 MB
encoded. A 2 s run gives 0.95 MB for the two-link arm and 3.2 MB for the Panda; a 10 s run 1.17 MB and
3.5 MB. Each further second adds about 27 kB (two-link) and 44 kB (Panda): 7 float32 per node per frame
for the robot and the ghost, plus the clock labels.
"""

from __future__ import annotations

import base64
import html as html_lib
import os
from pathlib import Path
from typing import Any

from pinsmc.io import atomic_write
from pinsmc.model.robot_model import RobotModel
from pinsmc.viz._deps import meshcat, umsgpack
from pinsmc.viz.commands import Command, static_commands
from pinsmc.viz.playback import compute_playback
from pinsmc.viz.visuals import build_visual_model

COMMAND_BLOCK = "application/x-meshcat-command+base64"
"""The ``type`` of the ``<script>`` data blocks holding the commands."""

_TEMPLATE = """<!DOCTYPE html>
<html>
<head>
<meta charset="utf-8">
<title>{title}</title>
<style>body {{ margin: 0; }} #meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}
#pinsmc-caption {{ position: absolute; left: 8px; bottom: 8px; font: 13px sans-serif; color: #fff;
  background: rgba(0, 0, 0, 0.45); padding: 4px 8px; border-radius: 4px; }}</style>
</head>
<body>
<div id="meshcat-pane"></div>
{caption}
{viewer}
{blocks}
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
(function () {{
  var blocks = document.querySelectorAll('script[type="{block_type}"]');
  for (var i = 0; i < blocks.length; i++) {{
    var text = atob(blocks[i].textContent.trim());
    var bytes = new Uint8Array(text.length);
    for (var j = 0; j < text.length; j++) bytes[j] = text.charCodeAt(j);
    viewer.handle_command_bytearray(bytes);
  }}
  window.pinsmcSeek = function (seconds) {{
    var animator = viewer.animator;
    animator.play();
    animator.pause();
    animator.seek(seconds);
    animator.display_progress(seconds);
  }};
  var match = /(?:^#|&)t=([0-9.eE+-]+)/.exec(window.location.hash);
  if (match) window.pinsmcSeek(parseFloat(match[1]));
}})();
</script>
</body>
</html>
"""


VIEWER_SCRIPT = "meshcat.js"
"""File name of the shared viewer script that the pages of one output folder reference."""


def viewer_script() -> str:
    """The meshcat viewer bundle (``main.min.js``), as meshcat's ``static_html()`` embeds it."""
    mc = meshcat()
    path = Path(str(mc.__file__)).parent / "viewer" / "dist" / "main.min.js"
    return path.read_text(encoding="utf-8")


def write_viewer_script(path: str | os.PathLike[str]) -> Path:
    """Write meshcat's viewer bundle to ``path`` (e.g. ``out/meshcat.js``) unless it is already there; return it.

    Pages exported with ``viewer_script=path`` load it with a relative ``<script src>``, so an output folder
    holds one copy (0.85 MB) however many pages it has.
    """
    data = viewer_script().encode("utf-8")
    target = Path(path)
    if not (target.is_file() and target.stat().st_size == len(data) and target.read_bytes() == data):
        atomic_write(target, lambda stream: stream.write(data))
    return target


def static_html(commands: list[Command], title: str = "pinsmc playback", *, viewer_src: str | None = None,
                caption: str | None = None) -> str:
    """A standalone meshcat page replaying ``commands`` (each encoded once).

    Args:
        commands: the scene's meshcat commands.
        title: the page title.
        viewer_src: URL (relative to the page) of a shared viewer script; None embeds the viewer.
        caption: text shown at the bottom left of the page.
    """
    packb = umsgpack().packb
    blocks = "\n".join(f'<script type="{COMMAND_BLOCK}">{base64.b64encode(packb(c)).decode("ascii")}</script>'
                       for c in commands)
    if viewer_src is not None:
        viewer = f'<script src="{html_lib.escape(viewer_src, quote=True)}"></script>'
    else:
        viewer = "<script>" + viewer_script().replace("</script", "<\\/script") + "</script>"
    caption_html = f'<div id="pinsmc-caption">{html_lib.escape(caption)}</div>' if caption else ""
    return _TEMPLATE.format(title=html_lib.escape(title), viewer=viewer, blocks=blocks, block_type=COMMAND_BLOCK,
                            caption=caption_html)


def viewer_src_for(page: str | os.PathLike[str], script: str | os.PathLike[str] | None) -> str | None:
    """The relative URL from ``page`` to the shared ``script`` (written when missing); None without one."""
    if script is None:
        return None
    script = write_viewer_script(script)
    return Path(os.path.relpath(script.resolve(), Path(page).resolve().parent)).as_posix()


def scene_commands(result: Any, fps: float = 30.0, *, robot: RobotModel | None = None,
                   ee_frame: str | None = None, ghost: bool = True, autoplay: bool = True,
                   loop: bool = False) -> list[Command]:
    """The commands of the animated scene of ``result`` (what :func:`export_html` embeds)."""
    meshcat()
    robot = robot if robot is not None else result.load_robot()
    visuals = build_visual_model(robot)
    playback = compute_playback(result, fps, robot=robot, visual_model=visuals, ee_frame=ee_frame, ghost=ghost)
    return static_commands(playback, visuals, autoplay=autoplay, loop=loop)


def result_html(result: Any, fps: float = 30.0, *, title: str | None = None, viewer_src: str | None = None,
                **options: Any) -> str:
    """The standalone page of ``result`` (see :func:`export_html` for the options)."""
    commands = scene_commands(result, fps, **options)
    metadata = getattr(result, "metadata", {}) or {}
    title = title or (f"pinsmc: {metadata.get('robot', 'robot')}, {metadata.get('controller', 'controller')}"
                      f" ({result.status})")
    return static_html(commands, title, viewer_src=viewer_src)


def export_html(result: Any, path: str | os.PathLike[str], fps: float = 30.0, *,
                robot: RobotModel | None = None, ee_frame: str | None = None, ghost: bool = True,
                autoplay: bool = True, loop: bool = False, title: str | None = None,
                viewer_script: str | os.PathLike[str] | None = None) -> Path:
    """Write an HTML playback of ``result`` to ``path`` atomically; return the path.

    Args:
        result: a :class:`pinsmc.SimulationResult` (in memory, or loaded: its robot is rebuilt from the
            metadata).
        path: the ``.html`` file to write.
        fps: frame rate the log is decimated to (nearest logged sample per frame).
        robot: draw this robot instead of ``result.load_robot()``.
        ee_frame: frame whose path is drawn (default: the robot's tool/TCP frame).
        ghost: draw the translucent reference configuration.
        autoplay: start playing on open (else press "play" in the Animations panel).
        loop: repeat forever.
        title: the page title.
        viewer_script: a shared viewer script file (e.g. ``out/meshcat.js``, written when missing) that the
            page loads relatively; None embeds the viewer, making the page self-contained.
    """
    page = result_html(result, fps, robot=robot, ee_frame=ee_frame, ghost=ghost, autoplay=autoplay,
                       loop=loop, title=title, viewer_src=viewer_src_for(path, viewer_script))
    data = page.encode("utf-8")
    return atomic_write(path, lambda stream: stream.write(data))


def show_inline(result: Any, fps: float = 30.0, *, height: int = 480, file: str | os.PathLike[str] | None = None,
                **options: Any) -> Any:
    """An IPython display object playing ``result`` inline; make it the last expression of a notebook cell.

    Without ``file`` the page travels in the cell (an ``<iframe srcdoc>`` of about 1 MB or more: meshcat's
    viewer and the meshes). With ``file`` (a path relative to the notebook, e.g. ``"playback/run.html"``)
    the page is written there, with the viewer script shared next to it (``meshcat.js``), and the cell holds
    only an ``<iframe>`` to it and a link: a stored notebook stays small. ``options`` are those of
    :func:`export_html`.
    """
    display = _ipython_display()
    style = f"width: 100%; height: {int(height)}px; border: none"
    if file is not None:
        written = export_html(result, file, fps, viewer_script=Path(file).parent / VIEWER_SCRIPT, **options)
        src = html_lib.escape(Path(file).as_posix(), quote=True)
        return display.HTML(f'<iframe src="{src}" style="{style}"></iframe>'
                            f'<p>3-D playback: <a href="{src}" target="_blank">{src}</a> '
                            f'({written.stat().st_size / 1e6:.2f} MB; opens in any browser, no server)</p>')
    page = result_html(result, fps, **options)
    return display.HTML(
        f'<div style="height: {int(height)}px; width: 100%; overflow-x: auto; overflow-y: hidden; '
        f'resize: both"><iframe srcdoc="{html_lib.escape(page, quote=True)}" '
        f'style="width: 100%; height: 100%; border: none"></iframe></div>')


def _ipython_display() -> Any:
    meshcat()
    from pinsmc.errors import require

    return require("IPython.display", "viz")
