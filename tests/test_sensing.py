"""The measurement and actuation chains against their closed forms; perfect sensing changes nothing; seeded noise."""

from __future__ import annotations

import math

import numpy as np
import pytest

import pinsmc
from pinsmc.controllers import make
from pinsmc.controllers.base import ControlInput, Controller, ControlOutput
from pinsmc.errors import InvalidParameterError, SettingsError
from pinsmc.plant import Actuation, DeadZone, Plant, Saturation
from pinsmc.plant.drive import Drive
from pinsmc.references import Sinusoid
from pinsmc.sensing import (
    BackwardDifference,
    FirstOrderFilter,
    LevantDifferentiator,
    MeasurementChain,
    MeasurementDelay,
    MeasurementNoise,
    Quantiser,
    TrueVelocity,
    encoder,
)

PERIOD = 1e-3


@pytest.fixture(scope="module")
def robot():
    return pinsmc.load_robot("two_link")


@pytest.fixture(scope="module")
def reference(robot):
    return Sinusoid(amplitude=np.full(robot.nv, 0.4), frequency=np.full(robot.nv, 2.0))


class Reader(Controller):
    """A PD law that logs what it reads (``read_q``, ``read_v``): the controller's side of the chain."""

    name = "reader"

    def compute(self, x: ControlInput, z: np.ndarray, log: bool = False) -> ControlOutput:
        e, e_dot = self.tracking_error(x)
        signals = {"read_q": x.q.copy(), "read_v": x.v.copy()} if log else {}
        return ControlOutput(-400.0 * e - 40.0 * e_dot, z, signals)


def run(robot, reference, sensing=None, actuation=None, duration=0.5, controller=None, **settings):
    plant = Plant(robot, [Saturation()], actuation=actuation)
    return pinsmc.simulate(plant, controller or Reader(robot), reference, duration=duration, sensing=sensing,
                           **settings)


# ------------------------------------------------------------------------------------------- quantiser
def test_quantiser_is_a_staircase_of_its_resolution_with_error_at_most_half_a_count(robot):
    quantiser = Quantiser(counts_per_revolution=2 ** 12).bind(robot)
    step = 2 * math.pi / 2 ** 12
    assert np.allclose(quantiser.resolution, step, rtol=0, atol=0)
    x = np.linspace(-1.0, 1.0, 200_001)
    read = np.array([quantiser.apply(np.array([xi, -xi])) for xi in x[::100]])
    assert np.all(np.abs(read[:, 0] - x[::100]) <= step / 2 + 1e-15)
    counts = read[:, 0] / step
    assert np.allclose(counts, np.round(counts), rtol=0, atol=1e-9)  # whole counts
    jumps = np.diff(read[:, 0])
    assert set(np.round(jumps[jumps != 0] / step, 9)) == {1.0}  # a staircase of steps of one count


def test_the_controller_reads_the_quantised_state_and_the_result_logs_both(robot, reference):
    resolution = 1e-3
    result = run(robot, reference, MeasurementChain(quantiser=Quantiser(resolution=resolution)))
    q, q_measured = result.q, result.signals["q_measured"]
    assert np.array_equal(result.signals["read_q"], q_measured)  # what the controller saw
    assert np.array_equal(result.signals["read_v"], result.signals["v_measured"])
    assert np.array_equal(q_measured, resolution * np.rint(q / resolution))
    assert 0 < np.max(np.abs(q_measured - q)) <= resolution / 2
    assert np.array_equal(result.v, result.signals["v_measured"])  # the true velocity passes through


# ------------------------------------------------------------------------------------------- delays
def test_a_measurement_delay_is_an_exact_shift_of_whole_samples(robot, reference):
    result = run(robot, reference, MeasurementChain(delay=MeasurementDelay(samples=2, time=1e-3)))
    q, read = result.q, result.signals["read_q"]
    assert np.array_equal(read[3:], q[:-3])
    assert np.array_equal(read[:3], np.repeat(q[:1], 3, axis=0))  # the line starts full of the first reading
    assert np.array_equal(result.signals["read_v"][3:], result.v[:-3])


def test_a_computation_delay_is_an_exact_shift_of_the_command(robot, reference):
    result = run(robot, reference, actuation=Actuation(delay_samples=2))
    control = result.control_rate
    assert np.array_equal(control.tau_applied[2:], np.clip(control.tau_cmd[:-2], -50, 50))
    assert np.array_equal(control.tau_applied[:2], np.clip(control.tau_cmd[[0, 0]], -50, 50))
    with pytest.raises(SettingsError, match="delay_time"):
        run(robot, reference, actuation=Actuation(delay_time=1.5e-3))


# ------------------------------------------------------------------------------------------- actuator dynamics
def step_drive(robot, actuation: Actuation, commands: np.ndarray, period: float = PERIOD):
    """The drive's torque into the plant's effects at each sample for a command sequence (k, nv)."""
    drive = Drive(Plant(robot, actuation=actuation), period)
    q, v = np.zeros(robot.nq), np.zeros(robot.nv)
    return np.array([drive.hold(k * period, (k + 1) * period, q, v, tau).tau_applied
                     for k, tau in enumerate(commands)])


def test_a_first_order_lag_follows_its_step_response(robot):
    bandwidth, onset = 20.0, 10
    commands = np.zeros((200, robot.nv))
    commands[onset:] = [5.0, -2.0]
    applied = step_drive(robot, Actuation(bandwidth=bandwidth), commands)
    elapsed = (np.arange(200) - onset) * PERIOD
    expected = np.where(elapsed[:, None] >= 0, [5.0, -2.0] * (1 - np.exp(-2 * math.pi * bandwidth * elapsed))[:, None],
                        0.0)
    assert np.allclose(applied, expected, rtol=0, atol=1e-12)
    assert applied[onset + 1, 0] > 0.5  # it moved, and not at once
    assert applied[onset + 1, 0] < 5.0


def test_the_lag_acts_inside_the_sample_at_each_integrator_stage(robot):
    drive = Drive(Plant(robot, actuation=Actuation(bandwidth=10.0)), PERIOD)
    q, v = np.zeros(robot.nq), np.zeros(robot.nv)
    drive.hold(0.0, PERIOD, q, v, np.zeros(robot.nv))
    held = drive.hold(PERIOD, 2 * PERIOD, q, v, np.array([1.0, 0.0]))
    ideal = Plant(robot)
    mid = 1.5 * PERIOD
    tau_mid = np.array([1.0, 0.0]) * (1 - math.exp(-2 * math.pi * 10.0 * 0.5 * PERIOD))
    assert np.allclose(held.acceleration(mid, q, v), ideal.acceleration(mid, q, v, tau_mid), rtol=1e-12, atol=1e-12)


def test_a_rate_limit_ramps_a_step_at_its_slope(robot):
    rate = 2000.0  # [N m/s]: 2 N m per sample
    commands = np.zeros((30, robot.nv))
    commands[5:] = [15.0, -3.0]
    applied = step_drive(robot, Actuation(rate_limit=rate), commands)
    k = np.arange(30)
    assert np.allclose(applied[:, 0], np.clip((k - 4) * rate * PERIOD, 0.0, 15.0), rtol=0, atol=1e-12)
    assert np.allclose(applied[:, 1], -np.clip((k - 4) * rate * PERIOD, 0.0, 3.0), rtol=0, atol=1e-12)
    assert np.max(np.abs(np.diff(applied, axis=0))) <= rate * PERIOD + 1e-12


def test_a_dead_zone_gives_nothing_inside_its_band_and_the_command_less_the_band_outside(robot):
    plant = Plant(robot, [DeadZone(band=[0.5, 1.0]), Saturation(limit=10.0)])
    q, v = np.zeros(robot.nq), np.zeros(robot.nv)
    for tau in np.linspace(-12.0, 12.0, 97):
        out = plant.actuator_torque(0.0, q, v, np.array([tau, tau]))
        for i, band in enumerate((0.5, 1.0)):
            expected = 0.0 if abs(tau) <= band else float(np.clip(tau - math.copysign(band, tau), -10, 10))
            assert out[i] == pytest.approx(expected, abs=1e-15)
    assert plant.effects[0].stage < plant.effects[1].stage  # before saturation, whatever the order given


# ------------------------------------------------------------------------------------------- velocity estimators
def differentiate(estimator, f: np.ndarray, f_dot0: float, period: float) -> np.ndarray:
    run_ = estimator.run(np.array([f[0]]), np.array([f_dot0]), period)
    return np.array([run_(np.array([x]), np.array([0.0]))[0] for x in f])


@pytest.mark.parametrize(("amplitude", "omega", "period"), [(1.0, math.pi, 1e-3), (0.5, 4 * math.pi, 5e-4)])
def test_levant_differentiates_a_quantised_sine_within_its_accuracy_bound(amplitude, omega, period):
    """Levant (1998, 2003): ``|z1 - f'| <= mu1 (eps L)^(1/2) + nu1 L T`` once converged; held here with 3, 3.

    ``f = A sin(w t)`` read by a quantiser of resolution ``Delta``: ``eps = Delta / 2``, ``L = A w^2`` bounds
    ``|f''|``. The backward difference of the same reading errs by up to ``Delta / T``, several times more.
    """
    t = np.arange(0, 10.0, period)
    truth = amplitude * omega * np.cos(omega * t)
    bound_l = amplitude * omega ** 2
    errors = []
    for bits in (12, 14, 16):
        delta = 2 * math.pi / 2 ** bits
        f = delta * np.rint(amplitude * np.sin(omega * t) / delta)
        estimate = differentiate(LevantDifferentiator(acceleration_bound=bound_l), f, amplitude * omega, period)
        error = np.max(np.abs(estimate - truth)[t >= 1.0])
        assert error <= 3.0 * (math.sqrt(delta / 2 * bound_l) + bound_l * period), (bits, error)
        backward = differentiate(BackwardDifference(), f, amplitude * omega, period)
        assert error < np.max(np.abs(backward - truth)[t >= 1.0]) / (3.0 if bits < 16 else 1.0)
        errors.append(error)
    assert errors[0] > errors[1] > errors[2]  # a finer encoder, a better derivative


def test_levant_is_exact_on_a_clean_signal_to_the_sampling_order():
    omega, period = 2.0, 1e-4
    t = np.arange(0, 4.0, period)
    f = np.sin(omega * t)
    estimate = differentiate(LevantDifferentiator(acceleration_bound=omega ** 2), f, omega, period)
    assert np.max(np.abs(estimate - omega * np.cos(omega * t))[t >= 1.0]) <= 4.0 * omega ** 2 * period


# ------------------------------------------------------------------------------------------- perfect sensing
def test_perfect_sensing_and_an_ideal_actuator_reproduce_the_default_run_bit_for_bit(robot, reference):
    controller = make("smc", robot)
    plain = run(robot, reference, controller=controller)
    for sensing in (MeasurementChain(), MeasurementChain(velocity=TrueVelocity())):
        same = run(robot, reference, sensing, Actuation(), controller=controller)
        for name in ("q", "v", "tau_cmd", "tau_applied"):
            assert np.array_equal(getattr(plain, name), getattr(same, name))
        assert same.signals.keys() == plain.signals.keys() and "sensing" not in same.metadata


# ------------------------------------------------------------------------------------------- noise
def test_seeded_noise_is_reproducible_and_the_seed_matters(robot, reference):
    chain = MeasurementChain(noise=MeasurementNoise(position_std=1e-4, velocity_std=1e-2), seed=11)
    first, again = run(robot, reference, chain), run(robot, reference, chain)
    assert np.array_equal(first.signals["q_measured"], again.signals["q_measured"])
    assert np.array_equal(first.q, again.q)
    other = run(robot, reference, MeasurementChain(noise=chain.noise, seed=12))
    assert not np.array_equal(first.q, other.q)
    noise = first.signals["q_measured"] - first.q
    assert 0.8e-4 < np.std(noise) < 1.2e-4
    assert first.metadata["sensing"]["seed"] == 11


# ------------------------------------------------------------------------------------------- modes and refusals
def test_continuous_mode_honours_the_quantiser_and_refuses_what_it_cannot(robot, reference):
    quantised = run(robot, reference, MeasurementChain(quantiser=Quantiser(resolution=1e-3)), mode="continuous",
                    duration=0.1)
    assert np.array_equal(quantised.signals["read_q"], 1e-3 * np.rint(quantised.q / 1e-3))
    for chain, element in ((encoder(16), "velocity"), (MeasurementChain(delay=MeasurementDelay(1)), "delay"),
                           (MeasurementChain(noise=MeasurementNoise(1e-4)), "noise")):
        with pytest.raises(SettingsError, match=f"sensing.{element}"):
            run(robot, reference, chain, mode="continuous", duration=0.1)
    with pytest.raises(SettingsError, match="actuation"):
        run(robot, reference, actuation=Actuation(bandwidth=50.0), mode="continuous", duration=0.1)


@pytest.mark.parametrize(("build", "message"), [
    (lambda: Quantiser(), "exactly one of resolution"),
    (lambda: Quantiser(resolution=-1.0).bind(pinsmc.load_robot("two_link")), "Quantiser.resolution"),
    (lambda: Actuation(delay_samples=-1), "Actuation.delay_samples"),
    (lambda: Actuation(bandwidth=0.0).bind(pinsmc.load_robot("two_link")), "Actuation.bandwidth"),
    (lambda: Actuation(rate_limit=-5.0).bind(pinsmc.load_robot("two_link")),
     r"Actuation.rate_limit: expected positive rates \[N m/s\] \(inf: none\) for every joint, received -5.0"),
    (lambda: Quantiser(counts_per_revolution=0.0).bind(pinsmc.load_robot("two_link")),
     "Quantiser.counts_per_revolution: expected positive counts"),
    (lambda: FirstOrderFilter(time_constant=[0.01, 0.0]).bind(pinsmc.load_robot("two_link")),
     r"FirstOrderFilter.time_constant: expected positive times \[s\] for every joint, received \[0.01, 0.0\]"),
    (lambda: LevantDifferentiator(acceleration_bound=-1.0).bind(pinsmc.load_robot("two_link")),
     "LevantDifferentiator.acceleration_bound: expected positive bounds"),
    (lambda: MeasurementDelay(samples=1.5), "MeasurementDelay.samples"),
    (lambda: MeasurementChain(seed=-3), "MeasurementChain.seed"),
    (lambda: encoder(16, "kalman"), "unknown velocity estimator"),
])
def test_bad_chain_parameters_are_refused_naming_the_field(build, message):
    with pytest.raises((InvalidParameterError, pinsmc.PinsmcError), match=message):
        build()


# ------------------------------------------------------------------------------------------- files and sweeps
SCENARIO = """
name = "noisy_encoder"
[robot]
source = "two_link"
[[effects]]
type = "saturation"
[[effects]]
type = "dead_zone"
band = 0.05
[reference]
type = "sinusoid"
amplitude = [0.4, -0.4]
frequency = 2.0
[[controllers]]
type = "smc"
[simulation]
duration = 0.3
[sensing]
counts_per_revolution = 65536
position_std = 2e-5
velocity_std = 1e-3
velocity = "first_order"
time_constant = 0.002
seed = 4
[actuation]
delay_samples = 1
bandwidth = 200.0
"""

SWEEP = """
scenario = "noisy_encoder.toml"
samples = 3
seed = 9
controllers = ["smc"]
tolerance = 0.5
[[parameters]]
name = "resolution"
target = "sensing.resolution"
distribution = "uniform"
low = 1e-4
high = 1e-3
[[parameters]]
name = "delay"
target = "actuation.delay_samples"
distribution = "grid"
values = [0, 2]
[[parameters]]
name = "bandwidth"
target = "actuation.bandwidth"
distribution = "uniform"
low = 50.0
high = 300.0
"""


def test_a_scenario_file_builds_the_chains_and_refuses_bad_keys_with_file_and_line(tmp_path):
    from pinsmc.scenarios import load_scenario
    from pinsmc.scenarios.schema import ScenarioError

    path = tmp_path / "noisy_encoder.toml"
    path.write_text(SCENARIO)
    scenario = load_scenario(path)
    result = scenario.run()["smc"]
    assert result.metadata["sensing"]["seed"] == 4
    assert result.metadata["actuation"]["delay_samples"] == 1
    assert result.metadata["plant_effects"][0]["type"] == "DeadZone"
    step = 2 * math.pi / 65536
    assert 0 < np.max(np.abs(result.signals["q_measured"] - result.q)) < step / 2 + 1e-4
    for old, new, key in (("seed = 4", "seed = 4\nbits = 3", "sensing.bits"),
                          ("bandwidth = 200.0", "bandwidth = -1.0", "actuation"),
                          ("time_constant = 0.002", "time_constant = 0.002\nacceleration_bound = 1.0", "sensing")):
        path.write_text(SCENARIO.replace(old, new))
        with pytest.raises(ScenarioError) as caught:
            load_scenario(path).run()
        assert caught.value.key == key and str(path) in str(caught.value)


def test_noise_driven_sweeps_are_bit_identical_across_executors_and_worker_counts(tmp_path):
    from pinsmc.sweep import load_sweep, run_sweep

    (tmp_path / "noisy_encoder.toml").write_text(SCENARIO.replace("counts_per_revolution = 65536", "resolution = 1e-4"))
    (tmp_path / "sweep.toml").write_text(SWEEP)
    sweep = load_sweep(tmp_path / "sweep.toml")
    tables = {}
    for executor, workers in (("serial", None), ("local", 1), ("local", 2)):
        out = tmp_path / f"{executor}{workers}"
        outcome = run_sweep(sweep, out, executor=executor, workers=workers, progress=False, figures=False)
        assert outcome.ran == 6
        tables[(executor, workers)] = (out / "rows.parquet").read_bytes()
        rows = outcome.rows
    assert len(set(tables.values())) == 1
    errors = rows.column("max_abs_error").to_pylist()
    assert len(set(errors)) == 6  # every sample its own values: the parameters reach the run


def test_the_high_frequency_torque_as_a_share_of_the_limit_grows_with_a_coarse_encoder(robot, reference):
    from pinsmc import metrics

    controller = make("smc", robot)
    plain = run(robot, reference, controller=controller, duration=1.0)
    coarse = run(robot, reference, encoder(12), controller=controller, duration=1.0)
    share = metrics.torque_high_frequency_effort_share(coarse, 0.5, 1.0)
    assert np.allclose(share, metrics.torque_high_frequency_rms(coarse, 0.5, 1.0) / 50.0, rtol=1e-12)
    assert np.all(share > 10 * metrics.torque_high_frequency_effort_share(plain, 0.5, 1.0))
