"""A diverging simulation returns status "diverged" with the time and the last finite state."""

from __future__ import annotations

import numpy as np
import pytest

import pinsmc
from conftest import load
from pinsmc import metrics
from pinsmc.errors import SimulationDivergedError
from pinsmc.references import Sinusoid


@pytest.fixture(scope="module")
def diverged():
    robot = load("two_link")
    # A stiff PD sampled far too slowly: the discrete loop is unstable and the state grows geometrically.
    ctrl = pinsmc.controllers.make("computed_torque", robot, kp=1e5, kd=1e3)
    reference = Sinusoid(amplitude=0.5, frequency=1.0, size=2)
    return pinsmc.simulate(pinsmc.Plant(robot), ctrl, reference, duration=5.0, dt=1e-3, period=2e-2,
                           q0=[0.1, 0.0])


def test_status_time_and_last_finite_state(diverged):
    assert diverged.status == "diverged" and not diverged.success
    assert diverged.diverged_at is not None and 0.0 < diverged.diverged_at < 5.0
    assert "diverged" in diverged.message and f"{diverged.diverged_at:.6g}" in diverged.message
    q_last, v_last = diverged.last_finite_state
    np.testing.assert_array_equal(q_last, diverged.q[-1])
    np.testing.assert_array_equal(v_last, diverged.v[-1])
    assert diverged.t[-1] < diverged.diverged_at


def test_no_nan_is_handed_on(diverged):
    for name in ("t", "q", "v", "q_ref", "error", "tau_cmd", "tau_applied", "tau_joint"):
        assert np.all(np.isfinite(getattr(diverged, name))), name


def test_metrics_refuse_a_window_past_the_blow_up(diverged):
    with pytest.raises(SimulationDivergedError, match="allow_diverged=True"):
        metrics.rms_error(diverged, 0.0, 5.0)
    assert np.all(np.isfinite(metrics.rms_error(diverged, 0.0, 5.0, allow_diverged=True)))
    with pytest.raises(SimulationDivergedError):
        diverged.raise_if_diverged()


def test_diverged_result_round_trips(diverged, tmp_path):
    loaded = pinsmc.SimulationResult.load(diverged.save(tmp_path / "d.npz"))
    assert loaded.status == "diverged" and loaded.diverged_at == diverged.diverged_at
    np.testing.assert_array_equal(loaded.last_finite_state[0], diverged.last_finite_state[0])
