"""Publication figures (pinsmc.plotting): the right joint in every panel, real vector files, diverged runs clipped."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest

import pinsmc
from pinsmc.errors import InvalidParameterError
from pinsmc.plotting import plot_comparison, plot_signal, plot_tracking, save_figure
from pinsmc.plotting.style import pyplot
from pinsmc.references import Sinusoid

# A continuous joint FIRST (nq = 2, nv = 1), then a revolute one: q = (cos a, sin a, b), v = (a', b').
CONTINUOUS_FIRST = """<robot name="wrist_first">
  <link name="base"/>
  <joint name="spin" type="continuous"><parent link="base"/><child link="disc"/><axis xyz="0 0 1"/>
    <limit effort="50" velocity="10"/></joint>
  <link name="disc"><inertial><origin xyz="0.1 0 0"/><mass value="1.0"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="lift" type="revolute"><parent link="disc"/><child link="arm"/><origin xyz="0.2 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="50" velocity="10"/></joint>
  <link name="arm"><inertial><origin xyz="0.15 0 0"/><mass value="0.5"/>
    <inertia ixx="0.001" iyy="0.005" izz="0.005" ixy="0" ixz="0" iyz="0"/></inertial></link>
</robot>"""


def _lines_with_label(ax, label):
    return [line for line in ax.get_lines() if line.get_label() == label]


@pytest.fixture(scope="module")
def continuous_first_result():
    robot = pinsmc.load_robot(CONTINUOUS_FIRST)
    # The spin angle sweeps 1.5 .. 4.5 rad, through +-pi (where atan2 would jump by 2 pi); lift stays near -0.4.
    reference = Sinusoid([1.5, 0.2], [2.0, 3.0], offset=[3.0, -0.4])  # [rad], [rad/s], [rad]
    controller = pinsmc.controllers.make("computed_torque", robot, kp=200.0, kd=30.0)
    result = pinsmc.simulate(pinsmc.Plant(robot), controller, reference, duration=1.5, dt=1e-3)
    assert result.success and robot.nq == 3 and robot.nv == 2
    return result


@pytest.fixture(scope="module")
def completed_and_diverged():
    robot = pinsmc.load_robot("two_link")
    reference = Sinusoid([1.0, -1.0], [0.4, 0.4])  # [rad], [rad/s]
    plant = pinsmc.Plant(robot, [pinsmc.Saturation(), pinsmc.LossOfEffectiveness([0.7, 0.7], start=1.0)])
    kwargs = {"duration": 2.0, "dt": 1e-3, "q0": reference.sample(0.0).position + [0.2, -0.2]}
    good = pinsmc.simulate(plant, pinsmc.controllers.make("computed_torque", robot, kp=100.0, kd=20.0),
                           reference, **kwargs)
    # Gains far past the sampled-data stability limit, no saturation: the state blows up within a few samples.
    unsaturated = pinsmc.Plant(robot, [pinsmc.LossOfEffectiveness([0.7, 0.7], start=1.0)])
    bad = pinsmc.simulate(unsaturated, pinsmc.controllers.make("computed_torque", robot, kp=1e7, kd=1e4), reference,
                          **kwargs)
    assert good.success and not bad.success and np.abs(bad.tau_cmd).max() > 1e5
    return good, bad


def test_a_continuous_joint_that_is_not_last_plots_the_right_joint(continuous_first_result):
    result = continuous_first_result
    q = result.q
    model = result.load_robot().pin_model
    # Known answer: the spin angle is the angle of its (cos, sin) pair, unwrapped; lift is q[:, 2] itself.
    spin = np.unwrap(np.arctan2(q[:, 1], q[:, 0]))
    lift = q[:, 2]
    # The same through Pinocchio: the tangent from the neutral configuration is (spin mod 2 pi, lift).
    tangent = np.array([pin.difference(model, pin.neutral(model), qi) for qi in q])
    np.testing.assert_allclose(np.angle(np.exp(1j * spin)), tangent[:, 0], atol=1e-9)
    np.testing.assert_allclose(lift, tangent[:, 1], atol=1e-12)
    assert spin.max() > np.pi + 0.5  # the run really wraps through +-pi

    figure = plot_comparison({"ct": result}, "position")
    top, bottom = figure.axes[:2]
    np.testing.assert_allclose(_lines_with_label(top, "ct")[0].get_ydata(), spin, atol=1e-9)
    np.testing.assert_allclose(_lines_with_label(bottom, "ct")[0].get_ydata(), lift, atol=1e-12)
    reference = _lines_with_label(top, "reference")[0].get_ydata()
    np.testing.assert_allclose(reference, 3.0 + 1.5 * np.sin(2.0 * result.t), atol=1e-9)
    assert "$q_{1}$ [rad]" == top.get_ylabel() and "$q_{2}$ [rad]" == bottom.get_ylabel()

    tracking = plot_tracking(result)
    angles = tracking.axes[0]
    np.testing.assert_allclose(_lines_with_label(angles, "spin")[0].get_ydata(), spin, atol=1e-9)
    np.testing.assert_allclose(_lines_with_label(angles, "lift")[0].get_ydata(), lift, atol=1e-12)
    pyplot().close("all")


def test_save_figure_writes_the_format_of_the_suffix(continuous_first_result, tmp_path):
    from PIL import Image

    figure = plot_tracking(continuous_first_result)
    save_figure(figure, tmp_path / "tracking.pdf")
    save_figure(figure, tmp_path / "tracking.svg")
    save_figure(figure, tmp_path / "tracking.png")
    pdf = (tmp_path / "tracking.pdf").read_bytes()
    assert pdf.startswith(b"%PDF-") and pdf.rstrip().endswith(b"%%EOF")
    # One page object in the PDF's object tree, with a page size (matplotlib writes it uncompressed).
    assert len(re.findall(rb"/Type\s*/Page\b", pdf)) == 1
    assert re.search(rb"/MediaBox\s*\[\s*0\s+0\s+[\d.]+\s+[\d.]+\s*\]", pdf)
    assert re.search(rb"/Type\s*/Pages\b.*?/Count\s+1\b", pdf, re.S)
    svg = ET.parse(tmp_path / "tracking.svg").getroot()
    assert svg.tag.endswith("svg") and svg.findall(".//{http://www.w3.org/2000/svg}path")
    with Image.open(tmp_path / "tracking.png") as image:
        assert image.format == "PNG" and min(image.info["dpi"]) >= 199.5 and image.size[0] >= 1500
    with pytest.raises(InvalidParameterError, match="tracking.jpeg"):
        save_figure(figure, tmp_path / "tracking.jpeg")
    pyplot().close("all")


@pytest.mark.parametrize("quantity", ["position", "error", "torque"])
def test_a_diverged_run_does_not_change_the_axes_of_the_others(completed_and_diverged, quantity):
    good, bad = completed_and_diverged
    alone = plot_comparison({"good": good}, quantity)
    both = plot_comparison({"good": good, "bad": bad}, quantity)
    assert len(alone.axes) == len(both.axes) >= 2
    for a, b in zip(alone.axes, both.axes, strict=True):
        np.testing.assert_allclose(a.get_ylim(), b.get_ylim(), rtol=1e-12)
        np.testing.assert_allclose(a.get_xlim(), b.get_xlim(), rtol=1e-12)
    for ax in both.axes[:2] if quantity != "error" else both.axes[::2]:
        low, high = ax.get_ylim()
        diverged = [line for line in ax.get_lines() if line.get_label().startswith("bad")]
        assert diverged and all(low <= y <= high for line in diverged for y in line.get_ydata())
        crosses = [line for line in ax.get_lines() if line.get_marker() == "X"]
        assert len(crosses) == 1 and crosses[0].get_xdata()[0] == pytest.approx(bad.diverged_at)
    pyplot().close("all")


def test_torque_figures_draw_the_limits_and_the_applied_torque(completed_and_diverged):
    good, _ = completed_and_diverged
    figure = plot_comparison({"good": good}, "torque")
    ax = figure.axes[0]
    horizontal = [line for line in ax.get_lines() if len(line.get_ydata()) == 2 and len(set(line.get_ydata())) == 1]
    assert sorted(line.get_ydata()[0] for line in horizontal) == [-50.0, 50.0]
    assert "saturation limit" in {line.get_label() for line in horizontal}
    np.testing.assert_allclose(_lines_with_label(ax, "good: applied")[0].get_ydata(), good.tau_applied[:, 0])
    commanded = _lines_with_label(ax, "good: commanded")
    assert commanded and np.abs(commanded[0].get_ydata()).max() > 50.0  # the command exceeds the limit
    assert ax.get_ylabel() == r"$\tau_{1}$ [N m]"
    legend = figure.legends[0]  # one legend, outside the panels
    assert not ax.get_legend()
    figure.canvas.draw()
    box, panel = legend.get_window_extent(), ax.get_window_extent()
    assert box.x0 >= panel.x1
    pyplot().close("all")


def test_the_error_figure_has_a_steady_state_zoom(completed_and_diverged):
    good, bad = completed_and_diverged
    figure = plot_comparison({"good": good, "bad": bad}, "error", steady_state=(1.5, 2.0))
    full, zoom = figure.axes[0], figure.axes[1]
    assert zoom.get_xlim() == (1.5, 2.0)
    in_window = np.abs(good.error[good.window(1.5, 2.0), 0]).max()
    assert max(abs(v) for v in zoom.get_ylim()) < 1.2 * in_window < max(abs(v) for v in full.get_ylim())
    pyplot().close("all")


def test_fault_onsets_are_named_in_words_and_a_healthy_wiring_is_no_fault(completed_and_diverged):
    good, _ = completed_and_diverged
    labels = [line.get_label() for line in plot_tracking(good).axes[1].get_lines()]
    assert "loss of effectiveness from 1 s" in labels
    robot = pinsmc.load_robot("two_link")
    healthy = pinsmc.Plant(robot, [pinsmc.Wiring([1.0, 1.0]), pinsmc.Wiring({"elbow": 1.0}, start=0.5)])
    reversed_ = pinsmc.Plant(robot, [pinsmc.Wiring({"elbow": -1.0}, start=0.5)])
    controller = pinsmc.controllers.make("computed_torque", robot, kp=100.0, kd=20.0)
    reference = Sinusoid([1.0, -1.0], [0.4, 0.4])  # [rad], [rad/s]
    assert pinsmc.simulate(healthy, controller, reference, duration=0.6, dt=1e-3).fault_onsets() == ()
    onsets = pinsmc.simulate(reversed_, controller, reference, duration=0.6, dt=1e-3).fault_onsets()
    assert [(o.kind, o.name, o.start) for o in onsets] == [("Wiring", "reversed wiring", 0.5)]
    pyplot().close("all")


def test_direction_estimates_get_one_panel_per_joint(completed_and_diverged):
    good, _ = completed_and_diverged
    n = good.t.size
    estimate = np.ones((n, 2))
    estimate[n // 2:, 1] = -1.0
    result = pinsmc.SimulationResult(**{**vars(good), "signals": {"direction": estimate}})
    figure = plot_signal({"run": result}, "direction")
    assert len(figure.axes) == 2
    for j, ax in enumerate(figure.axes):
        np.testing.assert_array_equal(_lines_with_label(ax, "run")[0].get_ydata(), estimate[:, j])
        assert ax.get_ylabel() == rf"direction estimate $\hat d_{{{j + 1}}}$"
    pyplot().close("all")


def test_the_zoom_is_scaled_to_the_best_runs(completed_and_diverged):
    good, _ = completed_and_diverged
    robot = pinsmc.load_robot("two_link")
    plant = pinsmc.Plant(robot, [pinsmc.Saturation()])
    loose = pinsmc.simulate(plant, pinsmc.controllers.make("computed_torque", robot, kp=1e-3, kd=1e-3),
                            Sinusoid([1.0, -1.0], [0.4, 0.4]), duration=2.0, dt=1e-3, q0=good.q[0] + 0.5)
    window = (1.5, 2.0)
    peak = {name: np.abs(r.error[r.window(*window), 0]).max() for name, r in (("good", good), ("loose", loose))}
    assert loose.success and peak["loose"] > 20 * peak["good"]
    zoom = plot_comparison({"good": good, "loose": loose}, "error", steady_state=window).axes[1]
    low, high = zoom.get_ylim()
    assert max(abs(low), abs(high)) < 1.2 * peak["good"]
    loose_line = [line for line in zoom.get_lines() if line.get_color() == "C1"][0]
    assert np.all((loose_line.get_ydata() >= low) & (loose_line.get_ydata() <= high))  # drawn, clipped
    pyplot().close("all")


def test_a_command_far_beyond_the_limits_is_clipped_to_the_applied_torque_axes():
    robot = pinsmc.load_robot("two_link")
    plant = pinsmc.Plant(robot, [pinsmc.Saturation()])
    # Gains far too high for the period, but saturated: the command swings by 1e5 N m, the applied torque by 50.
    bang = pinsmc.simulate(plant, pinsmc.controllers.make("computed_torque", robot, kp=1e7, kd=1e4),
                           Sinusoid([1.0, -1.0], [0.4, 0.4]), duration=0.5, dt=1e-3, q0=[0.2, -0.2])
    assert bang.success and np.abs(bang.tau_cmd).max() > 1e4
    ax = plot_comparison({"bang": bang}, "torque").axes[0]
    low, high = ax.get_ylim()
    assert -60.0 < low < -50.0 and 50.0 < high < 60.0  # set by the applied torque and the limits
    clipped = _lines_with_label(ax, "bang: commanded (clipped to the axes)")[0].get_ydata()
    assert clipped.max() <= high and clipped.min() >= low
    pyplot().close("all")


def test_plot_tracking_clips_a_far_command_too():
    robot = pinsmc.load_robot("two_link")
    plant = pinsmc.Plant(robot, [pinsmc.Saturation()])
    bang = pinsmc.simulate(plant, pinsmc.controllers.make("computed_torque", robot, kp=1e7, kd=1e4),
                           Sinusoid([1.0, -1.0], [0.4, 0.4]), duration=0.5, dt=1e-3, q0=[0.2, -0.2])
    torque = plot_tracking(bang).axes[2]
    low, high = torque.get_ylim()
    assert -60.0 < low < -50.0 and 50.0 < high < 60.0
    applied = _lines_with_label(torque, "shoulder")[0].get_ydata()
    np.testing.assert_allclose(applied, bang.tau_applied[:, 0])  # the applied torque is drawn unclipped
    assert _lines_with_label(torque, "shoulder (commanded, clipped to the axes)")
    pyplot().close("all")


def test_save_figure_simplifies_lines_at_one_pixel_and_keeps_the_picture(tmp_path, monkeypatch):
    """A chattering signal (20 000 samples, +-1 alternation on a sinusoid) written by save_figure: the renderer
    receives its path with simplify_threshold = 1 px (matplotlib's own savefig: 1/9), and the pixels match
    matplotlib's default drawing but for a few."""
    import io

    from matplotlib.backends.backend_agg import RendererAgg
    from PIL import Image

    from pinsmc.plotting.style import SIMPLIFY_THRESHOLD

    plt = pyplot()
    t = np.linspace(0.0, 10.0, 20_001)
    seen = []
    draw_path = RendererAgg.draw_path

    def recording(self, gc, path, transform, rgbFace=None):  # noqa: N803 (matplotlib's name)
        if len(path.vertices) > 10_000:  # the chattering line, not ticks or frames
            seen.append(path.simplify_threshold)
        return draw_path(self, gc, path, transform, rgbFace)

    monkeypatch.setattr(RendererAgg, "draw_path", recording)

    def picture(write):
        fig, ax = plt.subplots(figsize=(8, 3))
        ax.plot(t, 10.0 * np.sin(t) + np.where(np.arange(t.size) % 2, 1.0, -1.0), linewidth=1.0)
        buffer = io.BytesIO()
        write(fig, buffer)
        plt.close(fig)
        buffer.seek(0)
        return np.asarray(Image.open(buffer).convert("L"), dtype=int)

    def ours(fig, buffer):
        save_figure(fig, tmp_path / "ours.png")
        buffer.write((tmp_path / "ours.png").read_bytes())

    simplified = picture(ours)  # no layout engine: cropped to the drawn extent, like the default below
    assert seen == [SIMPLIFY_THRESHOLD] and SIMPLIFY_THRESHOLD == 1.0
    seen.clear()
    default = picture(lambda fig, buffer: fig.savefig(buffer, format="png", dpi=200, bbox_inches="tight"))
    assert seen == [pytest.approx(1.0 / 9.0)]  # matplotlib's own, outside save_figure
    assert simplified.shape == default.shape
    difference = np.abs(simplified - default)
    assert (difference > 128).mean() < 0.001 and (difference > 32).mean() < 0.01  # measured 0.03 %, 0.29 %


def test_png_is_a_256_colour_palette_close_to_the_drawing(tmp_path, continuous_first_result):
    """save_figure's PNG: palette mode at 200 dpi, within a quarter of the intensity range of matplotlib's RGBA
    drawing everywhere and within 16 of 255 on all but 0.1 % of the pixels (measured: 15 at most)."""
    import io

    import matplotlib
    from PIL import Image

    plt = pyplot()
    figure = plot_tracking(continuous_first_result)
    save_figure(figure, tmp_path / "tracking.png")
    buffer = io.BytesIO()
    with matplotlib.rc_context({"path.simplify_threshold": 1.0}):  # the same drawing: only the palette differs
        figure.savefig(buffer, format="png", dpi=200)
    size = tuple(round(200 * inches) for inches in figure.get_size_inches())
    plt.close(figure)
    with Image.open(tmp_path / "tracking.png") as image:
        assert image.mode == "P" and image.info["dpi"] == pytest.approx((200, 200), abs=0.01)
        assert image.size == size  # constrained layout: written as laid out, not cropped
        ours = np.asarray(image.convert("RGB"), dtype=int)
    buffer.seek(0)
    drawing = np.asarray(Image.open(buffer).convert("RGB"), dtype=int)
    error = np.abs(ours - drawing).max(axis=2)
    assert error.max() <= 64 and (error > 16).mean() < 0.001


def test_a_figure_without_constrained_layout_is_cropped_to_what_it_draws(tmp_path):
    """A user's figure whose text reaches past the canvas is written whole (bbox_inches="tight")."""
    from PIL import Image

    plt = pyplot()
    figure, ax = plt.subplots(figsize=(4, 3))
    ax.text(1.4, 0.5, "a label right of the canvas", transform=ax.transAxes)
    save_figure(figure, tmp_path / "wide.png")
    plt.close(figure)
    with Image.open(tmp_path / "wide.png") as image:
        assert image.size[0] > 4 * 200 * 1.05
