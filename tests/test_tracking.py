"""Computed torque closes the loop: bounded tracking on a perturbed UR5, correct errors across +-pi."""

from __future__ import annotations

import numpy as np

import pinsmc
from conftest import load
from pinsmc import metrics
from pinsmc.references import Sinusoid


def test_computed_torque_tracks_sinusoid_on_perturbed_ur5():
    robot = load("ur5")
    true = robot.perturbed(mass_scale=1.2, mass_spread=0.05, seed=0)  # +20 % masses, seeded spread
    plant = pinsmc.Plant(true, [pinsmc.Saturation()])
    ctrl = pinsmc.controllers.make("computed_torque", robot, kp=400.0, kd=40.0)
    reference = Sinusoid(amplitude=0.4, frequency=1.5, offset=[0.0, -1.2, 1.2, -1.5, 1.2, 0.0])
    result = pinsmc.simulate(plant, ctrl, reference, duration=6.0, dt=1e-3)
    assert result.success
    # Measured max |e| over 1-6 s: below 0.02 rad on every joint; the model error leaves a residual.
    worst = metrics.max_error(result, 1.0, 6.0)
    assert worst.max() < 0.03
    assert worst.max() > 1e-5  # the plant really differs from the model
    # The same controller on the exact model tracks far better: the error comes from the perturbation.
    exact = pinsmc.simulate(pinsmc.Plant(robot), ctrl, reference, duration=6.0, dt=1e-3)
    assert metrics.max_error(exact, 1.0, 6.0).max() < 0.1 * worst.max()


def test_tracking_error_uses_difference_across_the_wrap_of_a_continuous_joint():
    robot = load("double_pendulum_continuous")
    # Joint 1 sweeps through +pi (the angle wraps from +pi to -pi); joint 2 oscillates.
    reference = Sinusoid(amplitude=[1.0, 0.3], frequency=[1.0, 2.0], offset=[np.pi - 0.5, 0.0])
    ctrl = pinsmc.controllers.make("computed_torque", robot, kp=900.0, kd=60.0)
    plant = pinsmc.Plant(robot.perturbed(mass_scale=1.1))
    result = pinsmc.simulate(plant, ctrl, reference, duration=4.0, dt=1e-3)
    assert result.success
    angles = np.array([robot.coordinates_from_configuration(q) for q in result.q_ref])
    assert angles[:, 0].max() > 3.0 and angles[:, 0].min() < -3.0  # the reference really wraps
    naive = np.array([robot.coordinates_from_configuration(q) for q in result.q])[:, 0] - angles[:, 0]
    assert np.abs(naive).max() > 6.0  # plain subtraction of angles jumps by 2 pi at the wrap ...
    assert metrics.max_error(result).max() < 0.05  # ... the manifold difference does not.
    # And the logged error is exactly difference(q_ref, q).
    for k in range(0, result.t.size, 397):
        np.testing.assert_allclose(result.error[k], robot.difference(result.q_ref[k], result.q[k]), atol=1e-12)
