"""The comparison page (pinsmc.viz.export_comparison_html): every controller's run, side by side, one timeline.

Opened in headless Chromium (/usr/bin/chromium, scripts/install-browser.sh); fails, not skips, without it.
"""

from __future__ import annotations

import base64
import re
from pathlib import Path

import numpy as np
import pytest

import pinsmc
from pinsmc import viz
from pinsmc.references import Sinusoid
from viz_helpers import chromium_missing_message, project, screenshot

pytestmark = pytest.mark.filterwarnings("ignore:zmq.eventloop.ioloop is deprecated:DeprecationWarning")
SIZE = (960, 600)


@pytest.fixture(scope="module")
def runs() -> dict[str, pinsmc.SimulationResult]:
    robot = pinsmc.load_robot("two_link")
    moving = Sinusoid([0.8, 0.9], 2.0, offset=[0.3, 0.2])
    still = Sinusoid([0.0, 0.0], 1.0, offset=[0.3, 0.2])  # constant; the run starts on it and stays there
    plant = pinsmc.Plant(robot, [pinsmc.Saturation()])
    out = {}
    for label, kp in (("stiff", 400.0), ("soft", 25.0)):
        controller = pinsmc.controllers.make("computed_torque", robot, kp=kp, kd=2 * kp ** 0.5)
        out[label] = pinsmc.simulate(plant, controller, moving, duration=2.0, dt=1e-3)
    controller = pinsmc.controllers.make("computed_torque", robot, kp=100.0, kd=20.0)
    out["held still"] = pinsmc.simulate(plant, controller, still, duration=2.0, dt=1e-3, q0=[0.3, 0.2])
    assert all(r.success for r in out.values())
    return out


def _commands(html: Path) -> list[dict]:
    import umsgpack

    blocks = re.findall(r'<script type="application/x-meshcat-command\+base64">([^<]*)</script>',
                        html.read_text(encoding="utf-8"))
    return [umsgpack.unpackb(base64.b64decode(block)) for block in blocks]


def _node_positions(commands: list[dict], frame: int) -> tuple[dict[int, np.ndarray], np.ndarray]:
    """Per run, the viewer-frame positions of its robot nodes at ``frame``, read from the page; the camera eye."""
    camera = next(c for c in commands if c["type"] == "set_property" and c["path"].startswith("/Cameras"))
    ex, ez, minus_ey = camera["value"]
    root = next(c for c in commands if c["type"] == "set_transform" and c["path"] == "/meshcat/pinsmc")
    shift = np.array(root["matrix"][12:15])
    runs = next(c for c in commands if c["type"] == "set_object" and c["path"] == "/meshcat/pinsmc/runs")
    offsets = {int(g["name"].split("_")[1]): np.array(g["matrix"][12:15]) for g in runs["object"]["object"]["children"]}
    animation = next(c for c in commands if c["type"] == "set_animation")
    clip = next(a["clip"] for a in animation["animations"] if a["path"] == "/meshcat/pinsmc/runs/<object>")
    positions: dict[int, list[np.ndarray]] = {}
    for track in clip["tracks"]:
        name, prop = track["name"].rsplit(".", 1)
        if prop != "position" or "__robot__" not in name:
            continue
        run = int(name.split("__")[0][1:])
        values = np.frombuffer(track["values"].data, dtype=np.float32).reshape(-1, 3)
        positions.setdefault(run, []).append(values[min(frame, len(values) - 1)] + offsets[run] + shift)
    return {run: np.array(p) for run, p in positions.items()}, np.array([ex, -minus_ey, ez])


@pytest.mark.slow
def test_comparison_page_plays_every_controllers_robot_in_headless_chromium(runs, tmp_path):
    missing = chromium_missing_message()
    assert missing is None, missing
    fps, t0, t1 = 20.0, 0.0, 0.75
    page = viz.export_comparison_html(runs, tmp_path / "scenario" / "comparison.html", fps=fps,
                                      viewer_script=tmp_path / "meshcat.js")
    text = page.read_text(encoding="utf-8")
    # The viewer script is shared: written once next to the pages, loaded relatively, not embedded.
    assert '<script src="../meshcat.js"></script>' in text and len(text) < 400_000
    assert (tmp_path / "meshcat.js").stat().st_size > 500_000
    commands = _commands(page)
    # One timeline: a single set_animation whose robot clip moves every run's nodes.
    animations = [c for c in commands if c["type"] == "set_animation"]
    assert len(animations) == 1
    before = screenshot(page, tmp_path / "t0.png", seek=t0, size=SIZE)
    after = screenshot(page, tmp_path / "t1.png", seek=t1, size=SIZE)
    changed = np.abs(after - before).sum(axis=2) > 40
    (_, eye) = _node_positions(commands, 0)
    boxes = {}
    for frame in (round(t0 * fps), round(t1 * fps)):
        positions, _ = _node_positions(commands, frame)
        for run, points in positions.items():
            pixels = project(points, eye, SIZE)
            boxes.setdefault(run, []).append(pixels)
    assert sorted(boxes) == [0, 1, 2]
    counts = {}
    for run, pixel_sets in boxes.items():
        pixels = np.concatenate(pixel_sets)
        (x0, y0), (x1, y1) = pixels.min(axis=0) - 12, pixels.max(axis=0) + 12
        assert 0 <= x0 < x1 <= SIZE[0] and 0 <= y0 < y1 <= SIZE[1], (run, pixels)
        counts[run] = int(changed[int(y0):int(y1), int(x0):int(x1)].sum())
    labels = list(runs)
    assert counts[labels.index("stiff")] > 150 and counts[labels.index("soft")] > 150, counts
    assert counts[labels.index("held still")] < 20, counts  # the check sees motion, not noise
    # The runs are side by side: their screen boxes do not overlap.
    spans = sorted((np.concatenate(b)[:, 0].min(), np.concatenate(b)[:, 0].max()) for b in boxes.values())
    assert all(a[1] < b[0] for a, b in zip(spans, spans[1:], strict=False)), spans


def test_comparison_needs_runs_of_one_robot(runs):
    other = pinsmc.load_robot("three_link")
    controller = pinsmc.controllers.make("computed_torque", other, kp=100.0, kd=20.0)
    result = pinsmc.simulate(pinsmc.Plant(other), controller, Sinusoid(0.1, 1.0, size=3), duration=0.1, dt=1e-3)
    with pytest.raises(pinsmc.errors.InvalidParameterError, match="one robot"):
        viz.comparison_commands({"two": runs["stiff"], "three": result}, 10.0)


def test_scenario_outputs_share_one_viewer_script(runs, tmp_path):
    from pinsmc.artifacts import write_scenario_results
    from pinsmc.scenarios import load_scenario

    scenario = load_scenario("quickstart")
    write_scenario_results(scenario, runs, tmp_path, figures=False, html_fps=10.0)
    folder = tmp_path / scenario.name
    pages = sorted(folder.rglob("*.html"))
    assert [p.relative_to(folder).as_posix() for p in pages] == (
        ["comparison.html"] + sorted(f"{label}/playback.html" for label in runs))
    script = (tmp_path / "meshcat.js").read_bytes()
    assert b"MeshCat" in script and sorted(p.name for p in tmp_path.rglob("*.js")) == ["meshcat.js"]
    for page in pages:
        text = page.read_text(encoding="utf-8")
        depth = len(page.relative_to(tmp_path).parts) - 1
        assert f'<script src="{"../" * depth}meshcat.js"></script>' in text, page
        middle = script[len(script) // 2:len(script) // 2 + 300].decode("utf-8", "ignore")
        assert len(text) < 300_000 and middle not in text, page  # the viewer is not embedded


def test_a_healthy_wiring_shows_no_fault_and_the_ground_is_at_the_base():
    from pinsmc.viz.commands import GROUND, HUD, TRACE

    robot = pinsmc.load_robot("two_link")
    controller = pinsmc.controllers.make("computed_torque", robot, kp=100.0, kd=20.0)
    reference = Sinusoid([0.5, 0.5], 2.0, offset=[0.3, 0.2])
    healthy = pinsmc.simulate(pinsmc.Plant(robot, [pinsmc.Wiring([1.0, 1.0])]), controller, reference,
                              duration=1.0, dt=1e-3)
    reversed_ = pinsmc.simulate(pinsmc.Plant(robot, [pinsmc.Wiring({"elbow": -1.0}, start=0.5)]), controller,
                                reference, duration=1.0, dt=1e-3)
    for result, faults in ((healthy, 0), (reversed_, 1)):
        commands = viz.scene_commands(result, fps=10)
        hud = next(c for c in commands if c["type"] == "set_object" and c["path"] == HUD)
        names = [node["name"] for node in hud["object"]["object"]["children"]]
        assert len([n for n in names if n.startswith("fault_") and n.count("_") == 1]) == faults, names
        trace = next(c for c in commands if c["type"] == "set_object" and c["path"] == TRACE)
        segments = [n for n in trace["object"]["object"]["children"] if n["name"].startswith("segment_")]
        assert len(segments) == 1 + faults  # a red segment only after a real fault
        # meshcat's own grid is hidden; ours lies in the plane z = 0 of the robot's base, in world coordinates
        assert {"type": "set_property", "path": "/Grid", "property": "visible", "value": False} in commands
        ground = next(c for c in commands if c["type"] == "set_object" and c["path"] == GROUND)
        points = np.frombuffer(ground["object"]["geometries"][0]["data"]["attributes"]["position"]["array"].data,
                               dtype=np.float32).reshape(-1, 3)
        assert ground["object"]["object"]["type"] == "LineSegments" and len(points) >= 8
        np.testing.assert_array_equal(points[:, 2], 0.0)
