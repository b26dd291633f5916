"""Designed gains on every arm of the matrix (docs/design.md, "The robot matrix"): each case must complete with
max |e| over 6-10 s <= 0.02 rad on every joint, at most 5 % of the run saturated, and every adaptive estimate
bounded (at 10 s below 10 times its value at 5 s). Add a controller by name to MATRIX_CONTROLLERS."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from pinsmc.controllers import design
from pinsmc.errors import GainWarning
from pinsmc.model.posture import coordinate_limits
from robot_matrix import (
    MATRIX_CONTROLLERS,
    MATRIX_ROBOTS,
    OFFSET,
    OFFSET_CONTROLLERS,
    TORQUE_SHARE,
    load_matrix_robot,
    nominal_torques,
    reference,
    run_case,
)

TOLERANCE = 0.02  # [rad]
SATURATED = 0.05  # fraction of the run
GROWTH = 10.0
_ROBOTS: dict = {}


def robot(name: str):
    if name not in _ROBOTS:
        _ROBOTS[name] = load_matrix_robot(name)
    return _ROBOTS[name]


def check(robot_name: str, controller: str, dt: float) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error", GainWarning)  # designed gains never violate a sampled-data bound
        outcome = run_case(robot_name, controller, dt, robot=robot(robot_name))
    label = f"{controller} on {robot_name} at dt = {dt}"
    assert outcome.status == "completed", f"{label}: {outcome.result.message}"
    assert np.all(outcome.max_error <= TOLERANCE), f"{label}: max |e| over 6-10 s {outcome.max_error.tolist()}"
    assert np.all(outcome.saturated <= SATURATED), f"{label}: saturated fraction {outcome.saturated.tolist()}"
    for name, growth in outcome.growth.items():
        assert np.all(growth < GROWTH), f"{label}: {name} grew {growth.tolist()} times from 5 s to 10 s"
    if "direction" in outcome.result.signals:  # B = I: an unknown-direction law never flips a healthy joint
        after = outcome.result.t > 1.0
        assert np.all(outcome.result.signals["direction"][after] == 1.0), f"{label}: a direction flipped"
    used = outcome.result.metadata["controller_parameters"]
    assert used["period"] == dt
    for name, value in design(controller, robot(robot_name), dt).params.items():  # designed for this period
        if isinstance(value, str | bool):
            assert used[name] == value, f"{label}: {name}"
        else:
            np.testing.assert_allclose(np.broadcast_to(used[name], np.shape(used[name])),
                                       np.broadcast_to(value, np.shape(used[name])), rtol=1e-12, err_msg=label)


@pytest.mark.parametrize("robot_name", MATRIX_ROBOTS)
def test_the_matrix_reference_is_small_and_its_posture_quiet(robot_name: str) -> None:
    """Per joint a 0.25 Hz sinusoid of at most 0.3 rad and a sixth of the range, inside the limits, whose nominal
    torques stay within 40 % of the effort limits (measured worst: 26 %, the two-link arm)."""
    arm = robot(robot_name)
    ref = reference(arm)
    position = ref.sample_grid(np.linspace(0.0, 4.0, 401)).position  # one period
    amplitude = (position.max(axis=0) - position.min(axis=0)) / 2.0
    lower, upper = coordinate_limits(arm)
    np.testing.assert_allclose(amplitude, np.minimum(0.3, (upper - lower) / 6.0), rtol=1e-9)  # exactly that
    assert np.all((position >= lower) & (position <= upper))
    assert np.all(nominal_torques(arm, ref).max(axis=0) <= TORQUE_SHARE * arm.effort_limit)


KNOWN_FAILURES: dict[tuple[str, float, str], str] = {}
"""Matrix cases that fail, pinned as measured: strict, so a fix must remove its entry."""


def _marks(robot_name: str, dt: float, controller: str) -> list:
    reason = KNOWN_FAILURES.get((robot_name, dt, controller))
    return [pytest.mark.xfail(strict=True, raises=AssertionError, reason=reason)] if reason else []


@pytest.mark.slow
@pytest.mark.parametrize(("robot_name", "controller"),
                         [pytest.param(r, c, marks=_marks(r, 1e-3, c), id=f"{r}-{c}")
                          for r in MATRIX_ROBOTS for c in MATRIX_CONTROLLERS])
def test_designed_gains_at_1_khz(robot_name: str, controller: str) -> None:
    check(robot_name, controller, 1e-3)


def _period_cases():
    for robot_name in ("ur5", "panda"):
        for dt in (2e-3, 5e-4):
            for controller in MATRIX_CONTROLLERS:
                yield pytest.param(robot_name, dt, controller, marks=_marks(robot_name, dt, controller),
                                   id=f"{robot_name}-{dt}-{controller}")


@pytest.mark.slow
@pytest.mark.parametrize(("robot_name", "dt", "controller"), list(_period_cases()))
def test_the_design_follows_the_period(robot_name: str, dt: float, controller: str) -> None:
    check(robot_name, controller, dt)


@pytest.mark.slow
def test_adaptation_recovers_an_understated_uncertainty() -> None:
    """Designed for u = 0.02 (25 times too little): asmc's gains grow and beat smc's error by half; antsmc's
    estimates grow, stay within their ceilings, and it tracks."""
    import pinsmc
    from pinsmc import metrics
    from robot_matrix import plant, reference

    arm = robot("ur5")
    ref = reference(arm)
    errors, estimates = {}, {}
    for name in ("smc", "asmc", "antsmc"):
        params = design(name, arm, 1e-3, uncertainty=0.02).params
        result = pinsmc.simulate(plant(arm, ref), pinsmc.controllers.make(name, arm, uncertainty=0.02), ref,
                                 duration=10.0, dt=1e-3)
        assert result.status == "completed"
        errors[name] = metrics.max_error(result, 6.0, 10.0).max()
        estimates[name] = (result.signals.get("bound_factors" if name == "antsmc" else "switching_gain"), params)
    assert errors["asmc"] < 0.5 * errors["smc"] and errors["antsmc"] < TOLERANCE
    gain, params = estimates["asmc"]
    assert np.any(gain[-1] > 2 * np.asarray(params["switching_gain0"])) and np.all(
        gain <= params["switching_gain_max"])
    factors, params = estimates["antsmc"]
    assert factors[-1][0] > 2 * params["bound_factors0"][0] and np.all(factors <= np.asarray(
        params["bound_factors_max"]))


@pytest.mark.slow
@pytest.mark.parametrize(("robot_name", "controller"),
                         [(r, c) for r in MATRIX_ROBOTS for c in MATRIX_CONTROLLERS])
def test_at_250_hz_the_error_stays_within_twice_the_designed_prediction(robot_name: str, controller: str) -> None:
    """The design's predicted max |e| (for the matrix's reference) bounds the observed one to a factor 2.

    direction_asmc on the xarm7, whose light wrist reaches its effort limit at 250 Hz, stays within it (0.54 of
    the prediction): its commands are scaled within the limits.
    """
    robot = load_matrix_robot(robot_name)
    predicted = np.array(design(controller, robot, 4e-3, reference=reference(robot)).accuracy)
    outcome = run_case(robot_name, controller, 4e-3, robot=robot)
    assert outcome.status == "completed"
    assert np.all(outcome.max_error <= 2.0 * predicted)


OFFSET_FAILURES = {
    ("double_pendulum", "monitoring_smc"): "both joints switch and back at the 5 s fault (5.013-5.022 s), as they do "
                                            "from a start on the reference: the fault's kick, not the offset"}
"""Offset cases that fail, pinned as measured (strict)."""


@pytest.mark.slow
@pytest.mark.parametrize(("robot_name", "controller"),
                         [pytest.param(r, c, id=f"{r}-{c}", marks=[pytest.mark.xfail(
                             strict=True, raises=AssertionError, reason=OFFSET_FAILURES[(r, c)])]
                             if (r, c) in OFFSET_FAILURES else [])
                          for r in MATRIX_ROBOTS for c in OFFSET_CONTROLLERS])
def test_a_large_initial_offset_is_closed_within_the_effort_limits(robot_name: str, controller: str) -> None:
    """Started OFFSET off the reference on every joint, 1 kHz: completes, max |e| over 6-10 s <= 0.02 rad, at most
    5 % of the run saturated, the command never beyond the effort limit, and with B = I no direction ever switches.
    python benchmarks/robot_matrix.py --offset prints the figures."""
    arm = robot(robot_name)
    with warnings.catch_warnings():
        warnings.simplefilter("error", GainWarning)
        outcome = run_case(robot_name, controller, robot=arm, initial_offset=OFFSET)
    label = f"{controller} on {robot_name} from {OFFSET}"
    assert outcome.status == "completed", f"{label}: {outcome.result.message}"
    assert np.all(outcome.max_error <= TOLERANCE), f"{label}: max |e| over 6-10 s {outcome.max_error.tolist()}"
    assert np.all(outcome.saturated <= SATURATED), f"{label}: saturated fraction {outcome.saturated.tolist()}"
    assert np.all(np.abs(outcome.result.tau_cmd) <= arm.effort_limit), f"{label}: a command beyond the limit"
    if "direction" in outcome.result.signals:
        assert np.all(outcome.result.signals["direction"] == 1.0), f"{label}: a direction switched"
