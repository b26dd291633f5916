"""The unforced, frictionless plant conserves mechanical energy (RK4 at 1 ms over 10 s)."""

from __future__ import annotations

import numpy as np
import pytest

import pinsmc
from conftest import load
from pinsmc.references import Sinusoid


@pytest.mark.parametrize("name", ["two_link", "panda"])
def test_energy_drift_below_1e_6(name):
    robot = load(name)
    plant = pinsmc.Plant(robot)
    controller = pinsmc.controllers.make("open_loop", robot)  # zero torque
    rng = np.random.default_rng(3)
    start = robot.reference_configurations.get("default", np.array([0.3, 0.5]))
    v0 = rng.uniform(-1.0, 1.0, robot.nv)
    hold = Sinusoid(amplitude=0.0, offset=robot.coordinates_from_configuration(start))
    result = pinsmc.simulate(plant, controller, hold, duration=10.0, dt=1e-3, q0=start, v0=v0,
                             integrator="rk4", log_every=10)
    assert result.success
    energy = np.array([plant.energy(q, v) for q, v in zip(result.q, result.v, strict=True)])
    kinetic = np.array([robot.kinetic_energy(q, v) for q, v in zip(result.q, result.v, strict=True)])
    assert np.ptp(result.q) > 0.5  # the arm really swung
    drift = np.abs(energy - energy[0]).max()
    # Measured: 2-link 5.7e-12 J of 19.4 J; Panda (free fall, wrist up to 105 rad/s) 4.4e-5 J of 85 J.
    assert drift / abs(energy[0]) < 1e-6
    assert drift / kinetic.max() < 1e-6  # relative to the energy exchanged: independent of the datum


def test_semi_implicit_euler_is_first_order_and_bounded():
    robot = load("two_link")
    plant = pinsmc.Plant(robot)
    controller = pinsmc.controllers.make("open_loop", robot)
    hold = Sinusoid(amplitude=0.0, offset=[0.3, 0.5])
    drifts = []
    for dt in (2e-3, 1e-3):
        result = pinsmc.simulate(plant, controller, hold, duration=5.0, dt=dt, v0=[1.0, -1.0],
                                 integrator="semi_implicit_euler")
        energy = np.array([plant.energy(q, v) for q, v in zip(result.q, result.v, strict=True)])
        drifts.append(np.abs(energy - energy[0]).max())
    assert 1.6 < drifts[0] / drifts[1] < 2.5  # halving the step halves the (bounded) energy error
