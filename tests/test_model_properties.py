"""Mathematical properties of every test robot's dynamics (known identities, finite differences)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin


def _state(robot, rng):
    q = robot.random_configuration(rng)
    return q, rng.uniform(-2, 2, robot.nv)


def test_mass_matrix_is_full_symmetric_positive_definite(any_robot, rng):
    for _ in range(20):
        q, _ = _state(any_robot, rng)
        M = any_robot.mass_matrix(q)
        np.testing.assert_array_equal(M, M.T)
        assert np.linalg.eigvalsh(M).min() > 0
        # Both triangles carry the inertia: M e_i equals the torque of a unit acceleration (RNEA).
        zero = np.zeros(any_robot.nv)
        for i in range(any_robot.nv):
            unit = np.eye(any_robot.nv)[i]
            column = any_robot.inverse_dynamics(q, zero, unit) - any_robot.inverse_dynamics(q, zero, zero)
            np.testing.assert_allclose(M[:, i], column, atol=1e-9)


def test_mdot_minus_two_c_is_skew_symmetric(any_robot, rng):
    h = 1e-6
    for _ in range(10):
        q, v = _state(any_robot, rng)
        forward = any_robot.mass_matrix(any_robot.integrate(q, v, h))
        backward = any_robot.mass_matrix(any_robot.integrate(q, v, -h))
        mdot = (forward - backward) / (2 * h)
        N = mdot - 2 * any_robot.coriolis_matrix(q, v)
        scale = max(1.0, np.abs(mdot).max())
        assert np.abs(N + N.T).max() < 1e-6 * scale


def test_inverse_dynamics_inverts_forward_dynamics(any_robot, rng):
    for _ in range(20):
        q, v = _state(any_robot, rng)
        tau = rng.uniform(-10, 10, any_robot.nv)
        a = any_robot.forward_dynamics(q, v, tau)
        np.testing.assert_allclose(any_robot.inverse_dynamics(q, v, a), tau, atol=1e-9)


def test_nonlinear_effects_split_into_coriolis_and_gravity(any_robot, rng):
    q, v = _state(any_robot, rng)
    np.testing.assert_allclose(any_robot.nonlinear_effects(q, v),
                               any_robot.coriolis_matrix(q, v) @ v + any_robot.gravity(q), atol=1e-9)


def test_difference_and_integrate_are_inverse_on_the_manifold(any_robot, rng):
    model = any_robot.pin_model
    for _ in range(10):
        q0 = any_robot.random_configuration(rng)
        dv = rng.uniform(-1, 1, any_robot.nv)
        q1 = any_robot.integrate(q0, dv)
        np.testing.assert_allclose(any_robot.difference(q0, q1), dv, atol=1e-12)
        np.testing.assert_allclose(any_robot.difference(q0, q1), pin.difference(model, q0, q1), atol=1e-12)
        np.testing.assert_allclose(q1, pin.integrate(model, q0, dv), atol=1e-12)


def test_methods_return_fresh_arrays(any_robot, rng):
    q, v = _state(any_robot, rng)
    first = any_robot.gravity(q)
    kept = first.copy()
    any_robot.gravity(any_robot.random_configuration(rng))
    first_mass = any_robot.mass_matrix(q)
    any_robot.mass_matrix(any_robot.random_configuration(rng))
    np.testing.assert_array_equal(first, kept)
    np.testing.assert_array_equal(first_mass, any_robot.mass_matrix(q))


def test_continuous_joint_model_has_nq_greater_than_nv():
    from conftest import load

    robot = load("double_pendulum_continuous")
    assert (robot.nq, robot.nv) == (4, 2) and robot.has_continuous_joints
    theta = np.array([np.pi - 0.1, -np.pi + 0.2])
    q = robot.configuration_from_coordinates(theta)
    np.testing.assert_allclose(np.linalg.norm(q.reshape(2, 2), axis=1), 1.0)
    np.testing.assert_allclose(robot.coordinates_from_configuration(q), theta, atol=1e-12)
