"""Metrics against hand-computed answers on a synthetic result."""

from __future__ import annotations

import numpy as np
import pytest

from pinsmc import metrics
from pinsmc.errors import InvalidParameterError
from pinsmc.simulation.result import SimulationResult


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


def test_summary_is_json_friendly():
    summary = metrics.summary(synthetic())
    assert set(summary) == {"rms_error", "max_error", "torque_total_variation", "time_in_saturation",
                            "control_energy"}
    assert all(isinstance(v, list) and len(v) == 2 for v in summary.values())
