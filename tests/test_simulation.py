"""The simulator: sampled vs continuous modes, zero-order hold, repeatability, logs and files."""

from __future__ import annotations

import numpy as np
import pytest

import pinsmc
from conftest import load
from pinsmc import metrics
from pinsmc.controllers.base import Controller, ControlOutput
from pinsmc.io import atomic_write
from pinsmc.references import Sinusoid


class IntegralAction(Controller):
    """PD plus an integral state z' = -e: exercises the controller-state path of both modes."""

    name = "test_integral"

    def state_layout(self):
        return {"integral": self.nv}

    def compute(self, x, z, log=False):
        e, de = self.tracking_error(x)
        tau = self.robot.gravity(x.q) - 300.0 * e - 40.0 * de + 200.0 * z
        return ControlOutput(tau, -e, {"e": e} if log else {})


def _case(robot_name="two_link"):
    robot = load(robot_name)
    plant = pinsmc.Plant(robot.perturbed(mass_scale=1.3))
    return robot, plant, Sinusoid(amplitude=0.3, frequency=2.0, size=robot.nv)


@pytest.mark.slow
def test_continuous_mode_converges_to_the_sampled_mode_as_the_period_shrinks():
    robot, plant, ref = _case()
    ctrl = IntegralAction(robot)
    continuous = pinsmc.simulate(plant, ctrl, ref, duration=2.0, dt=1e-4, mode="continuous", q0=[0.1, 0.0])
    gaps = []
    for period in (4e-3, 1e-3):
        sampled = pinsmc.simulate(plant, ctrl, ref, duration=2.0, dt=1e-4, period=period, q0=[0.1, 0.0])
        on_grid = np.isin(np.round(continuous.t, 9), np.round(sampled.t, 9))
        gaps.append(np.abs(continuous.q[on_grid] - sampled.q).max())
    assert gaps[1] < gaps[0] / 2.5  # zero-order hold error shrinks with the period (first order)
    assert gaps[1] < 2e-3
    assert continuous.signals["integral"].shape == (continuous.t.size, 2)


def test_zero_order_hold_keeps_the_command_between_samples():
    robot, _, ref = _case()
    # An open-loop torque that switches every 1 ms, sampled every 10 ms, must act as a held staircase.
    def switching_torque(t):
        return np.array([1.0, -1.0]) * ((t * 1000) % 2 < 1)

    switching = pinsmc.controllers.make("open_loop", robot, torque=switching_torque)
    held = pinsmc.simulate(pinsmc.Plant(robot), switching, ref, duration=0.1, dt=1e-3, period=1e-2)
    constant = pinsmc.simulate(pinsmc.Plant(robot), pinsmc.controllers.make("open_loop", robot, torque=[1.0, -1.0]),
                               ref, duration=0.1, dt=1e-3, period=1e-2)
    np.testing.assert_array_equal(held.tau_cmd, constant.tau_cmd)  # every sample lands on t*1000 even
    np.testing.assert_allclose(held.q, constant.q, atol=1e-14)
    assert held.t.size == 11


def test_runs_are_repeatable_and_leave_the_controller_as_it_was():
    robot, plant, ref = _case()
    ctrl = IntegralAction(robot)
    before = ctrl.parameters()
    first = pinsmc.simulate(plant, ctrl, ref, duration=0.5, q0=[0.2, 0.0])
    assert np.abs(first.controller_state).max() > 0  # the result keeps the final state ...
    np.testing.assert_array_equal(first.controller_state, first.signals["integral"][-1])
    np.testing.assert_array_equal(ctrl.state, np.zeros(2))  # ... the controller is untouched
    assert ctrl.parameters() == before
    second = pinsmc.simulate(plant, ctrl, ref, duration=0.5, q0=[0.2, 0.0])
    np.testing.assert_array_equal(first.q, second.q)
    np.testing.assert_array_equal(first.signals["integral"], second.signals["integral"])


def test_sampled_state_update_is_forward_euler_at_the_samples():
    robot, plant, ref = _case()
    result = pinsmc.simulate(plant, IntegralAction(robot), ref, duration=0.2, dt=1e-3, period=1e-2,
                             q0=[0.2, 0.0])
    integral, error = result.signals["integral"], result.signals["e"]
    np.testing.assert_allclose(np.diff(integral, axis=0), -1e-2 * error[:-1], atol=1e-15)


def test_log_every_decimates_and_shapes_are_consistent():
    robot, plant, ref = _case("double_pendulum_continuous")
    ctrl = pinsmc.controllers.make("computed_torque", robot)
    result = pinsmc.simulate(plant, ctrl, ref, duration=1.0, dt=1e-3, log_every=10)
    assert result.t.shape == (101,) and result.q.shape == (101, 4) and result.v.shape == (101, 2)
    assert result.q_ref.shape == (101, 4) and result.error.shape == (101, 2)
    np.testing.assert_allclose(np.diff(result.t), 1e-2)


def test_result_round_trips_through_npz_with_units(tmp_path):
    robot, plant, ref = _case()
    result = pinsmc.simulate(plant, IntegralAction(robot), ref, duration=0.3, q0=[0.2, 0.0])
    path = result.save(tmp_path / "run" / "result.npz")
    loaded = pinsmc.SimulationResult.load(path)
    np.testing.assert_array_equal(loaded.t, result.t)  # float64 on disk
    for name in ("q", "v", "q_ref", "error", "tau_cmd", "tau_applied", "tau_joint"):  # float32 on disk
        np.testing.assert_allclose(getattr(loaded, name), getattr(result, name), rtol=1.2e-7,
                                   atol=1.2e-7 * np.abs(getattr(result, name)).max())
    np.testing.assert_allclose(loaded.signals["integral"], result.signals["integral"], rtol=1.2e-7)
    assert loaded.metadata["joint_names"] == ["shoulder", "elbow"]
    assert loaded.metadata["perturbation"]["bodies"][0]["mass"] == pytest.approx([0.5, 0.65])
    with np.load(path) as archive:
        assert '"tau_cmd": "N m"' in str(archive["header"])
    np.testing.assert_allclose(metrics.rms_error(loaded), metrics.rms_error(result), rtol=1e-6)
    assert loaded.load_robot().name == "two_link"


def test_atomic_write_leaves_the_old_file_when_the_writer_fails(tmp_path):
    target = tmp_path / "metrics.json"
    target.write_text("old")

    def broken(stream):
        stream.write(b"half")
        raise RuntimeError("disk full")

    with pytest.raises(RuntimeError):
        atomic_write(target, broken)
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["metrics.json"]


@pytest.mark.parametrize("mode", ["sampled", "continuous"])
def test_progress_is_reported_from_zero_to_one(mode):
    robot, plant, ref = _case()
    seen = []
    pinsmc.simulate(plant, pinsmc.controllers.make("computed_torque", robot), ref, duration=0.5, dt=1e-3,
                    mode=mode, progress=seen.append)
    assert seen[0] == 0.0 and seen[-1] == 1.0 and 50 <= len(seen) <= 110
    assert all(b >= a for a, b in zip(seen, seen[1:], strict=False))
