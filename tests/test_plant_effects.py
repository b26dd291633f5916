"""Every plant effect delivers its number, acts in the documented order and respects its window."""

from __future__ import annotations

import numpy as np
import pytest

import pinsmc
from conftest import load
from pinsmc.errors import InvalidParameterError, ShapeError, UnknownNameError
from pinsmc.plant import (
    BiasFault,
    Disturbance,
    Effect,
    Friction,
    LossOfEffectiveness,
    Plant,
    Saturation,
    Stage,
    StuckActuator,
    Wiring,
)
from pinsmc.signals import Sine
from pinsmc.studies.references import paper000_reference

Q, V = np.array([0.2, -0.4]), np.array([0.7, -1.5])


def applied(effects, tau, t=12.0, robot="two_link"):
    return Plant(load(robot), effects).actuator_torque(t, Q, V, np.asarray(tau, float))


def test_saturation_defaults_to_urdf_effort_limits():
    np.testing.assert_allclose(applied([Saturation()], [80.0, -20.0]), [50.0, -20.0])
    np.testing.assert_allclose(applied([Saturation(limit=10.0)], [80.0, -20.0]), [10.0, -10.0])
    np.testing.assert_allclose(applied([Saturation(limit={"elbow": 5.0})], [80.0, -20.0]), [80.0, -5.0])


def test_loss_of_effectiveness_delivers_fraction_of_saturated_command_after_onset():
    effects = [LossOfEffectiveness([0.7, 1.0], start=10.0), Saturation()]
    np.testing.assert_allclose(applied(effects, [80.0, 30.0], t=12.0), [0.7 * 50.0, 30.0])
    np.testing.assert_allclose(applied(effects, [80.0, 30.0], t=9.999), [50.0, 30.0])


def test_wiring_reverses_joint_one():
    np.testing.assert_allclose(applied([Wiring([-1, 1])], [3.0, 4.0]), [-3.0, 4.0])
    np.testing.assert_allclose(applied([Wiring({"shoulder": -1})], [3.0, 4.0]), [-3.0, 4.0])


def test_bias_fault_paper000_form():
    bias = BiasFault(Sine(offset=[2.0, 1.0], amplitude=1.0, frequency=1.0, phase=[0.0, np.pi / 2]), start=10.0)
    t = 11.3
    np.testing.assert_allclose(applied([bias], [1.0, 1.0], t=t), [1.0 + 2 + np.sin(t), 1.0 + 1 + np.cos(t)])
    np.testing.assert_allclose(applied([bias], [1.0, 1.0], t=5.0), [1.0, 1.0])


def test_stuck_actuator_holds_its_value_whatever_the_command():
    stuck = StuckActuator("elbow", value=3.5, start=1.0)
    np.testing.assert_allclose(applied([stuck], [10.0, -40.0], t=2.0), [10.0, 3.5])
    np.testing.assert_allclose(applied([stuck], [10.0, -40.0], t=0.5), [10.0, -40.0])


def test_friction_viscous_coulomb_and_smooth():
    plant = Plant(load("three_link"), [Friction()])  # defaults from three_link.side.toml
    v = np.array([0.5, -0.2, 0.0])
    expected = -(np.array([1.0, 0.5, 0.5]) * v + np.array([2.0, 1.0, 1.0]) * np.sign(v))
    np.testing.assert_allclose(plant.joint_torque(0.0, np.zeros(3), v, np.zeros(3)), expected)
    smooth = Friction(viscous=0.0, coulomb=2.0, velocity_scale=0.01).bind(load("three_link"))
    np.testing.assert_allclose(smooth.torque(v), 2.0 * np.tanh(v / 0.01))


def test_disturbance_adds_its_torque_and_friction_opposes_motion_in_the_dynamics():
    robot = load("two_link")
    d = Disturbance(Sine(amplitude=0.5, frequency=2.0, phase=[0.0, np.pi / 2]), start=10.0)
    plant = Plant(robot, [d, Friction(viscous=[1.0, 2.0], coulomb=0.0)])
    t = 10.4
    a = plant.acceleration(t, Q, V, np.array([1.0, 2.0]))
    tau_joint = np.array([1.0, 2.0]) - np.array([1.0, 2.0]) * V + 0.5 * np.array([np.sin(2 * t), np.cos(2 * t)])
    np.testing.assert_allclose(a, robot.forward_dynamics(Q, V, tau_joint), atol=1e-12)


def test_effects_act_in_stage_order_whatever_the_given_order():
    # tau_act = Phi sat(B tau) + f: saturation first, then wiring, effectiveness, bias.
    effects = [BiasFault([1.0, 0.0]), LossOfEffectiveness([0.5, 1.0]), Wiring([-1, 1]), Saturation(limit=10.0)]
    plant = Plant(load("two_link"), effects)
    assert [e.stage for e in plant.effects] == [Stage.SATURATION, Stage.WIRING, Stage.EFFECTIVENESS, Stage.BIAS]
    np.testing.assert_allclose(plant.actuator_torque(0.0, Q, V, np.array([30.0, 3.0])), [-5.0 + 1.0, 3.0])


def test_simulation_logs_applied_torque_with_the_fault():
    robot = load("two_link")
    plant = Plant(robot, [Saturation(), LossOfEffectiveness([0.7, 0.8], start=0.05)])
    ctrl = pinsmc.controllers.make("computed_torque", robot)
    result = pinsmc.simulate(plant, ctrl, paper000_reference(), duration=0.1, dt=1e-3)
    after = result.t >= 0.05
    expected = np.clip(result.tau_cmd, -50, 50) * np.where(after[:, None], [0.7, 0.8], 1.0)
    np.testing.assert_allclose(result.tau_applied, expected)


@pytest.mark.parametrize("effect, error, match", [
    (lambda: LossOfEffectiveness([1.3, 1.0]), InvalidParameterError, r"effectiveness: expected values in \[0, 1\]"),
    (lambda: Wiring([1, 0]), InvalidParameterError, "Wiring.signs: expected non-zero"),
    (lambda: Saturation(limit=[1.0, 2.0, 3.0]), ShapeError, r"Saturation.limit: expected a scalar, shape \(2,\)"),
    (lambda: StuckActuator("wrist"), UnknownNameError, "unknown joint 'wrist'; known joints: elbow, shoulder"),
    (lambda: Friction(coulomb=-1.0), InvalidParameterError, "Friction.coulomb: expected non-negative"),
])
def test_bad_effect_parameters_are_named(effect, error, match):
    with pytest.raises(error, match=match):
        Plant(load("two_link"), [effect()])


def test_activation_window_is_validated():
    with pytest.raises(InvalidParameterError, match="LossOfEffectiveness.start: expected a finite time >= 0"):
        LossOfEffectiveness([0.5, 0.5], start=-1.0)
    with pytest.raises(InvalidParameterError, match="end: expected a time after start=2.0"):
        Wiring([-1, 1], start=2.0, end=1.0)


def test_held_command_equals_full_torque_path_across_window_boundaries():
    robot = load("two_link")
    effects = [Saturation(), Wiring([-1, 1], start=0.0105), LossOfEffectiveness([0.7, 0.9], start=0.02),
               StuckActuator("elbow", 1.0, start=0.0302), BiasFault(Sine(offset=1.0, amplitude=0.5), start=0.01),
               Friction(viscous=0.3, coulomb=0.2)]
    plant = Plant(robot, effects)
    tau = np.array([70.0, -20.0])
    for t0 in (0.0, 0.01, 0.02, 0.03, 0.04):  # windows open inside some intervals, not others
        held = plant.hold(t0, t0 + 0.01, Q, V, tau)
        np.testing.assert_array_equal(held.tau_applied, plant.actuator_torque(t0, Q, V, tau))
        for t in (t0, t0 + 0.0005, t0 + 0.0051, t0 + 0.0099):
            np.testing.assert_allclose(held.acceleration(t, Q, V), plant.acceleration(t, Q, V, tau), rtol=0,
                                       atol=1e-12)


def test_hold_schedule_gives_the_held_command_of_plant_hold_bit_for_bit(monkeypatch):
    """The per-run schedule keeps one effect chain between switch times, and its numbers are Plant.hold's."""
    robot = load("two_link")
    effects = [Saturation(), Wiring([-1, 1], start=0.0105), LossOfEffectiveness([0.7, 0.9], start=0.02),
               StuckActuator("elbow", 1.0, start=0.0302, end=0.041), BiasFault(Sine(offset=1.0, amplitude=0.5),
                                                                               start=0.01),
               Friction(viscous=0.3, coulomb=0.2)]
    plant = Plant(robot, effects)
    exact = plant.hold
    calls = []
    monkeypatch.setattr(plant, "hold", lambda *args: calls.append(args[0]) or exact(*args))
    schedule = plant.hold_schedule()
    rng = np.random.default_rng(3)
    dt, samples = 1e-3, 60  # switch times on a sample (0.01, 0.02), inside one (0.0105, 0.0302) and at the end (0.041)
    for k in range(samples):
        t0 = k * dt
        q, v, tau = rng.normal(size=2), rng.normal(size=2), 80.0 * rng.normal(size=2)
        kept, reference = schedule.hold(t0, t0 + dt, q, v, tau), exact(t0, t0 + dt, q, v, tau)
        np.testing.assert_array_equal(kept.tau_applied, reference.tau_applied)
        for t in (t0, t0 + 0.5 * dt, t0 + dt):  # the RK4 stage times
            np.testing.assert_array_equal(kept.acceleration(t, q, v), reference.acceleration(t, q, v))
    near = [t0 for t0 in calls if not any(abs(t0 - b) < 2.5 * dt for b in (0.01, 0.0105, 0.02, 0.0302, 0.041))]
    assert near == [] and 0 < len(calls) < samples / 3  # the exact path only next to a switch time



class _Halve(Effect):
    """A constant effect after friction (a test's own): ``tau / 2`` on the joint torque."""

    stage = Stage.DISTURBANCE
    constant_while_active = True

    def apply(self, t, q, v, tau):
        return 0.5 * tau


@pytest.mark.parametrize("fault, friction", [(True, True), (True, False), (False, False)])
def test_a_constant_environment_effect_acts_at_every_stage_and_stays_out_of_the_actuator_output(fault, friction):
    """With or without a time-varying fault (active only in 30-40 ms) and friction: Plant.hold and the schedule
    agree bit for bit, and tau_applied is the actuator output, without the environment's effect."""
    robot = load("two_link")
    effects = [Saturation(), *([BiasFault(Sine(offset=1.0, amplitude=0.5), start=0.03, end=0.04)] if fault else []),
               _Halve(), *([Friction(viscous=0.3, coulomb=0.2)] if friction else [])]
    plant = Plant(robot, effects)
    schedule = plant.hold_schedule()
    tau = np.array([300.0, -20.0])
    for k in range(60):
        t0 = k * 1e-3
        kept, exact = schedule.hold(t0, t0 + 1e-3, Q, V, tau), plant.hold(t0, t0 + 1e-3, Q, V, tau)
        np.testing.assert_array_equal(kept.tau_applied, exact.tau_applied)
        np.testing.assert_array_equal(exact.tau_applied, plant.actuator_torque(t0, Q, V, tau))
        for t in (t0, t0 + 5e-4, t0 + 1e-3):
            np.testing.assert_array_equal(kept.acceleration(t, Q, V), exact.acceleration(t, Q, V))
            np.testing.assert_allclose(exact.acceleration(t, Q, V), plant.acceleration(t, Q, V, tau), rtol=0,
                                       atol=1e-12)
