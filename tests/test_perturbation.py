"""Perturbed "true" models: exactly the requested change, reproducible random draws, payloads."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import load
from pinsmc import Payload
from pinsmc.errors import InvalidParameterError, UnknownNameError


def test_mass_scale_scales_masses_and_inertias_and_keeps_the_nominal_untouched():
    robot = load("ur5")
    true = robot.perturbed(mass_scale=1.2)
    for i in range(1, robot.nv + 1):
        before, after = robot.pin_model.inertias[i], true.pin_model.inertias[i]
        assert after.mass == pytest.approx(1.2 * before.mass)
        np.testing.assert_allclose(after.inertia, 1.2 * before.inertia)
        np.testing.assert_allclose(after.lever, before.lever)
    assert true.total_mass == pytest.approx(1.2 * robot.total_mass)
    assert robot.perturbation is None and true.perturbation is not None
    assert list(true.perturbation.mass_ratios().values()) == pytest.approx([1.2] * robot.nv)
    # Same perturbation, different dynamics: gravity torque of a +20 % heavier arm is 1.2x.
    q = robot.random_configuration(np.random.default_rng(0))
    np.testing.assert_allclose(true.gravity(q), 1.2 * robot.gravity(q), rtol=1e-12, atol=1e-12)


def test_per_body_scale_accepts_joint_or_link_names():
    robot = load("two_link")
    true = robot.perturbed(mass_scale={"shoulder": 0.8, "link2": 0.8})
    assert true.link_masses == pytest.approx({"shoulder": 0.4, "elbow": 1.2})


def test_random_perturbation_is_seeded_and_recorded_exactly():
    robot = load("three_link")
    a = robot.perturbed(mass_spread=0.2, com_spread=0.01, inertia_spread=0.1, seed=7)
    b = robot.perturbed(mass_spread=0.2, com_spread=0.01, inertia_spread=0.1, seed=7)
    c = robot.perturbed(mass_spread=0.2, com_spread=0.01, inertia_spread=0.1, seed=8)
    assert a.link_masses == b.link_masses != c.link_masses
    for change, i in zip(a.perturbation.bodies, range(1, 4), strict=True):
        inertia = a.pin_model.inertias[i]
        assert change.mass_after == inertia.mass and 0.8 * 2.0 <= change.mass_after <= 1.2 * 2.0
        np.testing.assert_array_equal(change.com_after, inertia.lever)
        assert np.abs(change.com_after - change.com_before).max() <= 0.01
        np.testing.assert_array_equal(change.inertia_after, inertia.inertia)


def test_payload_adds_its_weight_at_the_frame():
    robot = load("two_link")
    true = robot.perturbed(payload=Payload(mass=2.0, frame="tool"))
    q = np.array([0.3, -0.2])
    # A point mass at the tool, (1.0 + 0.8) m from the shoulder along the arm: extra gravity torque m g x.
    x_tool = np.cos(q[0]) * 1.0 + np.cos(q[0] + q[1]) * 0.8
    x_from_elbow = np.cos(q[0] + q[1]) * 0.8
    np.testing.assert_allclose(true.gravity(q) - robot.gravity(q), 2.0 * 9.8 * np.array([x_tool, x_from_elbow]),
                               atol=1e-12)
    assert true.total_mass == pytest.approx(robot.total_mass + 2.0)


def test_bad_perturbations_are_named():
    robot = load("two_link")
    with pytest.raises(InvalidParameterError, match=r"mass_scale: expected a finite positive number, received -1"):
        robot.perturbed(mass_scale=-1.0)
    with pytest.raises(InvalidParameterError, match="seed: random perturbations"):
        robot.perturbed(mass_spread=0.1)
    with pytest.raises(UnknownNameError, match="unknown body 'forearm'"):
        robot.perturbed(mass_scale={"forearm": 1.1})
    with pytest.raises(InvalidParameterError, match=r"payload.mass: expected a positive mass \[kg\], received 0"):
        Payload(mass=0.0, frame="tool")
