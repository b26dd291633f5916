"""The designed laws and their actuators: commands within the effort limits with the feedback scaled as a whole,
anti-windup while clipped, the reaching reference of a large initial error, and the unknown-direction logic's
discount of clipped samples (docs/design.md, "Effort limits and the reaching phase")."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import pinsmc
from conftest import load
from pinsmc.controllers import design, make
from pinsmc.controllers.actuator_limits import hold_growth, limit_command, scaled_within
from pinsmc.controllers.base import ControlInput
from pinsmc.controllers.design import uncertainty_bound
from pinsmc.controllers.reaching import POSITION_PEAK, VELOCITY_PEAK, profile, reaching_duration
from pinsmc.model.workspace import workspace
from pinsmc.plant import Plant, Saturation
from pinsmc.references import Sinusoid

DESIGNED = ("smc", "asmc", "ntsmc", "antsmc", "monitoring_smc", "direction_asmc")


def _far(robot, error: float) -> ControlInput:
    """At the neutral posture, at rest, ``error`` [rad] from a reference at rest."""
    q = robot.neutral()
    zeros = np.zeros(robot.nv)
    return ControlInput(0.0, q + error, zeros, q, zeros, zeros)


# ------------------------------------------------------------------------------ the scaled command
def test_the_scaled_command_keeps_the_direction_and_the_binding_joint_sits_at_its_limit() -> None:
    base, tau, limit = np.array([1.0, -2.0, 0.5]), np.array([30.0, -12.0, -4.0]), np.array([10.0, 10.0, 10.0])
    scaled = scaled_within(base, tau, limit)
    k = (10.0 - 1.0) / (30.0 - 1.0)  # joint 0 binds
    np.testing.assert_allclose(scaled, base + k * (tau - base), rtol=1e-12)
    assert scaled[0] == 10.0 and np.all(np.abs(scaled) <= limit)
    clipped = np.clip(tau, -limit, limit)  # a per-joint clip turns the feedback's direction
    cosine = np.dot(clipped - base, tau - base) / (np.linalg.norm(clipped - base) * np.linalg.norm(tau - base))
    assert cosine < 0.99
    within = np.array([5.0, -3.0, 1.0])
    assert scaled_within(base, within, limit) is within  # a command that fits is the command itself


def test_a_feed_forward_that_does_not_fit_scales_the_whole_acceleration() -> None:
    robot = load("ur5")
    model, data = robot.pin_model, robot.pin_model.createData()
    q, v = robot.neutral(), np.zeros(robot.nv)
    a_ref = np.full(robot.nv, 500.0)  # the reference's own acceleration is beyond the actuators
    x = ControlInput(0.0, q, v, q, v, a_ref)
    tau = pin.rnea(model, data, q, v, a_ref + 100.0)
    limited = limit_command(model, data, x, tau, robot.effort_limit, None)
    gravity = pin.rnea(model, data, q, v, np.zeros(robot.nv))
    assert np.all(np.abs(limited) <= robot.effort_limit)
    step, full = limited - gravity, tau - gravity
    assert np.dot(step, full) / (np.linalg.norm(step) * np.linalg.norm(full)) > 1.0 - 1e-12  # on top of h0


@pytest.mark.parametrize("name", DESIGNED)
def test_every_designed_law_commands_within_the_effort_limits(name: str) -> None:
    """0.3 rad from a reference at rest on the UR5: the law's raw command is far beyond the limits (the paper
    laws' would be sent as it is); the designed law's is within them, one joint at its limit."""
    robot = load("ur5")
    law = make(name, robot)
    x = _far(robot, 0.3)
    z = law.jump(x, law.initial_state(), 1e-3)
    z[law.layout.parts.reaching_clock] = 0.0  # no reaching offset: the law meets the error itself
    tau = law.compute(x, z).tau
    assert np.all(np.abs(tau) <= robot.effort_limit) and np.any(np.abs(tau) == robot.effort_limit)


# ------------------------------------------------------------------------------ anti-windup
def test_conditional_integration_lets_a_state_shrink_but_not_grow_while_clipped() -> None:
    rate, value = np.array([1.0, -1.0, 1.0, 0.5]), np.array([2.0, 2.0, -1.0, 0.0])
    assert hold_growth(rate, value, False) is rate
    np.testing.assert_array_equal(hold_growth(rate, value, True), [0.0, -1.0, 1.0, 0.0])


@pytest.mark.parametrize(("name", "part"), [("smc", "integral"), ("asmc", "switching_gain"), ("asmc", "integral"),
                                            ("ntsmc", "integral"), ("antsmc", "bound_factors"),
                                            ("monitoring_smc", "xi"), ("direction_asmc", "xi")])
def test_no_integral_or_estimate_grows_while_the_command_is_clipped(name: str, part: str) -> None:
    """The same error grows the state on an arm without effort limits and not on the UR5, whose command clips."""
    robot = load("ur5")
    model = pin.Model(robot.pin_model)
    model.effortLimit[:] = 0.0
    free = robot.with_pin_model(model, None)
    rates = {}
    for label, arm in (("free", free), ("limited", robot)):
        law = make(name, arm, **design(name, robot).params)  # the UR5's gains on both
        x = _far(arm, 0.3)
        z = law.initial_state()
        z[law.layout.parts.reaching_clock] = (1.0, 0.0, 0.0)  # started, no offset
        grow = law.compute(x, z).state_derivative[getattr(law.layout.parts, part)]
        start = law.initial_state()[getattr(law.layout.parts, part)]
        rates[label] = grow * np.sign(np.where(start != 0.0, 1.0, np.sign(grow)))  # growth away from the start
    assert np.any(rates["free"] > 0.0)
    assert np.all(rates["limited"] <= 0.0)


# ------------------------------------------------------------------------------ the reaching reference
def test_the_reaching_profile_meets_its_ends_and_its_acceleration_bound() -> None:
    e0, de0, bound = np.array([0.2, -0.05, 0.0]), np.array([0.0, 0.4, 0.0]), np.array([5.0, 2.0, 1.0])
    duration = reaching_duration(e0, de0, bound)
    r, dr, ddr = profile(0.0, duration, e0, de0)
    np.testing.assert_allclose(r, e0)
    np.testing.assert_allclose(dr, de0)
    np.testing.assert_allclose(ddr, 0.0, atol=1e-12)
    end = profile(duration * (1.0 - 1e-9), duration, e0, de0)
    for value in end:
        np.testing.assert_allclose(value, 0.0, atol=1e-6)
    peak = np.max(np.abs([profile(t, duration, e0, de0)[2] for t in np.linspace(0.0, duration, 2001)]), axis=0)
    assert np.all(peak <= bound * (1.0 + 1e-6))
    still = np.zeros(3)  # from rest the bound is exact: the binding joint uses all of it
    duration = reaching_duration(e0, still, bound)
    peak = np.max(np.abs([profile(t, duration, e0, still)[2] for t in np.linspace(0.0, duration, 2001)]), axis=0)
    assert np.all(peak <= bound * (1.0 + 1e-6)) and np.max(peak / bound) > 1.0 - 1e-4
    assert POSITION_PEAK == pytest.approx(max(abs(-60 * u + 180 * u**2 - 120 * u**3) for u in np.linspace(0, 1, 10001)))
    assert VELOCITY_PEAK >= max(abs(-36 * u + 96 * u**2 - 60 * u**3) for u in np.linspace(0, 1, 10001))


def test_the_first_instant_takes_the_error_over_and_a_run_on_the_reference_is_unchanged() -> None:
    robot = load("ur5")
    law = make("smc", robot)
    x = _far(robot, 0.2)
    z = law.jump(x, law.initial_state(), 1e-3)
    shifted = law.reaching_input(x, z)
    e, de = law.tracking_error(shifted)
    np.testing.assert_allclose(e, 0.0, atol=1e-15)  # the law's own error starts at 0
    np.testing.assert_allclose(de, 0.0)
    assert law.jump(x, z, 1e-3) is z  # only the first instant takes over
    on = _far(robot, 0.0)
    z0 = law.jump(on, law.initial_state(), 1e-3)
    assert law.reaching_input(on, z0) is on  # started on the reference: no offset at all


def test_a_large_initial_error_is_closed_without_saturating() -> None:
    """0.2 rad off on the UR5 with the plant's saturation: the reaching reference keeps every command below the
    limits (without it smc saturates its joints for tens of ms and overshoots); the error is closed by 3 s."""
    robot = load("ur5")
    reference = Sinusoid(amplitude=0.1, frequency=1.0, size=robot.nv, offset=robot.neutral())
    q0 = reference.sample(0.0).position + 0.2
    result = pinsmc.simulate(Plant(robot, [Saturation()]), make("smc", robot), reference, duration=3.0, dt=1e-3,
                             q0=q0)
    assert result.success
    assert np.all(np.abs(result.tau_cmd) < robot.effort_limit)
    assert pinsmc.metrics.max_error(result, 2.5, 3.0).max() < 1e-3


# ------------------------------------------------------------------------------ the unknown-direction logic
@pytest.mark.parametrize("name", ["monitoring_smc", "direction_asmc"])
def test_the_unknown_direction_switching_gain_is_the_uncertainty_bound(name: str) -> None:
    robot = load("ur5")
    for uncertainty in (0.2, 0.5):
        params = design(name, robot, 1e-3, uncertainty=uncertainty).params
        bound = np.array(uncertainty_bound(workspace(robot), uncertainty)[0])
        np.testing.assert_allclose(params["switching_gain"], bound, rtol=1e-3)
        np.testing.assert_allclose(np.array(params["switching_gain"]) / np.array(params["boundary_layer"]),
                                   1.0 / (4 * 1e-3), rtol=1e-3)  # the layer's slope: 1 / (4 period)


def test_the_monitoring_function_holds_while_the_command_is_clipped() -> None:
    robot = load("ur5")
    law = make("monitoring_smc", robot)
    part = law.layout.parts.monitor
    for error, clipped in ((0.3, True), (1e-4, False)):
        x = _far(robot, error)
        z = law.initial_state()
        z[law.layout.parts.reaching_clock] = (1.0, 0.0, 0.0)
        z[part] = 0.5
        out = law.compute(x, z)
        assert law.clipped(out.tau) is clipped
        after = law.update(x, z, out, 1e-3)[part]
        if clipped:
            np.testing.assert_array_equal(after, 0.5)  # a clipped sample is no evidence: the function holds
        else:
            np.testing.assert_allclose(after, 0.5 * np.exp(-law.decay * 1e-3))


def test_the_estimator_weighs_a_clipped_sample_a_tenth() -> None:
    from pinsmc.controllers.direction_estimator import CLIPPED_WEIGHT

    robot = load("ur5")
    law = make("direction_asmc", robot)
    parts = law.layout.parts
    rng = np.random.default_rng(1)
    z = law.initial_state()
    z[parts.mean_command_prev] = rng.normal(size=robot.nv)
    z[parts.mean_v_prev] = rng.normal(size=robot.nv)
    z[parts.command_integral] = 1e-3 * rng.normal(size=robot.nv)
    z[parts.v_prev] = rng.normal(size=robot.nv)
    x = ControlInput(0.0, robot.neutral(), rng.normal(size=robot.nv), robot.neutral(), np.zeros(robot.nv),
                     np.zeros(robot.nv))
    sums = {}
    for clipped in (0.0, 1e-3):
        state = z.copy()
        state[parts.clipped_time] = clipped
        sums[clipped] = law.estimate(x, state, 1e-3)[0][parts.normal]
    assert CLIPPED_WEIGHT == 0.1
    np.testing.assert_allclose(sums[1e-3], CLIPPED_WEIGHT * sums[0.0], rtol=1e-12)
