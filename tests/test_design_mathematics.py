"""The designed laws compute what docs/design.md and docs/unknown_direction.md state, and the numbers those
pages print (gain margins of the sampled loop, poles, adaptation rates) are the laws' own."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import pinsmc
from conftest import load
from pinsmc.controllers import make
from pinsmc.controllers.base import ControlInput
from pinsmc.controllers.sampled_loop import gain_margin, loop_matrix, spectral_radius
from pinsmc.controllers.terminal import DAMPING_PERIOD
from pinsmc.plant import Plant, Wiring
from pinsmc.references import Sinusoid

DOCS = Path(__file__).resolve().parents[1] / "docs"
DESIGNED = ("smc", "asmc", "ntsmc", "antsmc", "monitoring_smc", "direction_asmc")
PERIODS = {"500 Hz": 2e-3, "1 kHz": 1e-3, "2 kHz": 5e-4}


def _table(page: str, heading: str) -> dict[str, list[str]]:
    """The rows of the first markdown table after ``heading`` in ``page``: first cell -> the other cells."""
    lines = (DOCS / page).read_text().split(heading, 1)[1].splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("|"))
    rows = {}
    for line in lines[start + 2:]:
        if not line.startswith("|"):
            break
        cells = [cell.strip() for cell in line.strip("|").split("|")]
        rows[cells[0].strip("`")] = cells[1:]
    return rows


# ------------------------------------------------------------------------------ the sampled loop
def test_the_hold_step_is_the_exact_double_integrator():
    """One period of a held acceleration: e+ = e + T e' + T^2 a / 2, e'+ = e' + T a (kappa = 1, a = -e)."""
    matrix = loop_matrix(np.array([-1.0, 0.0]), None, 0.1, 1.0)
    np.testing.assert_allclose(matrix, [[1 - 0.005, 0.1], [-0.1, 1.0]])


def test_the_gain_margin_of_a_sampled_pd_loop_has_its_closed_form():
    """a = -kp e - kd e' under a hold of period T: the characteristic polynomial is z^2 + a1 z + a0 with
    a1 = kappa (kp T^2/2 + kd T) - 2 and a0 = 1 - kappa (kd T - kp T^2/2). Jury: 1 + a1 + a0 = kappa kp T^2 > 0
    always; 1 - a1 + a0 = 4 - 2 kappa kd T > 0 and |a0| < 1 give kappa < min(2 / (kd T), 2 / (kd T - kp T^2/2)),
    which is 2 / (kd T) (a root leaves through z = -1)."""
    kp, kd, period = 100.0, 15.0, 0.01
    expected = min(2.0 / (kd * period), 2.0 / (kd * period - kp * period ** 2 / 2))
    found = gain_margin(lambda k: loop_matrix(np.array([-kp, -kd]), None, period, k))
    assert expected == pytest.approx(2.0 / (kd * period)) and found == pytest.approx(expected, rel=1e-6)
    assert spectral_radius(loop_matrix(np.array([-kp, -kd]), None, period, 1.01 * expected)) > 1.0
    assert spectral_radius(loop_matrix(np.array([-kp, -kd]), None, period, 0.99 * expected)) < 1.0


@pytest.mark.parametrize("name", DESIGNED)
def test_the_gain_margins_docs_design_prints_are_the_laws_own(name):
    """Each designed law's margin (its largest switching gain, the exact zero-order-hold loop) per period."""
    rows = _table("design.md", "### Gain margins of the sampled loop")
    printed = dict(zip(PERIODS, rows[name], strict=True))
    robot = load("ur5")
    for label, period in PERIODS.items():
        law = make(name, robot, period=period)
        margin = gain_margin(lambda k, law=law: law.sampled_loop(k))
        assert printed[label] == f"{margin:.3g}", f"{name} at {label}: {margin:.4g}, the page prints {printed[label]}"


def test_the_layer_poles_docs_unknown_direction_prints_are_the_laws_own():
    rows = _table("unknown_direction.md", "inside the layer, the poles of")
    robot = load("ur5")
    for label, period in PERIODS.items():
        poles = make("monitoring_smc", robot, period=period).layer_poles()
        assert rows[label] == [f"{poles[0]:.4g}", f"{poles[1]:.4g}"], label


# ------------------------------------------------------------------------------ antsmc's adaptation
def _at(robot, velocity: np.ndarray, error: float = 0.0) -> ControlInput:
    q = robot.neutral()
    return ControlInput(0.0, q + error, velocity, q, velocity, np.zeros(robot.nv))


def _without_effort_limits(robot):
    model = pin.Model(robot.pin_model)
    model.effortLimit[:] = 0.0  # 0 reads as "not given"
    return robot.with_pin_model(model, None)


def test_antsmc_grows_each_factor_by_at_most_adaptation_initial_values_per_second():
    """At ||q'|| = 10 rad/s with the switching saturated (x = 1), at rest (c = c0, no leakage):
    c' = adaptation c0 w with w = c0 phi / (c0 . phi), phi = (1, 10, 100): (2/12, 0.2/12, 2/12) per second.
    On the arm without effort limits: at 10 rad/s the two-link arm's Coriolis torque alone exceeds them."""
    robot = _without_effort_limits(load("two_link"))
    law = make("antsmc", robot, integral_rate=0.0)
    z = law.initial_state()
    x = _at(robot, np.array([10.0, 0.0]), error=10 * float(law.manifold_layer.max()))
    rate = law.compute(x, z).state_derivative[law.layout.parts.bound_factors]
    np.testing.assert_allclose(rate, [2 / 12, 0.2 / 12, 2 / 12], rtol=1e-12)
    assert np.all(rate <= law.adaptation * law.bound_factors0)  # the documented bound


def test_antsmc_adapts_while_the_switching_saturates_on_s_with_the_integrator():
    """S = s + k0 sigma: with sigma = 0.9 phi / k0 and s = 0.5 phi, S / phi = 1.4 and the estimates grow."""
    robot = load("two_link")
    law = make("antsmc", robot)
    phi = law.manifold_layer
    z = law.initial_state()
    z[law.layout.parts.integral] = 0.9 * phi / law.integral_rate
    q = robot.neutral()
    x = ControlInput(0.0, q + 0.5 * phi, np.zeros(2), q, np.zeros(2), np.zeros(2))  # e' = 0: s = e
    rate = law.compute(x, z).state_derivative[law.layout.parts.bound_factors]
    assert rate[0] > 0.0 and np.all(rate[1:] == 0.0)  # at rest (q' = 0) only c0 carries the bound
    z[law.layout.parts.integral] = 0.0  # S = s = 0.5 phi: inside the layer, nothing grows
    assert np.all(law.compute(x, z).state_derivative[law.layout.parts.bound_factors] == 0.0)


# ------------------------------------------------------------------------------ monitoring_smc's start
def test_monitoring_smc_does_not_switch_at_the_first_instant_from_an_initial_error():
    """B = I, e(0) = 0.02 rad at zero velocity error: phi_0 starts at |s(0)| + c_0, so no joint switches."""
    robot = load("two_link")
    reference = Sinusoid(amplitude=0.2, frequency=1.0, size=2)
    q0 = reference.sample(0.0).position + 0.02
    result = pinsmc.simulate(Plant(robot, [Wiring([1.0, 1.0])]), make("monitoring_smc", robot), reference,
                             duration=0.5, dt=1e-3, q0=q0)
    assert result.success
    assert np.all(result.signals["switches"] == 0.0) and np.all(result.signals["direction"] == 1.0)
    np.testing.assert_allclose(result.signals["monitor"][0], np.abs(result.signals["s"][0]))  # |s(t_0)|


# ------------------------------------------------------------------------------ the velocity layer
def test_the_terminal_velocity_layer_is_the_documented_secant():
    """Below v_c the term is (beta / r) v_c^(1-r) e' (continuous at v_c), its slope x T is DAMPING_PERIOD, and
    docs/design.md says so."""
    robot = load("ur5")
    law = make("ntsmc", robot)
    r = law.p_num / law.q_den
    v_c, beta = law.velocity_layer, law.beta
    slope = beta / r * v_c ** (1 - r)
    np.testing.assert_allclose(slope * law.period, DAMPING_PERIOD, rtol=2e-3)
    q = robot.neutral()
    for fraction in (0.5, 1.0 - 1e-9, 2.0):
        de = fraction * v_c
        _, a = law.manifold(ControlInput(0.0, q, de, q, np.zeros(6), np.zeros(6)))
        expected = np.where(fraction < 1.0, slope * de, beta / r * de ** (2 - r))
        np.testing.assert_allclose(-a, expected, rtol=1e-6)
    text = (DOCS / "design.md").read_text()
    assert "(beta / r) v_c^(1-r)" in text and "secant" in text
    assert "with the slope it has at `v_c`" not in text


def test_antsmc_states_the_layer_frequency_its_ceiling_allows():
    """The ceiling's reason gives the largest layer frequency x period; the law at its ceiling has it."""
    robot = load("ur5")
    design = pinsmc.controllers.design("antsmc", robot, 1e-3)
    stated = float(re.search(r"= ([0-9.]+) / period", design.reasons["ceiling_ratio"]).group(1))
    law = make("antsmc", robot, period=1e-3)
    actual = np.sqrt(law.stiffness + law.ceiling_ratio * law.switching_gain / law.manifold_layer) * law.period
    np.testing.assert_allclose(actual, stated, rtol=0.01)
