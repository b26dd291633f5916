"""Figures a reviewer can read: a chattering band never hides the other runs, a run equal to another stays
visible, a zoom shows the switching sample by sample, compact legends, named and unit-labelled bound
coefficients, and a steady-state zoom that holds no fault."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

import pinsmc
from pinsmc.plotting import plot_comparison, plot_signal, plot_tracking
from pinsmc.plotting.style import pyplot
from pinsmc.references import Sinusoid


@pytest.fixture(scope="module")
def smooth():
    """Computed torque on the two-link arm, 2 s at 1 ms, a 30 % loss of effectiveness from 1 s."""
    robot = pinsmc.load_robot("two_link")
    reference = Sinusoid([1.0, -1.0], [0.4, 0.4])  # [rad], [rad/s]
    plant = pinsmc.Plant(robot, [pinsmc.Saturation(), pinsmc.LossOfEffectiveness([0.7, 0.7], start=1.0)])
    result = pinsmc.simulate(plant, pinsmc.controllers.make("computed_torque", robot, kp=100.0, kd=20.0), reference,
                             duration=2.0, dt=1e-3, q0=reference.sample(0.0).position + [0.2, -0.2])
    assert result.success
    return result


def chattering(result, amplitude=8.0):
    """The same run with its torque alternating by +-``amplitude`` [N m] sample to sample (a sampled SMC)."""
    sign = np.where(np.arange(result.t.size) % 2, 1.0, -1.0)[:, None]
    tau = result.tau_applied + amplitude * sign
    return replace(result, tau_applied=tau, tau_cmd=tau)


def lines(ax, label):
    return [line for line in ax.get_lines() if line.get_label() == label]


def legend_texts(figure):
    return [text.get_text().replace("\n", " ") for text in figure.legends[0].get_texts()]


def test_a_chattering_band_lies_thin_and_translucent_under_the_smooth_runs(smooth):
    figure = plot_comparison({"smc": chattering(smooth), "ct": smooth}, "torque")
    ax = figure.axes[0]
    band, line = lines(ax, "smc: applied")[0], lines(ax, "ct: applied")[0]
    assert band.get_alpha() is not None and band.get_alpha() <= 0.5
    assert band.get_linewidth() < line.get_linewidth() and band.get_zorder() < line.get_zorder()
    pyplot().close("all")


def test_a_torque_figure_zooms_on_the_switching(smooth):
    figure = plot_comparison({"smc": chattering(smooth), "ct": smooth}, "torque")
    assert len(figure.axes) == 4  # two joints, each with its zoom
    zoom = figure.axes[1]
    low, high = zoom.get_xlim()
    assert zoom.get_title(loc="left").startswith("switching, ")
    assert high - low == pytest.approx(60 * 1e-3) and 1.5 <= low < high <= 2.0  # 60 periods, after the fault
    dots = lines(zoom, "_smc")[0]
    assert dots.get_marker() == "." and len(dots.get_xdata()) >= 59  # every sample shown
    assert len(plot_comparison({"ct": smooth}, "torque").axes) == 2  # nothing switches: no zoom
    pyplot().close("all")


@pytest.mark.parametrize("quantity", ["torque", "error"])
def test_a_run_equal_to_another_is_dashed_on_top_and_says_so(smooth, quantity):
    figure = plot_comparison({"asmc_banded": smooth, "direction_asmc": replace(smooth)}, quantity)
    ax = figure.axes[0]
    label = "direction_asmc (= asmc_banded)" + (": applied" if quantity == "torque" else "")
    copy, original = lines(ax, label)[0], lines(ax, label.replace("direction_asmc (= asmc_banded)", "asmc_banded"))[0]
    assert copy.get_linestyle() not in ("-", "solid") and copy.get_zorder() > original.get_zorder()
    assert "direction_asmc (= asmc_banded)" in legend_texts(figure)
    pyplot().close("all")


def test_legends_are_compact(smooth):
    labels = ["smc", "asmc", "asmc_banded", "nussbaum_asmc", "monitoring_smc", "direction_asmc"]
    runs = {label: replace(smooth, tau_applied=smooth.tau_applied * (1 + 0.01 * k),
                           tau_cmd=smooth.tau_cmd * (1 + 0.02 * k)) for k, label in enumerate(labels)}
    figure = plot_comparison(runs, "torque")
    figure.canvas.draw()
    legend = figure.legends[0]
    assert legend.get_window_extent().width < 0.25 * figure.bbox.width
    texts = legend_texts(figure)
    assert texts[-2:] == ["applied", "commanded (clipped to the axes when far beyond)"]  # a style: one entry
    assert all(label in texts for label in labels) and len(texts) <= len(labels) + 4
    pyplot().close("all")


def test_the_tracking_legend_names_each_joint_once():
    robot = pinsmc.load_robot("two_link")
    plant = pinsmc.Plant(robot, [pinsmc.Saturation()])
    bang = pinsmc.simulate(plant, pinsmc.controllers.make("computed_torque", robot, kp=1e7, kd=1e4),
                           Sinusoid([1.0, -1.0], [0.4, 0.4]), duration=0.5, dt=1e-3, q0=[0.2, -0.2])
    texts = legend_texts(plot_tracking(bang))
    assert texts.count("shoulder") == texts.count("elbow") == 1
    assert [t for t in texts if "commanded" in t] == ["commanded (clipped to the axes when far beyond)"]
    pyplot().close("all")


@pytest.mark.parametrize(("form", "units"), [("paper", ["[N m]", "[N m/rad]", "[N m s$^2$/rad$^2$]"]),
                                             ("designed", ["[1]", "[s/rad]", "[s$^2$/rad$^2$]"])])
def test_the_bound_coefficients_are_named_with_their_units(smooth, form, units):
    estimates = np.linspace([0.1, 0.2, 0.3], [1.0, 2.0, 3.0], smooth.t.size)
    metadata = {**smooth.metadata, "controller": "antsmc", "controller_parameters": {"form": form}}
    result = replace(smooth, signals={"b_hat": estimates}, metadata=metadata)
    figure = plot_signal({"antsmc": result}, "b_hat")
    assert len(figure.axes) == 3
    for k, (ax, unit) in enumerate(zip(figure.axes, units, strict=True)):
        assert ax.get_ylabel() == rf"$\hat b_{k}$ {unit}"
        np.testing.assert_array_equal(lines(ax, "antsmc")[0].get_ydata(), estimates[:, k])
    assert not any(t.endswith(("[1]", "[2]", "[3]")) for t in legend_texts(figure))
    pyplot().close("all")


def test_the_steady_state_zoom_holds_no_fault(smooth):
    zoom = plot_comparison({"ct": smooth}, "error").axes[1]  # the loss of effectiveness starts at 1 s
    low, high = zoom.get_xlim()
    assert 1.0 < low < high == 2.0 and zoom.get_title(loc="left") == f"steady state, {low:.4g}-2 s"
    given = plot_comparison({"ct": smooth}, "error", steady_state=(0.5, 2.0)).axes[1]
    assert given.get_title(loc="left") == "zoom, 0.5-2 s (fault at 1 s)"  # asked for: no longer "steady"
    pyplot().close("all")


def test_the_panda_tracking_legend_has_an_entry_per_joint_and_one_for_the_limits():
    panda = pinsmc.load_robot("panda", lock_joints=["panda_finger_joint1", "panda_finger_joint2"])
    reference = Sinusoid(amplitude=0.2, frequency=1.5, offset=panda.reference_configurations["default"])
    result = pinsmc.simulate(pinsmc.Plant(panda, [pinsmc.Saturation()]),
                             pinsmc.controllers.make("computed_torque", panda, kp=100.0, kd=20.0), reference,
                             duration=0.1, dt=1e-3)
    texts = legend_texts(plot_tracking(result))
    assert texts == [*panda.joint_names, "saturation limits (in the joint's colour)"]  # 14 entries before
    pyplot().close("all")
