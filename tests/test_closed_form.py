"""The shipped arms reproduce the closed-form models of docs/paper000.md and docs/paper001.md to 1e-10."""

from __future__ import annotations

import numpy as np
import pytest

import closed_form as cf
from conftest import load


def _states(rng: np.random.Generator, n: int, nv: int):
    for _ in range(n):
        yield rng.uniform(-np.pi, np.pi, nv), rng.uniform(-3, 3, nv), rng.uniform(-5, 5, nv)


def test_two_link_matches_feng_closed_form(rng):
    robot = load("two_link")
    for q, v, _ in _states(rng, 100, 2):
        np.testing.assert_allclose(robot.mass_matrix(q), cf.two_link_mass(q), rtol=0, atol=1e-10)
        np.testing.assert_allclose(robot.coriolis_matrix(q, v) @ v, cf.two_link_coriolis_times_v(q, v),
                                   rtol=0, atol=1e-10)
        np.testing.assert_allclose(robot.gravity(q), cf.two_link_gravity(q), rtol=0, atol=1e-10)
        np.testing.assert_allclose(robot.nonlinear_effects(q, v),
                                   cf.two_link_coriolis_times_v(q, v) + cf.two_link_gravity(q), atol=1e-10)


def test_three_link_matches_reconstructed_closed_form(rng):
    robot = load("three_link")
    for q, v, _ in _states(rng, 100, 3):
        np.testing.assert_allclose(robot.mass_matrix(q), cf.three_link_mass(q), rtol=0, atol=1e-10)
        # Pinocchio's C is the Christoffel one, like the closed form: compare the matrices, not only C v.
        np.testing.assert_allclose(robot.coriolis_matrix(q, v), cf.three_link_coriolis(q, v), rtol=0,
                                   atol=1e-10)
        np.testing.assert_allclose(robot.gravity(q), cf.three_link_gravity(q), rtol=0, atol=1e-10)


@pytest.mark.parametrize("name", ["two_link", "three_link"])
def test_forward_dynamics_solves_closed_form(name, rng):
    robot = load(name)
    mass, gravity = (cf.two_link_mass, cf.two_link_gravity) if name == "two_link" else \
        (cf.three_link_mass, cf.three_link_gravity)
    for q, v, tau in _states(rng, 20, robot.nv):
        a = robot.forward_dynamics(q, v, tau)
        bias = robot.coriolis_matrix(q, v) @ v + gravity(q)
        np.testing.assert_allclose(mass(q) @ a + bias, tau, atol=1e-9)
