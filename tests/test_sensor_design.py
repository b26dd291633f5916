"""The design for a stated sensor: its loop model against closed forms, its choice, its prediction against runs."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.integrate

import pinsmc
from pinsmc import metrics
from pinsmc.controllers import sensor_design as sd
from pinsmc.controllers.sampled_loop import loop_matrix
from pinsmc.errors import InvalidParameterError
from pinsmc.plant import Actuation
from pinsmc.sensing import MeasurementChain, MeasurementDelay, encoder
from robot_matrix import load_matrix_robot, plant, realistic_chain, reference

T = 1e-3


def velocity_only_loop(estimator: sd.Estimator, delay: int = 0) -> sd.Loop:
    """``a = -k v_hat`` on a plant that does not move (kappa = 0): the noise reaches ``a`` open loop."""
    return sd.joint_loop(np.array([0.0, -3.0]), None, T, 0.0, estimator, delay, None)


def band(theta_c: float, power) -> float:
    return scipy.integrate.quad(power, theta_c, math.pi, limit=400)[0] / math.pi


@pytest.mark.parametrize("delay", [0, 2])
def test_backward_difference_noise_above_the_cutoff_is_the_closed_form(delay: int) -> None:
    # a = -k (n_k - n_{k-1}) / T: |H|^2 = (k/T)^2 2 (1 - cos theta); a delay does not change |H|
    k, variance = 3.0, 1e-8
    theta_c = 2 * math.pi * sd.CUTOFF * T
    expected = variance * (k / T) ** 2 * 2 * (math.pi - theta_c + math.sin(theta_c)) / math.pi
    loop = velocity_only_loop(sd.Estimator("backward_difference"), delay)
    assert loop.high_frequency_variance(np.array([variance, 0.0]), T) == pytest.approx(expected, rel=1e-5)


def test_first_order_filter_noise_is_the_filtered_difference() -> None:
    tau, k = 5e-3, 3.0
    alpha = 1 - math.exp(-T / tau)

    def power(theta: float) -> float:
        z = np.exp(1j * theta)
        return abs(k / T * (1 - 1 / z) * alpha / (1 - (1 - alpha) / z)) ** 2

    loop = velocity_only_loop(sd.Estimator("first_order", tau))
    expected = band(2 * math.pi * sd.CUTOFF * T, power)
    assert loop.high_frequency_variance(np.array([1.0, 0.0]), T) == pytest.approx(expected, rel=1e-5)


def test_a_velocity_sensor_without_delay_is_the_laws_own_sampled_loop() -> None:
    robot = pinsmc.load_robot("ur5")
    controller = pinsmc.controllers.make("smc", robot, period=T)
    matrix = controller.sampled_loop(0.7, T, 1)
    feedback, integral = sd.feedback_row(controller.sampled_loop(1.0, T, 1), T)
    assert integral is not None
    np.testing.assert_allclose(loop_matrix(feedback, integral, T, 0.7), matrix, rtol=1e-12)
    loop = sd.joint_loop(feedback, integral, T, 0.7, sd.Estimator("true"), 0, None)
    np.testing.assert_allclose(loop.phi, matrix[[0, 1, 2]][:, [0, 1, 2]], rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("gain_period", [0.5, 0.9, 1.1])
def test_one_sample_of_delay_is_the_closed_form(gain_period: float) -> None:
    # a = -k e' on e'' = a, applied one sample late: v+ = v + T u, u+ = -k v, so lambda^2 - lambda + k T = 0
    # and |lambda| = sqrt(k T) (complex roots for k T > 1/4): stable iff k T < 1
    loop = sd.joint_loop(np.array([0.0, -gain_period / T]), None, T, 1.0, sd.Estimator("true"), 1, None)
    velocity_block = loop.phi[np.ix_([1, 2], [1, 2])]
    assert np.max(np.abs(np.linalg.eigvals(velocity_block))) == pytest.approx(math.sqrt(gain_period), rel=1e-12)


def test_the_actuator_lag_is_an_exact_first_order_hold_step() -> None:
    # with no feedback the applied torque's lag relaxes as exp(-omega T) per sample
    loop = sd.joint_loop(np.array([0.0, 0.0]), None, T, 1.0, sd.Estimator("true"), 0, 20.0)
    assert loop.phi[2, 2] == pytest.approx(math.exp(-2 * math.pi * 20.0 * T), rel=1e-12)


def test_feedback_row_refuses_a_matrix_that_is_not_a_held_loop() -> None:
    with pytest.raises(InvalidParameterError, match="not a held double integrator"):
        sd.feedback_row(np.eye(3) * 0.5, T)


def test_the_chain_states_resolution_noise_and_the_whole_delay() -> None:
    robot = pinsmc.load_robot("ur5")
    chain = MeasurementChain(quantiser=encoder(12).quantiser, delay=MeasurementDelay(samples=1))
    spec = chain.sensor_spec(robot, T, Actuation(delay_samples=2, bandwidth=50.0))
    np.testing.assert_allclose(spec.per_joint("resolution", robot.nv), 2 * math.pi / 4096)
    assert spec.delay == 3 and spec.velocity == "true"
    np.testing.assert_allclose(spec.bandwidth, 50.0)


def test_a_perfect_sensor_keeps_the_perfect_sensing_design() -> None:
    robot = pinsmc.load_robot("ur5")
    design = pinsmc.controllers.design("smc", robot, T, sensing=sd.SensorSpec())
    assert design.bandwidth_scale == 1.0 and design.velocity == "backward_difference"
    assert design.params == pinsmc.controllers.design("smc", robot, T).params


@pytest.mark.parametrize("bits", [16, 12])
def test_a_coarser_encoder_gets_a_lower_bandwidth_and_a_longer_filter(bits: int) -> None:
    robot = pinsmc.load_robot("ur5")
    sensing, actuation = realistic_chain(bits)
    design = pinsmc.controllers.design("smc", robot, T, sensing=sensing, actuation=actuation)
    assert design.bandwidth_scale < 1.0 and design.velocity == "first_order"
    assert max(design.predicted_share) <= sd.BUDGET
    finer = pinsmc.controllers.design("smc", robot, T, sensing=realistic_chain(bits + 2)[0], actuation=actuation)
    assert finer.bandwidth_scale >= design.bandwidth_scale
    assert "bandwidth_scale" in design.reasons and "Levant" in design.reasons["velocity"]
    made = pinsmc.controllers.make("smc", robot, period=T, sensing=sensing, actuation=actuation)
    np.testing.assert_allclose(made.linear_gain, design.params["linear_gain"])
    assert "[sensing] velocity estimator: velocity = 'first_order'" in design.to_toml()


@pytest.mark.parametrize("law", ["smc", "ntsmc", "direction_asmc"])
def test_the_predicted_noise_torque_agrees_with_a_run(law: str) -> None:
    """At the reference's inertia the prediction is within 25 % of the run; the design's (the workspace's
    largest inertia) is an upper bound, and the designed gains meet the budget."""
    robot = load_matrix_robot("ur5")
    sensing, actuation = realistic_chain(16)
    design = pinsmc.controllers.design(law, robot, T, sensing=sensing, actuation=actuation)
    chain = sensing.with_velocity(design.velocity, **design.velocity_options)
    controller = pinsmc.controllers.make(law, robot, period=T, **design.params)
    ref = reference(robot)
    result = pinsmc.simulate(plant(robot, ref, actuation), controller, ref, duration=10.0, dt=T, period=T,
                             sensing=chain)
    assert result.status == "completed"
    measured = metrics.torque_high_frequency_rms(result, 6.0, 10.0)
    spec = chain.sensor_spec(robot, T, actuation)
    acceleration, radius = sd.acceleration_noise(controller, spec, sd.Estimator(design.velocity,
                                                                                **design.velocity_options))
    grid = ref.sample_grid(np.arange(6.0, 10.0, 0.05))
    inertia = np.array([robot.mass_matrix(robot.configuration_from_coordinates(p)) for p in grid.position])
    at_reference = np.sqrt(np.mean((inertia ** 2) @ (acceleration ** 2), axis=0))
    assert radius < 1.0
    np.testing.assert_allclose(at_reference / measured, 1.0, rtol=0.25)
    assert np.all(np.asarray(design.predicted_rms) >= 0.9 * measured)
    share = metrics.torque_high_frequency_effort_share(result, 6.0, 10.0)
    assert np.nanmax(share) <= sd.BUDGET


def test_bad_sensor_requests_are_refused_clearly() -> None:
    robot = pinsmc.load_robot("two_link")
    with pytest.raises(InvalidParameterError, match="SensorSpec.delay"):
        sd.SensorSpec(delay=-1)
    with pytest.raises(InvalidParameterError, match="SensorSpec.resolution"):
        sd.SensorSpec(resolution=-1e-3)
    with pytest.raises(InvalidParameterError, match="budget"):
        pinsmc.controllers.design("smc", robot, T, sensing=sd.SensorSpec(), budget=0.0)
    with pytest.raises(InvalidParameterError, match="sensing: expected a SensorSpec"):
        pinsmc.controllers.design("smc", robot, T, sensing="16 bits")
    with pytest.raises(InvalidParameterError, match="give sensing too"):
        pinsmc.controllers.design("smc", robot, T, budget=0.05)
    with pytest.raises(InvalidParameterError, match="give sensing too"):
        pinsmc.controllers.make("smc", robot, actuation=Actuation(delay_samples=1))
    with pytest.raises(InvalidParameterError, match="no bandwidth scale"):
        pinsmc.controllers.design("smc", robot, T, sensing=sd.SensorSpec(resolution=0.1, delay=1), budget=1e-4)


@pytest.mark.parametrize("delay", [2, 3])
def test_longer_delays_are_the_characteristic_polynomial(delay: int) -> None:
    # v+ = v + T u_{k-d}, u_k = -k v_k: lambda^(d+1) - lambda^d + k T = 0
    gain_period = 0.3
    loop = sd.joint_loop(np.array([0.0, -gain_period / T]), None, T, 1.0, sd.Estimator("true"), delay, None)
    block = loop.phi[1:, 1:]
    expected = np.roots([1.0, -1.0] + [0.0] * (delay - 1) + [gain_period])
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(block)), np.sort_complex(expected), atol=1e-9)
