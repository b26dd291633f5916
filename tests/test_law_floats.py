"""The designed laws and the direction estimator compute joint by joint in Python floats: the same numbers.

Each law's torque and state derivative are compared bit for bit with the array expressions of its module
docstring, in the same order of operations, at random states (inside and outside every layer); the
estimator's closed-form solve is compared with LAPACK's.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from conftest import load
from pinsmc.controllers import make
from pinsmc.controllers.base import ControlInput, clamp, sat
from pinsmc.controllers.direction_estimator import RIDGE, least_squares, solve_joint


def inputs(robot, rng: np.random.Generator, count: int = 40) -> list[ControlInput]:
    """Random instants: errors from tiny (inside the layers) to large (outside), velocities of both signs."""
    rows = []
    for k in range(count):
        scale = 10.0 ** rng.uniform(-4, 0)
        q_ref = robot.neutral() + rng.uniform(-1, 1, robot.nv)
        rows.append(ControlInput(0.001 * k, q_ref + scale * rng.normal(size=robot.nv), rng.normal(size=robot.nv),
                                 q_ref, rng.normal(size=robot.nv) * (k % 3), rng.normal(size=robot.nv)))
    return rows


def rnea(law, x: ControlInput, a: np.ndarray) -> np.ndarray:
    return pin.rnea(law.robot.pin_model, law.robot.pin_model.createData(), x.q, x.v, a)


@pytest.fixture(scope="module")
def ur5():
    return load("ur5")


def test_the_first_order_law_in_floats_is_its_array_expression(ur5) -> None:
    rng = np.random.default_rng(1)
    for law in (make("smc", ur5), make("smc", ur5, integral=False, known_direction=[1, -1, 1, 1, -1, 1])):
        for x in inputs(ur5, rng):
            integral = rng.normal(size=ur5.nv) * 1e-2 if law.integral else np.zeros(0)
            e, de = x.q - x.q_ref, x.v - x.v_ref
            if law.integral:
                s = de + 2.0 * law.lam * e + law.lam * law.lam * integral
                a = x.a_ref - 2.0 * law.lam * de - law.lam * law.lam * e - law.linear_gain * s
            else:
                s = de + law.lam * e
                a = x.a_ref - law.lam * de - law.linear_gain * s
            tau = rnea(law, x, a - law.switching_gain * sat(s * (1.0 / law.boundary_layer))) / law.known_direction
            out = law.compute(x, integral, log=True)
            assert np.array_equal(out.tau, tau) and np.array_equal(out.signals["s"], s)


def test_asmc_adaptation_in_floats_is_its_array_expression(ur5) -> None:
    rng = np.random.default_rng(2)
    law = make("asmc", ur5)
    for x in inputs(ur5, rng):
        z = np.concatenate([law.switching_gain0 * rng.uniform(0.0, 3.0, ur5.nv), rng.normal(size=ur5.nv) * 1e-2])
        gain, integral = z[:ur5.nv], z[ur5.nv:]
        e, de = x.q - x.q_ref, x.v - x.v_ref
        s = de + 2.0 * law.lam * e + law.lam * law.lam * integral
        ratio = s * (1.0 / law.boundary_layer)
        rate = (law.adaptation * law.switching_gain0 * clamp(np.abs(ratio) - 1.0, 0.0, 1.0)
                - law.leakage * (gain - law.switching_gain0))
        out = law.compute(x, z)
        assert np.array_equal(out.state_derivative, np.concatenate([rate, e]))


def test_the_terminal_law_in_floats_is_its_array_expression(ur5) -> None:
    rng = np.random.default_rng(3)
    for law in (make("ntsmc", ur5), make("ntsmc", ur5, integral_rate=0.0)):
        r = law.p_num / law.q_den
        for x in inputs(ur5, rng):
            sigma = rng.normal(size=ur5.nv) * 1e-3 if law.integral_rate > 0 else np.zeros(0)
            e, de = x.q - x.q_ref, x.v - x.v_ref
            ade = np.abs(de)
            s = e + (1.0 / law.beta) * (de * ade ** (r - 1.0))
            slope = law.beta / r * law.velocity_layer ** (1.0 - r)
            a = x.a_ref - np.where(ade < law.velocity_layer, slope * de,
                                   law.beta / r * np.copysign(ade ** (2.0 - r), de))
            big_s = s + law.integral_rate * sigma if sigma.size else s
            unit = sat(big_s * (1.0 / law.manifold_layer))
            tau = rnea(law, x, a - law.switching_gain * unit - law.stiffness * big_s)
            out = law.compute(x, sigma, log=True)
            assert np.array_equal(out.tau, tau) and np.array_equal(out.signals["s"], s)
            if sigma.size:
                assert np.array_equal(out.state_derivative, law.manifold_layer * unit - law.integral_rate * sigma)


@pytest.mark.parametrize("name", ["direction_asmc", "monitoring_smc"])
def test_the_direction_law_in_floats_is_its_array_expression(ur5, name: str) -> None:
    rng = np.random.default_rng(4)
    law = make(name, ur5)
    parts = law.layout.parts
    xi_max = law.integral_limit / law.integral_gain
    for x in inputs(ur5, rng):
        z = law.initial_state()
        z[parts.xi] = xi_max * rng.choice([-1.0, -0.5, 0.5, 1.0], ur5.nv)  # at the bounds and inside
        z[parts.held_direction] = rng.choice([-1.0, 1.0], ur5.nv)
        e, de = x.q - x.q_ref, x.v - x.v_ref
        s = de + law.lam * e
        xi = z[parts.xi]
        a = (x.a_ref - law.lam * de - law.linear_gain * s - law.integral_gain * xi
             - law.switching_gain * sat(s * (1.0 / law.boundary_layer)))
        out = law.compute(x, z, log=True)
        assert np.array_equal(out.tau, z[parts.held_direction] * rnea(law, x, a))
        assert np.array_equal(out.state_derivative[parts.xi], np.where((np.abs(xi) >= xi_max) & (s * xi > 0.0),
                                                                       0.0, s))
        assert np.array_equal(out.signals["s"], s)


def test_the_closed_form_solve_agrees_with_lapack() -> None:
    rng = np.random.default_rng(5)
    for condition in (1.0, 1e3, 1e6):
        basis = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        normal = basis @ np.diag([1.0, 1.0 / np.sqrt(condition), 1.0 / condition]) @ basis.T * 1e4
        moment = rng.normal(size=3) * 1e2
        ridged = normal + (np.trace(normal) * RIDGE + 1e-12) * np.eye(3)
        theta = np.linalg.solve(ridged, moment)
        *estimate, inflation = solve_joint(normal.ravel().tolist(), moment.tolist())
        np.testing.assert_allclose(estimate, theta, rtol=1e-9 * condition)
        assert inflation == pytest.approx(normal[0, 0] * np.linalg.inv(ridged)[0, 0], rel=1e-9 * condition)
    assert np.isinf(least_squares(np.zeros((1, 3, 3)), np.zeros((1, 3)))[1][0])  # no data: undetermined
