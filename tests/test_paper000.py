"""Paper 000 (ANTSMC vs NTSMC, Feng, Yu & Man 2002): the controllers' law and the paper's claims, in numbers.

Every 20 s run (0.5 ms, sampled, RK4 plant) is simulated once per session through the ``run`` fixture.
Measured values (pinocchio 4.1, numpy 2.4) are recorded next to each assertion; an independent plain-numpy
reimplementation (closed-form model, explicit Euler) agreed with them to about 1 %.
"""

from __future__ import annotations

import numpy as np
import pytest

import pinsmc
from closed_form import two_link_coriolis_times_v, two_link_gravity, two_link_mass
from pinsmc import metrics
from pinsmc.controllers.antsmc import ANTSMC
from pinsmc.controllers.base import ControlInput
from pinsmc.controllers.ntsmc import NTSMC
from pinsmc.controllers.registry import available, make
from pinsmc.controllers.terminal_sliding import sig
from pinsmc.errors import InvalidParameterError, ShapeError
from pinsmc.papers import feng_case, nominal_robot, paper000_case
from pinsmc.references.papers import paper001_reference


@pytest.fixture(scope="module")
def run():
    """``run(label, faults)``: the 20 s paper-000 result, simulated at most once per session."""
    runs: dict[tuple[str, bool], pinsmc.SimulationResult] = {}

    def get(label: str, faults: bool) -> pinsmc.SimulationResult:
        if (label, faults) not in runs:
            result = paper000_case(label, faults).run()
            assert result.success, result.message
            runs[label, faults] = result
        return runs[label, faults]

    return get


def worst(values: np.ndarray) -> float:
    return float(np.max(values))


# ------------------------------------------------------------------------------------------ the law
def nominal_closed_form(q, v):
    """EQUATIONS.md's closed form with the estimated masses (0.4, 1.2 kg): mass terms x 0.8, J exact."""
    rotor = np.diag([5.0, 5.0])
    return (0.8 * (two_link_mass(q) - rotor) + rotor, 0.8 * two_link_coriolis_times_v(q, v),
            0.8 * two_link_gravity(q))


def control_input(q, v, q_ref, v_ref, a_ref, t=0.3):
    return ControlInput(t, *(np.asarray(x, dtype=float) for x in (q, v, q_ref, v_ref, a_ref)))


X = control_input([0.5, -0.4], [0.2, -0.1], [0.45, -0.45], [0.1, 0.3], [0.0, 0.1])


def reference_law(x, bound, p=5, q=3, beta=1.0, delta=1e-5):
    """EQUATIONS.md's NTSMC (eqs. 5-8, squared smoothing) written out with numpy, independently."""
    r = p / q
    e, de = x.q - x.q_ref, x.v - x.v_ref
    s = e + np.sign(de) * np.abs(de) ** r / beta
    m0, cv, g = nominal_closed_form(x.q, x.v)
    tau0 = m0 @ x.a_ref + cv + g - (q / p) * m0 @ (beta * np.sign(de) * np.abs(de) ** (2 - r))
    a = r / beta * np.diag(np.abs(de) ** (r - 1)) @ np.linalg.inv(m0)
    sta = s @ a
    rho = bound[0] + bound[1] * np.linalg.norm(x.q) + bound[2] * x.v @ x.v
    tau1 = -sta / (np.linalg.norm(sta) + delta) ** 2 * np.linalg.norm(s) * np.linalg.norm(a, 2) * rho
    return tau0 + tau1, s, np.linalg.norm(s) * np.linalg.norm(a, 2)


def test_ntsmc_matches_the_equations():
    ctrl = NTSMC(nominal_robot(), bound=(1.0, 2.0, 3.0))
    out = ctrl.compute(X, ctrl.initial_state(), log=True)
    tau, s, _ = reference_law(X, (1.0, 2.0, 3.0))
    np.testing.assert_allclose(out.tau, tau, rtol=1e-10)
    np.testing.assert_allclose(out.signals["s"], s, rtol=1e-12)
    assert out.state_derivative.shape == (0,)


def test_antsmc_matches_the_equations():
    ctrl = ANTSMC(nominal_robot(), b_hat0=(0.1, 0.2, 0.3), gamma=(50.0, 40.0, 30.0))
    z = np.array([1.0, 2.0, 3.0])
    out = ctrl.compute(X, z, log=True)
    tau, _, s_a = reference_law(X, z)
    np.testing.assert_allclose(out.tau, tau, rtol=1e-10)
    phi = np.array([1.0, np.linalg.norm(X.q), X.v @ X.v])
    np.testing.assert_allclose(out.state_derivative, np.array([50.0, 40.0, 30.0]) * s_a * phi, rtol=1e-10)
    np.testing.assert_allclose(ctrl.update(X, z, out, 1e-3), z + 1e-3 * out.state_derivative)
    assert ctrl.state_layout() == {"b_hat": 3}
    np.testing.assert_array_equal(ctrl.initial_state(), [0.1, 0.2, 0.3])


@pytest.mark.parametrize("smoothing", ["squared", "piecewise", "boundary_layer"])
@pytest.mark.parametrize("de", [[0.0, 0.0], [0.0, 0.3], [-0.2, 0.0]])
def test_finite_where_a_loses_rank(smoothing, de):
    """A = 0 (or rank-deficient) when some e'_i = 0: the smoothing turns 0/0 into a finite torque."""
    x = control_input([0.5, -0.4], np.array([0.1, 0.3]) + de, [0.45, -0.45], [0.1, 0.3], [0.0, 0.1])
    for ctrl in (NTSMC(nominal_robot(), smoothing=smoothing), ANTSMC(nominal_robot(), smoothing=smoothing)):
        out = ctrl.compute(x, ctrl.initial_state(), log=True)
        assert np.all(np.isfinite(out.tau)) and np.all(np.isfinite(out.state_derivative))
        if de == [0.0, 0.0]:  # on e' = 0 the robust part vanishes: tau = M0 q_d'' + C0 q' + G0
            m0, cv, g = nominal_closed_form(x.q, x.v)
            np.testing.assert_allclose(out.tau, m0 @ x.a_ref + cv + g, rtol=1e-10)


def test_signed_power_is_finite_at_zero():
    np.testing.assert_array_equal(sig(np.array([-8.0, 0.0, 8.0]), 1 / 3), [-2.0, 0.0, 2.0])
    assert np.all(np.isfinite(sig(np.zeros(3), 2 / 3)))


def test_registered_and_parameters_json_friendly():
    assert {"ntsmc", "antsmc"} <= set(available())
    ctrl = make("antsmc", nominal_robot(), gamma=10.0, beta=[1.0, 2.0])
    params = ctrl.parameters()
    assert params["gamma"] == [10.0, 10.0, 10.0] and params["beta"] == [1.0, 2.0] and params["p"] == 5
    assert make("ntsmc", nominal_robot()).parameters()["bound"] == [1.0, 2.0, 3.0]


# ------------------------------------------------------------------------------------------ validation
@pytest.mark.parametrize(("kwargs", "error", "match"), [
    ({"p": 4}, InvalidParameterError, r"^p: expected a positive odd integer, received 4$"),
    ({"q": 2}, InvalidParameterError, r"^q: expected a positive odd integer, received 2$"),
    ({"p": -5}, InvalidParameterError, r"^p: expected a positive odd integer, received -5$"),
    ({"p": 5.0}, InvalidParameterError, r"^p: expected a positive odd integer, received 5\.0$"),
    ({"p": True}, InvalidParameterError, r"^p: expected a positive odd integer, received True$"),
    ({"p": 7, "q": 3}, InvalidParameterError, r"^p, q: expected 1 < p/q < 2, received p=7, q=3"),
    ({"p": 3, "q": 3}, InvalidParameterError, r"^p, q: expected 1 < p/q < 2, received p=3, q=3"),
    ({"p": 3, "q": 5}, InvalidParameterError, r"p/q = 0\.6"),
    ({"beta": 0.0}, InvalidParameterError, r"^beta: expected positive values"),
    ({"beta": [1.0, 1.0, 1.0]}, ShapeError, r"^beta: expected shape \(2,\)"),
    ({"delta": 0.0}, InvalidParameterError, r"^delta: expected a finite positive number, received 0\.0"),
    ({"smoothing": "tanh"}, InvalidParameterError, r"^smoothing: expected one of .*received 'tanh'"),
])
def test_common_parameter_errors(kwargs, error, match):
    for cls in (NTSMC, ANTSMC):
        with pytest.raises(error, match=match):
            cls(nominal_robot(), **kwargs)


@pytest.mark.parametrize(("kwargs", "error", "match"), [
    ({"gamma": (50.0, 0.0, 50.0)}, InvalidParameterError, r"^gamma: expected positive values, received \[50"),
    ({"gamma": -1.0}, InvalidParameterError, r"^gamma: expected positive values"),
    ({"gamma": (1.0, 2.0)}, ShapeError, r"^gamma: expected shape \(3,\) or a scalar, received shape \(2,\)"),
    ({"b_hat0": (0.1, 0.2, 0.3, 0.4)}, ShapeError, r"^b_hat0: expected shape \(3,\)"),
    ({"b_hat0": (-0.1, 0.2, 0.3)}, InvalidParameterError, r"^b_hat0: expected non-negative values"),
    ({"b_max": (5.0, 0.1, 5.0)}, InvalidParameterError, r"^b_max: expected values >= b_hat0"),
    ({"adapt_on": "q"}, InvalidParameterError, r"^adapt_on: expected 's' or 'e', received 'q'"),
    ({"dead_zone": -1.0}, InvalidParameterError, r"^dead_zone: expected a finite non-negative number, received -1\.0"),
])
def test_antsmc_parameter_errors(kwargs, error, match):
    with pytest.raises(error, match=match):
        ANTSMC(nominal_robot(), **kwargs)


def test_ntsmc_bound_errors():
    with pytest.raises(ShapeError, match=r"^bound: expected shape \(3,\) or a scalar, received shape \(2,\)"):
        NTSMC(nominal_robot(), bound=(1.0, 2.0))
    with pytest.raises(InvalidParameterError, match=r"^bound: expected non-negative values"):
        NTSMC(nominal_robot(), bound=(1.0, -2.0, 3.0))


# ------------------------------------------------------------------------------------------ Feng 2002
@pytest.mark.slow
def test_feng_benchmark_converges_within_3_s():
    result = feng_case("ntsmc1").run()  # 10 s, (b0, b1, b2) = (1, 2, 3)
    assert result.success
    # measured: settling times (2.60, 1.46) s; max |e| over 3-10 s (0.0039, 0.0074) rad
    assert np.all(metrics.settling_time(result, 0.01) <= 3.0)
    assert worst(metrics.max_error(result, 3.0, 10.0)) < 0.01


# ------------------------------------------------------------------------------------------ paper 000
@pytest.mark.slow
def test_antsmc_tracks_after_2_s(run):
    # measured: (0.0084, 0.0051) rad over 2-20 s (max |e| over 0-2 s is the 0.5 rad start)
    assert worst(metrics.max_error(run("antsmc", False), 2.0, 20.0)) <= 0.02


@pytest.mark.slow
def test_ntsmc1_loses_tracking_in_2_5_to_5_8_s(run):
    low = worst(metrics.max_error(run("ntsmc1", False), 2.5, 5.8))  # measured 0.754 rad
    adaptive = worst(metrics.max_error(run("antsmc", False), 2.5, 5.8))  # measured 0.0057 rad (ratio ~130)
    assert low >= 10 * adaptive


@pytest.mark.slow
def test_ntsmc2_chatters_and_saturates_in_the_first_1_5_s(run):
    high, adaptive = run("ntsmc2", False), run("antsmc", False)
    # measured TV(0-1.5 s): NTSMC2 (134391, 213329) N m, ANTSMC (7834, 12805) N m (ratio ~17 per joint).
    # (EQUATIONS.md's ~1966 and ~261 match the sample-to-sample TV only after decimating the log: most
    # of it is period-2 sampling chatter; our independent numpy Euler loop gives our numbers.)
    tv_high = metrics.torque_total_variation(high, 0.0, 1.5)
    tv_adaptive = metrics.torque_total_variation(adaptive, 0.0, 1.5)
    assert np.all(tv_high >= 3 * tv_adaptive)
    # measured: share of torque power above 10 Hz (0.973, 0.994) NTSMC2, (0.627, 0.674) ANTSMC
    share_high = metrics.torque_high_frequency_share(high, 0.0, 1.5)
    assert np.all(share_high > metrics.torque_high_frequency_share(adaptive, 0.0, 1.5))
    # measured: (0.516, 0.567) s at the 50 N m limit
    assert np.all(metrics.time_in_saturation(high, 0.0, 1.5) > 0)


@pytest.mark.slow
def test_antsmc_estimates_rise(run):
    b_hat = run("antsmc", False).signals["b_hat"]
    # measured: (0.1, 0.2, 0.3) -> (7.336, 5.857, 2.196), levelling off (7.330, 5.850, 2.192 at 10 s)
    assert np.all(b_hat[-1] > b_hat[0])
    np.testing.assert_array_equal(b_hat[0], [0.1, 0.2, 0.3])
    assert np.all(np.diff(b_hat, axis=0) >= 0)


@pytest.mark.slow
def test_faults_antsmc_and_ntsmc2_recover_ntsmc1_does_not(run):
    adaptive = worst(metrics.max_error(run("antsmc", True), 12.0, 20.0))  # measured 0.0129 rad
    high = worst(metrics.max_error(run("ntsmc2", True), 12.0, 20.0))  # measured 0.0060 rad
    low = worst(metrics.max_error(run("ntsmc1", True), 12.0, 20.0))  # measured 1.165 rad (ratio ~90)
    assert adaptive <= 0.05 and high <= 0.05
    assert low >= 10 * adaptive


# ------------------------------------------------------------------------------------------ modes, n-DOF
@pytest.mark.parametrize("label", ["ntsmc2", "antsmc"])
def test_continuous_mode_runs(label):
    result = paper000_case(label, True, mode="continuous").run(duration=0.5)
    assert result.success and result.metadata["mode"] == "continuous"
    assert np.all(np.isfinite(result.tau_cmd)) and np.all(np.isfinite(result.signals["s"]))
    if label == "antsmc":
        assert np.all(result.signals["b_hat"][-1] > result.signals["b_hat"][0])


def test_generic_three_dof():
    """A 3-DOF arm (the SVD branch of ||A||), sampled at 0.5 ms for 1 s, started 0.1 rad off."""
    true = pinsmc.load_robot("three_link")
    nominal = true.perturbed(mass_scale=0.9)
    reference = paper001_reference(3)
    # gamma = 1: with the paper's gamma = 50 (or 10) the estimates run away on this arm at 0.5 ms (the
    # law's gain scales with M0^-1); measured max |e| over 0.8-1 s: NTSMC (0.036, 0.041, 0.002),
    # ANTSMC (0.048, 0.037, 0.018) rad.
    for ctrl in (NTSMC(nominal, bound=(5.0, 1.0, 1.0)), ANTSMC(nominal, gamma=1.0)):
        result = pinsmc.simulate(pinsmc.Plant(true), ctrl, reference, duration=1.0, dt=5e-4,
                                 q0=reference.sample(0.0).position + 0.1)
        assert result.success and result.signals["s"].shape == (result.t.size, 3)
        assert worst(metrics.max_error(result, 0.8, 1.0)) < 0.06


def test_continuous_joints_use_the_manifold_error():
    """nq != nv (revolute joints without limits): e = q (-) q_d wraps around, the law stays finite."""
    nominal = pinsmc.load_robot("double_pendulum_continuous").perturbed(mass_scale=0.9)
    q = nominal.configuration_from_coordinates(np.array([3.0, -3.0]))
    q_ref = nominal.configuration_from_coordinates(np.array([-3.0, 3.0]))
    x = ControlInput(0.0, q, np.array([0.1, 0.0]), q_ref, np.zeros(2), np.zeros(2))
    wrapped = np.array([6.0 - 2 * np.pi, 2 * np.pi - 6.0])
    for ctrl in (NTSMC(nominal, bound=(0.05, 0.01, 0.01)), ANTSMC(nominal, b_hat0=0.01, gamma=1.0)):
        out = ctrl.compute(x, ctrl.initial_state(), log=True)
        np.testing.assert_allclose(out.signals["s"], wrapped + np.array([0.1 ** (5 / 3), 0.0]), atol=1e-12)
        assert np.all(np.isfinite(out.tau)) and np.all(np.isfinite(out.state_derivative))
