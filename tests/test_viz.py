"""meshcat playback (pinsmc.viz): HTML export in headless Chromium, loopback-only live server, kinematics.

The browser tests need /usr/bin/chromium (scripts/install-browser.sh) and fail, not skip, without it.
"""

from __future__ import annotations

import base64
import math
import re
import subprocess
import sys
import urllib.request
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import pinsmc
from pinsmc import viz  # the package itself never needs meshcat to import
from pinsmc.errors import MissingDependencyError
from pinsmc.references import Sinusoid
from pinsmc.simulation.result import FaultOnset
from viz_helpers import (  # noqa: E402
    chromium_missing_message,
    listening_sockets,
    screenshot,
    urdf_visual_origins,
)

PANDA_LOCKED = ["panda_finger_joint1", "panda_finger_joint2"]
pytestmark = pytest.mark.filterwarnings("ignore:zmq.eventloop.ioloop is deprecated:DeprecationWarning")


def _run(name: str, reference: Sinusoid, duration: float, *, lock=(), effects=()) -> pinsmc.SimulationResult:
    robot = pinsmc.load_robot(name, lock_joints=list(lock))
    controller = pinsmc.controllers.make("computed_torque", robot, kp=100.0, kd=20.0)
    return pinsmc.simulate(pinsmc.Plant(robot, list(effects)), controller, reference, duration=duration, dt=1e-3)


@pytest.fixture(scope="module")
def two_link_result() -> pinsmc.SimulationResult:
    # A 70 % loss of effectiveness at 1 s (a fault onset to show) and a saturation (not a fault).
    return _run("two_link", Sinusoid([0.8, 0.9], 2.0, offset=[0.3, 0.2]), 2.0,
                effects=[pinsmc.Saturation(), pinsmc.LossOfEffectiveness(0.3, start=1.0)])


@pytest.fixture(scope="module")
def panda_result() -> pinsmc.SimulationResult:
    reference = Sinusoid([0.8, 0.5, 0.4, 0.5, 0.6, 0.5, 0.8], 2.0, offset=[0, -0.3, 0, -2.0, 0, 1.8, 0.8])
    return _run("panda", reference, 1.5, lock=PANDA_LOCKED)


@pytest.fixture(scope="module")
def pendulum_result() -> pinsmc.SimulationResult:
    # Angles from 0.5 to 3.5 rad: the continuous joints' (cos, sin) configurations wrap through +-pi.
    return _run("double_pendulum_continuous", Sinusoid([1.5, 1.5], [2.0, 3.0], offset=[2.0, 2.0]), 2.0)


@pytest.fixture(scope="module")
def exports(tmp_path_factory, two_link_result, panda_result) -> dict[str, Path]:
    folder = tmp_path_factory.mktemp("viz")
    return {"two_link": viz.export_html(two_link_result, folder / "two_link.html", fps=30),
            "panda": viz.export_html(panda_result, folder / "panda.html", fps=30)}


def _commands_in(html: Path) -> list[dict]:
    import umsgpack

    blocks = re.findall(r'<script type="application/x-meshcat-command\+base64">([^<]*)</script>',
                        html.read_text(encoding="utf-8"))
    return [umsgpack.unpackb(base64.b64decode(block)) for block in blocks]


# ------------------------------------------------------------------------------------------ imports
@pytest.mark.slow
def test_importing_pinsmc_and_viz_does_not_load_meshcat():
    code = ("import sys, pinsmc, pinsmc.viz; "
            "print(sorted(m for m in ('meshcat', 'umsgpack', 'zmq', 'tornado', 'IPython') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_missing_meshcat_raises_missing_dependency_error(monkeypatch, two_link_result, tmp_path):
    monkeypatch.setitem(sys.modules, "meshcat", None)  # makes "import meshcat" fail
    for call in (lambda: viz.export_html(two_link_result, tmp_path / "x.html"),
                 lambda: viz.show_inline(two_link_result),
                 lambda: viz.play(two_link_result),
                 lambda: viz.LiveServer()):
        with pytest.raises(MissingDependencyError, match=r"pinsmc\[viz\]"):
            call()
    assert not (tmp_path / "x.html").exists()


# ------------------------------------------------------------------------------------------ 1. export
@pytest.mark.slow
def test_export_html_renders_and_animates_in_headless_chromium(exports, tmp_path):
    missing = chromium_missing_message()
    if missing:
        pytest.fail(missing)
    shots = {(name, t): tmp_path / f"{name}_{t}.png" for name in exports for t in (0.2, 1.2)}
    with ThreadPoolExecutor(max_workers=2) as pool:
        images = dict(zip(shots, pool.map(lambda key: screenshot(exports[key[0]], shots[key], seek=key[1]),
                                          shots), strict=True))
    for name in exports:
        early, late = images[(name, 0.2)], images[(name, 1.2)]
        for image in (early, late):
            pane = image[30:]  # below meshcat's "Open Controls" bar
            assert pane.std() > 20.0, f"{name}: blank page (WebGL did not render)"
            # The background is a vertical gradient: count pixels away from their row's median colour.
            content = np.abs(pane - np.median(pane, axis=1, keepdims=True)).sum(axis=2) > 60
            assert content.mean() > 0.01, f"{name}: nothing drawn over the background ({content.mean():.4f})"
        changed = np.abs(early - late).sum(axis=2) > 30
        height, width = changed.shape
        below_hud = changed[int(0.25 * height):]
        assert below_hud.mean() > 0.003, f"{name}: the robot did not move between 0.2 s and 1.2 s"
        # The clock ("t = 0.2 s" -> "t = 1.2 s") sits in the top-left corner, away from the robot:
        clock = changed[int(0.05 * height):int(0.14 * height), int(0.10 * width):int(0.35 * width)]
        assert clock.sum() > 50, f"{name}: the displayed time did not change ({clock.sum()} pixels)"


def test_export_is_self_contained_atomic_and_embeds_each_mesh_once(exports, panda_result):
    for name, html in exports.items():
        text = html.read_text(encoding="utf-8")
        assert not re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", text), f"{name}: external resource"
        page_script = text.rsplit("<script>", 1)[1]  # the last script: the one pinsmc writes
        assert "connect(" not in page_script and "WebSocket" not in page_script, f"{name}: connects to a server"
        assert not list(html.parent.glob(f".{html.name}.*")), "atomic_write left a temporary file"
    commands = _commands_in(exports["panda"])
    geometries = [g for c in commands if c["type"] == "set_object" for g in c["object"].get("geometries", [])]
    meshes = [g for g in geometries if g["type"] in ("BufferGeometry", "_meshfile_geometry")
              and "index" in g.get("data", {})]
    visuals = viz.build_visual_model(panda_result.robot)
    unique_files = {item.shape for item in visuals.items}
    assert len(visuals.items) == 11 and len(unique_files) == 10  # the two fingers share finger.dae
    assert len(meshes) == 10, "each mesh once, shared by the robot, the ghost and both fingers"
    robot = next(c["object"] for c in commands if c["type"] == "set_object" and c["path"].endswith("/robot"))
    uses: dict[str, int] = {}
    for node in robot["object"]["children"]:
        for child in node["children"]:
            uses[child["geometry"]] = uses.get(child["geometry"], 0) + 1
    assert sorted(uses.values()) == [2] * 9 + [4]  # robot + ghost; the finger mesh: 2 fingers x 2
    mesh_bytes = sum(len(g["data"]["attributes"]["position"]["array"].data)
                     + len(g["data"]["index"]["array"].data) for g in meshes)
    size = exports["panda"].stat().st_size
    assert mesh_bytes * 4 / 3 < size < mesh_bytes * 4 / 3 + 1.5e6, (mesh_bytes, size)


def test_export_of_a_loaded_result_matches_the_in_memory_one(two_link_result, tmp_path):
    two_link_result.save(tmp_path / "run.npz")
    loaded = pinsmc.SimulationResult.load(tmp_path / "run.npz")
    assert loaded.robot is None
    a = viz.export_html(two_link_result, tmp_path / "a.html", fps=20)
    b = viz.export_html(loaded, tmp_path / "b.html", fps=20)
    assert len(a.read_bytes()) == len(b.read_bytes())  # the same page, up to the float32 rounding of the file
    shown, replayed = viz.compute_playback(two_link_result, fps=20), viz.compute_playback(loaded, fps=20)
    np.testing.assert_array_equal(shown.sample_index, replayed.sample_index)
    for name in ("robot", "ghost", "trace", "trace_reference"):
        np.testing.assert_allclose(getattr(replayed, name), getattr(shown, name), atol=1e-6)


def test_show_inline_returns_an_iframe_display_object(two_link_result):
    shown = viz.show_inline(two_link_result, fps=10, height=360)
    html = shown._repr_html_() if hasattr(shown, "_repr_html_") else shown.data
    assert "<iframe srcdoc=" in html and "height: 360px" in html
    assert "MeshCat.Viewer" in html and "application/x-meshcat-command+base64" in html


# ------------------------------------------------------------------------------------------ 2. live
@pytest.mark.slow
def test_live_server_listens_on_loopback_only(two_link_result):
    with viz.LiveServer() as server:
        assert server.web_url.startswith("http://127.0.0.1:") and server.zmq_url.startswith("tcp://127.0.0.1:")
        sockets = listening_sockets(server.pid)
        assert {port for _, port in sockets} >= set(server.ports), sockets
        assert sockets and all(address == "127.0.0.1" for address, _ in sockets), sockets
        assert not any(address in ("0.0.0.0", "::") for address, _ in sockets)
        with urllib.request.urlopen(server.web_url, timeout=10) as response:
            assert response.status == 200 and b"MeshCat" in response.read()
        report = viz.play(two_link_result, server=server, fps=15, speed=20.0)
        assert report.frames == 31 and report.shown + report.dropped == report.frames
        assert report.url == server.web_url
        scene = server.visualizer().static_html()  # the server's scene tree now holds the playback
        assert scene.count("fetch(") > 2 * 5
    assert not server.alive()


class _RecordingWindow:
    def __init__(self):
        self.sent = []

    def send(self, command):
        self.sent.append(command.lower())


class _RecordingVisualizer:
    def __init__(self):
        self.window = _RecordingWindow()


class _FakeClock:
    def __init__(self):
        self.now = 100.0
        self.slept = []

    def __call__(self):
        return self.now

    def sleep(self, seconds):
        self.slept.append(seconds)
        self.now += seconds


def test_live_play_is_paced_in_real_time_by_the_viewer(pendulum_result):
    clock, vis = _FakeClock(), _RecordingVisualizer()
    report = viz.play(pendulum_result, visualizer=vis, fps=10, speed=2.0, clock=clock, sleep=clock.sleep)
    assert report.frames == 21 and report.shown == 21 and report.dropped == 0
    assert math.isclose(clock.now - 100.0, 2.0 / 2.0, abs_tol=1e-9)  # 2 s of log at speed 2
    assert np.allclose(clock.slept, 0.05)
    # The transforms streamed for each frame are Pinocchio's forward kinematics of the logged sample.
    robot = pendulum_result.robot
    visuals = viz.build_visual_model(robot)
    playback = viz.compute_playback(pendulum_result, 10)
    sent = [c for c in vis.window.sent if c["type"] == "set_transform" and "/robot/robot__" in c["path"]]
    assert len(sent) == 21 * len(visuals.items)
    frames = [sent[k * len(visuals.items):(k + 1) * len(visuals.items)] for k in range(21)]
    for k, commands in enumerate(frames):
        q = pendulum_result.q[playback.sample_index[k]]
        for item, command in zip(visuals.items, commands, strict=True):
            assert command["path"].endswith(f"/robot__{item.name}")
            transform = np.array(command["matrix"]).reshape(4, 4).T
            expected = robot.frame_placement(q, item.frame).homogeneous @ item.offset
            np.testing.assert_allclose(transform, expected, atol=1e-9)


def test_live_play_drops_late_frames_instead_of_slowing_down(two_link_result):
    clock, vis = _FakeClock(), _RecordingVisualizer()
    window_send = vis.window.send

    def slow_send(command):  # every message takes 5 ms: a frame of 10 nodes takes 50 ms > 1/30 s
        clock.now += 0.005
        window_send(command)

    vis.window.send = slow_send
    report = viz.play(two_link_result, visualizer=vis, fps=30, clock=clock, sleep=clock.sleep)
    assert report.dropped > 0 and report.shown + report.dropped == report.frames
    assert report.wall_time < 2.0 + 0.2  # stays close to real time (2 s of log)


# ------------------------------------------------------------------------------------------ 4. kinematics
def _check_animation_matches_kinematics(result, robot, *, fps=30.0):
    commands = viz.scene_commands(result, fps)
    times, transforms = viz.animation_transforms(commands)
    playback = viz.compute_playback(result, fps)
    visuals = viz.build_visual_model(robot)
    t = result.t
    dt = float(np.diff(t).max())
    np.testing.assert_allclose(times, np.arange(playback.n_frames) / fps, atol=1e-5)
    assert np.all(np.abs(t[playback.sample_index] - (t[0] + times)) <= dt / 2 + 1e-9)
    origins = urdf_visual_origins(robot.source.urdf_xml)
    for item in visuals.items:
        offset = origins[item.frame][int(item.geometry_name.rsplit("_", 1)[1])]  # URDF <visual><origin>
        for node, configurations in ((f"robot__{item.name}", result.q), (f"ghost__{item.name}", result.q_ref)):
            assert transforms[node].shape == (playback.n_frames, 4, 4)
            for k in range(playback.n_frames):
                q = configurations[playback.sample_index[k]]
                expected = robot.frame_placement(q, item.frame).homogeneous @ offset
                np.testing.assert_allclose(transforms[node][k], expected, atol=2e-6,  # float32 on the wire
                                           err_msg=f"{node} at frame {k}")
    return playback, visuals


def test_continuous_joint_playback_matches_forward_kinematics(pendulum_result):
    robot = pendulum_result.robot
    assert robot.has_continuous_joints and robot.nq == 4 and robot.nv == 2
    angles = np.array([robot.coordinates_from_configuration(q) for q in pendulum_result.q])
    assert angles.max() > 3.0 and angles.min() < -3.0, "the test run should wrap through +-pi"
    playback, _ = _check_animation_matches_kinematics(pendulum_result, robot)
    # The end-effector trace against Pinocchio on a model built afresh from the URDF (not RobotModel's call).
    model = pin.buildModelFromXML(robot.source.urdf_xml)
    data, frame = model.createData(), model.getFrameId(playback.ee_frame)
    index = np.searchsorted(pendulum_result.t, playback.trace_times)
    np.testing.assert_array_equal(pendulum_result.t[index], playback.trace_times)  # the trace is at log samples
    for point, i in zip(playback.trace, index, strict=True):
        pin.framesForwardKinematics(model, data, pendulum_result.q[i])
        np.testing.assert_allclose(point, data.oMf[frame].translation, atol=1e-12)


@pytest.mark.slow
def test_locked_joint_playback_matches_forward_kinematics(panda_result):
    robot = panda_result.robot
    assert robot.nq == 7 and set(robot.source.locked_joints) == set(PANDA_LOCKED)
    playback, visuals = _check_animation_matches_kinematics(panda_result, robot, fps=10.0)
    # Independently of the reduced model: the full Panda with the fingers at their locked positions.
    full = pin.buildModelFromXML(robot.source.urdf_xml)
    data = full.createData()
    origins = urdf_visual_origins(robot.source.urdf_xml)
    for k in (0, playback.n_frames // 2, playback.n_frames - 1):
        q_full = pin.neutral(full)
        for name in robot.joint_names:
            q_full[full.joints[full.getJointId(name)].idx_q] = panda_result.q[playback.sample_index[k],
                                                                              robot.joint_index(name)]
        for name, value in robot.source.locked_joints.items():
            q_full[full.joints[full.getJointId(name)].idx_q] = value
        pin.framesForwardKinematics(full, data, q_full)
        for i, item in enumerate(visuals.items):
            expected = data.oMf[full.getFrameId(item.frame)].homogeneous @ origins[item.frame][0]
            np.testing.assert_allclose(playback.robot[k, i], expected, atol=1e-9, err_msg=item.name)
    fingers = [i for i, item in enumerate(visuals.items) if "finger" in item.name]
    assert len(fingers) == 2 and playback.ee_frame == "panda_hand_tcp"


# ------------------------------------------------------------------------------------------ scene
def test_fault_onsets_come_from_plant_effects_and_switch_the_hud(two_link_result):
    assert two_link_result.fault_onsets() == (FaultOnset("LossOfEffectiveness", 1.0),)
    commands = viz.scene_commands(two_link_result, 30)
    animation = next(c for c in commands if c["type"] == "set_animation")
    hud = next(a["clip"] for a in animation["animations"] if a["path"].endswith("/hud/<object>"))
    banner = next(track for track in hud["tracks"] if track["name"] == "fault_0.visible")
    from pinsmc.viz.threejs import decode_typed_array

    switch_times = decode_typed_array(banner["times"]) / hud["fps"]
    assert banner["values"][:2] == [False, True]
    assert switch_times[1] == pytest.approx(1.0, abs=1e-3)
    trace = next(c["object"] for c in commands if c["type"] == "set_object" and c["path"].endswith("/trace"))
    names = [child["name"] for child in trace["object"]["children"]]
    assert {"reference", "segment_0", "segment_1", "onset_0"} <= set(names)
    clocks = [track for track in hud["tracks"] if track["name"].startswith("clock_")]
    assert len(clocks) == 21  # t = 0.0 ... 2.0 s in steps of 0.1 s


def test_frame_decimation_picks_the_nearest_logged_sample():
    from pinsmc.viz.playback import frame_samples

    t = np.arange(0, 1.0001, 0.004)
    times, index = frame_samples(t, 30)
    assert len(times) == 31 and np.all(np.abs(t[index] - times) <= 0.002 + 1e-12)
    coarse = np.arange(0, 1.0001, 0.1)  # a log coarser than the frame rate: frames hold samples
    times, index = frame_samples(coarse, 30)
    assert len(times) == 31 and set(index) == set(range(11))
