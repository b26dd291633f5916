"""Metrics against hand-computed answers on a synthetic result."""

from __future__ import annotations

import numpy as np
import pytest

from pinsmc import metrics
from pinsmc.errors import InvalidParameterError
from pinsmc.simulation.result import ControlRate, SimulationResult
from pinsmc.studies.paper000 import paper000_case


def synthetic(status="completed"):
    t = np.arange(0, 1.0001, 0.1)  # 11 samples, 0.1 s apart
    n = t.size
    error = np.stack([np.exp(-5 * t), 0.2 * np.ones(n)], axis=1)
    tau = np.stack([np.where(np.arange(n) % 2 == 0, 1.0, -1.0), np.linspace(0, 10, n)], axis=1)
    zeros = np.zeros((n, 2))
    return SimulationResult(status=status, message=status, t=t, q=error, v=zeros, q_ref=zeros, v_ref=zeros,
                            a_ref=zeros, error=error, error_dot=zeros, tau_cmd=tau, tau_applied=tau,
                            tau_joint=tau, metadata={"saturation_limit": [1.0, 8.0]})


def test_rms_and_max_error_over_a_window():
    r = synthetic()
    window = (r.t >= 0.5 - 1e-12) & (r.t <= 1.0)
    np.testing.assert_allclose(metrics.rms_error(r, 0.5 - 1e-12, 1.0),
                               [np.sqrt(np.mean(np.exp(-10 * r.t[window]))), 0.2])
    np.testing.assert_allclose(metrics.max_error(r, 0.0, 1.0), [1.0, 0.2])


def test_settling_time():
    r = synthetic()
    # exp(-5t) < 0.05 from t > 0.599: first sample inside the band is 0.6; joint 2 never settles at 0.1.
    np.testing.assert_allclose(metrics.settling_time(r, 0.05), [0.6, np.inf])
    np.testing.assert_allclose(metrics.settling_time(r, 0.5), [0.2, 0.0])


def test_total_variation_saturation_time_and_energy():
    r = synthetic()
    np.testing.assert_allclose(metrics.torque_total_variation(r), [20.0, 10.0])
    np.testing.assert_allclose(metrics.torque_total_variation(r, 0.0, 0.25), [4.0, 2.0])
    # |tau| >= limit: joint 1 always (11 samples), joint 2 at 8, 9, 10 N m (3 samples); 0.1 s each.
    np.testing.assert_allclose(metrics.time_in_saturation(r), [1.1, 0.3])
    np.testing.assert_allclose(metrics.control_energy(r), [1.1, 0.1 * np.sum(np.linspace(0, 10, 11) ** 2)])
    with pytest.raises(InvalidParameterError, match="signal: expected 'tau_cmd' or 'tau_applied'"):
        metrics.torque_total_variation(r, signal="tau")


def test_empty_window_is_an_error():
    with pytest.raises(InvalidParameterError, match=r"window \[5.0, 6.0\] s: no logged sample inside"):
        metrics.rms_error(synthetic(), 5.0, 6.0)


def test_summary_is_json_friendly_and_names_the_torque_grid():
    summary = metrics.summary(synthetic())
    assert summary.pop("torque_grid") == "log"  # built from arrays alone: measured on the log's own grid
    assert set(summary) == {"rms_error", "max_error", "torque_total_variation", "torque_high_frequency_share",
                            "torque_high_frequency_rms",
                            "time_in_saturation", "control_energy"}
    assert all(isinstance(v, list) and len(v) == 2 for v in summary.values())
    assert summary["torque_high_frequency_share"] == [0.0, 0.0]  # 0.1 s samples: nothing above 5 Hz exists
    short = metrics.summary(synthetic(), 0.0, 0.25)  # 3 samples: no spectrum to speak of
    assert short["torque_high_frequency_share"] == [None, None]


def tones(amplitudes, frequencies, rate=1000.0, duration=2.0, period_of_log=1):
    """Cosines [N m] (whole periods: orthogonal to the detrended line) on a gravity-like ramp, at ``rate`` [Hz]."""
    t = np.arange(round(duration * rate)) / rate
    tau = 5.0 + 3.0 * t + sum(a * np.cos(2 * np.pi * f * t) for a, f in zip(amplitudes, frequencies, strict=True))
    tau = np.stack([tau, np.zeros_like(t)], axis=1)
    zeros = np.zeros_like(tau)
    every = slice(None, None, period_of_log)
    return SimulationResult(status="completed", message="", t=t[every], q=zeros[every], v=zeros[every],
                            q_ref=zeros[every], v_ref=zeros[every], a_ref=zeros[every], error=zeros[every],
                            error_dot=zeros[every], tau_cmd=tau[every], tau_applied=tau[every],
                            tau_joint=tau[every], control_rate=ControlRate(1.0 / rate, tau, tau))


def test_high_frequency_share_of_two_tones():
    """1 Hz at amplitude 1 and 100 Hz at 0.5: the 100 Hz tone carries 0.25 / 1.25 = 20 % of the power."""
    r = tones([1.0, 0.5], [1.0, 100.0])
    share = metrics.torque_high_frequency_share(r)
    assert share[0] == pytest.approx(0.2, abs=1e-3) and share[1] == 0.0  # a zero torque has no power at all
    assert metrics.torque_high_frequency_share(r, cutoff=200.0)[0] == pytest.approx(0.0, abs=1e-6)
    # The Hann window spreads a tone over +-1 bin (0.5 Hz here): a cut-off 3 bins below 1 Hz keeps all of it.
    assert metrics.torque_high_frequency_share(r, cutoff=0.25)[0] == pytest.approx(1.0, abs=1e-6)
    smooth = tones([1.0], [2.0])  # the ramp and the offset carry no power: detrended
    assert metrics.torque_high_frequency_share(smooth)[0] == pytest.approx(0.0, abs=1e-6)
    with pytest.raises(InvalidParameterError, match="cutoff: expected a positive frequency"):
        metrics.torque_high_frequency_share(r, cutoff=0.0)


def test_high_frequency_rms_of_two_tones_is_the_fast_tone_amplitude_over_root_2():
    """1 Hz at amplitude 1 and 100 Hz at 0.5: above 10 Hz, an RMS of 0.5 / sqrt(2) [N m]; nothing above 200 Hz."""
    r = tones([1.0, 0.5], [1.0, 100.0])
    rms = metrics.torque_high_frequency_rms(r)
    assert rms[0] == pytest.approx(0.5 / np.sqrt(2.0), rel=1e-3) and rms[1] == 0.0
    assert metrics.torque_high_frequency_rms(r, cutoff=200.0)[0] == pytest.approx(0.0, abs=1e-6)
    doubled = tones([2.0, 1.0], [1.0, 100.0])  # twice the chattering: twice the measure (the share stays)
    assert metrics.torque_high_frequency_rms(doubled)[0] == pytest.approx(2.0 * rms[0], rel=1e-9)


def test_control_rate_torque_is_used_whatever_the_log_keeps():
    full, decimated = tones([1.0, 0.5], [1.0, 100.0]), tones([1.0, 0.5], [1.0, 100.0], period_of_log=10)
    assert metrics.torque_grid(decimated) == "control"
    for metric in (metrics.torque_total_variation, metrics.torque_high_frequency_share,
                   metrics.torque_high_frequency_rms):
        np.testing.assert_array_equal(metric(decimated, 0.2, 1.7), metric(full, 0.2, 1.7))
    # The 100 Hz tone sampled every 10 ms is a constant: from the log alone it vanishes.
    decimated.control_rate = None
    assert metrics.torque_high_frequency_share(decimated)[0] < 0.01


@pytest.mark.parametrize("label", ["ntsmc2", "antsmc"])
def test_paper000_chattering_measures_do_not_depend_on_the_log_rate(label):
    """Logged every sample and every 10th: the same TV and spectral share, from the control-rate torque."""
    every_sample = paper000_case(label).run(duration=1.5)
    every_tenth = paper000_case(label).run(duration=1.5, log_every=10)
    for window in ((0.0, 1.5), (0.1234, 0.987)):
        full, decimated = metrics.summary(every_sample, *window), metrics.summary(every_tenth, *window)
        assert full["torque_grid"] == decimated["torque_grid"] == "control"
        for name in ("torque_total_variation", "torque_high_frequency_share", "torque_high_frequency_rms"):
            np.testing.assert_allclose(decimated[name], full[name], rtol=1e-9)
    # measured over 0-1.5 s: TV (134391, 213329) N m NTSMC2, (7834, 12805) ANTSMC; from every 10th logged
    # sample alone (3144, 3398) and (398, 532): what this test guards against.
    every_tenth.control_rate = None
    assert np.all(metrics.torque_total_variation(every_tenth, 0.0, 1.5)
                  < 0.2 * metrics.torque_total_variation(every_sample, 0.0, 1.5))
