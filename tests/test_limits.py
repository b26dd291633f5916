"""A URDF placeholder limit (range lower = upper, effort or velocity 0) reads as no limit (docs/validation.md)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

import pinsmc
from pinsmc.controllers import design
from pinsmc.controllers.design import CEILING
from pinsmc.model.inspection import summarize
from pinsmc.model.posture import coordinate_limits, quiet_posture, sinusoid_amplitudes
from pinsmc.model.workspace import workspace

TWO_LINK = Path(__file__).parents[1] / "robots" / "two_link.urdf"
ELBOW_LIMIT = '<limit lower="-6.2832" upper="6.2832" effort="50" velocity="20"/>\n  </joint>\n  <link name="link2">'


def test_the_double_pendulums_placeholder_limits_read_as_none() -> None:
    """example-robot-data's double pendulum: ``<limit lower="0" upper="0" effort="0" velocity="0"/>``."""
    robot = pinsmc.load_robot("double_pendulum")
    assert np.all(robot.pin_model.lowerPositionLimit == 0.0) and np.all(robot.pin_model.upperPositionLimit == 0.0)
    lower, upper = robot.position_limits
    assert np.all(lower == -np.inf) and np.all(upper == np.inf)
    assert np.all(robot.velocity_limit == np.inf) and np.all(robot.effort_limit == np.inf)
    np.testing.assert_array_equal(sinusoid_amplitudes(robot), [0.3, 0.3])  # room for a test sinusoid
    assert np.ptp([robot.random_configuration(np.random.default_rng(k)) for k in range(20)], axis=0).min() > 1.0
    warnings = summarize(robot).warnings
    assert sum("gives no range (lower = upper = 0): read as unlimited" in w for w in warnings) == 2


def test_only_the_joint_without_a_range_is_unlimited() -> None:
    """The two-link arm with its elbow's range replaced by 0.5 / 0.5: the shoulder keeps its limits."""
    text = TWO_LINK.read_text()
    assert text.count(ELBOW_LIMIT) == 1
    robot = pinsmc.load_robot(text.replace(ELBOW_LIMIT, ELBOW_LIMIT.replace('lower="-6.2832" upper="6.2832"',
                                                                            'lower="0.5" upper="0.5"')),
                              side_file=TWO_LINK.with_suffix(".side.toml"))
    lower, upper = coordinate_limits(robot)
    np.testing.assert_array_equal(lower, [-6.2832, -np.inf])
    np.testing.assert_array_equal(upper, [6.2832, np.inf])
    np.testing.assert_array_equal(robot.effort_limit, [50.0, 50.0])


def test_the_design_sees_the_whole_circle_like_the_continuous_twin() -> None:
    """The revolute double pendulum without a range is designed as its continuous twin (same links): over the
    whole circle, not at q = 0 only, where gravity is zero (the pendulum hangs) and M is at its largest."""
    revolute, continuous = pinsmc.load_robot("double_pendulum"), pinsmc.load_robot("double_pendulum_continuous")
    ours, twin = workspace(revolute), workspace(continuous)
    for field in ("mass_diag_min", "mass_diag_max", "gravity_abs_max", "gravity_acceleration_max"):
        np.testing.assert_allclose(getattr(ours, field), getattr(twin, field), rtol=0.05, err_msg=field)
    assert ours.mass_diag_min[0] < 0.9 * ours.mass_diag_max[0]  # the elbow was bent: M_11 varied
    for name in ("smc", "direction_asmc"):
        for key, value in design(name, revolute, 1e-3).params.items():
            if not isinstance(value, str | bool):
                np.testing.assert_allclose(value, design(name, continuous, 1e-3).params[key], rtol=0.05,
                                           err_msg=f"{name}.{key}")
    assert np.all(np.isfinite(quiet_posture(revolute)))


def test_the_quiet_posture_of_an_arm_without_effort_limits_is_judged_by_its_gravity_load() -> None:
    """The two-link arm with effort="0" (none): the posture rule falls back to max |G_i| [N m]; the mid-range
    posture (both links horizontal, the largest load) is no longer chosen by default."""
    text = TWO_LINK.read_text().replace('effort="50"', 'effort="0"')
    robot = pinsmc.load_robot(text, side_file=TWO_LINK.with_suffix(".side.toml"))
    assert np.all(robot.effort_limit == np.inf)
    horizontal = np.abs(robot.gravity(robot.configuration_from_coordinates(np.zeros(2)))).max()
    quiet = np.abs(robot.gravity(robot.configuration_from_coordinates(quiet_posture(robot)))).max()
    assert horizontal > 25.0 and quiet < 0.1 * horizontal


def test_an_unlimited_joints_integral_bound_is_four_times_the_uncertainty_bound() -> None:
    """monitoring_smc / direction_asmc on the double pendulum (no effort limits): integral_limit = 4 eta of the
    first-order design (smc's switching gain); a limited joint keeps max |M^-1| . effort."""
    robot = pinsmc.load_robot("double_pendulum")
    eta = np.asarray(design("smc", robot, 1e-3).params["switching_gain"])
    for name in ("monitoring_smc", "direction_asmc"):
        np.testing.assert_allclose(design(name, robot, 1e-3).params["integral_limit"], CEILING * eta,
                                   rtol=1e-3)
    assert CEILING == 4.0 and np.all(eta > 100.0)  # measured 404 and 734 rad/s^2
    limited = pinsmc.load_robot("two_link")
    space = workspace(limited)
    np.testing.assert_allclose(design("direction_asmc", limited, 1e-3).params["integral_limit"],
                               space.inverse_abs_max @ limited.effort_limit, rtol=1e-3)
