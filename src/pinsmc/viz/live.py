"""Live playback against a meshcat server on 127.0.0.1, paced in real time by this viewer code.

:class:`LiveServer` runs :mod:`pinsmc.viz.server` (loopback only) in a child process; :func:`play` draws
the scene once (:class:`pinsmc.viz.commands.LiveScene`) and then streams each frame's transforms, waiting
until the frame's wall-clock due time ``start + (t_k - t_0) / speed``. Frames whose due time has passed by
more than a frame period are dropped (counted in the report), so a slow link never slows the clock. The
simulator is never paced: results are computed first, as fast as possible, and played afterwards.
"""

from __future__ import annotations

import atexit
import os
import queue
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from urllib.parse import urlparse

from pinsmc.errors import InvalidParameterError, PinsmcError, check_positive
from pinsmc.model.robot_model import RobotModel
from pinsmc.viz._deps import meshcat
from pinsmc.viz.commands import Command, LiveScene
from pinsmc.viz.playback import compute_playback
from pinsmc.viz.visuals import build_visual_model


class LiveServerError(PinsmcError, RuntimeError):
    """The meshcat server process did not start or report its URLs."""


class LiveServer:
    """A loopback-only meshcat server in a child process.

    It ends with :meth:`close`, at exit, or when this process dies however it dies (the server watches a
    pipe only this process holds).

    Attributes:
        zmq_url: ``tcp://127.0.0.1:<port>`` for ``meshcat.Visualizer(zmq_url=...)``.
        web_url: ``http://127.0.0.1:<port>/static/``: open it in a browser on this machine.
    """  # noqa: D405

    def __init__(self, *, zmq_port: int | None = None, web_port: int | None = None,
                 timeout: float = 30.0) -> None:
        meshcat()
        command = [sys.executable, "-u", "-m", "pinsmc.viz.server", "--exit-with-stdin"]
        if zmq_port:
            command += ["--zmq-port", str(int(zmq_port))]
        if web_port:
            command += ["--web-port", str(int(web_port))]
        env = dict(os.environ)
        package_root = str(Path(__file__).resolve().parents[2])  # the folder holding pinsmc/
        env["PYTHONPATH"] = os.pathsep.join(p for p in (package_root, env.get("PYTHONPATH", "")) if p)
        self._stderr = tempfile.TemporaryFile()
        self.process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=self._stderr,
                                        stdin=subprocess.PIPE, env=env, text=True, start_new_session=True)
        # the pipe's write end, held only here: the server exits at its end of file, when we die
        self._visualizer: Any = None
        lines: queue.Queue[str | None] = queue.Queue()
        self._reader = threading.Thread(target=_drain, args=(self.process.stdout, lines), daemon=True)
        self._reader.start()
        atexit.register(self.close)
        found: dict[str, str] = {}
        deadline = time.monotonic() + timeout
        while len(found) < 2:
            try:
                line = lines.get(timeout=max(0.0, deadline - time.monotonic()))
            except queue.Empty:
                line = None
            if line is None:
                self.close()
                raise LiveServerError(f"the meshcat server did not start within {timeout:g} s: {self._errors()}")
            key, sep, value = line.strip().partition("=")
            if sep and key in ("zmq_url", "web_url"):
                found[key] = value
        self.zmq_url = found["zmq_url"]
        self.web_url = found["web_url"]

    @property
    def pid(self) -> int:
        """Process id of the server."""
        return int(self.process.pid)

    @property
    def ports(self) -> tuple[int, int]:
        """(ZMQ port, web port)."""
        return int(urlparse(self.zmq_url).port or 0), int(urlparse(self.web_url).port or 0)

    def alive(self) -> bool:
        """Whether the server process is running."""
        return self.process.poll() is None

    def visualizer(self) -> Any:
        """A ``meshcat.Visualizer`` connected to this server (one, reused)."""
        if self._visualizer is None:
            self._visualizer = meshcat().Visualizer(zmq_url=self.zmq_url)
        return self._visualizer

    def close(self) -> None:
        """Stop the server process."""
        if self.process.stdin is not None:
            self.process.stdin.close()
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait(timeout=5)
        self._reader.join(timeout=5)  # reads to end of file once the process is gone
        if self.process.stdout is not None and not self._reader.is_alive():
            self.process.stdout.close()

    def _errors(self) -> str:
        self._stderr.seek(0)
        text = self._stderr.read().decode("utf-8", "replace").strip()
        return text[-2000:] or "(no output)"

    def __enter__(self) -> LiveServer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"LiveServer(web_url={self.web_url!r}, pid={self.pid}, alive={self.alive()})"


def _drain(stream: Any, lines: queue.Queue[str | None]) -> None:
    for line in stream:
        lines.put(line)
    lines.put(None)


_DEFAULT_SERVER: LiveServer | None = None


def default_server() -> LiveServer:
    """The shared :class:`LiveServer` of this process, started on first use."""
    global _DEFAULT_SERVER
    if _DEFAULT_SERVER is None or not _DEFAULT_SERVER.alive():
        _DEFAULT_SERVER = LiveServer()
    return _DEFAULT_SERVER


@dataclass(frozen=True)
class PlaybackReport:
    """What :func:`play` did: frames in the playback, shown, dropped to keep real time, wall time [s]."""

    frames: int
    shown: int
    dropped: int
    wall_time: float
    speed: float
    url: str | None


class _Lowered:
    """A command already in meshcat's lowered form (what ``ViewerWindow.send`` packs)."""

    __slots__ = ("data",)

    def __init__(self, data: Command) -> None:
        self.data = data

    def lower(self) -> Command:
        return self.data


def play(result: Any, *, server: LiveServer | None = None, visualizer: Any = None, fps: float = 30.0,
         speed: float = 1.0, robot: RobotModel | None = None, ee_frame: str | None = None,
         ghost: bool = True, wait_for_browser: bool = False, open_browser: bool = False,
         clock: Callable[[], float] = time.monotonic,
         sleep: Callable[[float], None] = time.sleep) -> PlaybackReport:
    """Play ``result`` live in a meshcat viewer, in real time (``speed`` times faster); blocks until done.

    Args:
        result: a :class:`pinsmc.SimulationResult`.
        server: the server to draw in (default: the shared :func:`default_server`, started on first use;
            its ``web_url`` is printed and reported).
        visualizer: a connected ``meshcat.Visualizer`` to draw in instead of ``server``.
        fps: frame rate the log is decimated to.
        speed: playback speed (2 plays twice as fast as real time).
        robot, ee_frame, ghost: as for :func:`pinsmc.viz.export_html`.
        wait_for_browser: wait until a browser has the viewer open before playing.
        open_browser: open the viewer in the default web browser first.
        clock, sleep: the wall clock and the wait used for pacing (replaceable in tests).
    """
    speed = check_positive("speed", speed)
    meshcat()
    if visualizer is None:
        server = server if server is not None else default_server()
        visualizer = server.visualizer()
    window = getattr(visualizer, "window", None)
    if window is None or not hasattr(window, "send"):
        raise InvalidParameterError(f"visualizer: expected a meshcat.Visualizer, received {visualizer!r}")
    robot = robot if robot is not None else result.load_robot()
    visuals = build_visual_model(robot)
    playback = compute_playback(result, fps, robot=robot, visual_model=visuals, ee_frame=ee_frame, ghost=ghost)
    scene = LiveScene(playback, visuals)
    if open_browser:
        visualizer.open()
    if wait_for_browser:
        visualizer.wait()

    def send(commands: list[Command]) -> None:
        for command in commands:
            window.send(_Lowered(command))

    send(scene.setup_commands())
    start = clock()
    period = 1.0 / playback.fps
    shown, dropped = 1, 0
    for k in range(1, playback.n_frames):
        due = start + (playback.frame_times[k] - playback.frame_times[0]) / speed
        now = clock()
        if now > due + period and k < playback.n_frames - 1:
            dropped += 1
            continue
        if due > now:
            sleep(due - now)
        send(scene.frame_commands(k))
        shown += 1
    url = getattr(window, "web_url", None)
    return PlaybackReport(playback.n_frames, shown, dropped, clock() - start, speed, url)
